#!/usr/bin/env bash
# Sensei's one entry point for set-up, build, demo, tests and benchmarks.
#
#   ./run.sh demo          install missing Debian packages, build Release, run the main job
#   ./run.sh test          same set-up, then the whole test suite through ctest (of the
#                          benchmark programs only solver_bench, which a test runs, is built)
#   ./run.sh test asan     the same suite built with AddressSanitizer + UBSan (build-asan/)
#   ./run.sh bench         build Release, run the benchmarks, write JSON to build/bench/
#   ./run.sh build         set-up and build only
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
JOBS=${JOBS:-$(nproc)}

log() { printf '[run.sh] %s\n' "$*" >&2; }

install_packages() {
  local list="$ROOT/.ci/debian-packages.txt" missing=()
  while read -r pkg; do
    pkg=${pkg%%#*}; pkg=${pkg//[[:space:]]/}
    [ -n "$pkg" ] || continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done <"$list"
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing missing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq
    $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

configure_and_build() {  # $1 = build dir, $2.. = extra cmake args; $TARGET: one target only
  local dir=$1; shift
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" --parallel "$JOBS" ${TARGET:+--target "$TARGET"}
}

# The main job: `sensei demo` runs the whole pipeline on cube6 with the oracle expert in
# one command (about 5 minutes of CPU with the default plan rounds): active learning (Algorithms 1 and 2, the oracle's
# demonstrations, recovery), an RRT* plan of every demonstrated task under the learned
# sensitivities, the comparison of demonstration and plan under the ground truth, and the report.
# Outputs in build/demo/: report.md, summary.json, active/, plans/, compare/. A second run reuses
# the demonstrations in build/demo/active/demos/ (seconds instead of minutes for that stage).
# Exit 4 is a run that completed and whose verdict is "NOT ok" (the report's first line says what
# disagrees with the ground truth): the job worked, so the script says so and succeeds.
run_demo() {
  local sensei=$1 out="$ROOT/build/demo" status=0
  "$sensei" --version
  log "sensei demo --out build/demo"
  "$sensei" demo --out "$out" || status=$?
  [ "$status" -eq 0 ] || [ "$status" -eq 4 ] || exit "$status"
  log "verdict: $(head -n 1 "$out/report.md" | cut -c 1-300)"
  log "report: $out/report.md; summary: $out/summary.json"
}

cmd=${1:-demo}
shift || true
case "$cmd" in
  build)
    install_packages
    configure_and_build build -DSENSEI_BUILD_BENCHMARKS=ON
    ;;
  demo)
    install_packages
    TARGET=sensei configure_and_build build  # the main job needs the CLI only
    run_demo "$ROOT/build/app/sensei"
    ;;
  test)
    install_packages
    if [ "${1:-}" = asan ]; then
      configure_and_build build-asan -DSENSEI_SANITIZE=ON -DSENSEI_BUILD_BENCHMARKS=OFF
      cd build-asan
    else
      # The test programs and solver_bench (a test runs it), not the other benchmarks.
      configure_and_build build -DSENSEI_BUILD_BENCHMARKS=OFF
      cd build
    fi
    ctest --output-on-failure --parallel "$JOBS"
    ;;
  bench)
    install_packages
    configure_and_build build -DSENSEI_BUILD_BENCHMARKS=ON
    mkdir -p build/bench
    for b in build/tests/bench/*_bench; do
      name=$(basename "$b")
      log "running $name (pinned to one core)"
      taskset -c 0 "$b" --benchmark_out="build/bench/$name.json" --benchmark_out_format=json "$@"
    done
    log "results in build/bench/*.json"
    ;;
  *)
    echo "usage: ./run.sh demo | test [asan] | bench | build" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# Sensei's one entry point for set-up, build, demo, tests and benchmarks.
#
#   ./run.sh demo          install missing Debian packages, build Release, run the main job
#   ./run.sh test          same set-up, then the whole test suite through ctest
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

configure_and_build() {  # $1 = build dir, $2.. = extra cmake args
  local dir=$1; shift
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" --parallel "$JOBS"
}

# The main job. Until `sensei demo` (issue 9) runs the whole pipeline with active learning, this runs
# each real stage once on cube6, on short budgets (about 3 minutes on 2 cores; outputs in
# build/demo/): scene, costs and a simulation; the three bundled tasks demonstrated by script,
# recorded and replayed bit for bit; sensitivities learned from them (objects no demonstration
# touches are reported unidentifiable); an RRT* plan of one task under the ground truth, with
# puncture and cut checks; and the demonstration and the plan compared side by side.
run_demo() {
  local sensei=$1 out="$ROOT/build/demo"
  "$sensei" --version
  mkdir -p "$out"
  log "sensei scene info cube6"
  "$sensei" scene info cube6
  echo
  log "sensei scene cost cube6 --path cube6-seam-push"
  "$sensei" scene cost cube6 --path cube6-seam-push
  echo
  log "sensei simulate cube6 --path cube6-face-push"
  "$sensei" simulate cube6 --path cube6-face-push
  echo
  local demos=()
  for task in cube6-L1-M1 cube6-L1-H1 cube6-M1-H1; do
    log "sensei record cube6 --task $task --input script:$task (then replay --check)"
    "$sensei" record cube6 --task "$task" --input "script:$task" --out "$out/$task.demo" --force
    "$sensei" replay "$out/$task.demo" --check
    demos+=("$out/$task.demo")
  done
  "$sensei" demos list "$out"
  echo
  log "sensei learn (3 demonstrations, 50 samples each, voxel features)"
  "$sensei" learn "${demos[@]}" --samples 50 --quiet --out "$out/sensitivities.json"
  echo
  log "sensei plan cube6 --task cube6-L1-H1 --sensitivities truth (RRT*, 400 iterations)"
  "$sensei" plan cube6 --task cube6-L1-H1 --sensitivities truth --time 120 --iterations 400 \
    --out "$out/cube6-L1-H1.plan.csv"
  echo
  log "sensei compare: the demonstration and the plan, costs under the ground truth"
  "$sensei" compare "$out/cube6-L1-H1.demo" "$out/cube6-L1-H1.plan.csv" --png "$out/compare.png"
  log "sensei scene render cube6 --out build/demo/cube6.png"
  "$sensei" scene render cube6 --out "$out/cube6.png"
  log "outputs in $out"
}

cmd=${1:-demo}
shift || true
case "$cmd" in
  build)
    install_packages
    configure_and_build build
    ;;
  demo)
    install_packages
    configure_and_build build
    run_demo "$ROOT/build/app/sensei"
    ;;
  test)
    install_packages
    if [ "${1:-}" = asan ]; then
      configure_and_build build-asan -DSENSEI_SANITIZE=ON
      cd build-asan
    else
      configure_and_build build
      cd build
    fi
    ctest --output-on-failure --parallel "$JOBS"
    ;;
  bench)
    install_packages
    configure_and_build build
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

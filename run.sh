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

# The main job. Until the capture, learning and planning stages exist this runs the most complete
# real pipeline there is: both bundled scenes voxelised, the bundled probe paths costed, one path
# executed in the soft-body simulation, one task demonstrated by script, recorded and replayed bit
# for bit, and a picture of cube6 rendered (outputs in build/demo/).
run_demo() {
  local sensei=$1
  "$sensei" --version
  for scene in cube6 planar5; do
    log "sensei scene info $scene"
    "$sensei" scene info "$scene"
    echo
  done
  for path in cube6-face-push cube6-seam-push; do
    log "sensei scene cost cube6 --path $path"
    "$sensei" scene cost cube6 --path "$path"
    echo
  done
  for path in planar5-upper planar5-lower; do
    log "sensei scene cost planar5 --path $path"
    "$sensei" scene cost planar5 --path "$path"
    echo
  done
  log "sensei simulate cube6 --path cube6-face-push"
  "$sensei" simulate cube6 --path cube6-face-push
  echo
  mkdir -p "$ROOT/build/demo"
  log "sensei record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 (then replay --check)"
  "$sensei" record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 \
    --out "$ROOT/build/demo/cube6-L1-M1.demo" --force
  "$sensei" replay "$ROOT/build/demo/cube6-L1-M1.demo" --check
  log "sensei scene render cube6 --out build/demo/cube6.png"
  "$sensei" scene render cube6 --out "$ROOT/build/demo/cube6.png"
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

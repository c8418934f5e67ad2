#!/usr/bin/env bash
# Curvework's one entry point: installs what is missing (Debian 12), builds (Release), then runs or tests.
#   ./build.sh run    start the workstation on the bundled sample project (circles packed on the bunny)
#   ./build.sh test   build and run the whole suite (GUI tests under xvfb-run)
#   ./build.sh build  only install and build
#   ./build.sh fuzz [SECONDS]  the loaders' libFuzzer targets (clang, sanitizers), SECONDS each (default 60)
#   ./build.sh asan   the core and commands suites under AddressSanitizer + UBSan (build-asan/)
#   ./build.sh tsan   the threaded suites under ThreadSanitizer (build-tsan/)
# CURVEWORK_CCACHE=1 compiles through ccache (worth it when build directories are made anew often).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libgl-dev
  libvtk9-dev libeigen3-dev libspectra-dev libosd-dev libopenmesh-dev libcgal-dev
  nlohmann-json3-dev libtinyxml2-dev libgtest-dev libgmock-dev libbenchmark-dev
  libopenvdb-dev libboost-iostreams-dev libtbb-dev lib3mf-dev prusa-slicer
  libsuitesparse-dev
  clang libclang-rt-14-dev
  xvfb xauth libgl1-mesa-dri
)
BUILD_DIR=${CURVEWORK_BUILD_DIR:-build}
FUZZ_DIR=${CURVEWORK_FUZZ_DIR:-build-fuzz}
CI_FUZZ_SECONDS=20  # each fuzz target's share of ./build.sh test
# The programs whose tests run our own threads (WorkPool, the live solver): the only test programs
# the tsan build compiles, so its `ctest -L 'core|commands'` runs exactly their tests.
THREADED_TESTS='test_core_solver|test_core_analysis|test_core_pack|test_commands'

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@";
  else echo "build.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; fi
}

install_missing() {
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "build.sh: installing ${#missing[@]} missing packages: ${missing[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  install_missing
  # ccache only when asked (CURVEWORK_CCACHE=1): with the precompiled headers a cold cache made
  # compiling 22 to 27% slower (it hashes each file's 180 MB header), and a fresh machine's cache
  # is always cold; ninja already rebuilds only what changed.
  local launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER= -DCMAKE_C_COMPILER_LAUNCHER=)
  if [ "${CURVEWORK_CCACHE:-0}" = 1 ] && command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    # Lets ccache cache the files that use a precompiled header.
    export CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
  fi
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  cmake --build "$BUILD_DIR" -j "$(nproc)"
}

# Only the loaders, with clang's libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer.
fuzz() {
  install_missing
  CC=clang CXX=clang++ cmake -S . -B "$FUZZ_DIR" -G Ninja -DCURVEWORK_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cmake --build "$FUZZ_DIR" -j "$(nproc)"
  tests/fuzz/run_fuzzers.sh "$FUZZ_DIR" "$1"
}

# The headless suites, instrumented. $1: address|thread, $2: build directory, $3: ctest labels,
# $4: the test programs to build (a regular expression over target names).
sanitized() {
  install_missing
  cmake -S . -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCURVEWORK_SANITIZE="$1"
  # Only these programs and what they link: the GUI and the benchmarks are not instrumented.
  local targets
  targets=$(cmake --build "$2" --target help | sed -n 's/^\([a-z_]*\): .*/\1/p' | grep -E "^($4)\$" | sort -u)
  cmake --build "$2" -j "$(nproc)" --target $targets
  ctest --test-dir "$2" --output-on-failure -j "$(nproc)" -L "$3"
}

case "${1:-}" in
  run)
    build
    if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
      cat >&2 <<MSG
build.sh: no display found (DISPLAY is not set), so the workstation window cannot open.
  - on a headless machine:  xvfb-run -a $BUILD_DIR/app/curvework resources/samples/bunny-network.cwk
  - or use the batch CLI:   $BUILD_DIR/app/curvework-cli --help
MSG
      exit 2
    fi
    exec "$BUILD_DIR/app/curvework" resources/samples/bunny-network.cwk
    ;;
  test)
    build
    # The whole suite runs inside one virtual X server: the GUI and render tests need GLX.
    xvfb-run -a -s "-screen 0 1920x1200x24" \
      ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)"
    fuzz "$CI_FUZZ_SECONDS"
    ;;
  fuzz) fuzz "${2:-60}" ;;
  asan)
    # Any UBSan finding aborts the test (see cmake/CurveworkSanitizers.cmake); leaks are reported too,
    # but for lib3MF 1.8's own (tests/sanitizers/lsan.supp). The save-crash loop kills fewer times.
    CURVEWORK_CRASH_KILLS=40 LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp" \
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
      sanitized address "${CURVEWORK_ASAN_DIR:-build-asan}" 'core|commands' 'test_core_.*|test_commands.*|crash_helper'
    ;;
  tsan)
    # Qt is not instrumented: its queued-call handoff is suppressed (tests/sanitizers/tsan.supp);
    # the longest history, so that the worker's side of a report keeps the stack those name.
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 history_size=7 suppressions=$PWD/tests/sanitizers/tsan.supp" \
      sanitized thread "${CURVEWORK_TSAN_DIR:-build-tsan}" 'core|commands' "$THREADED_TESTS"
    ;;
  build) build ;;
  *) echo "usage: ./build.sh run|test|build|fuzz [SECONDS]|asan|tsan" >&2; exit 2 ;;
esac

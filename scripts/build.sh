#!/usr/bin/env bash
# Configures and builds one flavour of Drift: release (default), asan (clang, ASan + UBSan,
# with the fuzz targets) or tsan (ThreadSanitizer).
#   scripts/build.sh [release|asan|tsan] [extra cmake targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
flavour=${1:-release}
shift || true
jobs=${DRIFT_JOBS:-2}
# Unity batches (CMake's, 8 sources to a batch): the heavy headers (Beast, nlohmann, Eigen,
# OpenCV, GoogleTest) are parsed once a batch instead of once a file, which halves a cold
# build on 2 cores (README, the test command). DRIFT_UNITY=OFF compiles file by file, for
# quicker rebuilds of one file while working on it.
unity=-DCMAKE_UNITY_BUILD=${DRIFT_UNITY:-ON}
# Ninja where installed, for a new build folder (one made with Makefiles keeps them): it
# compiles a target's sources while the libraries it links are still being built, where
# Makefiles build target after target, so fewer cores stand idle (the sanitizer build: 216 s
# against 249 s cold on 2 cores, for the same CPU time).
generator=()
if [ ! -e "build/$flavour/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
case "$flavour" in
  release) cmake "${generator[@]}" -S . -B build/release -DCMAKE_BUILD_TYPE=Release "$unity" >/dev/null ;;
  # The sanitizer build (ASan + UBSan, clang) serves the test suites and the libFuzzer
  # targets alike; it needs no benchmarks. -O1 with line tables only (what ASan's reports
  # need): most of its compile time is the optimiser on instrumented code, and its tests run
  # as fast as at -O2 -g (README, the test command).
  asan) CC=clang CXX=clang++ cmake "${generator[@]}" -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
          -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" -DDRIFT_SANITIZE=ON \
          -DDRIFT_FUZZ=ON -DDRIFT_BUILD_BENCH=OFF "$unity" >/dev/null ;;
  # ThreadSanitizer, for the engine and server suites: not part of the test command (run it
  # with: scripts/build.sh tsan drift_engine_tests drift_server_tests && ctest --test-dir build/tsan -j2 -L 'engine|server').
  tsan) cmake "${generator[@]}" -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRIFT_TSAN=ON -DDRIFT_BUILD_BENCH=OFF "$unity" >/dev/null ;;
  *) echo "usage: scripts/build.sh [release|asan|tsan] [targets...]" >&2; exit 2 ;;
esac
if [ $# -gt 0 ]; then
  cmake --build "build/$flavour" -j "$jobs" --target "$@"
else
  cmake --build "build/$flavour" -j "$jobs"
fi

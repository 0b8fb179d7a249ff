#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for a bounded time.
#   scripts/fuzz.sh [SECONDS per target, default 30] [target ...]
# Targets: ros_map movingai cloud_import rest_json ws_command http_target (default: all).
# The committed seeds (fuzz/corpus/<target>/) are read, never written: what a run finds
# goes to build/fuzz/corpus/<target>/, and a crash to build/fuzz/crashes/<target>/ with
# the exit code non-zero. The longer documented run: scripts/fuzz.sh 600.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(ros_map movingai cloud_import rest_json ws_command http_target)

scripts/build.sh asan "${targets[@]/#/fuzz_}"  # the sanitizer build holds the fuzzers

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p build/fuzz
rm -f build/fuzz/*.result
# One fuzzer a core (each is one process, one thread): DRIFT_JOBS at once, 2 by default.
jobs=${DRIFT_JOBS:-2}
fuzz_one() {
  local t=$1 work=build/fuzz/corpus/$1 crashes=build/fuzz/crashes/$1 log=build/fuzz/$1.log result
  mkdir -p "$work" "$crashes"
  if build/asan/fuzz/fuzz_"$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3000 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$crashes/" "$work" "fuzz/corpus/$t" >"$log" 2>&1; then
    result=clean
  else
    result="FAILED (see $log and $crashes/)"
  fi
  local runs rate corpus
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  corpus=$(find "$work" -type f | wc -l)
  printf '%-14s %12s %10s %8s %s\n' "$t" "$runs" "$rate" "$corpus" "$result" >"build/fuzz/$t.result"
}
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  fuzz_one "$t" &
done
wait
status=0
printf '%-14s %12s %10s %8s %s\n' target executions exec/s corpus result
for t in "${targets[@]}"; do
  cat "build/fuzz/$t.result"
  grep -q ' clean$' "build/fuzz/$t.result" || status=1
done
exit $status

#!/usr/bin/env bash
# What `drift simulate --mcap` costs, on the demo map and across mine_b:
#   a. the MCAP file's size per simulated minute (time_s of the run's JSON), without and with
#      --candidates (which adds the dwa/candidates topic); the --frames JSONL's size alongside.
#      The file carries a fixed part (the latched map grids and route: large on a big map), so
#      a second run cut at --max-time 30 splits it: marginal B/min = size difference over time
#      difference, fixed = size - marginal * time;
#   b. its wall time: plain, --frames, --frames --mcap and --mcap, 5 runs each, interleaved so
#      that drift in the machine's load hits all alike; medians and the ratios
#      (frames+mcap)/frames (what --mcap adds to a run that keeps its frames) and mcap/plain.
#      The CLI fsyncs each file it writes, so the times include the disk under /tmp.
# Needs a release build (build/release/server/drift). Usage: bench/mcap_size.sh [repeats=5]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/server/drift
reps=${1:-5}
out=$(mktemp -d /tmp/drift-mcap.XXXXXX)
trap 'rm -rf "$out"' EXIT
# mine_b: the whole run of bench/dwa_bench.cpp (WholeRun); 5,15 is rock on mine_b for this chassis.
runs=("demo maps/demo.yaml 4,11.5 76,31.5" "mine_b maps/mine_b.yaml 4.05,12.55 195.95,82.05")

median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
# The run's simulated seconds, from the one-line JSON on stdout.
time_s() { sed -n 's/.*"time_s":\([0-9.e+-]*\).*/\1/p'; }
# Wall seconds of one run (output discarded: the terminal is not what is measured).
wall() { local t0; t0=$(date +%s%N); "$bin" simulate "$@" >/dev/null; echo "$(( $(date +%s%N) - t0 ))" | awk '{print $1 / 1e9}'; }

echo "== a. bytes per simulated minute"
printf '%-7s %-13s %7s %10s %11s %13s %10s %13s\n' map variant time_s mcap_B mcap_B/min marginal_B/min fixed_B frames_B/min
for r in "${runs[@]}"; do
  read -r name map start goal <<<"$r"
  for variant in default --candidates; do
    flags=(--map "$map" --start "$start" --goal "$goal"); [ "$variant" = --candidates ] && flags+=(--candidates)
    t=$("$bin" simulate "${flags[@]}" --mcap "$out/x.mcap" --frames "$out/f.jsonl" | time_s)
    m=$(stat -c %s "$out/x.mcap"); f=$(stat -c %s "$out/f.jsonl")
    t30=$({ "$bin" simulate "${flags[@]}" --max-time 30 --mcap "$out/x.mcap" || true; } | time_s)  # exits 3: timeout
    m30=$(stat -c %s "$out/x.mcap")
    awk -v n="$name" -v v="$variant" -v t="$t" -v m="$m" -v f="$f" -v t30="$t30" -v m30="$m30" 'BEGIN {
      r = (m - m30) / (t - t30)
      printf "%-7s %-13s %7.1f %10d %11.0f %13.0f %10.0f %13.0f\n", n, v, t, m, m * 60 / t, r * 60, m - r * t, f * 60 / t }'
  done
done

echo "== b. wall time, median of $reps interleaved runs (no --candidates)"
printf '%-7s %8s %9s %14s %7s %13s %11s\n' map plain_s frames_s frames+mcap_s mcap_s '(f+m)/frames' mcap/plain
for r in "${runs[@]}"; do
  read -r name map start goal <<<"$r"
  args=(--map "$map" --start "$start" --goal "$goal")
  wall "${args[@]}" >/dev/null  # warm the page cache with the map
  : >"$out/plain"; : >"$out/frames"; : >"$out/both"; : >"$out/mcap"
  for _ in $(seq "$reps"); do
    wall "${args[@]}" >>"$out/plain"
    wall "${args[@]}" --frames "$out/f.jsonl" >>"$out/frames"
    wall "${args[@]}" --frames "$out/f.jsonl" --mcap "$out/x.mcap" >>"$out/both"
    wall "${args[@]}" --mcap "$out/x.mcap" >>"$out/mcap"
  done
  p=$(median <"$out/plain"); f=$(median <"$out/frames"); b=$(median <"$out/both"); m=$(median <"$out/mcap")
  printf '%-7s %8.3f %9.3f %14.3f %7.3f %13.3f %11.3f\n' "$name" "$p" "$f" "$b" "$m" \
    "$(awk -v a="$b" -v c="$f" 'BEGIN {print a / c}')" "$(awk -v a="$m" -v c="$p" 'BEGIN {print a / c}')"
  for v in plain frames both mcap; do echo "  $v [s]: $(paste -sd' ' "$out/$v")"; done
done

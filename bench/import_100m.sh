#!/usr/bin/env bash
# The import of a 100 M-point synthetic cloud: the mine_a layout (160 x 110 m) scanned ten
# times as densely as drift_import_bench's (101 M points, a 1.6 GB binary PCD), read a chunk
# at a time. Measured three ways: `drift import` on the command line (time and the whole
# process's peak RSS), drift_import_bench on the same file against PCL's reading of it alone
# (the peer, as a ratio), and the cloud uploaded to `drift serve` (its import job's time and
# the server's peak RSS, VmHWM). Needs a release build (drift, drift_import_bench), python3,
# 2 GB of disk and 7 GB of memory for the generator.
# Usage: bench/import_100m.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/server/drift
dir=$(mktemp -d /tmp/drift-import.XXXXXX)
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$dir"' EXIT
cloud=$dir/mine_a_100M.pcd
t0=$(date +%s%N)
"$bin" generate --cloud "$cloud" --density 7200 --size 160x110 --seed 11 --encoding binary >/dev/null
echo "generate: $(( ($(date +%s%N) - t0) / 1000000 )) ms, $(( $(stat -c %s "$cloud") / 1000000 )) MB"

bench/timed_import.sh "$dir" "$cloud" -o "$dir/m.yaml" --voxel 0.1

DRIFT_BENCH_CLOUD=$cloud build/release/bench/drift_import_bench 2>/dev/null | grep -E '^(pcl_read|import)/|ratio'

mkdir -p "$dir/data"
"$bin" serve --port 0 --data-dir "$dir/data" --web-dir web --max-upload-mb 2048 --quiet 2>"$dir/log" &
pid=$!
for _ in $(seq 100); do grep -q 'listening on' "$dir/log" && break; sleep 0.1; done
port=$(sed -n 's|.*listening on http://[^:]*:\([0-9]*\)/.*|\1|p' "$dir/log")
api="http://127.0.0.1:$port/api/v1"
t0=$(date +%s%N)
job=$(curl -sf -X POST -T "$cloud" -H "Expect:" "$api/maps?name=dense&format=pcd&resolution=0.1" |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["job"]["id"])')
t1=$(date +%s%N)
while :; do
  state=$(curl -sf "$api/jobs/$job" | python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["state"], j.get("error", {}).get("message", ""))')
  case $state in done*|failed*|cancelled*) break ;; esac
  sleep 0.2
done
t2=$(date +%s%N)
echo "drift serve: upload $(( (t1 - t0) / 1000000 )) ms, import job $(( (t2 - t1) / 1000000 )) ms ($state), peak RSS $(awk '/VmHWM/ {printf "%.2f GB", $2 / 1048576}' "/proc/$pid/status")"

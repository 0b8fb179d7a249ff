#!/usr/bin/env bash
# The soak test: a `drift serve` on a free loopback port with a fresh data folder, and many
# clients at once for a set time (drift_soak: planners, WebSocket simulations, uploads of
# ROS maps and point clouds); reports errors, plan latency and the server's memory every
# 5 s. Fails when any request failed or the server died.
#   bench/soak.sh [SECONDS, default 60] [drift_soak options]
# Needs a release build (scripts/build.sh release drift drift_soak).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
bin=build/release/server/drift
soak=build/release/bench/drift_soak
work=$(mktemp -d)
$bin generate --cloud "$work/small.pcd" --size 30x20 --seed 3 >/dev/null
$bin serve --port 0 --data-dir "$work/data" --quiet 2>"$work/log" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do grep -q listening "$work/log" && break; sleep 0.1; done
port=$(sed -n 's/.*127.0.0.1:\([0-9]*\).*/\1/p' "$work/log" | head -1)
echo "== soak: drift serve pid $pid on port $port for $seconds s"
$soak --port "$port" --pid "$pid" --seconds "$seconds" --png maps/demo.png --cloud "$work/small.pcd" "$@"
kill -0 $pid 2>/dev/null || { echo "soak: the server died"; exit 1; }
# Every soak map was deleted: only the bundled ones are left, and no temporary file.
leftover=$(find "$work/data" -name '*.tmp-*' -o -name 'soak_*' | head -5)
[ -z "$leftover" ] || { echo "soak: left behind: $leftover"; exit 1; }
echo "soak: clean"

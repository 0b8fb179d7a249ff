#!/usr/bin/env bash
# The server's numbers, measured from outside over loopback (README, "Numbers"):
#   1. wrk: POST /api/v1/plan on the demo map at 2, 16 and 64 connections (10 s each);
#   2. drift_load rest: client latency minus the engine time the server reports (overhead);
#   3. drift_load ws: 50 WebSocket simulations at 20 frames per second for 60 s.
# Needs a release build (scripts/build.sh release drift drift_load) and wrk (installed
# here when missing). Usage: bench/load.sh [ws_seconds]
set -euo pipefail
cd "$(dirname "$0")/.."
command -v wrk >/dev/null || { sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo; $sudo apt-get install -y wrk; }
bin=build/release/server/drift
load=build/release/bench/drift_load
data=$(mktemp -d)
log=$(mktemp)
$bin serve --port 0 --data-dir "$data" --quiet 2>"$log" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$data" "$log"' EXIT
for _ in $(seq 100); do grep -q listening "$log" && break; sleep 0.1; done
port=$(sed -n 's/.*127.0.0.1:\([0-9]*\).*/\1/p' "$log" | head -1)
echo "== drift serve pid $pid on port $port"
$load rest --port "$port" --requests 20 >/dev/null  # warm the planning map
for c in 2 16 64; do
  echo "== wrk, $c connections"
  wrk -t 2 -c "$c" -d 10s --latency -s bench/rest_plan.lua "http://127.0.0.1:$port/api/v1/plan" |
    grep -E "Requests/sec|Latency  |50%|99%|Non-2xx|Socket errors"
  sleep 2  # wrk leaves plans of closed connections behind; let them finish
done
echo "== REST overhead (sequential plans)"
$load rest --port "$port" --requests 500
echo "== 50 WebSocket simulations at 20 frames/s"
$load ws --port "$port" --sessions 50 --seconds "${1:-60}" --speed 2 --pid "$pid"

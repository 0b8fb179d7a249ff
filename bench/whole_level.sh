#!/usr/bin/env bash
# `drift serve` holding a whole mine level: a generated 2 km x 1 km level at 0.2 m (10000 x
# 5000 cells; at 0.1 m 200 M cells) as a tile directory (docs/map_formats.md). First the
# level uploaded as one ROS map PNG (stored as tiles as it is read); then, as the page meets
# it: the first tile (the planning map and the tile pyramid are built), a tile of a built
# pyramid, the roadway graph, then a route between the graph's two dead ends farthest apart,
# hierarchical three times (the first on each of the two worker threads takes its search
# state's pages) and flat three times; the server's engine time of each plan (Server-Timing)
# and its search time, and the whole process's peak RSS (VmHWM) after each step; then the
# median engine time of PLANS more hierarchical plans (default 15; both worker threads warm
# by then). Needs a release build and python3.
# Usage: [PLANS=15] bench/whole_level.sh [resolution=0.2]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/server/drift
res=${1:-0.2}
dir=$(mktemp -d /tmp/drift-level.XXXXXX)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT
mkdir -p "$dir/maps" "$dir/data"
t0=$(date +%s%N)
cells=$(awk -v r="$res" 'BEGIN {printf "%d", (2000 / r + 1) * (1000 / r + 1)}')
"$bin" generate --mine-level --size 2000x1000 --resolution "$res" --max-cells "$cells" -o "$dir/maps/level.tiles" >/dev/null
echo "generate: $(( ($(date +%s%N) - t0) / 1000000 )) ms, $(ls "$dir/maps/level.tiles" | wc -l) files, $(du -sm "$dir/maps/level.tiles" | cut -f1) MB"
"$bin" serve --port 0 --data-dir "$dir/data" --maps-dir "$dir/maps" --web-dir web --max-cells "$cells" --quiet 2>"$dir/log" &
pid=$!
for _ in $(seq 100); do grep -q 'listening on' "$dir/log" && break; sleep 0.1; done
port=$(sed -n 's|.*listening on http://[^:]*:\([0-9]*\)/.*|\1|p' "$dir/log")
api="http://127.0.0.1:$port/api/v1"
rss() { awk '/VmHWM/ {printf "%.2f GB", $2 / 1048576}' "/proc/$pid/status"; }
step() {  # label, curl arguments...
  local label=$1; shift
  local t; t=$(curl -s -o "$dir/out" -w '%{time_total}' "$@")
  echo "$label: $(awk -v t="$t" 'BEGIN {printf "%.0f", t * 1000}') ms, peak RSS $(rss)"
}
# The same level uploaded as a ROS map (one PNG), before anything else has grown the process:
# past 16 Mi cells it goes to tiles a row at a time.
"$bin" generate --mine-level --size 2000x1000 --resolution "$res" --max-cells "$cells" --image png -o "$dir/upload.yaml" >/dev/null
step "upload of the level as a ROS map ($(du -m "$dir/upload.png" | cut -f1) MB PNG)" -X POST --data-binary @"$dir/upload.png" "$api/maps?name=uploaded&format=png&resolution=$res"
python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['map']; print('  stored: %dx%d cells, %d free' % (m['width'], m['height'], m['cells']['free']))" "$dir/out"
curl -s "$api/maps/level" | python3 -c 'import json,sys; m=json.load(sys.stdin); print("map: %dx%d cells, %.0f %% free, %d tile levels" % (m["width"], m["height"], 100*m["cells"]["free"]/(m["width"]*m["height"]), m["tiles"]["levels"]))'
step "first tile (planning map + pyramid)" "$api/maps/level/tiles/0/0/0.png"
step "a tile of the built pyramid" "$api/maps/level/tiles/6/20/10.png"
step "roadway graph" "$api/maps/level/graph"
pair=$(python3 - "$dir/out" <<'PY'
import itertools, json, math, sys
g = json.load(open(sys.argv[1]))
ends = [f["geometry"]["coordinates"] for f in g["features"]
        if f["geometry"]["type"] == "Point" and f["properties"]["kind"] == "dead_end" and f["properties"]["clearance_m"] >= 1.5]
a, b = max(itertools.combinations(ends, 2), key=lambda p: math.dist(*p))
print(json.dumps({"start": a, "goal": b}))
PY
)
body_for() {  # search mode: the plan request for the pair
  python3 -c "import json,sys; p=json.loads(sys.argv[1]); p.update(map='level', options={'search': sys.argv[2]}); print(json.dumps(p))" "$pair" "$1"
}
engine_ms() {  # request body, where to write the answer: the engine time the server reports
  curl -s -D - -o "$2" -X POST "$api/plan" -d "$1" | sed -n 's/^[Ss]erver-[Tt]iming: engine;dur=\([0-9.]*\).*/\1/p' | tr -d '\r'
}
for mode in hierarchical hierarchical hierarchical flat flat flat; do
  body=$(body_for "$mode")
  timing=$(engine_ms "$body" "$dir/plan")
  python3 -c "import json,sys; p=json.load(open(sys.argv[1])); print('plan %s: %s, %.0f m, engine %.0f ms, peak RSS ' % (sys.argv[2], p.get('status', p), p.get('length_m', 0), float(sys.argv[3] or 0)), end='')" "$dir/plan" "$mode" "$timing"
  rss; echo
  python3 -c "import json,sys; p=json.load(open(sys.argv[1])); c=p.get('counters', {}); print('  search %.0f ms, %s cells expanded; corridor %s' % (c.get('time_ms', 0), c.get('closed'), p.get('corridor')))" "$dir/plan"
done
body=$(body_for hierarchical)
times=$(for _ in $(seq "${PLANS:-15}"); do
  engine_ms "$body" /dev/null
done)
echo "hierarchical, ${PLANS:-15} more plans: median $(printf '%s\n' $times | sort -n | awk '{v[NR] = $1} END {printf "%.1f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}') ms of engine time (fastest $(printf '%s\n' $times | sort -n | head -1 | awk '{printf "%.1f", $1}'), slowest $(printf '%s\n' $times | sort -n | tail -1 | awk '{printf "%.1f", $1}')), peak RSS $(rss)"

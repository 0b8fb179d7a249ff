#!/usr/bin/env bash
# `drift import CLOUD ARGS...` timed: its time, the whole process's peak RSS, its stages and
# its grid, with the report kept in DIR/report.json (bench/import_100m.sh, import_level.sh).
# Usage: bench/timed_import.sh DIR CLOUD [drift import's options...]
set -euo pipefail
dir=$1 cloud=$2
shift 2
bin="$(dirname "$0")/../build/release/server/drift"
/usr/bin/time -f '%e %M' -o "$dir/time" "$bin" import "$cloud" "$@" >"$dir/report.json" 2>/dev/null
read -r secs kb <"$dir/time"
python3 - "$dir/report.json" "$secs" "$kb" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("drift import: %s s, peak RSS %.2f GB, streamed %s" % (sys.argv[2], int(sys.argv[3]) / 1048576, r["streamed"]))
print("  stages: " + ", ".join("%s %.0f ms (%d)" % (s["stage"], s["ms"], s["points"]) for s in r["stages"]))
print("  grid %dx%d, %d free cells" % (r["width"], r["height"], r["free_cells"]))
PY

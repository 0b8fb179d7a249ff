#!/usr/bin/env bash
# The import of a whole mine level's cloud: `drift generate --mine-level --cloud` over
# 2 km x 1 km (haulage drifts, panels, a ramp; 119 M points at --density 100, a 1.9 GB
# binary_compressed PCD, no tilt so the truth's frame is the import's), imported at 0.2 m
# (0.2 m voxels, as the server imports) into a tile directory. Prints the import's time, the
# whole process's peak RSS and its stages, and its free space against the generator's
# scanned truth (drift_free_iou). Needs a release build (drift, drift_free_iou), python3,
# 2 GB of disk and 12 GB of memory for the generator.
# Usage: bench/import_level.sh [WxH]     (default 2000x1000)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-2000x1000}
bin=build/release/server/drift
dir=$(mktemp -d /tmp/drift-level.XXXXXX)
trap 'rm -rf "$dir"' EXIT
cloud=$dir/level.pcd
t0=$(date +%s%N)
"$bin" generate --mine-level --cloud "$cloud" -o "$dir/truth.yaml" --resolution 0.2 --size "$size" --seed 7 --density 100 --tilt 0,0 >/dev/null
echo "generate: $(( ($(date +%s%N) - t0) / 1000000 )) ms, $(( $(stat -c %s "$cloud") / 1000000 )) MB"

bench/timed_import.sh "$dir" "$cloud" -o "$dir/level.tiles" --resolution 0.2 --voxel 0.2 --max-cells 60000000
build/release/bench/drift_free_iou "$dir/truth.yaml" "$dir/level.tiles"

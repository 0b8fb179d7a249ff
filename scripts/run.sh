#!/usr/bin/env bash
# The newcomer's first command: install what is missing, build, and run Drift on the
# bundled demo map.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release drift
echo "drift: planning across the bundled demo map (maps/demo.yaml)"
exec build/release/server/drift plan --map maps/demo.yaml --start 4,11.5 --goal 76,31.5 "$@"

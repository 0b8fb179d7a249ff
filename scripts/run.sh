#!/usr/bin/env bash
# The newcomer's first command: install what is missing, build, and start `drift serve` on
# the bundled maps (http://127.0.0.1:8080/, uploads kept in ./drift-data). Extra arguments
# go to `drift serve` (for example --port 9000, or --host 0.0.0.0 --token T).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release drift
echo "drift: serving the bundled maps on http://127.0.0.1:8080/ (Ctrl-C stops it)"
exec build/release/server/drift serve --maps-dir maps --web-dir web --data-dir drift-data "$@"

#!/usr/bin/env bash
# Installs the Debian packages Drift builds and tests with; does nothing when all are there.
set -euo pipefail

packages=(
  g++ cmake make ninja-build pkg-config ccache
  libopencv-dev libeigen3-dev libboost-dev nlohmann-json3-dev libpcl-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev  # the sanitizer build and libFuzzer
  lld  # links in a quarter of GNU ld's time
  chromium  # the browser tests drive it headless (playwright-core)
  nginx     # the replicas test puts it in front of three servers
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Node.js runs the browser tests: Debian's nodejs and npm unless a node is already there
# (a NodeSource node brings its own npm and conflicts with Debian's).
if ! command -v node >/dev/null; then missing+=(nodejs npm)
elif ! command -v npm >/dev/null; then missing+=(npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"

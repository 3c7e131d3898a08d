#!/usr/bin/env bash
# Installs every Debian package shapeprint needs to build, test and run its examples, and the
# web page's npm packages.
# Used by the README's commands and by .ci/run. Safe to run repeatedly.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libeigen3-dev libopen3d-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  libsqlite3-dev libpq-dev postgresql libcairo2-dev libgtest-dev libgmock-dev libbenchmark-dev
  libssl-dev libtinygltf-dev lib3mf-dev libcpp-httplib-dev chromium
  libcgal-dev libcgal-demo
  python3 python3-dev python3-numpy python3-pytest python3-pybind11 pybind11-dev
  python3-dask python3-distributed
  iproute2
)
# Node and npm fetch the web page's three.js and the browser tests' playwright-core; a Node
# already installed (e.g. from NodeSource, whose package holds npm) is kept.
command -v npm >/dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# three.js and playwright-core at the versions web/package-lock.json pins; again when it changes.
if [ ! -f web/node_modules/.package-lock.json ] ||
   [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  npm ci --prefix web --no-audit --no-fund --loglevel=error
fi

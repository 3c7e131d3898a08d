#!/usr/bin/env bash
# Builds the Debian package (docs/packaging.md): installs the dependencies, builds, and runs
# cpack in build/, which writes build/shapeprint_VERSION_ARCH.deb. Install it with
#   sudo apt-get install ./build/shapeprint_*.deb
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
cd build
cpack -G DEB

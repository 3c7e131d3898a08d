#!/usr/bin/env bash
# Configures and builds shapeprint (Release) into ./build. Used by the example and test scripts.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release ${SHAPEPRINT_DATA:+-DSHAPEPRINT_DATA_DIR="$SHAPEPRINT_DATA"} >/dev/null
cmake --build build -j "$(nproc)"

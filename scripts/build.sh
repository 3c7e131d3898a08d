#!/usr/bin/env bash
# Configures and builds shapeprint (Release) into ./build: every target, or only the TARGETs given
# (the example builds just the CLI). Used by the example and test scripts.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release ${SHAPEPRINT_DATA:+-DSHAPEPRINT_DATA_DIR="$SHAPEPRINT_DATA"} >/dev/null
cmake --build build -j "$(nproc)" ${1:+--target "$@"}

#!/usr/bin/env bash
# Installs the dependencies, checks the formatting, builds, and runs every test (CTest).
# Real-data tests read
# $SHAPEPRINT_DATA (default: ../shared/data next to the repository); with CI=true they fail
# when the data is missing instead of being skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/check-format.sh
./scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 900

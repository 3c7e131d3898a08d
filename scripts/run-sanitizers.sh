#!/usr/bin/env bash
# Builds shapeprint with AddressSanitizer and UndefinedBehaviorSanitizer into ./build-sanitize and
# runs the whole test suite there (docs/reliability.md). Run it before resolving an issue; it
# takes about three times as long as scripts/run-tests.sh. Extra arguments go to ctest
# (e.g. -L unit for the quick tests only).
set -euo pipefail
cd "$(dirname "$0")/.."
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# Without the Python package (an instrumented extension needs the sanitizer runtime preloaded into
# Python) and without the package test (its consumer project is built without the sanitizers).
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHAPEPRINT_BUILD_BENCH=OFF \
  -DSHAPEPRINT_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  ${SHAPEPRINT_DATA:+-DSHAPEPRINT_DATA_DIR="$SHAPEPRINT_DATA"} >/dev/null
cmake --build build-sanitize -j "$(nproc)"
# Leaks inside the uninstrumented system libraries (Open3D's and OpenMP's one-time allocations)
# are suppressed by name; every other leak, overflow or undefined behaviour fails the test.
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizer-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd build-sanitize
ctest --output-on-failure -j "$(nproc)" --timeout 1800 -E "^Package\." "$@"

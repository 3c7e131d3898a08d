#!/usr/bin/env bash
# The long fuzz campaign (docs/reliability.md): builds the libFuzzer harnesses of test/fuzz with
# clang, AddressSanitizer and UndefinedBehaviorSanitizer into ./build-fuzz, then runs each for
# RUNS executions or SECONDS seconds, whichever comes first, starting from the committed corpus.
# New inputs go to build-fuzz/corpus/FORMAT, crashes to build-fuzz/findings/FORMAT; a crash found
# and fixed belongs in test/fuzz/corpus/FORMAT, which the normal test suite replays.
#   usage: scripts/run-fuzz.sh [RUNS [SECONDS [FORMAT...]]]   (default 1000000 1800, every format)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
seconds=${2:-1800}
shift $(($# < 2 ? $# : 2))
formats=("$@")
[[ ${#formats[@]} -gt 0 ]] || formats=(fp off ply obj stl gltf glb 3mf xyz pcd conf labels)
command -v clang++-14 >/dev/null || sudo apt-get install -y clang-14 libfuzzer-14-dev libclang-rt-14-dev
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSHAPEPRINT_FUZZ=ON -DSHAPEPRINT_BUILD_TESTS=OFF -DSHAPEPRINT_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${formats[@]/#/fuzz_}"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizer-suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for format in "${formats[@]}"; do
  mkdir -p "build-fuzz/corpus/$format" "build-fuzz/findings/$format"
  echo "== $format: up to $runs runs or $seconds s"
  # -rss_limit_mb: a reader that needs more than 2 GB for a small input is itself a finding.
  "build-fuzz/test/fuzz/fuzz_$format" "build-fuzz/corpus/$format" "test/fuzz/corpus/$format" \
    -runs="$runs" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="build-fuzz/findings/$format/" -print_final_stats=1 2>&1 |
    grep -E "^#[0-9]+[[:space:]]*(DONE|INITED)|stat::number_of_executed_units|ERROR|SUMMARY|Test unit written" || true
done

#!/usr/bin/env bash
# The alignment test bed of docs/alignment.md (issue 29): virtual scan sets of the 94 meshes of
# bench/alignment_testbed.tsv (the shared meshes and libcgal-demo's), development and validation
# halves reported apart, and the real bunny scans. libcgal-demo's meshes are unpacked once into
# ${SHAPEPRINT_CGAL_DATA:-~/.cache/shapeprint/cgal-data}. Arguments go to the benchmark
# (e.g. --half val, --only fandisk, --verbose). About 40 minutes on 2 cores for everything.
set -euo pipefail
cd "$(dirname "$0")/.."
archive=/usr/share/doc/libcgal-dev/data.tar.gz
[ -f "$archive" ] || { echo "run-alignment-testbed: $archive missing (apt-get install libcgal-demo)" >&2; exit 1; }
export SHAPEPRINT_CGAL_DATA="${SHAPEPRINT_CGAL_DATA:-$HOME/.cache/shapeprint/cgal-data}"
if [ ! -d "$SHAPEPRINT_CGAL_DATA/data/meshes" ]; then
  mkdir -p "$SHAPEPRINT_CGAL_DATA"
  tar -xzf "$archive" -C "$SHAPEPRINT_CGAL_DATA" data/meshes
fi
./scripts/build.sh alignment_testbed
./build/bench/alignment_testbed "$@"

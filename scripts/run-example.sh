#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on real meshes: fingerprints of models
# shipped by Debian's libcgal-demo package (an elephant and a finer remeshing of it, and a moved
# copy of the camel re-saved with 7 significant digits), then their pairwise resemblance matrix
# as a table, CSV and heat map in ./example/, and which of them are copies, variants or parts of
# which (`duplicates`); then a store of them that `shapeprint serve` searches from a browser.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh shapeprint_cli

out=example
mkdir -p "$out/meshes"
tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$out/meshes" --strip-components=2 \
  data/meshes/bunny00.off data/meshes/camel.off data/meshes/cow.off data/meshes/elephant.off \
  data/meshes/refined_elephant.off
# A copy of the camel, rotated and translated, written by another program (awk): the same shape.
awk '/^[[:space:]]*(#|$)/ { print; next }
     state == 0 { print; state = 1; next }
     state == 1 { nv = $1; print; state = 2; next }
     state == 2 && done < nv { printf "%.7g %.7g %.7g\n", -$2 + 3, $1 - 1, $3 + 0.5; done++; next }
     { print }' \
  "$out/meshes/camel.off" > "$out/meshes/camel_moved.off"

./build/shapeprint fingerprint "$out"/meshes/*.off -o "$out/fingerprints"
./build/shapeprint compare "$out/fingerprints/camel.fp" "$out/fingerprints/camel_moved.fp"
./build/shapeprint matrix "$out"/fingerprints/*.fp --csv "$out/matrix.csv" --png "$out/matrix.png"
# The library job: which files are copies, variants or parts of which.
./build/shapeprint duplicates "$out"/meshes/*.off --csv "$out/duplicates.csv"
# A store of the same meshes, to search from a browser with `serve` (docs/http.md).
rm -f "$out/collection.db"
./build/shapeprint db init "$out/collection.db" --normalize diagonal
./build/shapeprint db add "$out/collection.db" "$out"/meshes/*.off
echo "wrote $out/matrix.csv, $out/matrix.png, $out/duplicates.csv and $out/collection.db"
echo "search the store from a browser: ./build/shapeprint serve $out/collection.db, then open http://127.0.0.1:8080/"

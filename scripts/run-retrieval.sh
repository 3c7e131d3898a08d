#!/usr/bin/env bash
# The retrieval figures of docs/retrieval.md: every labelled shape of the shared data
# ($SHAPEPRINT_DATA/labels.tsv, default ../shared/data) in a normalised database with default
# parameters, then the leave-one-out scores and the MDS picture. About 2 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
data="${SHAPEPRINT_DATA:-../shared/data}"
db="$(mktemp -d)/labelled.db"
files=()
while IFS=$'\t' read -r file _; do files+=("$data/$file"); done < <(tail -n +2 "$data/labels.tsv")
./build/shapeprint db init "$db" --normalize diagonal
./build/shapeprint db add "$db" "${files[@]}" --labels "$data/labels.tsv"
./build/shapeprint db info "$db"
echo "# leave-one-out scores"
./build/shapeprint evaluate "$db"
mkdir -p docs/retrieval
./build/shapeprint evaluate "$db" --json > docs/retrieval/scores.json
./build/shapeprint embed "$db" --png docs/retrieval/embed.png --csv docs/retrieval/embed.csv
./build/shapeprint embed "$db" --png docs/retrieval/embed_without_bunny.png --exclude-label bunny
echo "# example queries"
for q in articulated/sumner_horse/horse-02.obj retrieval/shrec07_watertight/cup_033.off \
         bunny/scans/bun045.ply; do
  echo "## $q"
  ./build/shapeprint db query "$db" "$data/$q" --top 5
done

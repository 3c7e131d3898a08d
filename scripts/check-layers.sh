#!/usr/bin/env bash
# Checks that each layer of the library includes only the layers below it (docs/architecture.md).
# Prints every offending include and exits 1 if there is one.
set -euo pipefail
cd "$(dirname "$0")/.."

# Layer: the layers its headers and sources may include (besides itself).
declare -A allowed=(
  [util]=""
  [geometry]="util"
  [io]="util geometry"
  [sampling]="util geometry"
  [shingles]="util geometry"
  [signatures]="util geometry shingles"
  [hashing]="util"
  [fingerprint]="util geometry sampling shingles signatures hashing"
  [pipeline]="util geometry sampling shingles signatures hashing fingerprint"
  [alignment]="util geometry fingerprint"
  [retrieval]="util fingerprint"
  [store]="util geometry io pipeline fingerprint retrieval"
  [plot]="util"
  [applications]="util geometry io sampling shingles signatures hashing fingerprint pipeline alignment retrieval store"
  [server]="util geometry io sampling shingles signatures hashing fingerprint pipeline alignment retrieval store applications plot"
)

status=0
for dir in include/shapeprint/* src/*; do
  layer=$(basename "$dir")
  if [[ -z ${allowed[$layer]+set} ]]; then
    echo "$dir: a layer docs/architecture.md and this script do not know"
    status=1
    continue
  fi
  while IFS= read -r line; do
    file=${line%%:*}
    # "shapeprint/LAYER/..." or a relative "../LAYER/..." (internal headers beside the sources).
    used=$(sed -n -e 's|.*#include "shapeprint/\([a-z_]*\)/.*|\1|p' \
                  -e 's|.*#include "\.\./\([a-z_]*\)/.*|\1|p' <<<"$line")
    [[ $used == "$layer" ]] && continue
    if [[ " ${allowed[$layer]} " != *" $used "* ]]; then
      echo "$file: layer '$layer' includes '$used' (allowed: ${allowed[$layer]:-none})"
      status=1
    fi
  done < <(grep -HE '#include "(shapeprint|\.\.)/' "$dir"/* 2>/dev/null || true)
done
((status == 0)) && echo "layers: every include goes to a lower layer"
exit $status

#!/usr/bin/env bash
# Regenerates the measurements of docs/accuracy.md: the partial-scan, articulation and
# robustness experiments with the default (quantised) signatures, then the partial-scan
# experiment with sign-projection (LSH) signatures for comparison. Pictures go to docs/accuracy/.
# Reads $SHAPEPRINT_DATA (default ../shared/data). About 10 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
mkdir -p docs/accuracy
echo "# quantised signatures (default)"
./build/bench/accuracy --out docs/accuracy
for bits in 12 24; do
  echo "# sign projections, $bits bits, 8 x 8 bins"
  ./build/bench/accuracy --experiments scans --signature sign-projections --projection-bits "$bits" \
    --alpha-bins 8 --beta-bins 8
done
echo "# sign projections, 32 bits, 8 x 8 bins, rho 30 mm"
./build/bench/accuracy --experiments scans --signature sign-projections --projection-bits 32 \
  --alpha-bins 8 --beta-bins 8 --rho 0.03

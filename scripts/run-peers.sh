#!/usr/bin/env bash
# Side-by-side benchmarks against the peers a user would otherwise pick (docs/performance.md).
# Installs the peers (Debian's libpcl-dev and mash; never needed by the build or the tests),
# rebuilds so that bench/spin_image_peer is compiled, then in one run:
#   1. spin images: shapeprint against PCL's SpinImageEstimation (same mesh, shingle count, radius);
#   2. all-pairs comparison: `shapeprint matrix` of N fingerprints against `mash dist -p 1` of N
#      sketches of s = 1000, CPU seconds of each (user + system).
# Reads $SHAPEPRINT_DATA (default ../shared/data). Usage: scripts/run-peers.sh [N] (default 1000)
set -euo pipefail
cd "$(dirname "$0")/.."
count="${1:-1000}"
data="${SHAPEPRINT_DATA:-../shared/data}"
./scripts/install-deps.sh
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
for p in libpcl-dev mash; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$p"
done
./scripts/build.sh

echo "## spin images against PCL (one core)"
./build/bench/spin_image_peer

echo "## all-pairs comparison of $count fingerprints against mash dist of $count sketches"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Fingerprints: the 40 SHREC'07 meshes (one scale, so one set of parameters serves them all),
# copied under new names up to N files (a comparison costs the same whatever the shapes are: m
# entries compared in order).
./build/shapeprint fingerprint "$data"/retrieval/shrec07_watertight/*.off -o "$work/real" --quiet
real=("$work"/real/*.fp)
mkdir -p "$work/fp" "$work/fa"
for ((i = 0; i < count; ++i)); do cp "${real[i % ${#real[@]}]}" "$work/fp/shape$i.fp"; done
# Sketch inputs: N random 10 kb DNA sequences (a fixed seed, so the run repeats).
python3 - "$work/fa" "$count" <<'PY'
import random, sys
random.seed(1)
for i in range(int(sys.argv[2])):
    with open(f"{sys.argv[1]}/seq{i}.fa", "w") as f:
        f.write(f">seq{i}\n" + "".join(random.choice("ACGT") for _ in range(10000)) + "\n")
PY
mash sketch -s 1000 -p 1 -o "$work/sketches" "$work"/fa/*.fa > /dev/null 2>&1
cpu() { /usr/bin/time -f "%U %S" "$@" 2>&1 >/dev/null | tail -1 | awk '{print $1 + $2}'; }
ours=$(cpu ./build/shapeprint matrix "$work"/fp/*.fp --csv "$work/matrix.csv")
theirs=$(cpu mash dist -p 1 "$work/sketches.msh" "$work/sketches.msh")
echo "| pairs | shapeprint matrix CPU s | mash dist -p 1 CPU s | mash / shapeprint |"
echo "|---|---|---|---|"
awk -v n="$count" -v a="$ours" -v b="$theirs" 'BEGIN { printf "| %d | %.2f | %.2f | %.1f |\n", n * n, a, b, b / a }'

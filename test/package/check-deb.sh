#!/usr/bin/env bash
# Builds the Debian package of BUILD_DIR with cpack, checks its files and dependencies, unpacks it
# into a scratch root and runs the unpacked CLI and Python module from there.
#   usage: test/package/check-deb.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
scratch=$(mktemp -d /tmp/shapeprint-deb-XXXXXX)
trap 'rm -rf "$scratch"' EXIT
(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/out" >/dev/null)
deb=$(ls "$scratch"/out/shapeprint_*.deb)
echo "package: $(basename "$deb") ($(du -k "$deb" | cut -f1) kB)"
files=$(dpkg-deb -c "$deb")
for f in ./usr/bin/shapeprint ./usr/include/shapeprint/version.h \
  ./usr/include/shapeprint/pipeline/fingerprint_shape.h ./usr/lib/python3/dist-packages/shapeprint/__init__.py; do
  grep -q " $f\$" <<<"$files" || { echo "missing from the package: $f"; exit 1; }
done
grep -q "cmake/shapeprint/shapeprintConfig.cmake$" <<<"$files" || { echo "no CMake package"; exit 1; }
grep -q "dist-packages/shapeprint/_shapeprint.*\.so$" <<<"$files" || { echo "no Python module"; exit 1; }
depends=$(dpkg-deb -f "$deb" Depends)
echo "depends: $depends"
for d in libopen3d libtbb libsqlite3 libpq python3-numpy; do
  grep -q "$d" <<<"$depends" || { echo "missing dependency: $d"; exit 1; }
done
dpkg-deb -x "$deb" "$scratch/root"
"$scratch/root/usr/bin/shapeprint" --version
PYTHONPATH="$scratch/root/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
  'import shapeprint; print("python module", shapeprint.__version__)'

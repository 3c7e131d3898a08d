#!/usr/bin/env bash
# Installs the build in BUILD_DIR into a scratch prefix with `cmake --install`, builds this
# folder's consumer project against it with find_package(shapeprint), and runs it on MESH.
#   usage: test/package/check-consumer.sh BUILD_DIR MESH
set -euo pipefail
build=$(cd "$1" && pwd)
mesh=$2
scratch=$(mktemp -d /tmp/shapeprint-package-XXXXXX)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$(dirname "$0")" -B "$scratch/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/consumer" >/dev/null
out=$("$scratch/consumer/consumer" "$mesh" "$scratch/store.db")
echo "$out"
# The mesh finds itself at resemblance 1 in the store it was just added to.
grep -q "^best 1.000$" <<<"$out"
version=$("$scratch/prefix/bin/shapeprint" --version)
echo "installed CLI: $version"
[[ "$version" == "$(head -1 <<<"$out")" ]]

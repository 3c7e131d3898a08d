#!/usr/bin/env bash
# The web page of `shapeprint serve` in a real browser (Debian's chromium, driven by
# playwright-core from web/node_modules): fills a store with the shared SHREC meshes and a planted
# moved copy, starts the server on a free loopback port, runs serve_page.test.mjs against it and
# stops it. Exit 77 (skipped) when chromium, node or playwright-core is missing, except under
# CI=true, where that fails.
# Usage: run-browser-tests.sh CLI SOURCE_DIR DATA_DIR SCREENSHOT ($SHAPEPRINT_DATA overrides DATA_DIR)
set -euo pipefail
cli=$1 source_dir=$2 data=${SHAPEPRINT_DATA:-$3} screenshot=$4

missing=""
[ -x /usr/bin/chromium ] || missing="/usr/bin/chromium"
command -v node >/dev/null || missing="node"
[ -d "$source_dir/web/node_modules/playwright-core" ] || missing="web/node_modules/playwright-core"
meshes="$data/retrieval/shrec07_watertight"
[ -d "$meshes" ] || missing="$meshes"
if [ -n "$missing" ]; then
  echo "browser tests: $missing is missing (scripts/install-deps.sh installs it)"
  [ "${CI:-}" = "true" ] && exit 1
  exit 77
fi

work=$(mktemp -d)
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

store="$work/collection.db"
"$cli" db init "$store" --normalize diagonal >/dev/null
# A copy of ant_081 turned a quarter about z and moved, written by another program (awk).
awk '/^[[:space:]]*(#|$)/ { print; next }
     state == 0 { print; state = 1; next }
     state == 1 { nv = $1; print; state = 2; next }
     state == 2 && done < nv { printf "%.7g %.7g %.7g\n", -$2 + 3, $1 - 1, $3 + 0.5; done++; next }
     { print }' "$meshes/ant_081.off" > "$work/ant_081_moved.off"
"$cli" db add "$store" "$meshes"/*.off "$work/ant_081_moved.off" --labels "$data/labels.tsv" 2>/dev/null
printf 'ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n' > "$work/broken.ply"

"$cli" serve "$store" --port 0 --quiet > "$work/serve.out" 2> "$work/serve.err" &
server_pid=$!
for _ in $(seq 100); do
  grep -q '^serving' "$work/serve.out" 2>/dev/null && break
  sleep 0.1
done
url=$(sed -n 's|^serving .* at \(http://[^ ]*\)$|\1|p' "$work/serve.out")
if [ -z "$url" ]; then
  echo "the server did not start:"; cat "$work/serve.err"; exit 1
fi

mkdir -p "$(dirname "$screenshot")"
SERVE_URL=$url UPLOAD="$meshes/airplane_061.off" BAD_UPLOAD="$work/broken.ply" \
  PLANTED_A=ant_081 PLANTED_B=ant_081_moved PLANTED_B_FILE="$work/ant_081_moved.off" SHAPES=$(ls "$meshes"/*.off | wc -l | awk '{print $1 + 1}') \
  SCREENSHOT="$screenshot" USER_DATA_ROOT="$work" NODE_PATH="$source_dir/web/node_modules" \
  node --test "$source_dir/test/browser/serve_page.test.mjs"

#!/usr/bin/env bash
# Render every example scene in the three modes into out/gallery/ (or the folder given).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/gallery}"
xbsc="${XBSC:-target/release/xbsc}"
mkdir -p "$out"
for scene in examples/*.json; do
  name=$(basename "$scene" .json)
  for mode in outline flat diffuse; do
    "$xbsc" render "$scene" -o "$out/$name-$mode.png" --mode "$mode" --width "${WIDTH:-700}"
  done
done
echo "Rendered $(ls "$out"/*.png | wc -l) pictures into $out/"

#!/usr/bin/env bash
# Writes a scene of N random five-point strokes (radii 2-12 px, 700x700 canvas) to stdout, from
# a fixed seed: the scenes the scale benchmarks and the editor's scale measurement use.
#   scripts/random-scene.sh N [SEED] > scene.json
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo run --quiet --release --locked -p xbsc-render --example random_scene -- "$@"

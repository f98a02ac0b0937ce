#!/usr/bin/env bash
# Writes a scene of N random five-point strokes (radii 2-12 px, 700x700 canvas) to stdout, from
# a fixed seed: the scenes the scale benchmarks and the editor's scale measurement use.
#   scripts/random-scene.sh N [SEED] > scene.json
set -euo pipefail
cd "$(dirname "$0")/.."
# The test profile, which `make test` has built xbsc-render in already (its e2e run draws on the
# 1,000-stroke scene): no release copy of the world for a generator. The scene is the same
# bytes in either profile.
exec cargo run --quiet --profile test --locked -p xbsc-render --example random_scene -- "$@"

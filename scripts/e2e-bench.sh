#!/usr/bin/env bash
# The editor's scale measurement (issue 15): the built app in Debian's Chromium on generated
# scenes of 1,000 and 10,000 random strokes (scripts/random-scene.sh, fixed seed), printing
# frame times of zoom, pan and a point drag, view switches, Open, Save and autosave. A
# measurement, not a pass/fail test: it fails only when it cannot measure.
# Needs web/pkg (scripts/build-wasm.sh) and the web tools (scripts/ensure-web-tools.sh).
#   scripts/e2e-bench.sh            (scenes and screenshots in out/bench/)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib-web.sh"

if [ ! -f "$PKG/xbsc_wasm.js" ]; then
  echo "e2e-bench: web/pkg is missing; run scripts/build-wasm.sh first" >&2
  exit 1
fi
generated_scenes 1000 10000
cd "$WEB"
npm run --silent build -- --logLevel warn
CHROMIUM="$CHROMIUM" BENCH_SCENES="$ROOT/out/bench" E2E_SCREENSHOTS="$ROOT/out/bench/screenshots" node e2e/run.mjs bench

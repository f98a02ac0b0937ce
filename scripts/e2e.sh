#!/usr/bin/env bash
# End-to-end tests of the editor: build the app (web/dist), serve it with `vite preview` on a
# free local port and drive it in Debian's Chromium (/usr/bin/chromium) with playwright-core.
# Needs web/pkg (scripts/build-wasm.sh) and the web tools (scripts/ensure-web-tools.sh).
# Screenshots: out/screenshots/ (the run prints the folder). The Pen scenario in the flat view
# draws on the generated 1,000-stroke scene (out/bench/random-1000.json, made once).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib-web.sh"

if [ ! -f "$PKG/xbsc_wasm.js" ]; then
  echo "e2e: web/pkg is missing; run scripts/build-wasm.sh first" >&2
  exit 1
fi
if [ ! -x "$CHROMIUM" ]; then
  echo "e2e: $CHROMIUM is missing; run scripts/ensure-web-tools.sh" >&2
  exit 1
fi
generated_scenes 1000
cd "$WEB"
npm run --silent build -- --logLevel warn
CHROMIUM="$CHROMIUM" BENCH_SCENES="$ROOT/out/bench" node e2e/run.mjs

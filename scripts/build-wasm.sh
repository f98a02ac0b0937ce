#!/usr/bin/env bash
# Builds the core for the browser: xbsc-wasm for wasm32-unknown-unknown (release), then
# wasm-bindgen --target web into web/pkg/ (gitignored), which the editor imports.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib-web.sh"
cd "$ROOT"

# WebAssembly SIMD (every current browser and Node.js has it) lets the solver's inner loops
# vectorise: about 20 % off a 700 x 460 diffused refresh in the editor.
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="${CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS:--C target-feature=+simd128}"
cargo build -p xbsc-wasm --release --target wasm32-unknown-unknown
want="$(pinned_wasm_bindgen_version)"
have="$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)"
if [ "$have" != "$want" ]; then
  echo "build-wasm: wasm-bindgen-cli $want is needed (found: ${have:-none}); run scripts/ensure-web-tools.sh" >&2
  exit 1
fi
target_dir="$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
wasm-bindgen --target web --out-dir "$PKG" "$target_dir/wasm32-unknown-unknown/release/xbsc_wasm.wasm"
echo "build-wasm: web/pkg/ ($(du -k "$PKG/xbsc_wasm_bg.wasm" | cut -f1) KiB of wasm)"

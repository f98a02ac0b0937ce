# Shared by the web scripts: paths and the wasm-bindgen version pinned in Cargo.lock.
# shellcheck shell=bash
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WEB="$ROOT/web"
PKG="$WEB/pkg"
CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"

# The version of the `wasm-bindgen` crate in Cargo.lock; the CLI must match it exactly.
pinned_wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$ROOT/Cargo.lock"
}

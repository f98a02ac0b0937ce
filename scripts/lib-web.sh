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

# The generated scenes of N random strokes (scripts/random-scene.sh, seed 1) in out/bench/, made
# once: `generated_scenes 1000 10000`.
generated_scenes() {
  mkdir -p "$ROOT/out/bench"
  local n scene
  for n in "$@"; do
    scene="$ROOT/out/bench/random-$n.json"
    [ -s "$scene" ] || bash "$ROOT/scripts/random-scene.sh" "$n" 1 > "$scene"
  done
}

#!/usr/bin/env bash
# Installs what the editor's build and tests need, when missing; quick when all is present.
#   - the wasm32-unknown-unknown Rust target
#   - wasm-bindgen-cli at exactly the version pinned in Cargo.lock
#   - the editor's npm packages (npm ci from web/package-lock.json)
#   - Debian's chromium at /usr/bin/chromium, for the end-to-end tests (as root only)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib-web.sh"

if [ ! -d "$(rustc --print sysroot)/lib/rustlib/wasm32-unknown-unknown" ]; then
  if ! command -v rustup > /dev/null; then
    echo "ensure-web-tools: the wasm32-unknown-unknown target is missing and there is no rustup to add it" >&2
    exit 1
  fi
  echo "ensure-web-tools: adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

want="$(pinned_wasm_bindgen_version)"
if [ -z "$want" ]; then
  echo "ensure-web-tools: no wasm-bindgen in Cargo.lock; run cargo build -p xbsc-wasm first" >&2
  exit 1
fi
have="$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)"
if [ "$have" != "$want" ]; then
  echo "ensure-web-tools: installing wasm-bindgen-cli $want (found: ${have:-none}); this compiles for a few minutes"
  if ! cargo install wasm-bindgen-cli --version "$want" --locked; then
    # The CLI's own lock file can name a dependency version the registry no longer serves;
    # resolving afresh within its semver ranges still gives the same CLI version.
    echo "ensure-web-tools: the locked install failed; retrying without --locked"
    cargo install wasm-bindgen-cli --version "$want"
  fi
fi

stamp="$WEB/node_modules/.package-lock.json"
if [ ! -f "$stamp" ] || [ "$WEB/package-lock.json" -nt "$stamp" ]; then
  echo "ensure-web-tools: npm ci in web/"
  (cd "$WEB" && npm ci --no-audit --no-fund)
fi

if [ ! -x "$CHROMIUM" ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get > /dev/null; then
    echo "ensure-web-tools: installing Debian's chromium"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium
  else
    echo "ensure-web-tools: $CHROMIUM is missing; install it with: sudo apt-get install -y chromium" >&2
    echo "  (or set CHROMIUM to a Chromium binary)" >&2
    exit 1
  fi
fi

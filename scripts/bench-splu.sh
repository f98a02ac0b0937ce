#!/usr/bin/env bash
# The one-shot solver against scipy's sparse LU (`splu`) on the same constraint images: builds
# the release CLI, makes a virtual environment with numpy and scipy in target/splu-venv (once),
# and runs scripts/bench_splu.py on the images given, or on the constraint images of the three
# diffusion-curve files at 700 x 700 (made by `xbsc render --constraints`). Not part of
# `make test`: a timing is a measurement, not a pass/fail check.
#
#   scripts/bench-splu.sh [--rounds N] [--threads N] [IMAGE.png ...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
VENV=target/splu-venv
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c "import numpy, scipy" 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet numpy scipy
fi
cargo build --release --locked -p xbsc-cli
exec "$VENV/bin/python" scripts/bench_splu.py --xbsc target/release/xbsc "$@"

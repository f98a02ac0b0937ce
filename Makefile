# xbsc: two commands are all a new user needs.
#   make run    build everything and serve the editor at http://127.0.0.1:5173
#   make test   install what is missing, then run every check and test
# `make bench` runs the benchmarks; `make examples` renders the example gallery into out/gallery/.
# `make fuzz` runs the fuzzing campaign (nightly Rust and cargo-fuzz; FUZZ_SECONDS per target,
# default 600); it is not part of `make test`.

CARGO ?= cargo
SHELL := /bin/bash

.PHONY: run test rust-checks rust-test web-test py-test bench examples wasm cli fuzz

cli:
	$(CARGO) build --release -p xbsc-cli

run:
	bash scripts/ensure-web-tools.sh
	bash scripts/build-wasm.sh
	cd web && npm run dev -- --host 127.0.0.1 --port 5173 --strictPort

wasm:
	bash scripts/ensure-web-tools.sh
	bash scripts/build-wasm.sh

examples: cli
	bash scripts/render-gallery.sh

# The fuzz workspace is left out of the main one (see fuzz/Cargo.toml), so `cargo fmt --all`
# and clippy do not reach it: rustfmt checks its sources directly, and a check of its targets
# (stable Rust, some 20 s) catches a change of the crates' API that would break one.
rust-checks:
	$(CARGO) fmt --all --check
	rustfmt --check --edition 2021 fuzz/fuzz_targets/*.rs fuzz/src/*.rs
	$(CARGO) clippy --workspace --all-targets --locked -- -D warnings
	$(CARGO) check --manifest-path fuzz/Cargo.toml --bins --locked

rust-test:
	$(CARGO) test --workspace --locked

web-test:
	bash scripts/ensure-web-tools.sh
	bash scripts/build-wasm.sh
	cd web && npm run typecheck && npm test
	bash scripts/e2e.sh

# The Python package (docs/PYTHON.md): a virtual environment under target/ with the pinned
# build and test tools, the package built into it, then pytest against the CLI. Both are built
# in the test profile, the one `cargo test` already built the CLI and its dependencies in (the
# same numbers as release: no float operation depends on the optimisation level), so `make test`
# compiles no second, release copy of the world. A warm rerun rebuilds nothing that did not
# change.
PYTHON ?= python3
PY_VENV := target/py-venv
PY_REQUIREMENTS := crates/xbsc-py/requirements-dev.txt

$(PY_VENV)/.installed: $(PY_REQUIREMENTS)
	$(PYTHON) -m venv $(PY_VENV)
	$(PY_VENV)/bin/python -m pip install --quiet --disable-pip-version-check -r $(PY_REQUIREMENTS)
	touch $@

py-test: $(PY_VENV)/.installed
	$(CARGO) build --profile test --locked -p xbsc-cli
	VIRTUAL_ENV=$(abspath $(PY_VENV)) $(PY_VENV)/bin/maturin develop --locked --quiet
	XBSC_CLI=$(abspath target/debug/xbsc) $(PY_VENV)/bin/python -m pytest tests/python -q

test: rust-checks rust-test web-test py-test

fuzz:
	bash scripts/fuzz.sh

bench:
	XBSC_BENCH_BASELINE=1 $(CARGO) bench --workspace

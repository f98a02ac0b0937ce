# xbsc: two commands are all a new user needs.
#   make run    build everything and serve the editor at http://127.0.0.1:5173
#   make test   install what is missing, then run every check and test
# `make bench` runs the benchmarks; `make examples` renders the example gallery into out/gallery/.
# `make fuzz` runs the fuzzing campaign (nightly Rust and cargo-fuzz; FUZZ_SECONDS per target,
# default 600); it is not part of `make test`.

CARGO ?= cargo
SHELL := /bin/bash

.PHONY: run test rust-checks rust-test web-test bench examples wasm cli fuzz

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

rust-checks:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets --locked -- -D warnings

rust-test:
	$(CARGO) test --workspace --locked

web-test:
	bash scripts/ensure-web-tools.sh
	bash scripts/build-wasm.sh
	cd web && npm run typecheck && npm test
	bash scripts/e2e.sh

test: rust-checks rust-test web-test

fuzz:
	bash scripts/fuzz.sh

bench:
	XBSC_BENCH_BASELINE=1 $(CARGO) bench --workspace

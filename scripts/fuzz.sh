#!/usr/bin/env bash
# The fuzzing campaign (`make fuzz`): every cargo-fuzz target in fuzz/ for FUZZ_SECONDS seconds
# (default 600), one after the other in one process each (libFuzzer's default; no -jobs or
# -workers: the machine is shared), on nightly Rust. New inputs go to fuzz/work/TARGET (not
# committed); fuzz/corpus/TARGET is the committed, minimised seed corpus. A crash stops the
# campaign, with its input in fuzz/artifacts/TARGET/. Each target's libFuzzer statistics
# (executions, executions per second) are in fuzz/logs/TARGET.log.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds="${FUZZ_SECONDS:-600}"
targets="${FUZZ_TARGETS:-scene_reader geometry deform animation orzan_reader svg_reader constraint_png fit}"
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "make fuzz needs nightly Rust and cargo-fuzz: rustup toolchain install nightly; cargo install cargo-fuzz --locked" >&2
    exit 1
fi
cargo +nightly fuzz build -O
mkdir -p logs
for target in $targets; do
    mkdir -p "work/$target" "corpus/$target"
    echo "== $target: $seconds s" >&2
    started=$(date +%s)
    # The structured targets are slow (tens of runs a second): libFuzzer's slow growth of the
    # input length would keep them on tiny scenes, so they start at their full length.
    case "$target" in
        geometry | deform) lengths=(-len_control=0 -max_len=512) ;;
        animation) lengths=(-len_control=0 -max_len=1024) ;;
        fit) lengths=(-len_control=0 -max_len=4096) ;;
        *) lengths=(-max_len=8192) ;;
    esac
    set +e
    cargo +nightly fuzz run -O "$target" "work/$target" "corpus/$target" -- \
        -max_total_time="$seconds" -print_final_stats=1 "${lengths[@]}" > "logs/$target.log" 2>&1
    status=$?
    set -e
    grep -E "^(#[0-9]+ *DONE|stat::(number_of_executed_units|average_exec_per_sec)|SUMMARY)" \
        "logs/$target.log" >&2 || true
    echo "== $target: $(( $(date +%s) - started )) s of real time, exit $status" | tee -a "logs/$target.log" >&2
    if [ "$status" -ne 0 ]; then
        exit "$status"
    fi
done

#!/usr/bin/env bash
# Coverage-guided fuzzing (cargo fuzz / libFuzzer) of the scenario parser and validator, with a
# short simulation of every input that validates. Installs cargo-fuzz when missing, runs the
# `scenario` target of fuzz/ for FUZZ_SECONDS (default 60) seeded from fuzz/seeds/, and fails
# when a crash is found (the input is left under fuzz/artifacts/scenario/: add it to
# crates/coxswain-cli/tests/fuzz_regressions/ once fixed).
#
# cargo-fuzz needs nightly-only rustc flags; RUSTC_BOOTSTRAP=1 lets the stable toolchain accept
# them. The sanitizer is off (`-s none`): the crate is safe Rust, what we look for are panics,
# aborts, overflows (debug assertions are on: `-a`), timeouts and memory blow-ups.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_TO_FUZZ="${FUZZ_SECONDS:-60}"
export RUSTC_BOOTSTRAP=1

if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi

mkdir -p fuzz/corpus/scenario
cargo fuzz run --fuzz-dir fuzz -s none -a scenario fuzz/corpus/scenario fuzz/seeds -- \
    -max_total_time="$SECONDS_TO_FUZZ" \
    -dict=fuzz/scenario.dict \
    -timeout=10 \
    -rss_limit_mb=2048 \
    -max_len=4096 \
    -print_final_stats=1

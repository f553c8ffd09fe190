#!/usr/bin/env bash
# The Python package's tests: build the wheel from crates/coxswain-py (pip runs maturin, the
# PEP 517 backend, which it fetches into an isolated build environment), install it into a
# fresh venv with pytest, gymnasium, control, scipy, numpy, matplotlib, pandas, mypy and mcap, and run
# pytest over crates/coxswain-py/tests/ (which also runs examples/python/ and compares with the
# `coxswain` binary, built by cargo when `cargo test` has not built it already).
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$python" -m venv "$work/venv"
pip="$work/venv/bin/pip"
"$pip" install --quiet --upgrade pip
start=$SECONDS
"$pip" wheel --quiet --no-deps --wheel-dir "$work/wheels" ./crates/coxswain-py
echo "wheel built in $((SECONDS - start)) s: $(ls "$work/wheels")"
# Kept for .ci/ros.sh when COXSWAIN_WHEEL_DIR names a folder (only this build's wheel in it).
if [ -n "${COXSWAIN_WHEEL_DIR:-}" ]; then
    mkdir -p "$COXSWAIN_WHEEL_DIR"
    rm -f "$COXSWAIN_WHEEL_DIR"/coxswain-*.whl
    cp "$work"/wheels/coxswain-*.whl "$COXSWAIN_WHEEL_DIR"/
fi
# One abi3 wheel for every CPython >= 3.9, and an sdist: both with metadata PyPI accepts.
case "$(ls "$work/wheels")" in
    *-abi3-*.whl) ;;
    *) echo "the wheel is not abi3: $(ls "$work/wheels")" >&2; exit 1 ;;
esac
"$pip" install --quiet maturin twine
"$work/venv/bin/maturin" sdist --manifest-path crates/coxswain-py/Cargo.toml --out "$work/sdist"
"$work/venv/bin/twine" check --strict "$work"/wheels/coxswain-*.whl "$work"/sdist/coxswain-*.tar.gz
"$pip" install --quiet "$work"/wheels/coxswain-*.whl pytest gymnasium control scipy matplotlib pandas mypy mcap
cd crates/coxswain-py
MPLBACKEND=Agg "$work/venv/bin/python" -m pytest -q tests

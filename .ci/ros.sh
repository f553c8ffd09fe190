#!/usr/bin/env bash
# The ROS 2 nodes' tests (docs/ros2.md): a fresh venv with the coxswain wheel and its `ros` extra
# (ROS 2 Kilted's rclpy, Fast DDS and the message packages, as wheels), then pytest over
# crates/coxswain-py/tests/ros/ inside a network namespace of its own (loopback only, DDS
# discovery on localhost), so the nodes' traffic stays off the machine's network. The wheel is
# the one .ci/python.sh built when COXSWAIN_WHEEL_DIR names its folder; built here otherwise.
# Needs root for `unshare -n` (CI runs as root).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
python="${PYTHON:-python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$python" -m venv "$work/venv"
pip="$work/venv/bin/pip"
"$pip" install --quiet --upgrade pip
wheel=""
if [ -n "${COXSWAIN_WHEEL_DIR:-}" ]; then
    wheel="$(ls "$COXSWAIN_WHEEL_DIR"/coxswain-*.whl 2>/dev/null | head -n 1 || true)"
fi
if [ -z "$wheel" ]; then
    "$pip" wheel --quiet --no-deps --wheel-dir "$work/wheels" ./crates/coxswain-py
    wheel="$(ls "$work"/wheels/coxswain-*.whl)"
fi
echo "wheel: $wheel"
"$pip" install --quiet "$wheel[ros]" pytest
echo "installed in $((SECONDS - start)) s"
cd crates/coxswain-py
# `unshare -n`: a new network namespace, whose loopback starts down. Shared memory (which Fast
# DDS also uses between processes of one host) is not in a network namespace: a domain of this
# run's own keeps another run's nodes on the same machine apart.
domain=$(( $$ % 200 + 1 ))
unshare -n sh -c 'ip link set lo up && exec "$@"' sh \
    env ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID="$domain" COXSWAIN_REQUIRE_ROS=1 \
    "$work/venv/bin/python" -m pytest -q tests/ros
echo "ros.sh: $((SECONDS - start)) s"

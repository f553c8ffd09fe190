"""Shared fixtures: the repository, and the `coxswain` command the Python results are checked
against (`COXSWAIN_BIN`, or the build `cargo build`/`cargo test` left when it is up to date;
built by cargo, with a note on the terminal, otherwise)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "scenarios"


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


def _newest_source() -> float:
    """The modification time of the newest file the `coxswain` binary is built from: the
    library's and the CLI's sources and manifests, the workspace's manifest and lock file."""
    files = [REPO / "Cargo.toml", REPO / "Cargo.lock"]
    for crate in ("coxswain", "coxswain-cli"):
        root = REPO / "crates" / crate
        files.append(root / "Cargo.toml")
        files.extend(p for p in (root / "src").rglob("*") if p.is_file())
    return max(p.stat().st_mtime for p in files if p.exists())


def _say(message: str) -> None:
    """A line on the terminal even while pytest captures the output."""
    print(f"\n[coxswain tests] {message}", file=sys.__stderr__, flush=True)


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `coxswain` binary the Python results are checked against: `COXSWAIN_BIN` when set;
    otherwise the newer of `target/release/coxswain` and `target/debug/coxswain` that is no
    older than the sources (as `cargo build` or `cargo test` left it); otherwise cargo builds
    the dev profile's, saying so first (a cold build takes minutes)."""
    given = os.environ.get("COXSWAIN_BIN")
    if given:
        path = Path(given)
        if not path.is_file():
            raise AssertionError(f"COXSWAIN_BIN={given}: no such file")
        return path
    newest = _newest_source()
    built = [
        p for p in (REPO / "target" / "release" / "coxswain", REPO / "target" / "debug" / "coxswain")
        if p.is_file() and p.stat().st_mtime >= newest
    ]
    if built:
        return max(built, key=lambda p: p.stat().st_mtime)
    _say(
        "building the coxswain CLI (cargo build -p coxswain-cli --bin coxswain): no "
        "target/{release,debug}/coxswain newer than the sources; set COXSWAIN_BIN to use "
        "another binary"
    )
    start = time.monotonic()
    out = subprocess.run(
        ["cargo", "build", "--quiet", "-p", "coxswain-cli", "--bin", "coxswain",
         "--message-format=json"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout
    _say(f"built the coxswain CLI in {time.monotonic() - start:.0f} s")
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable"):
            if msg["target"]["name"] == "coxswain":
                return Path(msg["executable"])
    raise AssertionError("cargo built no coxswain executable")


def read_csv(path: Path) -> Dict[str, np.ndarray]:
    """The columns of a `timeseries.csv`, each float parsed exactly (shortest round-trip
    text, so `float` gives back the very double the simulator logged)."""
    with open(path, newline="") as f:
        rows: List[List[str]] = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {
        name: np.array([float(r[i]) for r in body], dtype=np.float64)
        for i, name in enumerate(header)
    }


# The ROS 2 nodes' tests (tests/ros/, marked `ros`) need ROS 2's Python packages (`pip install
# 'coxswain[ros]'`) and are skipped without them, except where `COXSWAIN_REQUIRE_ROS` is set
# (`.ci/ros.sh`, which runs them inside a network namespace of their own, on loopback).


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "ros: needs ROS 2's rclpy and message packages")


def pytest_collection_modifyitems(config: pytest.Config, items: List[pytest.Item]) -> None:
    import importlib.util

    if importlib.util.find_spec("rclpy") is not None:
        return
    if os.environ.get("COXSWAIN_REQUIRE_ROS"):
        raise pytest.UsageError("COXSWAIN_REQUIRE_ROS is set but rclpy is not installed")
    skip = pytest.mark.skip(reason="needs ROS 2's Python packages: pip install 'coxswain[ros]'")
    for item in items:
        if item.get_closest_marker("ros") is not None:
            item.add_marker(skip)

"""Shared fixtures: the repository, and the `coxswain` command the Python results are checked
against (built by cargo if needed; after `cargo test` it is already there)."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
SCENARIOS = REPO / "scenarios"


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `coxswain` binary of this checkout (cargo's dev profile, as `cargo test` builds it)."""
    out = subprocess.run(
        ["cargo", "build", "--quiet", "-p", "coxswain-cli", "--bin", "coxswain",
         "--message-format=json"],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout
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

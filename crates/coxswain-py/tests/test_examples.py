"""Every example under examples/python/ runs (bounded to seconds) and says what it did."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO

EXAMPLES = REPO / "examples" / "python"


def run_example(name: str, *args: str, cwd: Path) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        cwd=cwd, capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_every_example_is_tested() -> None:
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == [
        "case1_plot.py", "gym_random.py", "monte_carlo.py", "pid.py",
    ]


def test_every_example_says_which_extra_it_needs() -> None:
    """The first line names the extra whose packages the example imports (pyproject.toml's
    `examples` extra holds matplotlib and gymnasium), or says it needs none."""
    import re

    try:
        import tomllib
    except ImportError:  # Python < 3.11
        tomllib = pytest.importorskip("tomli")
    pyproject = tomllib.loads((REPO / "crates" / "coxswain-py" / "pyproject.toml").read_text())
    extra = pyproject["project"]["optional-dependencies"]["examples"]
    packages = {re.split(r"[<>=\[ ]", p)[0] for p in extra}
    assert packages == {"matplotlib", "gymnasium"}
    for path in EXAMPLES.glob("*.py"):
        text = path.read_text()
        first = text.splitlines()[0]
        imported = {m for m in packages if re.search(rf"^\s*(import|from) {m}\b", text, re.M)}
        if imported:
            assert first.startswith("# Needs the examples extra") and 'coxswain[examples]' in first, path.name
            assert all(m in first for m in imported), (path.name, first)
        else:
            assert first == "# Needs no extra: pip install coxswain", path.name


def test_case1_plot(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    out = run_example("case1_plot.py", "--out", "fig.png", cwd=tmp_path)
    assert "ft-ordcl: completed, IAE of z_e = 132.34" in out  # the README's figure
    png = (tmp_path / "fig.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")


def test_pid(tmp_path: Path) -> None:
    out = run_example("pid.py", "--duration", "60", cwd=tmp_path)
    assert out.startswith("Python PI on the Rust plant, 60 s")


def test_gym_random(tmp_path: Path) -> None:
    pytest.importorskip("gymnasium")
    out = run_example("gym_random.py", "--steps", "50", cwd=tmp_path)
    assert out.startswith("50 steps to t = 5.00 s") and "frame (256, 256, 3)" in out


def test_monte_carlo(tmp_path: Path) -> None:
    out = run_example("monte_carlo.py", "--runs", "6", "--duration", "20", cwd=tmp_path)
    assert out.startswith("6 runs of 20 s on 2 threads") and "0 failed" in out

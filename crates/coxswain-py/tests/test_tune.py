"""`coxswain.tune`: the CLI's tuner from Python, its history as arrays, the same files as
`coxswain tune --out`."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest

import coxswain
from conftest import SCENARIOS


def study(budget: int = 8) -> Dict[str, Any]:
    """A PID study small enough for seconds: one gain over two training draws of 4-s runs of
    Case 1 with a drawn current, one validation draw. One parameter gives the default
    population 4 + floor(3 ln 1) = 4, so a budget of 8 is two generations."""
    return {
        "base": str(SCENARIOS / "case1.toml"),
        "train_runs": 2,
        "train_seed": 1,
        "validate_runs": 1,
        "validate_seed": 2,
        "budget": budget,
        "seed": 5,
        "objective": "mean(iae_z_e)",
        "failure_penalty": 1e4,
        "base_overrides": {
            "duration": 4.0,
            "metrics": {"steady_window": 1.0, "transient": 1.0},
            "controller": {"scheme": "pid"},
        },
        "vary": {"current_speed": {"uniform": [0.0, 0.5]}},
        "tune": {"controller": {"k_pu": {"min": 9.6e3, "max": 9.6e5, "scale": "log"}}},
    }


def test_history_best_and_determinism() -> None:
    r = coxswain.tune(study(), threads=2)
    h = r.history
    assert list(h) == ["index", "generation", "controller.k_pu", "objective", "failures"]
    assert all(len(col) == 8 for col in h.values())
    assert np.array_equal(h["index"], np.arange(8))
    assert r.parameters == ["controller.k_pu"]
    # The best is the history's minimum, at its index.
    assert r.best_objective == h["objective"].min()
    assert r.best == {"controller.k_pu": h["controller.k_pu"][r.best_index]}
    assert h["objective"][r.best_index] == r.best_objective
    assert np.all((h["controller.k_pu"] >= 9.6e3) & (h["controller.k_pu"] <= 9.6e5))
    assert r.paths == {}
    assert r.summary["budget"] == 8
    # The same seed gives the same history, bit for bit, whatever the threads.
    again = coxswain.tune(study(), threads=1)
    for name, col in h.items():
        assert np.array_equal(col, again.history[name]), name
    frame = r.to_pandas()
    assert list(frame.columns) == list(h) and len(frame) == 8


def test_the_cli_files_and_the_same_history(cli: Path, tmp_path: Path) -> None:
    """With `out`, the files `coxswain tune --out` writes; the history equals history.csv
    and the CLI's own run of the same file."""
    import json

    text = tmp_path / "study.toml"
    d = study()
    # The same study as a file: TOML from the dict (json's strings and numbers are TOML's).
    lines = [f"{k} = {json.dumps(v)}" for k, v in d.items() if not isinstance(v, dict)]
    lines += [
        "[base_overrides]",
        "duration = 4.0",
        "metrics = { steady_window = 1.0, transient = 1.0 }",
        'controller = { scheme = "pid" }',
        "[vary]",
        "current_speed = { uniform = [0.0, 0.5] }",
        "[tune]",
        'controller.k_pu = { min = 9.6e3, max = 9.6e5, scale = "log" }',
    ]
    text.write_text("\n".join(lines) + "\n")
    r = coxswain.tune(text, out=tmp_path / "py")
    for name in ("best.toml", "history.csv", "summary.json", "validation"):
        assert Path(r.paths[name]).exists(), name
    # The convergence figure and the report are the command line's.
    assert "report.html" not in r.paths and not (tmp_path / "py" / "report.html").exists()
    assert not (tmp_path / "py" / "tune.journal").exists()
    with open(r.paths["history.csv"], newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == list(r.history)
    for i, name in enumerate(rows[0]):
        assert np.array_equal(np.array([float(row[i]) for row in rows[1:]]), r.history[name])
    done = subprocess.run(
        [str(cli), "tune", str(text), "--out", str(tmp_path / "cli")], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "cli" / "history.csv").read_text() == Path(r.paths["history.csv"]).read_text()
    # A second tune into the same out: nothing partial there, so it runs again.
    assert coxswain.tune(text, out=tmp_path / "py").best == r.best


def test_bad_input() -> None:
    bad = study()
    bad["tune"] = {"controller": {"k_nope": {"min": 1.0, "max": 2.0}}}
    with pytest.raises(ValueError, match="k_nope") as info:
        coxswain.tune(bad)
    assert isinstance(info.value, coxswain.ScenarioError)
    assert any("k_nope" in p for p in info.value.problems)
    low = study(budget=3)  # below the population of 4
    with pytest.raises(coxswain.ScenarioError, match="budget"):
        coxswain.tune(low)
    with pytest.raises(FileNotFoundError):
        coxswain.tune("/nonexistent/study.toml")
    with pytest.raises(ValueError, match="threads"):
        coxswain.tune(study(), threads=0)
    with pytest.raises(ValueError, match="out"):
        coxswain.tune(study(), resume=True)


def test_resume_continues_the_journal(tmp_path: Path) -> None:
    """A journal holding the first generation (4 evaluations) of the study: `resume=True`
    tells the journaled objectives instead of running those candidates and continues to the
    uninterrupted history; without `resume` (or `fresh`) the journal is refused, naming the
    Python arguments."""
    full = coxswain.tune(study(), out=tmp_path / "full")
    lines = Path(full.paths["history.csv"]).read_text().splitlines()
    header = (
        f"coxswain tune journal: hash {full.summary['hash']} params controller.k_pu "
        f"population 4 budget 8"
    )
    partial = tmp_path / "partial"
    partial.mkdir()
    journal = partial / "tune.journal"
    journal.write_text("\n".join([header, *lines[1:5]]) + "\n")
    with pytest.raises(ValueError, match="resume=True continues it, fresh=True discards it"):
        coxswain.tune(study(), out=partial)
    resumed = coxswain.tune(study(), out=partial, resume=True)
    assert (partial / "history.csv").read_text() == Path(full.paths["history.csv"]).read_text()
    assert not journal.exists()
    # The journal's objectives are what is told: one changed there shows in the history.
    cells = lines[1].split(",")
    cells[3] = "0.5"  # evaluation 0's objective (index, generation, k_pu, objective, ...)
    journal.write_text("\n".join([header, ",".join(cells), *lines[2:5]]) + "\n")
    told = coxswain.tune(study(), out=partial, resume=True)
    assert told.history["objective"][0] == 0.5 and told.best_objective == 0.5
    assert resumed.best == full.best
    # fresh=True discards a journal and starts over: the uninterrupted history again.
    journal.write_text(header + "\n")
    again = coxswain.tune(study(), out=partial, fresh=True)
    assert np.array_equal(again.history["objective"], full.history["objective"])


def chance_study() -> Dict[str, Any]:
    """The small study under the chance constraint P(fail) <= 10 %, a CVaR objective: with
    ``epsilon = 0.1`` the fewest certification draws are ceil(ln 0.05 / ln 0.9) = 29, and
    4-s runs of Case 1 with a current of at most 0.5 m/s have nothing to fail on, so the
    winner is certified with 0 failures of 29 and the bound 1 - 0.05 ** (1 / 29)."""
    d = study()
    d.update({"objective": "cvar(iae_z_e, 0.9)", "epsilon": 0.1, "certify_seed": 7})
    return d


def test_the_chance_constrained_objective_and_its_certificate() -> None:
    r = coxswain.tune(chance_study(), threads=2)
    c = r.summary["certificate"]
    assert c["epsilon"] == 0.1
    assert c["runs"] == 29 and c["seed"] == 7
    assert c["met"] is True
    assert c["failures"] == 0 and c["draws"] == 29
    assert c["upper_bound"] == pytest.approx(1 - 0.05 ** (1 / 29), rel=1e-12)
    assert r.summary["objective"] == "cvar(iae_z_e, 0.9)"
    # The winner is the certified candidate (an evaluation, or the defaults).
    if c["defaults"]:
        assert r.best_index is None
    else:
        assert r.best_index == c["index"]
        assert r.best_objective == r.history["objective"][r.best_index]


@pytest.mark.parametrize(
    "key, value, rule",
    [
        ("epsilon", 0.0, "> 0 and < 1"),
        ("epsilon", 1.5, "> 0 and < 1"),
        ("objective", "cvar(iae_z_e, 1.0)", "0 < level < 1"),
        ("objective", "median(iae_z_e) + cvar(iae_z_e, 0.0)", "0 < level < 1"),
    ],
)
def test_a_bad_chance_constraint_raises_the_typed_error(key: str, value: Any, rule: str) -> None:
    d = chance_study()
    d[key] = value
    with pytest.raises(coxswain.ScenarioError) as e:
        coxswain.tune(d)
    assert f"`{key}`" in str(e.value) and rule in str(e.value)
    assert isinstance(e.value, ValueError)

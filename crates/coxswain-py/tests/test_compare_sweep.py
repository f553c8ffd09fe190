"""`coxswain.compare` and `coxswain.sweep` against the CLI's files."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import coxswain
from conftest import read_csv


def test_compare_is_the_cli_table(cli: Path, tmp_path: Path) -> None:
    scenario = tmp_path / "short.toml"
    scenario.write_text("name = 'short'\nduration = 20.0\n")
    done = subprocess.run(
        [str(cli), "compare", str(scenario), "--controllers", "ft-ordcl,pid", "--out", str(tmp_path / "cli")],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stderr
    result = coxswain.compare(scenario, ["ft-ordcl", "pid"], out=tmp_path / "py")
    expected = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    assert result["table"] == expected
    assert result["markdown"] == (tmp_path / "cli" / "metrics.md").read_text()
    for label in ("ft-ordcl", "pid"):
        csv_columns = read_csv(tmp_path / "cli" / label / "timeseries.csv")
        run = result["runs"][label]
        assert list(run.columns) == list(csv_columns)
        for name, values in csv_columns.items():
            assert np.array_equal(run.columns[name], values), (label, name)
    # The data files are the command's, byte for byte; the figures and report are its alone.
    for name in ("metrics.md", "metrics.tex", "metrics.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "cli" / "report.html").exists()
    assert not (tmp_path / "py" / "report.html").exists()
    assert not (tmp_path / "py" / "figures").exists()


def test_compare_without_out_and_layered_keys() -> None:
    result = coxswain.compare({"duration": 5.0}, ["ft-ordcl", ("stiff", {"k_z2": 1.1})])
    assert result["table"]["controllers"] == ["ft-ordcl", "stiff"] and result["out"] is None
    iae = result["table"]["metrics"]["iae_z_e"]["values"]
    assert iae == [result["runs"][k].metrics["iae_z_e"] for k in ("ft-ordcl", "stiff")]
    with pytest.raises(coxswain.ScenarioError, match="given twice"):
        coxswain.compare({"duration": 5.0}, "pid,pid")


def test_sweep_rows_are_runs_csv(cli: Path, tmp_path: Path) -> None:
    base = tmp_path / "base.toml"
    base.write_text("duration = 10.0\n")
    sweep = tmp_path / "small.toml"
    sweep.write_text(
        'base = "base.toml"\nruns = 4\nseed = 3\n[vary]\n'
        "disturbance_scale = { uniform = [0.5, 1.5] }\n"
        '[variants]\nft-ordcl = { scheme = "ft-ordcl" }\npid = { scheme = "pid" }\n'
    )
    done = subprocess.run(
        [str(cli), "sweep", str(sweep), "--out", str(tmp_path / "cli")], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    result = coxswain.sweep(sweep, threads=2)
    with open(tmp_path / "cli" / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(result["rows"]["run"]) == 8
    assert [r["variant"] for r in rows] == result["rows"]["variant"]
    for key in ("iae_z_e", "ss_max_abs_z_e", "disturbance_scale"):
        assert [float(r[key]) for r in rows] == list(result["rows"][key]), key
    for key in ("failure_kind", "failure_quantity"):
        assert [r[key] for r in rows] == result["rows"][key], key
    for key in ("failure_value", "failure_time"):
        want = [float(r[key]) if r[key] else None for r in rows]
        got = [None if x != x else float(x) for x in result["rows"][key]]
        assert got == want, key
    assert result["summary"] == json.loads((tmp_path / "cli" / "summary.json").read_text())

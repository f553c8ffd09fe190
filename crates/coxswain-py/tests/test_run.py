"""`coxswain.run` against `coxswain run`: the same rows, bit for bit, the same metrics, the
same faults; and runs in threads."""

from __future__ import annotations

import concurrent.futures
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import coxswain
from conftest import SCENARIOS, read_csv


def cli_run(cli: Path, scenario: Path, out: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(cli), "run", str(scenario), "--out", str(out), *args],
        capture_output=True, text=True,
    )


def assert_same_as_cli(result: coxswain.RunResult, out: Path) -> None:
    csv_columns = read_csv(out / "timeseries.csv")
    assert list(result.columns) == list(csv_columns), "the CSV's columns, in its order"
    for name, values in csv_columns.items():
        got = result.columns[name]
        assert got.dtype == np.float64 and got.ndim == 1
        # Exact equality: the CSV holds each double in its shortest round-trip form.
        assert np.array_equal(got, values), name
    summary = json.loads((out / "summary.json").read_text())
    assert result.status == summary["status"]
    assert result.error == summary["error"]
    assert result.steps == summary["steps"]
    assert result.rows == summary["rows"]
    assert result.metrics == summary["metrics"]
    assert result.last_state == summary["last_state"]


def test_reference_configuration_bit_for_bit(cli: Path, tmp_path: Path) -> None:
    """SPEC §9's Case 1 (300 s, 30,001 rows): every column of every row equals the CSV's."""
    scenario = SCENARIOS / "case1.toml"
    done = cli_run(cli, scenario, tmp_path)
    assert done.returncode == 0, done.stderr
    result = coxswain.run(scenario)
    assert result.rows == 30001 and result.status == "completed" and result.error is None
    assert_same_as_cli(result, tmp_path)


@pytest.mark.parametrize("scheme", ["ft-nn", "pid"])
def test_controller_override_and_log_every(cli: Path, tmp_path: Path, scheme: str) -> None:
    scenario = SCENARIOS / "case2.toml"
    done = cli_run(cli, scenario, tmp_path, "--controller", scheme, "--log-every", "7")
    assert done.returncode == 0, done.stderr
    result = coxswain.run(str(scenario), controller=scheme, log_every=7)
    assert result.controller == scheme
    # Rows k = 0, 7, 14, … up to N = 30,000: 30,000 // 7 + 1 of them.
    assert len(result.columns["t"]) == 30000 // 7 + 1
    assert_same_as_cli(result, tmp_path)


def test_fault_keeps_finite_rows(cli: Path, tmp_path: Path) -> None:
    """h = 0.02 with τ_d = 0.1 breaks the weight update's stability bound at t = 0.06 s
    (docs/cli.md, Numerical faults): a failed result, no exception, only the finite rows."""
    path = tmp_path / "unstable.toml"
    path.write_text('duration = 10.0\nstep = 0.02\n[controller]\ntau_d = 0.1\n')
    done = cli_run(cli, path, tmp_path / "out")
    assert done.returncode == 1, done.stderr
    result = coxswain.run(path)
    assert result.status == "failed" and not result.completed
    assert result.error is not None and "t = 0.06" in result.error
    for values in result.columns.values():
        assert np.isfinite(values).all()
    assert_same_as_cli(result, tmp_path / "out")


def test_dict_and_text_scenarios_are_the_file() -> None:
    """A dict of the same keys and the same TOML text run the same scenario as the file."""
    text = (SCENARIOS / "case1.toml").read_text().replace("duration = 300.0", "duration = 5.0")
    from_text = coxswain.run(text)
    from_dict = coxswain.run({"duration": 5.0, "name": "case1"})
    assert from_text.scenario == from_dict.scenario == "case1"
    for name, values in from_text.columns.items():
        assert np.array_equal(values, from_dict.columns[name]), name
    assert from_text.metrics == from_dict.metrics


def test_controller_keys_layered() -> None:
    """A dict controller is layered on the scenario's, as a controller file: FT-NN's fixed
    k_wu = 0 against the FT-ORDCL default changes the run."""
    base = coxswain.run({"duration": 5.0})
    nn = coxswain.run({"duration": 5.0}, controller={"scheme": "ft-nn"})
    same = coxswain.run({"duration": 5.0, "controller": {"scheme": "ft-nn"}})
    assert nn.controller == "ft-nn"
    assert not np.array_equal(base.columns["tau_u"], nn.columns["tau_u"])
    assert np.array_equal(nn.columns["tau_u"], same.columns["tau_u"])


def test_to_pandas() -> None:
    pd = pytest.importorskip("pandas")
    r = coxswain.run({"duration": 1.0}, log_every=10)
    frame = r.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(r.columns) and len(frame) == 11


def test_threads_give_the_runs_of_one_thread() -> None:
    """Runs in a thread pool (the interpreter released while they simulate) give exactly the
    results of the same runs one after another."""
    scenarios = [{"duration": 20.0, "disturbance": {"disturbance_scale": s}} for s in (0.5, 1.0, 1.5, 2.0)]
    alone = [coxswain.run(s).metrics for s in scenarios]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        together = [r.metrics for r in pool.map(coxswain.run, scenarios)]
    assert together == alone


@pytest.mark.parametrize("name", ["case1-saturated.toml", "case1-noisy.toml", "cs2-circle.toml"])
def test_world_scenarios_bit_for_bit(cli: Path, tmp_path: Path, name: str) -> None:
    done = cli_run(cli, SCENARIOS / name, tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert_same_as_cli(coxswain.run(SCENARIOS / name), tmp_path)

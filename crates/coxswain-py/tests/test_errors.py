"""Bad scenarios raise `ScenarioError` listing every problem, the lines `coxswain check`
prints."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

import coxswain

BAD = """duration = -1.0
[controller]
k_z1 = -1
contoller_typo = 3
"""


def check_lines(cli: Path, path: Path) -> list:
    done = subprocess.run([str(cli), "check", str(path)], capture_output=True, text=True)
    assert done.returncode == 2
    return [line.removeprefix("error: ") for line in done.stderr.splitlines() if line.startswith("error: ")]


def test_every_problem_as_the_cli_lists_it(cli: Path, tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(BAD)
    expected = check_lines(cli, path)
    assert len(expected) >= 3, expected  # duration, k_z1 and the unknown key at least
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.run(path)
    assert info.value.problems == expected
    assert info.value.file == str(path)
    assert str(info.value).splitlines() == expected
    # The same keys as a dict: the same problems, naming `<dict>`.
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.Simulation({"duration": -1.0, "controller": {"k_z1": -1, "contoller_typo": 3}})
    assert [p.replace("<dict>", str(path), 1) for p in info.value.problems] == expected


def test_text_and_unknown_scheme() -> None:
    with pytest.raises(coxswain.ScenarioError) as info:
        coxswain.run("step = 0.0\n[reference]\nkind = 'spiral'\n")
    problems = info.value.problems
    assert len(problems) >= 2
    assert all(p.startswith("<string>: ") for p in problems)
    assert any("`step`" in p for p in problems) and any("reference.kind" in p for p in problems)
    with pytest.raises(coxswain.ScenarioError, match="controller.scheme"):
        coxswain.run({"duration": 1.0}, controller="lqr")
    with pytest.raises(coxswain.ScenarioError, match="not a TOML value"):
        coxswain.run({"duration": None})
    with pytest.raises(FileNotFoundError, match="scenario: no such file"):
        coxswain.run("missing.toml")
    with pytest.raises(ValueError, match="log_every"):
        coxswain.run({"duration": 1.0}, log_every=0)

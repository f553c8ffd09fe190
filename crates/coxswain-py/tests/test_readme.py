"""The package's and the repository's README examples run as written (from the repository's root, where its paths
point), so that what a newcomer copies works."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

READMES = [
    Path(__file__).resolve().parents[1] / "README.md",  # the package's
    Path(__file__).resolve().parents[3] / "README.md",  # the repository's
]


def python_blocks() -> list:
    return [
        block
        for readme in READMES
        for block in re.findall(r"```python\n(.*?)```", readme.read_text(encoding="utf-8"), re.S)
    ]


def test_the_readme_has_examples() -> None:
    for readme in READMES:
        assert "```python" in readme.read_text(encoding="utf-8"), f"{readme} has no python example"


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_example_runs(repo: Path, index: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(repo)
    namespace: dict = {}
    exec(compile(python_blocks()[index], f"README python block {index}", "exec"), namespace)
    # The first example's run completed and carries the columns it names.
    if "r" in namespace:
        assert namespace["r"].status == "completed"
        assert len(namespace["r"].columns["z_e"]) > 1
    assert os.getcwd() == str(repo)

"""The package README's examples and every Python block of the guide (docs/*.md) run as written (from the
repository's root, where their paths point), so that what a newcomer copies works. The repository's README links into
the guide and holds no example of its own. A guide block that cannot run on its own (a fragment, or one that needs what
this venv does not have) is fenced ```python no-run```: the ROS 2 chapter's, which needs ROS 2 and a controller node."""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

import coxswain

READMES = [
    Path(__file__).resolve().parents[1] / "README.md",  # the package's
]


GUIDE = sorted((Path(__file__).resolve().parents[3] / "docs").glob("*.md"))

# A fenced block whose info string is exactly "python" (not "python no-run"), up to its closing fence.
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def python_blocks() -> list:
    return [block for readme in READMES for block in BLOCK.findall(readme.read_text(encoding="utf-8"))]


def guide_blocks() -> list:
    return [
        (page.name, block) for page in GUIDE for block in BLOCK.findall(page.read_text(encoding="utf-8"))
    ]


def test_the_guide_has_python_blocks() -> None:
    # The Python chapter has one at least, and so has the tuning chapter's Python section.
    names = {name for name, _ in guide_blocks()}
    assert {"python.md", "tune.md"} <= names, names


@pytest.mark.parametrize("index", range(len(guide_blocks())))
def test_guide_example_runs(repo: Path, index: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(repo)
    name, block = guide_blocks()[index]
    namespace: dict = {}
    exec(compile(block, f"docs/{name} python block {index}", "exec"), namespace)
    # A block that ran a scenario into `r` ran it to the end.
    if isinstance(namespace.get("r"), coxswain.RunResult):
        assert namespace["r"].status == "completed"
    assert os.getcwd() == str(repo)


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

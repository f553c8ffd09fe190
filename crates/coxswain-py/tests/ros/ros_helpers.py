"""What the ROS 2 nodes' tests share: the repository's paths and the controller's child
process (tests/conftest.py skips them where ROS 2 is not installed)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[4]
CASE1 = REPO / "scenarios" / "case1.toml"


def controller_process(*args: str) -> subprocess.Popen:
    """``python -m coxswain.ros controller ARGS`` in a child process."""
    return subprocess.Popen([sys.executable, "-m", "coxswain.ros", "controller", *args])


def stop(child: subprocess.Popen) -> None:
    child.terminate()
    child.wait(timeout=30)


def lockstep(scenario: Path, steps: int):
    """The first ``steps`` steps of ``scenario`` lock-stepped: the plant node here, the
    controller node of the same scenario in a child process; the plant's ``LockstepResult``."""
    from coxswain.ros import PlantNode

    child = controller_process(str(scenario))
    try:
        with PlantNode(scenario) as plant:
            return plant.run_lockstep(steps)
    finally:
        stop(child)

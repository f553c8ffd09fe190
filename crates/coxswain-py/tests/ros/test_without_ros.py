"""Without ROS 2's packages the package still imports; the nodes and the command name the
extra that installs them."""

from __future__ import annotations

import subprocess
import sys

from ros_helpers import CASE1

# Makes `import rclpy` fail in the child, as where ROS 2 is not installed.
BLOCK = "import sys; sys.modules['rclpy'] = None; "


def child(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", BLOCK + code], capture_output=True, text=True, timeout=120
    )


def test_a_node_names_the_extra() -> None:
    out = child(
        "import coxswain, coxswain.ros\n"
        "try:\n"
        f"    coxswain.ros.PlantNode({str(CASE1)!r})\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    assert out.returncode == 0, out.stderr
    assert "pip install 'coxswain[ros]'" in out.stdout and "rclpy" in out.stdout


def test_the_command_exits_2_naming_the_extra() -> None:
    out = child(
        "import runpy; sys.argv = ['coxswain.ros', 'plant', "
        f"{str(CASE1)!r}]; runpy.run_module('coxswain.ros', run_name='__main__')"
    )
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "coxswain[ros]" in lines[0] and out.stdout == ""

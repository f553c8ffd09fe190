"""Bad input to the nodes: a `ScenarioError` (exit status 2 and one line from the command)
before anything is published."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

import coxswain
from ros_helpers import CASE1, REPO

pytestmark = pytest.mark.ros


def test_a_topic_name_ros_rejects() -> None:
    from coxswain.ros import ControllerNode, PlantNode, Topics

    with pytest.raises(coxswain.ScenarioError, match=r"--odometry = 'bad name': ROS 2 rejects"):
        PlantNode(CASE1, Topics(odometry="bad name"))
    with pytest.raises(coxswain.ScenarioError, match=r"--command = '/x//y': ROS 2 rejects"):
        ControllerNode(CASE1, topics=Topics(command="/x//y"))


def test_the_command_exits_2_on_a_bad_topic() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "coxswain.ros", "sil", str(CASE1), "--reference", "9lives"],
        capture_output=True, text=True, timeout=120,
    )
    assert out.returncode == 2 and out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "--reference = '9lives'" in lines[0], out.stderr


def test_a_scheme_without_its_reference() -> None:
    from coxswain.ros import ControllerNode

    with pytest.raises(coxswain.ScenarioError, match="ft-ordcl tracks a reference"):
        ControllerNode(CASE1, reference="none")
    # Path following: the guidance comes from the plant, with the reference, and from
    # nowhere else.
    route = REPO / "scenarios" / "otter-alos.toml"
    with pytest.raises(coxswain.ScenarioError, match=r"follows a route \(\[guidance\]\)"):
        ControllerNode(route, reference="scenario")


def test_a_route_with_a_navigation_filter() -> None:
    """The guidance of a run with `[observer]` is stepped from the filter's estimate, which
    exists only inside a step: the plant cannot publish it ahead, and refuses."""
    from coxswain.ros import PlantNode

    text = (REPO / "scenarios" / "otter-alos.toml").read_text().replace(
        '"../vessels/otter.toml"', repr(str(REPO / "vessels" / "otter.toml")).replace("'", '"')
    )
    text += '\n[sensor]\nnoise_x = 0.5\nnoise_y = 0.5\n\n[observer]\nkind = "ekf"\n'
    with pytest.raises(coxswain.ScenarioError, match=r"^\[guidance\] with \[observer\]"):
        PlantNode(text)


def odometry_with(field: str, value: float):
    from coxswain.ros import messages

    m = messages.odometry([20.0, 190.0, -0.02 * math.pi, 0.0, 0.0, 0.0], 0)
    obj = m
    *path, last = field.split(".")
    for part in path:
        obj = getattr(obj, part)
    setattr(obj, last, value)
    return m


@pytest.mark.parametrize(
    "field", ["pose.pose.position.x", "pose.pose.orientation.w", "twist.twist.angular.z"]
)
def test_non_finite_odometry(field: str) -> None:
    from coxswain.ros import ControllerNode

    with ControllerNode(CASE1, reference="scenario") as node:
        with pytest.raises(coxswain.ScenarioError, match=rf"/coxswain/odometry: {field} = nan"):
            node.on_odometry(odometry_with(field, math.nan))
        assert node.published == 0
        # The same message with the field finite is answered (the check is the field's).
        node.on_odometry(odometry_with("pose.pose.position.x", 20.0))
        assert node.published == 1


def test_a_non_finite_command() -> None:
    from coxswain.ros import PlantNode, messages

    with PlantNode(CASE1) as plant:
        with pytest.raises(coxswain.ScenarioError, match=r"wrench.torque.z = inf"):
            plant._on_command(messages.command((0.0, math.inf), 0))
        assert plant.sim.k == 0

"""The ROS 2 launch description (`coxswain.ros.LAUNCH_FILE`) read with a recording stand-in
for the `launch` package (not published as wheels, so not installed here): for each set of
launch arguments it starts the plant and exactly one controller, each a command line that
`python -m coxswain.ros` parses to the node and flags the arguments ask for, the controller's
the same as `sil` gives its child; the plant's exit ends the launch."""

from __future__ import annotations

import importlib.util
import sys
import types
from typing import Any, Dict, List

import pytest

import coxswain.ros
from coxswain.ros import cli


class _Recorded:
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.args, self.kwargs = args, kwargs


class LaunchConfiguration(_Recorded):
    pass


class PythonExpression(_Recorded):
    pass


class IfCondition(_Recorded):
    negate = False


class UnlessCondition(_Recorded):
    negate = True


@pytest.fixture
def launch_module(monkeypatch: pytest.MonkeyPatch) -> types.ModuleType:
    names = {
        "launch": ["LaunchDescription"],
        "launch.actions": ["DeclareLaunchArgument", "EmitEvent", "ExecuteProcess",
                           "RegisterEventHandler"],
        "launch.event_handlers": ["OnProcessExit"],
        "launch.events": ["Shutdown"],
    }
    for module, classes in names.items():
        m = types.ModuleType(module)
        for c in classes:
            setattr(m, c, type(c, (_Recorded,), {}))
        monkeypatch.setitem(sys.modules, module, m)
    conditions = types.ModuleType("launch.conditions")
    conditions.IfCondition, conditions.UnlessCondition = IfCondition, UnlessCondition
    substitutions = types.ModuleType("launch.substitutions")
    substitutions.LaunchConfiguration = LaunchConfiguration
    substitutions.PythonExpression = PythonExpression
    monkeypatch.setitem(sys.modules, "launch.conditions", conditions)
    monkeypatch.setitem(sys.modules, "launch.substitutions", substitutions)
    spec = importlib.util.spec_from_file_location("sil_launch", coxswain.ros.LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _resolve(x: Any, args: Dict[str, str]) -> str:
    """A substitution's text as `launch` gives it: a configuration's value, a Python
    expression's result as a string."""
    if isinstance(x, LaunchConfiguration):
        return args[x.args[0]]
    if isinstance(x, PythonExpression):
        return str(eval("".join(_resolve(p, args) for p in x.args[0])))
    return x


def _started(description: Any, given: Dict[str, str]) -> List[List[str]]:
    entities = description.args[0]
    declared = {e.args[0]: e.kwargs.get("default_value") for e in entities
                if type(e).__name__ == "DeclareLaunchArgument"}
    args = {**{k: v for k, v in declared.items() if v is not None}, **given}
    assert set(args) == set(declared), "every argument has a value"
    processes = [e for e in entities if type(e).__name__ == "ExecuteProcess"]
    started = []
    for p in processes:
        condition = p.kwargs.get("condition")
        if condition is not None:
            holds = _resolve(condition.args[0], args).lower() in ("true", "1")
            if holds == condition.negate:
                continue
        started.append([_resolve(c, args) for c in p.kwargs["cmd"]])
    (handler,) = [e for e in entities if type(e).__name__ == "RegisterEventHandler"]
    on_exit = handler.args[0]
    plant = on_exit.kwargs["target_action"]
    assert plant in processes and plant.kwargs["cmd"][3] == "plant"
    assert [type(a).__name__ for a in on_exit.kwargs["on_exit"]] == ["EmitEvent"]
    return started


@pytest.mark.parametrize("given", [
    {"scenario": "scenarios/case1.toml"},
    {"scenario": "scenarios/case2.toml", "mode": "realtime", "controller": "pid",
     "reference_source": "scenario", "namespace": "/boat"},
])
def test_the_launch_starts_the_plant_and_one_controller(launch_module, given) -> None:
    started = _started(launch_module.generate_launch_description(), given)
    assert len(started) == 2
    for cmd in started:
        assert cmd[:3] == [sys.executable, "-m", "coxswain.ros"]
    parsed = {a.node: a for a in (cli._parser().parse_args(cmd[3:]) for cmd in started)}
    assert set(parsed) == {"plant", "controller"}
    plant, controller = parsed["plant"], parsed["controller"]
    assert plant.scenario == controller.scenario == given["scenario"]
    assert plant.mode == given.get("mode", "lockstep")
    assert controller.controller == (given.get("controller") or None)
    assert controller.reference_source == given.get("reference_source", "topic")
    assert plant.namespace == controller.namespace == given.get("namespace", "/")
    # The controller as `sil` starts it (with the same flags): the same parsed arguments.
    sil = cli._parser().parse_args(
        ["sil", given["scenario"], "--reference-source", controller.reference_source,
         "--namespace", controller.namespace]
        + (["--controller", given["controller"]] if given.get("controller") else []))
    for key in ("scenario", "controller", "reference_source", "namespace", "odometry",
                "reference", "command", "diagnostics", "clock"):
        assert getattr(controller, key) == getattr(sil, key), key


def test_the_scenario_is_required(launch_module) -> None:
    with pytest.raises(AssertionError, match="every argument"):
        _started(launch_module.generate_launch_description(), {})

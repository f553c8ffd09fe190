"""``python -m coxswain.ros``: the plant and the controller nodes as commands, and ``sil``,
which runs the two together (the controller in a child process), in place of a launch file:
ROS 2's ``launch`` and ``launch_ros`` are not published as wheels (docs/ros2.md).

Bad input (a scenario, a topic name ROS 2 rejects, a reference the scheme cannot have, a
non-finite message) is one line on standard error and exit status 2, before anything is
published for it; a numerical fault of the run is exit status 1."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from typing import List, Optional, Sequence

from .topics import Topics

_TOPICS = ("odometry", "reference", "command", "diagnostics", "clock")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m coxswain.ros",
        description="coxswain's plant and controllers as ROS 2 nodes (docs/ros2.md).",
    )
    sub = p.add_subparsers(dest="node", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("scenario", help="the scenario file (TOML)")
    defaults = Topics()
    for name in _TOPICS:
        common.add_argument(f"--{name}", default=getattr(defaults, name), metavar="TOPIC",
                            help=f"the {name} topic (default {getattr(defaults, name)})")
    common.add_argument("--namespace", default="/", help="the namespace of relative topics")
    plant = argparse.ArgumentParser(add_help=False)
    plant.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep",
                       help="lock-stepped on simulated time, or at the wall clock's rate")
    plant.add_argument("--steps", type=int, default=None,
                       help="steps to take (default: the scenario's duration)")
    plant.add_argument("--timeout", type=float, default=30.0,
                       help="seconds to wait for the controller (default 30)")
    controller = argparse.ArgumentParser(add_help=False)
    controller.add_argument("--controller", default=None,
                            help="a scheme name in place of the scenario's [controller] scheme")
    controller.add_argument("--reference-source", choices=("topic", "scenario", "none"),
                            default="topic", help="where the controller takes its reference")
    sub.add_parser("plant", parents=[common, plant],
                   help="the simulator: odometry, reference and /clock out, commands in")
    sub.add_parser("controller", parents=[common, controller],
                   help="a controller: odometry (and reference) in, command and diagnostics out")
    sub.add_parser("sil", parents=[common, plant, controller],
                   help="the plant here and the controller in a child process")
    return p


def _topics(a: argparse.Namespace) -> Topics:
    return Topics(namespace=a.namespace, **{n: getattr(a, n) for n in _TOPICS})


def _topic_args(a: argparse.Namespace) -> List[str]:
    out = ["--namespace", a.namespace]
    for n in _TOPICS:
        out += [f"--{n}", getattr(a, n)]
    return out


def _plant(a: argparse.Namespace) -> int:
    from .plant import PlantNode

    with PlantNode(a.scenario, _topics(a)) as node:
        if a.mode == "lockstep":
            r = node.run_lockstep(a.steps, timeout=a.timeout)
            report = {"mode": "lockstep", "steps": r.steps, "seconds": r.seconds,
                      "steps_per_second": r.steps_per_second, "status": r.status,
                      "error": r.error}
            if r.steps:
                report["final_state"] = {k: float(r.columns[k][-1])
                                         for k in ("t", "x", "y", "phi", "u", "v", "r")}
        else:
            report = {"mode": "realtime", **node.run_realtime(a.steps, timeout=a.timeout).as_dict()}
    print(json.dumps(report))
    return 0 if report.get("status", "completed") == "completed" else 1


def _controller(a: argparse.Namespace) -> int:
    from .controller import ControllerNode

    with ControllerNode(a.scenario, a.controller, _topics(a), a.reference_source) as node:
        try:
            node.spin()
        except KeyboardInterrupt:
            pass
    return 0


def _sil(a: argparse.Namespace) -> int:
    from .controller import check_reference
    from .. import Controller

    # The child's bad input is the parent's: checked here first, so nothing starts.
    _topics(a).checked()
    check_reference(Controller(a.scenario, a.controller).scheme, a.reference_source, a.scenario)
    cmd = [sys.executable, "-m", "coxswain.ros", "controller", a.scenario,
           "--reference-source", a.reference_source, *_topic_args(a)]
    if a.controller is not None:
        cmd += ["--controller", a.controller]
    child = subprocess.Popen(cmd, env=os.environ.copy())
    try:
        return _plant(a)
    finally:
        child.terminate()
        child.wait(timeout=10)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line; returns the exit status."""
    a = _parser().parse_args(argv)
    from .. import ScenarioError

    try:
        run = {"plant": _plant, "controller": _controller, "sil": _sil}[a.node]
        return run(a)
    except ScenarioError as e:
        lines = str(e).splitlines() or [""]
        print(f"error: {lines[0]}" if len(lines) == 1 else "error:\n" + str(e), file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except TimeoutError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1

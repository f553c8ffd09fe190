"""A ROS 2 launch description of software-in-the-loop: coxswain's plant node and a controller
node on one scenario (docs/ros2.md, "Both at once"). For a ROS 2 installation with ``launch``
and ``launch_ros`` (they are not published as wheels) and coxswain installed in the same
Python::

    ros2 launch "$(python -c 'import coxswain.ros as r; print(r.LAUNCH_FILE)')" \\
        scenario:=scenarios/case1.toml mode:=lockstep

Arguments: ``scenario`` (required), ``mode`` (``lockstep`` or ``realtime``), ``controller`` (a
scheme name; empty: the scenario's own), ``reference_source`` (``topic``, ``scenario`` or
``none``), ``namespace`` (of relative topic names). The plant's exit ends the launch. Each
node is the command ``python -m coxswain.ros plant|controller`` runs, so a launch and
``python -m coxswain.ros sil`` start the same nodes with the same flags."""

import sys

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, ExecuteProcess, RegisterEventHandler
from launch.conditions import IfCondition, UnlessCondition
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration, PythonExpression

# (name, default, description); `None`: required.
ARGUMENTS = (
    ("scenario", None, "the scenario file (TOML)"),
    ("mode", "lockstep", "lockstep (on simulated time) or realtime (at the wall clock's rate)"),
    ("controller", "", "a scheme name in place of the scenario's [controller] (empty: its own)"),
    ("reference_source", "topic", "where the controller takes its reference: topic, scenario or none"),
    ("namespace", "/", "the namespace of relative topic names"),
)


def _node(kind, *flags):
    """``python -m coxswain.ros KIND SCENARIO --namespace NS FLAGS…`` as a process."""
    return [sys.executable, "-m", "coxswain.ros", kind, LaunchConfiguration("scenario"),
            "--namespace", LaunchConfiguration("namespace"), *flags]


def generate_launch_description():
    """The plant and the controller (with ``--controller`` when one is named), the plant's
    exit shutting the launch down."""
    arguments = [
        DeclareLaunchArgument(name, description=text)
        if default is None
        else DeclareLaunchArgument(name, default_value=default, description=text)
        for name, default, text in ARGUMENTS
    ]
    plant = ExecuteProcess(
        cmd=_node("plant", "--mode", LaunchConfiguration("mode")),
        name="coxswain_plant",
        output="screen",
    )
    named = PythonExpression(["'", LaunchConfiguration("controller"), "' != ''"])
    reference = ("--reference-source", LaunchConfiguration("reference_source"))
    controllers = [
        ExecuteProcess(
            cmd=_node("controller", *reference, "--controller", LaunchConfiguration("controller")),
            name="coxswain_controller",
            output="screen",
            condition=IfCondition(named),
        ),
        ExecuteProcess(
            cmd=_node("controller", *reference),
            name="coxswain_controller",
            output="screen",
            condition=UnlessCondition(named),
        ),
    ]
    end = RegisterEventHandler(
        OnProcessExit(target_action=plant, on_exit=[EmitEvent(event=Shutdown())])
    )
    return LaunchDescription([*arguments, *controllers, plant, end])

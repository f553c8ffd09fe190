"""ROS 2 nodes for software-in-the-loop (``pip install 'coxswain[ros]'``; docs/ros2.md).

- :class:`PlantNode`: a scenario's simulator publishing the vessel's odometry
  (``nav_msgs/Odometry``), the reference and ``/clock`` (``rosgraph_msgs/Clock``), stepping on
  commands (``geometry_msgs/WrenchStamped``), lock-stepped on simulated time
  (:meth:`PlantNode.run_lockstep`) or free-running at the wall clock's rate
  (:meth:`PlantNode.run_realtime`, which reports late steps and the loop's latency);
- :class:`ControllerNode`: any of coxswain's controllers answering each odometry with a
  command and its diagnostics;
- ``python -m coxswain.ros plant|controller|sil SCENARIO``: the nodes as commands;
- :data:`LAUNCH_FILE`: the two as a ROS 2 launch description (``ros2 launch``, for a ROS 2
  installation with ``launch_ros``).

The message layouts are :mod:`coxswain.ros.messages`'. ROS 2's ``rclpy`` and message
packages are imported when a node is made (or a topic name checked), not before: without them
that raises ``ImportError`` naming the extra, and ``import coxswain`` never imports them.
"""

from __future__ import annotations

from pathlib import Path

from ._deps import EXTRA
from .controller import REFERENCES, ControllerNode
from .plant import LockstepResult, PlantNode, RealtimeReport
from .topics import Topics

#: The launch description of the plant and a controller node (``sil.launch.py``, beside this
#: module): ``ros2 launch LAUNCH_FILE scenario:=FILE [mode:=…] [controller:=…]``.
LAUNCH_FILE = Path(__file__).with_name("sil.launch.py")

__all__ = [
    "EXTRA",
    "LAUNCH_FILE",
    "REFERENCES",
    "ControllerNode",
    "LockstepResult",
    "PlantNode",
    "RealtimeReport",
    "Topics",
]

"""The ROS 2 packages ``coxswain.ros`` needs, imported on first use with an error that names
the extra that installs them."""

from __future__ import annotations

from types import ModuleType
from typing import Any, Dict

EXTRA = "pip install 'coxswain[ros]'"
"""The command that installs ROS 2's Python client library and message packages."""

_MODULES = (
    "rclpy",
    "rclpy.executors",
    "rclpy.qos",
    "builtin_interfaces.msg",
    "geometry_msgs.msg",
    "nav_msgs.msg",
    "rosgraph_msgs.msg",
    "std_msgs.msg",
)

_loaded: Dict[str, ModuleType] = {}


def ros() -> Dict[str, ModuleType]:
    """The ROS 2 modules by name, imported once; ``ImportError`` naming the extra when ROS 2's
    Python packages are missing."""
    if not _loaded:
        import importlib

        for name in _MODULES:
            try:
                _loaded[name] = importlib.import_module(name)
            except ImportError as e:
                _loaded.clear()
                raise ImportError(
                    f"coxswain.ros needs ROS 2's rclpy and message packages ({name} is "
                    f"missing): {EXTRA}"
                ) from e
    return _loaded


def msg(package: str, name: str) -> Any:
    """The message class ``package/msg/name`` (e.g. ``nav_msgs``, ``Odometry``)."""
    return getattr(ros()[f"{package}.msg"], name)

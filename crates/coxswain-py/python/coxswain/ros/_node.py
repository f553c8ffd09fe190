"""What the plant and the controller node share: a ROS 2 context, node and single-threaded
executor of their own, and their shutdown."""

from __future__ import annotations

from typing import Any, TypeVar

from ._deps import ros

_N = TypeVar("_N", bound="OwnNode")


class OwnNode:
    """A node in a context of its own, spun by its own single-threaded executor; closed by
    :meth:`close` or by leaving a ``with`` block."""

    def _start(self, name: str) -> None:
        """Initialises the context and creates the node ``name`` and its executor."""
        rclpy = ros()["rclpy"]
        self._context = rclpy.Context()
        rclpy.init(context=self._context)
        self.node = rclpy.create_node(name, context=self._context)
        self._executor = ros()["rclpy.executors"].SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self.node)

    def close(self) -> None:
        """Destroys the node and shuts its context down."""
        self._executor.shutdown()
        self.node.destroy_node()
        self._context.try_shutdown()

    def __enter__(self: _N) -> _N:
        return self

    def __exit__(self, *_: Any) -> None:
        self.close()

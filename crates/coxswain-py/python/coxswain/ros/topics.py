"""The topics the nodes use, checked against ROS 2's rules before any node is made."""

from __future__ import annotations

from dataclasses import dataclass, fields

from .messages import topic_name


@dataclass(frozen=True)
class Topics:
    """The topic names of the plant and the controller nodes (absolute or relative to
    ``namespace``); the defaults are docs/ros2.md's."""

    odometry: str = "/coxswain/odometry"
    reference: str = "/coxswain/reference"
    command: str = "/coxswain/command"
    diagnostics: str = "/coxswain/diagnostics"
    clock: str = "/clock"
    namespace: str = "/"

    def checked(self) -> "Topics":
        """The names expanded to absolute ones; a ``ScenarioError`` naming the first that
        ROS 2 rejects (as ``--odometry`` and the other flags of ``python -m coxswain.ros``)."""
        if not self.namespace.startswith("/"):
            raise_namespace(self.namespace)
        expanded = {
            f.name: topic_name(f"--{f.name}", getattr(self, f.name), self.namespace)
            for f in fields(self)
            if f.name != "namespace"
        }
        return Topics(namespace=self.namespace, **expanded)


def raise_namespace(namespace: str) -> None:
    from .. import ScenarioError

    raise ScenarioError(f"--namespace = {namespace!r}: a namespace must start with '/'")

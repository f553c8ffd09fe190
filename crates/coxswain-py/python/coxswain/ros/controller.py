"""The controller node: any of coxswain's controllers, built from a scenario as
``coxswain.Controller`` builds it, answering each odometry with a command and its
diagnostics (docs/ros2.md)."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Tuple

from .. import Controller, ScenarioError, Simulation
from . import messages
from ._deps import msg
from ._node import OwnNode
from .topics import Topics

REFERENCES = ("topic", "scenario", "none")
"""Where the controller node takes its reference: the reference topic (the plant's, or any
node's), its own scenario's ``[reference]`` path, or none (a scheme that tracks nothing)."""

# Schemes that track no reference: their inputs are scheduled in time.
_WITHOUT_REFERENCE = ("open-loop",)


def check_reference(scheme: str, reference: str, scenario: Any) -> None:
    """A ``ScenarioError`` when the controller cannot have the reference its scheme needs:
    an unknown source, ``none`` for a scheme that tracks a reference, or another source than
    the topic for a scenario with ``[guidance]`` (path following), whose guidance the plant
    computes from the position the controller sees and publishes with the reference."""
    if reference not in REFERENCES:
        raise ScenarioError(
            f"--reference-source = {reference!r}: must be one of {', '.join(REFERENCES)}"
        )
    if reference == "none" and scheme not in _WITHOUT_REFERENCE:
        raise ScenarioError(
            f"--reference-source = none: the scheme {scheme} tracks a reference; give it the "
            "reference topic (topic) or its scenario's path (scenario)"
        )
    if reference != "topic" and "psi_d" in Simulation(scenario).columns:
        raise ScenarioError(
            f"--reference-source = {reference}: the scenario follows a route ([guidance]), whose "
            "guidance the plant computes and publishes with the reference: take the reference "
            "topic (topic)"
        )


class ControllerNode(OwnNode):
    """The controller of ``scenario`` (``controller``: a scheme name or a dict of
    ``[controller]`` keys, as ``coxswain.Controller`` takes them) as a ROS 2 node named
    ``name``. It answers each odometry stamped ``t_k`` with one command stamped ``t_k``, the
    diagnostics published just before it, and steps its controller once per step, in order;
    ``reference`` is one of :data:`REFERENCES`. A bad topic name, reference source or
    scenario is a ``ScenarioError`` before the node exists; odometry or a reference with a
    non-finite field is a ``ScenarioError`` raised from :meth:`spin`, with nothing published
    for it."""

    def __init__(
        self,
        scenario: Any,
        controller: Any = None,
        topics: Topics = Topics(),
        reference: str = "topic",
        name: str = "coxswain_controller",
    ) -> None:
        self.topics = topics.checked()
        self.controller = Controller(scenario, controller)
        check_reference(self.controller.scheme, reference, scenario)
        self.reference = reference
        self.published = 0
        self._dt = self.controller.dt
        self._odometry: Dict[int, List[float]] = {}
        self._references: Dict[int, Tuple[List[float], Optional[Dict[str, float]]]] = {}
        self._phi: Optional[float] = None
        self._answered: Optional[tuple] = None
        self._start(name)
        qos = messages.qos()
        t = self.topics
        self._command = self.node.create_publisher(
            msg("geometry_msgs", "WrenchStamped"), t.command, qos
        )
        self._diagnostics = self.node.create_publisher(
            msg("std_msgs", "Float64MultiArray"), t.diagnostics, qos
        )
        self.node.create_subscription(msg("nav_msgs", "Odometry"), t.odometry, self.on_odometry, qos)
        if reference == "topic":
            self.node.create_subscription(
                msg("std_msgs", "Float64MultiArray"), t.reference, self.on_reference, qos
            )

    def on_odometry(self, m: Any) -> None:
        """Takes an odometry message (the subscription's callback)."""
        ns = messages.ns_of(m.header.stamp)
        k = messages.step_of(ns, self._dt)
        if self._answered is not None and k == self._answered[0]:
            # The plant published this step again: the answer it did not get.
            self._send(*self._answered[1:])
            return
        previous = self._phi if self._phi is not None else 0.0
        state = messages.state_of_odometry(m, self.topics.odometry, previous)
        self._phi = state[2]
        self._odometry[k] = state
        self._answer()

    def on_reference(self, m: Any) -> None:
        """Takes a reference message (the subscription's callback)."""
        t, values, guidance = messages.reference_of(m, self.topics.reference)
        self._references[round(t / self._dt)] = (values, guidance)
        self._answer()

    def _answer(self) -> None:
        for k in sorted(self._odometry):
            if self._answered is not None and k <= self._answered[0]:
                del self._odometry[k]
                continue
            reference = guidance = None
            if self.reference == "topic":
                if k not in self._references:
                    if any(j > k for j in self._references):
                        # References come in order: this step's was lost (published before
                        # the subscription matched), and the step is skipped.
                        del self._odometry[k]
                        continue
                    return
                reference, guidance = self._references.pop(k)
            state = self._odometry.pop(k)
            t = k * self._dt
            tau = self.controller.step(t, state, reference, guidance)
            names = list(self.controller.channels)
            values = list(self.controller.diagnostics.values())
            estimate = self.controller.estimate
            if estimate is not None:
                names += ["D_u_hat", "D_r_hat"]
                values += list(estimate)
            ns = messages.stamp_ns(k, self._dt)
            answer = (messages.diagnostics(names, values), messages.command(tau, ns))
            self._answered = (k, *answer)
            self._send(*answer)
        # References of steps already answered are never needed again.
        if self._answered is not None:
            for k in [k for k in self._references if k <= self._answered[0]]:
                del self._references[k]

    def _send(self, diagnostics: Any, command: Any) -> None:
        self._diagnostics.publish(diagnostics)
        self._command.publish(command)
        self.published += 1

    def spin(self) -> None:
        """Answers odometry until the context shuts down (or a bad message raises)."""
        while self._context.ok():
            self._executor.spin_once(timeout_sec=0.1)

    def spin_once(self, timeout: float = 0.1) -> None:
        """Takes at most one message, waiting up to ``timeout`` seconds."""
        self._executor.spin_once(timeout_sec=timeout)

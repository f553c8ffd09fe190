"""The plant node: a scenario's simulator (its vessel, sea, current, actuators, sensor)
publishing the vessel's odometry (measured, with a sensor), the reference and ``/clock``, and
stepping on the controller's commands, lock-stepped on simulated time or free-running at the
wall clock's rate (docs/ros2.md)."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from .. import ScenarioError, Simulation, SimulationFault
from . import messages
from ._deps import msg
from ._node import OwnNode
from .topics import Topics


@dataclass
class LockstepResult:
    """A lock-stepped run: ``columns`` are the simulator's ``timeseries.csv`` columns of the
    steps taken (a step with the caller's input: no controller columns), ``steps`` how many,
    ``seconds`` the wall time of the exchange, ``status`` ``"completed"`` or ``"failed"``
    (``error`` the fault)."""

    columns: Dict[str, np.ndarray]
    steps: int
    seconds: float
    status: str
    error: Optional[str] = None

    @property
    def steps_per_second(self) -> float:
        """Steps per second of wall time."""
        return self.steps / self.seconds if self.seconds > 0 else float("inf")


@dataclass
class RealtimeReport:
    """A free-running run at the wall clock's rate.

    ``steps`` is the number of steps taken, ``late_steps`` those that began more than one
    period after their deadline (``max_lateness_ms`` the worst start past a deadline),
    ``fresh`` the steps that applied the command answering the previous odometry and
    ``stale`` those that held an older one (``fresh + stale == steps``), ``commands`` the
    commands received (at most one per odometry published, ``steps + 1``). The latency of the
    control loop is the command's receipt less its odometry's publication, both on the
    plant's monotonic clock: ``latency_median_ms``, ``latency_max_ms`` over the commands
    received (``None`` when none was). ``rate_hz`` is the steps per second of wall time."""

    period_ms: float
    steps: int
    late_steps: int
    max_lateness_ms: float
    fresh: int
    stale: int
    commands: int
    latency_median_ms: Optional[float]
    latency_max_ms: Optional[float]
    rate_hz: float
    latencies_ms: List[float] = field(default_factory=list, repr=False)

    def as_dict(self) -> Dict[str, Any]:
        """The report without the latencies' list (what ``python -m coxswain.ros`` prints)."""
        d = dict(self.__dict__)
        d.pop("latencies_ms")
        return d


class PlantNode(OwnNode):
    """The simulator of ``scenario`` (a path, TOML text or a dict) as a ROS 2 node named
    ``name``, on ``topics``. The odometry is the vessel's true state, or with a ``[sensor]``
    in the scenario the sensor's measurement of it (delayed, sampled, biased, noisy: the very
    sample the in-process controller sees); a scenario's ``[observer]`` stays in-process
    (docs/ros2.md). Bad topic names are a ``ScenarioError`` before the node exists."""

    def __init__(
        self,
        scenario: Any,
        topics: Topics = Topics(),
        name: str = "coxswain_plant",
    ) -> None:
        self.topics = topics.checked()
        self.sim = Simulation(scenario)
        self._start(name)
        qos = messages.qos()
        t = self.topics
        self._clock = self.node.create_publisher(msg("rosgraph_msgs", "Clock"), t.clock, qos)
        self._odometry = self.node.create_publisher(msg("nav_msgs", "Odometry"), t.odometry, qos)
        self._reference = self.node.create_publisher(
            msg("std_msgs", "Float64MultiArray"), t.reference, qos
        )
        self._command = self.node.create_subscription(
            msg("geometry_msgs", "WrenchStamped"), t.command, self._on_command, qos
        )
        if "x_hat" in self.sim.columns and "psi_d" in self.sim.columns:
            raise ScenarioError(
                "[guidance] with [observer]: the route's guidance is stepped from the "
                "navigation filter's estimate, which exists only inside a step, so the plant "
                "cannot publish it ahead of the command; run the scenario in-process"
            )
        if "x_hat" in self.sim.columns:
            self.node.get_logger().warning(
                "the scenario's [observer] acts in-process only: the odometry is the sensor's "
                "measurement, and a controller node sees it unfiltered (docs/ros2.md)"
            )
        self._commands: Dict[int, Tuple[Tuple[float, float], float]] = {}
        self._latest: Tuple[int, Tuple[float, float]] = (-1, (0.0, 0.0))
        self._published: Dict[int, float] = {}

    def _on_command(self, m: Any) -> None:
        now = time.monotonic()
        tau = messages.tau_of_command(m, self.topics.command)
        k = messages.step_of(messages.ns_of(m.header.stamp), self.sim.dt)
        self._commands[k] = (tau, now)
        if k > self._latest[0]:
            self._latest = (k, tau)

    def _publish(self, k: int) -> None:
        ns = messages.stamp_ns(k, self.sim.dt)
        self._clock.publish(messages.clock(ns))
        reference = messages.reference(self.sim.t, self.sim.reference, self.sim.guidance)
        self._reference.publish(reference)
        self._published[k] = time.monotonic()
        measured = self.sim.measurement
        state = self.sim.state if measured is None else measured
        self._odometry.publish(messages.odometry(state, ns))

    def wait_for_controller(self, timeout: float = 30.0) -> None:
        """Waits until a node subscribes to the odometry and one publishes commands;
        ``TimeoutError`` after ``timeout`` seconds."""
        end = time.monotonic() + timeout
        while self._odometry.get_subscription_count() == 0 or self._command.get_publisher_count() == 0:
            if time.monotonic() > end:
                raise TimeoutError(
                    f"no controller on {self.topics.odometry} and {self.topics.command} "
                    f"after {timeout} s"
                )
            self._executor.spin_once(timeout_sec=0.05)

    def _steps(self, steps: Optional[int]) -> int:
        total = self.sim.steps + 1 - self.sim.k
        if steps is None:
            return total
        if not 0 < steps <= total:
            raise ScenarioError(f"steps = {steps}: must be in 1..={total} (the scenario's)")
        return steps

    def run_lockstep(
        self, steps: Optional[int] = None, timeout: float = 30.0, resend: float = 1.0
    ) -> LockstepResult:
        """Lock-step on simulated time: for each step ``k`` publishes ``/clock`` at ``t_k``,
        the reference and the odometry of ``t_k``, waits for the command stamped ``t_k``,
        then steps the plant with it. ``steps`` (default: to the scenario's end) bounds the
        run; the odometry is published again every ``resend`` seconds without an answer,
        and ``TimeoutError`` is raised after ``timeout`` seconds."""
        n = self._steps(steps)
        self.wait_for_controller(timeout)
        rows: List[Dict[str, float]] = []
        status, error = "completed", None
        start = time.monotonic()
        for _ in range(n):
            k = self.sim.k
            self._publish(k)
            sent = last = time.monotonic()
            while k not in self._commands:
                self._executor.spin_once(timeout_sec=resend)
                now = time.monotonic()
                if k in self._commands:
                    break
                if now - sent > timeout:
                    raise TimeoutError(f"no command for t = {self.sim.t} s after {timeout} s")
                if now - last > resend:
                    self._publish(k)
                    last = now
            tau, _ = self._commands.pop(k)
            try:
                self.sim.step(tau)
            except SimulationFault as e:
                status, error = "failed", str(e)
                break
            rows.append(self.sim.record)
        seconds = time.monotonic() - start
        columns = {name: np.array([r[name] for r in rows]) for name in rows[0]} if rows else {}
        return LockstepResult(columns, len(rows), seconds, status, error)

    def run_realtime(self, steps: Optional[int] = None, timeout: float = 30.0) -> RealtimeReport:
        """Free-running at the wall clock: step ``k`` is due ``(k + 1) h`` after the first
        odometry; at its deadline the plant applies the newest command it has (the one
        answering odometry ``k`` when it arrived in time, zero before any), steps and
        publishes the odometry of ``t_{k+1}``. ``steps`` (default: to the scenario's end)
        bounds the run."""
        n = self._steps(steps) - 1
        self.wait_for_controller(timeout)
        h = self.sim.dt
        late = fresh = 0
        max_lateness = 0.0
        start = time.monotonic()
        self._publish(self.sim.k)
        for i in range(n):
            k = self.sim.k
            deadline = start + (i + 1) * h
            while True:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    break
                self._executor.spin_once(timeout_sec=remaining)
            lateness = time.monotonic() - deadline
            max_lateness = max(max_lateness, lateness)
            if lateness > h:
                late += 1
            if k in self._commands:
                fresh += 1
            self.sim.step(self._latest[1])
            self._publish(self.sim.k)
        # The answer to the last odometry, if it comes within a period, counts for the latency.
        end = time.monotonic() + h
        while self.sim.k not in self._commands and time.monotonic() < end:
            self._executor.spin_once(timeout_sec=max(0.0, end - time.monotonic()))
        elapsed = time.monotonic() - start
        latencies = sorted(
            (received - self._published[k]) * 1e3
            for k, (_, received) in self._commands.items()
            if k in self._published
        )
        return RealtimeReport(
            period_ms=h * 1e3,
            steps=n,
            late_steps=late,
            max_lateness_ms=max_lateness * 1e3,
            fresh=fresh,
            stale=n - fresh,
            commands=len(self._commands),
            latency_median_ms=statistics.median(latencies) if latencies else None,
            latency_max_ms=latencies[-1] if latencies else None,
            rate_hz=n / elapsed if elapsed > 0 else float("inf"),
            latencies_ms=latencies,
        )

"""What travels on the topics: the layouts of the messages the nodes exchange and their
conversions to and from the simulator's arrays (docs/ros2.md).

- odometry, ``nav_msgs/Odometry``: ``header.stamp`` is ``t_k``; ``pose.pose.position`` is
  ``(x, y, 0)`` (m, in the ``map`` frame), ``pose.pose.orientation`` the yaw quaternion of
  ``phi`` (``z = sin(phi/2)``, ``w = cos(phi/2)``); ``twist.twist`` is body-frame
  (``base_link``): ``linear.x = u``, ``linear.y = v``, ``angular.z = r``.
- reference, ``std_msgs/Float64MultiArray``: one dimension labelled :data:`REFERENCE_LABEL`,
  ``data = [t, x_d, y_d, x_d_dot, y_d_dot, x_d_ddot, y_d_ddot]``; for path following the
  guidance's sample follows (labelled :data:`GUIDED_REFERENCE_LABEL`, 15 values: ``psi_ref,
  x_e, y_e, pi_h, adaptive, psi_d, r_d, waypoint``, ``Simulation.guidance``).
- command, ``geometry_msgs/WrenchStamped``: ``wrench.force.x = tau_u`` (N),
  ``wrench.torque.z = tau_r`` (N·m), ``header.stamp`` the stamp of the odometry it answers.
- diagnostics, ``std_msgs/Float64MultiArray``: one dimension whose label is the names of the
  values, comma-separated (the controller's channels, then ``D_u_hat,D_r_hat`` when it
  estimates the lumped unknowns), ``header``-less; published with each command.
"""

from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

from .. import ScenarioError
from ._deps import msg, ros

REFERENCE_FIELDS = ("t", "x_d", "y_d", "x_d_dot", "y_d_dot", "x_d_ddot", "y_d_ddot")
REFERENCE_LABEL = ",".join(REFERENCE_FIELDS)
"""The label of the reference message's one dimension: the names of its seven values."""

GUIDANCE_FIELDS = ("psi_ref", "x_e", "y_e", "pi_h", "adaptive", "psi_d", "r_d", "waypoint")
GUIDED_REFERENCE_LABEL = ",".join(REFERENCE_FIELDS + GUIDANCE_FIELDS)
"""The label of a path-following run's reference message: the reference's seven values, then
the guidance's eight."""

MAP_FRAME = "map"
BODY_FRAME = "base_link"

_NS_PER_S = 1_000_000_000


def stamp_ns(k: int, step: float) -> int:
    """The stamp of step ``k`` in integer nanoseconds: ``k`` periods of ``step`` seconds,
    rounded once (the period in nanoseconds is an integer for every step the scenario rules
    allow down to 1 ns, so ``k`` is recovered exactly by :func:`step_of`)."""
    return k * round(step * _NS_PER_S)


def step_of(ns: int, step: float) -> int:
    """The step index ``k`` of a stamp made by :func:`stamp_ns`."""
    period = round(step * _NS_PER_S)
    return (ns + period // 2) // period


def time_msg(ns: int):
    """``builtin_interfaces/Time`` of ``ns`` nanoseconds."""
    return msg("builtin_interfaces", "Time")(sec=ns // _NS_PER_S, nanosec=ns % _NS_PER_S)


def ns_of(stamp) -> int:
    """Integer nanoseconds of a ``builtin_interfaces/Time``."""
    return stamp.sec * _NS_PER_S + stamp.nanosec


def odometry(state: Sequence[float], ns: int):
    """The odometry message of ``state`` (``x, y, phi, u, v, r``) at ``ns``."""
    m = msg("nav_msgs", "Odometry")()
    m.header.stamp = time_msg(ns)
    m.header.frame_id = MAP_FRAME
    m.child_frame_id = BODY_FRAME
    x, y, phi, u, v, r = (float(s) for s in state)
    m.pose.pose.position.x = x
    m.pose.pose.position.y = y
    m.pose.pose.orientation.z, m.pose.pose.orientation.w = yaw_quaternion(phi)
    m.twist.twist.linear.x = u
    m.twist.twist.linear.y = v
    m.twist.twist.angular.z = r
    return m


def _finite(topic: str, fields: Sequence[Tuple[str, float]]) -> None:
    for name, value in fields:
        if not math.isfinite(value):
            raise ScenarioError(f"{topic}: {name} = {value}: must be finite")


def state_of_odometry(m, topic: str, previous_phi: float) -> List[float]:
    """``[x, y, phi, u, v, r]`` of an odometry message. ``phi`` is the quaternion's yaw,
    ``2 atan2(q_z, q_w)``, taken within π of ``previous_phi`` (the heading is continuous, as
    the simulator's is; a wrapped angle would be the same heading for the controllers'
    trigonometry). A non-finite field is a :class:`ScenarioError` naming the topic and the
    field."""
    p, q = m.pose.pose.position, m.pose.pose.orientation
    t, w = m.twist.twist.linear, m.twist.twist.angular
    _finite(
        topic,
        [
            ("pose.pose.position.x", p.x),
            ("pose.pose.position.y", p.y),
            ("pose.pose.orientation.z", q.z),
            ("pose.pose.orientation.w", q.w),
            ("twist.twist.linear.x", t.x),
            ("twist.twist.linear.y", t.y),
            ("twist.twist.angular.z", w.z),
        ],
    )
    if q.z == 0.0 and q.w == 0.0:
        raise ScenarioError(f"{topic}: pose.pose.orientation = (z 0, w 0): not a rotation")
    return [p.x, p.y, yaw_of(q.z, q.w, previous_phi), t.x, t.y, w.z]


def yaw_of(z: float, w: float, previous_phi: float) -> float:
    """The heading of the yaw quaternion ``(0, 0, z, w)``: ``2 atan2(z, w)``, shifted by whole
    turns to within π of ``previous_phi`` (the simulator's heading is continuous)."""
    yaw = 2.0 * math.atan2(z, w)
    turns = round((previous_phi - yaw) / _TURN)
    return yaw + turns * _TURN if turns else yaw


_TURN = 2.0 * math.pi
# How many representable neighbours of z = sin(phi/2) yaw_quaternion tries on each side.
_NEIGHBOURS = 16


def _neighbours(x: float, n: int) -> List[float]:
    """``x`` and its ``n`` representable neighbours on each side, nearest first."""
    out, up, down = [x], x, x
    for _ in range(n):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        out += [up, down]
    return out


def yaw_quaternion(phi: float) -> Tuple[float, float]:
    """``(z, w)`` of the yaw quaternion of ``phi``: ``(sin(phi/2), cos(phi/2))``, moved (one
    Newton step on the rounding error of :func:`yaw_of`, then at most :data:`_NEIGHBOURS`
    units in the last place of ``z`` and 4 of ``w``; a change of the quaternion's norm of the
    order of 1e-16) to a pair from which :func:`yaw_of` recovers ``phi`` exactly, when one is
    found. So the heading, the one value that travels in another form than the simulator's,
    reaches the controller with the same bits."""
    z, w = math.sin(0.5 * phi), math.cos(0.5 * phi)
    error = phi - yaw_of(z, w, phi)
    if error == 0.0:
        return z, w
    # d(2 atan2(z, w))/dz = 2 w on the unit circle.
    start = z + 0.5 * error * w
    for cw in _neighbours(w, 4):
        for cz in _neighbours(start, _NEIGHBOURS):
            if yaw_of(cz, cw, phi) == phi:
                return cz, cw
    return z, w


def reference(t: float, sample: dict, guidance: Optional[dict] = None):
    """The reference message of the desired point ``sample`` (``Simulation.reference``) at
    ``t``, with the path-following ``guidance`` (``Simulation.guidance``) when given."""
    values = [t] + [float(sample[k]) for k in REFERENCE_FIELDS[1:]]
    if guidance is None:
        return _array(REFERENCE_LABEL, values)
    return _array(GUIDED_REFERENCE_LABEL, values + [float(guidance[k]) for k in GUIDANCE_FIELDS])


def reference_of(m, topic: str) -> Tuple[float, List[float], Optional[Dict[str, float]]]:
    """``(t, [x_d, y_d, x_d_dot, y_d_dot, x_d_ddot, y_d_ddot], guidance)`` of a reference
    message, ``guidance`` the path-following sample (a dict of :data:`GUIDANCE_FIELDS`) or
    ``None``; a :class:`ScenarioError` for another layout or a non-finite value."""
    values = list(m.data)
    sizes = (len(REFERENCE_FIELDS), len(REFERENCE_FIELDS) + len(GUIDANCE_FIELDS))
    if len(values) not in sizes:
        raise ScenarioError(
            f"{topic}: {len(values)} values: the reference has {sizes[0]} ({REFERENCE_LABEL}), "
            f"or {sizes[1]} with path following ({GUIDED_REFERENCE_LABEL})"
        )
    fields = REFERENCE_FIELDS + GUIDANCE_FIELDS[: len(values) - sizes[0]]
    _finite(topic, list(zip(fields, values)))
    n = sizes[0]
    guidance = dict(zip(GUIDANCE_FIELDS, values[n:])) if len(values) > n else None
    return values[0], values[1:n], guidance


def _array(label: str, values: Sequence[float]):
    m = msg("std_msgs", "Float64MultiArray")()
    dim = msg("std_msgs", "MultiArrayDimension")(label=label, size=len(values), stride=len(values))
    m.layout.dim = [dim]
    m.data = [float(v) for v in values]
    return m


def diagnostics(names: Sequence[str], values: Sequence[float]):
    """The diagnostics message: ``values`` under the comma-separated ``names``."""
    return _array(",".join(names), values)


def command(tau: Tuple[float, float], ns: int):
    """The command message of ``tau = (tau_u, tau_r)``, stamped with the odometry's ``ns``."""
    m = msg("geometry_msgs", "WrenchStamped")()
    m.header.stamp = time_msg(ns)
    m.header.frame_id = BODY_FRAME
    m.wrench.force.x = float(tau[0])
    m.wrench.torque.z = float(tau[1])
    return m


def tau_of_command(m, topic: str) -> Tuple[float, float]:
    """``(tau_u, tau_r)`` of a command message; a :class:`ScenarioError` when non-finite."""
    tau = (m.wrench.force.x, m.wrench.torque.z)
    _finite(topic, [("wrench.force.x", tau[0]), ("wrench.torque.z", tau[1])])
    return tau


def clock(ns: int):
    """``rosgraph_msgs/Clock`` at ``ns``."""
    return msg("rosgraph_msgs", "Clock")(clock=time_msg(ns))


def topic_name(flag: str, name: str, namespace: str = "/") -> str:
    """``name`` expanded in ``namespace`` when ROS 2 accepts it; a :class:`ScenarioError`
    naming ``flag``, the name and ROS 2's rule otherwise (before any node exists)."""
    ros()
    from rclpy.expand_topic_name import expand_topic_name
    from rclpy.validate_full_topic_name import validate_full_topic_name

    try:
        full = expand_topic_name(name, "coxswain", namespace)
        validate_full_topic_name(full)
    except Exception as e:  # rclpy's InvalidTopicNameException, and rcl's own errors
        reason = " ".join(str(e).split("\n")[0].split())
        raise ScenarioError(f"{flag} = {name!r}: ROS 2 rejects the topic name: {reason}") from None
    return full


def qos():
    """The topics' quality of service: reliable, the last 10 messages (a lock-stepped loop
    has one message in flight per topic)."""
    q = ros()["rclpy.qos"]
    return q.QoSProfile(
        depth=10,
        reliability=q.ReliabilityPolicy.RELIABLE,
        history=q.HistoryPolicy.KEEP_LAST,
        durability=q.DurabilityPolicy.VOLATILE,
    )

"""A Gymnasium environment over a coxswain scenario: ``coxswain/Tracking-v0``.

``pip install coxswain[gym]``; importing this module registers the id, so either
``import coxswain.gym`` then ``gymnasium.make("coxswain/Tracking-v0")``, or
``gymnasium.make("coxswain.gym:coxswain/Tracking-v0")``.

The agent is the controller: the scenario's plant (vessel, uncertain dynamics, disturbances),
reference path, tracking task and divergence bounds are the simulator's, exactly as in
``coxswain run``; the scenario's own controller does not act.

**Observation** (float64, shape ``(5,)``), at the time after the step:

====  ===========  =====  ==========================================================
 i    name         unit   bounds
====  ===========  =====  ==========================================================
 0    ``z_e``      m      ``[-z0, max_distance - z0]`` (z_s = z_e + z0 is in [0, max_distance])
 1    ``theta_e``  rad    ``[-pi, pi]``
 2    ``u``        m/s    ``[-max_speed, max_speed]``
 3    ``v``        m/s    ``[-max_speed, max_speed]``
 4    ``r``        rad/s  ``[-max_yaw_rate, max_yaw_rate]``
====  ===========  =====  ==========================================================

``z_e``, ``theta_e`` are the tracking task's errors (SPEC (4)); the bounds are the scenario's
``[limits]`` (beyond them the simulator stops the run as divergent), and an observation is
clipped to them.

**Action** (float32, in ``[-1, 1]``; clipped to it, a non-finite entry is a ``ValueError``),
held for ``action_repeat`` simulator steps of ``h``. With ``actions="tau"`` (the default),
shape ``(2,)``: the normalised inputs;
``tau_u = a[0] * tau_limits[0]`` (N), ``tau_r = a[1] * tau_limits[1]`` (N·m). The default limits,
``(4e5 N, 1.5e7 N·m)``, are above the peaks the built-in controllers ask for on Case 1 (2.8e5 N
and 4.7e6 N·m for FT-ORDCL, 3.4e5 N and 1.3e7 N·m for the PID).

With ``actions="shaft-speeds"``, for a vessel with thrusters (``vessels/otter.toml``'s two
propellers), shape ``(m,)``, one entry per thruster in the vessel file's order
(``Simulation.thrusters()``): each mapped linearly onto its thruster's speed range,
``n_c = n_min + (a + 1) * (n_max - n_min) / 2`` (rad/s; ``-1`` is ``n_min``, ``1`` is ``n_max``),
commanded to the shaft in the place of the controller and the thrust allocation
(``Simulation.step(shaft_speeds=...)``): each shaft follows its command by its lag and the plant
receives what the speeds produce. ``tau_limits`` plays no part. A scenario without thrusters is
a ``ValueError``. The id ``coxswain/TrackingShaftSpeeds-v0`` makes this mode.

**Reward** per step: ``-(z_e**2 + w_theta * theta_e**2 + w_effort * sum(a**2))``
with the observation after the step (``z_e`` in m, ``theta_e`` in rad; defaults
``w_theta = 100``, so that 0.1 rad costs as much as 1 m, and ``w_effort = 0.01``). A step that
meets a fault adds ``-fault_penalty`` (default 1000).

**Termination**: a numerical fault of the simulator (divergence beyond ``[limits]``,
non-finite state, input beyond the bounds); ``info["fault"]`` holds its message.
**Truncation**: the scenario's duration (every sample ``k = 0..=N`` taken).

``step()`` before the first ``reset()`` raises ``gymnasium.error.ResetNeeded``, as the
Gymnasium API has it (``gymnasium.make``'s order-enforcing wrapper says the same).

``reset(seed=...)`` is deterministic. Everything random is drawn from the environment's
``np_random``: the optional initial-state noise (``initial_noise``: standard deviations of
``x, y, phi, u, v, r``, default zeros) and, for a scenario with a ``[sensor]`` table, the
seed of the sensor noise of the episode (so episodes differ, and a seeded reset repeats one
exactly).

**Vectorised**: ``gymnasium.make_vec("coxswain/Tracking-v0", num_envs=N, scenario=...)``
makes a :class:`TrackingVecEnv` (the id's vector entry point): N simulations stepped in one
Rust call across threads, bit for bit the N single environments; with
``vectorization_mode="sync"`` (or ``"async"``) gymnasium wraps N :class:`TrackingEnv` instead.

``render_mode="rgb_array"`` draws the path so far, the vessel and the desired point on a
256 × 256 image.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Sequence, Tuple

import gymnasium
import numpy as np
from gymnasium import spaces

from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import Simulation, SimulationFault, _coxswain

__all__ = ["TrackingEnv", "TrackingVecEnv", "ENV_ID", "SHAFT_SPEEDS_ENV_ID"]

ENV_ID = "coxswain/Tracking-v0"
# TrackingEnv with actions="shaft-speeds" (see the module's documentation).
SHAFT_SPEEDS_ENV_ID = "coxswain/TrackingShaftSpeeds-v0"

_ACTION_MODES = ("tau", "shaft-speeds")

# Above the built-in controllers' peaks on Case 1 (see the module's documentation).
_DEFAULT_TAU_LIMITS = (4.0e5, 1.5e7)


def _finite(x: Any) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def _bounds(sim: Simulation) -> Tuple[np.ndarray, np.ndarray]:
    """The observation's bounds: the scenario's ``[limits]`` (see the module's documentation)."""
    limits = sim.limits
    z0 = sim.z0
    high = np.array(
        [
            limits["max_distance"] - z0,
            math.pi,
            limits["max_speed"],
            limits["max_speed"],
            limits["max_yaw_rate"],
        ]
    )
    low = np.array([-z0, -math.pi, -high[2], -high[3], -high[4]])
    return low, high


def _shaft_ranges(sim: Simulation, actions: str) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """The thrusters' speed ranges ``(n_min, n_max)`` for ``actions="shaft-speeds"`` (``None``
    for ``"tau"``); a ``ValueError`` for another mode or a vessel without thrusters."""
    if actions not in _ACTION_MODES:
        raise ValueError(f"actions = {actions!r}: must be 'tau' or 'shaft-speeds'")
    if actions == "tau":
        return None
    thrusters = sim.thrusters()
    if not thrusters:
        raise ValueError(
            "actions = 'shaft-speeds': the scenario's vessel has no thrusters "
            "(a vessel file with [[thruster]] tables has, e.g. vessels/otter.toml)"
        )
    return (
        np.array([t["n_min"] for t in thrusters], dtype=np.float64),
        np.array([t["n_max"] for t in thrusters], dtype=np.float64),
    )


def _check_arguments(
    tau_limits: Sequence[float],
    w_theta: float,
    w_effort: float,
    fault_penalty: float,
    initial_noise: Sequence[float],
) -> None:
    """Refuses, naming the argument, what would make every reward NaN or infinite."""
    if len(tau_limits) != 2 or not all(_finite(x) and x > 0 for x in tau_limits):
        raise ValueError(f"tau_limits {tuple(tau_limits)!r}: must be two finite numbers > 0 (N, N·m)")
    for name, value in (
        ("w_theta", w_theta),
        ("w_effort", w_effort),
        ("fault_penalty", fault_penalty),
    ):
        if not (_finite(value) and value >= 0):
            raise ValueError(f"{name} = {value!r}: must be finite and >= 0")
    if len(initial_noise) != 6 or not all(_finite(x) and x >= 0 for x in initial_noise):
        raise ValueError(
            f"initial_noise {tuple(initial_noise)!r}: must be six finite standard deviations >= 0"
        )


class TrackingEnv(gymnasium.Env):
    """Trajectory tracking of a scenario's vessel with the agent as its controller (see the
    module's documentation for the observation, action, reward and episode end)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: Any = None,
        tau_limits: Sequence[float] = _DEFAULT_TAU_LIMITS,
        action_repeat: int = 10,
        w_theta: float = 100.0,
        w_effort: float = 0.01,
        fault_penalty: float = 1000.0,
        initial_noise: Sequence[float] = (0.0,) * 6,
        render_mode: Optional[str] = None,
        actions: str = "tau",
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r}: must be None or 'rgb_array'")
        if action_repeat < 1:
            raise ValueError("action_repeat: must be at least 1")
        _check_arguments(tau_limits, w_theta, w_effort, fault_penalty, initial_noise)
        self.sim = Simulation({} if scenario is None else scenario)
        self._shafts = _shaft_ranges(self.sim, actions)
        self.actions = actions
        self.render_mode = render_mode
        self.tau_limits = np.array(tau_limits, dtype=np.float64)
        self.action_repeat = int(action_repeat)
        self.w_theta = float(w_theta)
        self.w_effort = float(w_effort)
        self.fault_penalty = float(fault_penalty)
        self.initial_noise = np.array(initial_noise, dtype=np.float64)
        low, high = _bounds(self.sim)
        self._low, self._high = low, high
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float64)
        width = 2 if self._shafts is None else len(self._shafts[0])
        self.action_space = spaces.Box(-1.0, 1.0, shape=(width,), dtype=np.float32)
        self._initial = self.sim.state.copy()
        self._trail: list = []
        self._done = False
        # The Gymnasium API: step() before the first reset() is an error.
        self._reset_once = False

    def _observation(self) -> np.ndarray:
        e = self.sim.tracking_error
        s = self.sim.state
        obs = np.array([e["z_e"], e["theta_e"], s[3], s[4], s[5]], dtype=np.float64)
        return np.clip(obs, self._low, self._high)

    def _info(self) -> Dict[str, Any]:
        return {"t": self.sim.t, "state": self.sim.state, "reference": self.sim.reference}

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        noise = self.np_random.normal(0.0, 1.0, size=6) * self.initial_noise
        sensor_seed = int(self.np_random.integers(0, 2**63))
        self.sim.reset(seed=sensor_seed, initial=list(self._initial + noise))
        self._trail = []
        self._done = False
        self._reset_once = True
        self._remember()
        return self._observation(), self._info()

    def step(
        self, action: Any
    ) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        if not self._reset_once:
            raise ResetNeeded("step() before reset(): call reset() first (the Gymnasium API)")
        if self._done:
            raise RuntimeError("the episode has ended: call reset()")
        a = np.asarray(action, dtype=np.float64)
        width = self.action_space.shape[0]
        if a.shape != (width,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action {action!r}: must be {width} finite numbers (in [-1, 1])")
        a = np.clip(a, -1.0, 1.0)
        if self._shafts is None:
            tau = (float(a[0] * self.tau_limits[0]), float(a[1] * self.tau_limits[1]))
            command: Dict[str, Any] = {"tau": tau}
            effort = float(a[0] * a[0] + a[1] * a[1])
        else:
            # n_c = n_min + (a + 1) (n_max - n_min) / 2, and the effort summed in order:
            # the same operations as TrackingVecEnv's native step.
            n_min, n_max = self._shafts
            speeds = [
                float(lo + (x + 1.0) * (0.5 * (hi - lo)))
                for x, lo, hi in zip(a.tolist(), n_min.tolist(), n_max.tolist())
            ]
            command = {"shaft_speeds": speeds}
            effort = 0.0
            for x in a.tolist():
                effort += x * x
        fault: Optional[str] = None
        for _ in range(self.action_repeat):
            if self.sim.finished:
                break
            try:
                self.sim.step(**command)
            except SimulationFault as e:
                fault = str(e)
                break
        obs = self._observation()
        # Products, not powers: the same operations as TrackingVecEnv's native step.
        reward = -(obs[0] * obs[0] + self.w_theta * (obs[1] * obs[1]) + self.w_effort * effort)
        terminated = fault is not None
        if terminated:
            reward -= self.fault_penalty
        truncated = not terminated and self.sim.finished
        self._done = terminated or truncated
        info = self._info()
        if fault is not None:
            info["fault"] = fault
        self._remember()
        return obs, float(reward), terminated, truncated, info

    def _remember(self) -> None:
        if self.render_mode is None:
            return
        s = self.sim.state
        r = self.sim.reference
        self._trail.append((s[0], s[1], r["x_d"], r["y_d"]))
        if len(self._trail) > 4000:
            del self._trail[::2]

    def render(self) -> Optional[np.ndarray]:
        """An RGB image (256 × 256 × 3, uint8) of the vessel's path (blue), the desired
        point's (grey), the vessel (black) and the desired point (vermilion)."""
        if self.render_mode != "rgb_array":
            return None
        size = 256
        img = np.full((size, size, 3), 255, dtype=np.uint8)
        if not self._trail:
            return img
        pts = np.array(self._trail, dtype=np.float64)
        xs = np.concatenate([pts[:, 0], pts[:, 2]])
        ys = np.concatenate([pts[:, 1], pts[:, 3]])
        cx, cy = (xs.max() + xs.min()) / 2, (ys.max() + ys.min()) / 2
        span = max(xs.max() - xs.min(), ys.max() - ys.min(), 1.0) * 1.1

        def pixel(x: np.ndarray, y: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
            col = ((x - cx) / span + 0.5) * (size - 1)
            row = (0.5 - (y - cy) / span) * (size - 1)
            return (
                np.clip(row, 0, size - 1).astype(int),
                np.clip(col, 0, size - 1).astype(int),
            )

        rr, cc = pixel(pts[:, 2], pts[:, 3])
        img[rr, cc] = (160, 160, 160)
        rr, cc = pixel(pts[:, 0], pts[:, 1])
        img[rr, cc] = (0, 114, 178)
        marks = ((pts[-1, 2], pts[-1, 3], (213, 94, 0)), (pts[-1, 0], pts[-1, 1], (0, 0, 0)))
        for x, y, colour in marks:
            r0, c0 = pixel(np.array([x]), np.array([y]))
            img[max(r0[0] - 2, 0) : r0[0] + 3, max(c0[0] - 2, 0) : c0[0] + 3] = colour
        return img


class TrackingVecEnv(VectorEnv):
    """``num_envs`` copies of :class:`TrackingEnv` stepped together in Rust: one
    ``step(actions)`` advances every simulation in one call, the interpreter released and the
    simulations split across ``threads`` worker threads (default one per core).

    The arguments, observation, action, reward and episode end are :class:`TrackingEnv`'s
    (without rendering, with ``actions="tau"`` or ``"shaft-speeds"`` as there); a step's
    ``actions`` have shape ``(num_envs, 2)``, or ``(num_envs, m)`` for ``m`` thrusters with
    shaft-speed actions, the observations ``(num_envs, 5)``. Environment ``i`` is the single environment seeded ``seed + i`` by
    ``reset(seed=seed)`` (or ``seed[i]`` for a list), bit for bit. Autoreset is gymnasium's
    ``NEXT_STEP`` mode (as ``SyncVectorEnv``'s): the step after an episode ends resets that
    environment (from its own generator, as ``reset()`` without a seed) and returns its first
    observation with reward 0 and both flags false. ``info`` holds ``t`` (each environment's
    time) and, when a fault ended an episode, ``fault`` (the message, ``""`` elsewhere) with
    its mask ``_fault``. A non-finite action is a ``ValueError``.

    ``num_envs`` is at most ``coxswain._coxswain.MAX_NUM_ENVS`` (65,536): each environment
    holds its own simulation, about 13 kB for Case 1, and a larger batch is refused with a
    ``ValueError`` that gives the memory it would take, before anything is built.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        scenario: Any = None,
        tau_limits: Sequence[float] = _DEFAULT_TAU_LIMITS,
        action_repeat: int = 10,
        w_theta: float = 100.0,
        w_effort: float = 0.01,
        fault_penalty: float = 1000.0,
        initial_noise: Sequence[float] = (0.0,) * 6,
        threads: Optional[int] = None,
        render_mode: Optional[str] = None,
        actions: str = "tau",
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: TrackingVecEnv does not render")
        if int(num_envs) < 1:
            raise ValueError(f"num_envs = {num_envs!r}: must be at least 1")
        if action_repeat < 1:
            raise ValueError("action_repeat: must be at least 1")
        _check_arguments(tau_limits, w_theta, w_effort, fault_penalty, initial_noise)
        scenario = {} if scenario is None else scenario
        probe = Simulation(scenario)
        shafts = _shaft_ranges(probe, actions)
        self.actions = actions
        low, high = _bounds(probe)
        self._initial = probe.state.copy()
        self.num_envs = int(num_envs)
        self.action_repeat = int(action_repeat)
        self.tau_limits = np.array(tau_limits, dtype=np.float64)
        self.w_theta = float(w_theta)
        self.w_effort = float(w_effort)
        self.fault_penalty = float(fault_penalty)
        self.initial_noise = np.array(initial_noise, dtype=np.float64)
        self.render_mode = None
        self._batch = _coxswain.TrackingBatch(
            scenario, self.num_envs, tuple(self.tau_limits), self.action_repeat,
            self.w_theta, self.w_effort, self.fault_penalty, tuple(low), tuple(high), threads,
            actions,
        )
        self.single_observation_space = spaces.Box(low=low, high=high, dtype=np.float64)
        width = 2 if shafts is None else len(shafts[0])
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(width,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: list = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._all = np.ones(self.num_envs, dtype=bool)
        self._reset_once = False

    def _reset_envs(self, indices: Any) -> np.ndarray:
        """``TrackingEnv.reset``'s draws from each environment's generator, then the batch's
        reset of those environments; every environment's observation."""
        initial = np.empty((len(indices), 6), dtype=np.float64)
        seeds = []
        for row, i in enumerate(indices):
            rng = self._rngs[i]
            noise = rng.normal(0.0, 1.0, size=6) * self.initial_noise
            seeds.append(int(rng.integers(0, 2**63)))
            initial[row] = self._initial + noise
        return self._batch.reset([int(i) for i in indices], initial, seeds)

    def reset(
        self,
        *,
        seed: Optional[Any] = None,
        options: Optional[Dict[str, Any]] = None,
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        if seed is None:
            seeds: list = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
            super().reset(seed=int(seed))
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: {len(seeds)} seeds for {self.num_envs} environments")
        for i, s in enumerate(seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
        self._autoreset[:] = False
        obs = self._reset_envs(range(self.num_envs))
        self._reset_once = True
        return obs, {"t": self._batch.t}

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        if not self._reset_once:
            raise ResetNeeded("step() before reset(): call reset() first (the Gymnasium API)")
        a = np.asarray(actions, dtype=np.float64)
        width = self.single_action_space.shape[0]
        if a.shape != (self.num_envs, width):
            raise ValueError(f"actions: need shape ({self.num_envs}, {width}), not {a.shape}")
        ending = np.flatnonzero(self._autoreset)
        if ending.size:
            self._reset_envs(ending)
            active = ~self._autoreset
        else:
            active = self._all
        obs, reward, terminated, truncated, faults = self._batch.step(a, active)
        self._autoreset = terminated | truncated
        info: Dict[str, Any] = {"t": self._batch.t}
        if faults:
            messages = np.full(self.num_envs, "", dtype=object)
            mask = np.zeros(self.num_envs, dtype=bool)
            for i, message in faults:
                messages[i], mask[i] = message, True
            info["fault"], info["_fault"] = messages, mask
        return obs, reward, terminated, truncated, info


def _register() -> None:
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="coxswain.gym:TrackingEnv",
            vector_entry_point="coxswain.gym:TrackingVecEnv",
        )
    if SHAFT_SPEEDS_ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=SHAFT_SPEEDS_ENV_ID,
            entry_point="coxswain.gym:TrackingEnv",
            vector_entry_point="coxswain.gym:TrackingVecEnv",
            kwargs={"actions": "shaft-speeds"},
        )


_register()

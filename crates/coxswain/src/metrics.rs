//! The run metrics of SPEC §12, accumulated step by step (no trace is kept).
//!
//! With samples `t_k = k h`, `k = 0..=N`, and the trapezoid rule for every integral:
//! - `iae_*`, `ise_*`, `itae_*`: `∫|e| dt`, `∫e² dt`, `∫t|e| dt` over the run, for `e = z_e`
//!   and `e = θ_e`;
//! - `ss_max_abs_*`: `max |e|` over the steady-state window, the samples with
//!   `k ≥ N − round(W / h)` (`W` = 100 s by default; the whole run when it is shorter);
//! - `settling_time_*`: the first sample time after which `|e|` stays within its band
//!   (0.1 m for `z_e`, 0.01 rad for `θ_e` by default); `None` when the last sample is outside;
//! - `rms_D_*_error`: `√(∫(D − D̂)² dt / (t_N − t_0'))` over the samples with
//!   `k ≥ round(t_transient / h)` (50 s by default); `None` with fewer than two such samples
//!   or for a controller that gives no estimate `D̂`;
//! - `max_abs_tau_*` and `int_abs_tau_*`: `max |τ|` and `∫|τ| dt` of the command;
//!
//! and, only for a run whose world has the model they measure ([`WORLD_METRICS`]):
//! - `time_saturated_*` (an actuator, WORLD §3): `h` times the number of periods
//!   `[t_k, t_{k+1})`, `k < N`, whose command the saturation clipped;
//! - `time_saturated_NAME` (a vessel's thruster `NAME`, BOATS §2, [`THRUSTER_METRIC`]): the
//!   same for the periods in which a limit cut what allocation asked of that thruster;
//!
//! and, only for a run that follows a route ([`ROUTE_METRICS`], BOATS §4): `rms_y_e`,
//! `max_abs_y_e` (the route's cross-track error from `t_transient` on), `waypoints_reached`,
//! `time_last_waypoint`, and the legs' times, `mean_time_per_leg`, `max_time_per_leg` (each
//! leg's in [`MetricsAccumulator::leg_times`]).
//!
//! A metric of [`METRICS`] is always reported (`null` when undefined for the run), except that
//! a run that follows a route leaves out those that score the tracking task's `z_e`, `θ_e`
//! ([`MetricDef::scores_task`]): its point at rest means nothing there. One of
//! [`WORLD_METRICS`] or [`ROUTE_METRICS`] is left out of a run without its model (not `null`:
//! absent), so the outputs of a run in the paper's ideal world are those of the first release.

use std::ops::ControlFlow;

use crate::actuator::thrusters::{MAX_THRUSTERS, ThrusterRecord};
use crate::params::Violation;
use crate::sim::{StepObserver, StepRecord};

/// The choices the metrics leave open, with SPEC §12's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsConfig {
    /// Length `W` of the steady-state window at the end of the run (s).
    pub steady_window: f64,
    /// Settling band for `|z_e|` (m).
    pub settle_band_z_e: f64,
    /// Settling band for `|θ_e|` (rad).
    pub settle_band_theta_e: f64,
    /// Start of the estimation-error RMS (s).
    pub transient: f64,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        Self {
            steady_window: 100.0,
            settle_band_z_e: 0.1,
            settle_band_theta_e: 0.01,
            transient: 50.0,
        }
    }
}

impl MetricsConfig {
    /// Every rule broken: all values finite and positive (the transient may be zero).
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_positive(&mut out, "steady_window", self.steady_window);
        Violation::check_positive(&mut out, "settle_band_z_e", self.settle_band_z_e);
        Violation::check_positive(&mut out, "settle_band_theta_e", self.settle_band_theta_e);
        Violation::check_non_negative(&mut out, "transient", self.transient);
        out
    }
}

/// The metrics of one run. Field names are the `summary.json` keys.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(non_snake_case)]
pub struct Metrics {
    /// `∫|z_e| dt` (m·s).
    pub iae_z_e: f64,
    /// `∫z_e² dt` (m²·s).
    pub ise_z_e: f64,
    /// `∫t|z_e| dt` (m·s²).
    pub itae_z_e: f64,
    /// `∫|θ_e| dt` (rad·s).
    pub iae_theta_e: f64,
    /// `∫θ_e² dt` (rad²·s).
    pub ise_theta_e: f64,
    /// `∫t|θ_e| dt` (rad·s²).
    pub itae_theta_e: f64,
    /// Steady-state `max |z_e|` (m).
    pub ss_max_abs_z_e: Option<f64>,
    /// Steady-state `max |θ_e|` (rad).
    pub ss_max_abs_theta_e: Option<f64>,
    /// Settling time of `z_e` (s).
    pub settling_time_z_e: Option<f64>,
    /// Settling time of `θ_e` (s).
    pub settling_time_theta_e: Option<f64>,
    /// RMS of `D_u − D̂_u` after the transient (N).
    pub rms_D_u_error: Option<f64>,
    /// RMS of `D_r − D̂_r` after the transient (N·m).
    pub rms_D_r_error: Option<f64>,
    /// `max |τ_u|` (N).
    pub max_abs_tau_u: f64,
    /// `max |τ_r|` (N·m).
    pub max_abs_tau_r: f64,
    /// `∫|τ_u| dt` (N·s).
    pub int_abs_tau_u: f64,
    /// `∫|τ_r| dt` (N·m·s).
    pub int_abs_tau_r: f64,
    /// Time the saturation clipped `τ_u` (s); `None` for a run without an actuator.
    pub time_saturated_u: Option<f64>,
    /// Time the saturation clipped `τ_r` (s); `None` for a run without an actuator.
    pub time_saturated_r: Option<f64>,
    /// RMS of the cross-track error `y_e` after the transient (m); `None` for a run that
    /// follows no route.
    pub rms_y_e: Option<f64>,
    /// `max |y_e|` after the transient (m); `None` for a run that follows no route.
    pub max_abs_y_e: Option<f64>,
    /// The waypoints reached (the switches of the route's active waypoint).
    pub waypoints_reached: Option<f64>,
    /// The time of the last switch (s), 0 when none.
    pub time_last_waypoint: Option<f64>,
    /// The mean time per leg (s): between reaching successive waypoints, the first leg's from
    /// the start; `None` when no waypoint was reached or for a run that follows no route.
    pub mean_time_per_leg: Option<f64>,
    /// The longest leg's time (s); `None` as [`Metrics::mean_time_per_leg`].
    pub max_time_per_leg: Option<f64>,
    /// Per thruster (BOATS §2), in the vessel's order: the key `time_saturated_NAME` and the
    /// time (s) allocation asked it for its full thrust or more; `None` past the last thruster.
    pub time_saturated_thrusters: [Option<(&'static str, f64)>; MAX_THRUSTERS],
}

/// The metric of each thruster `NAME`, for the documentation: its key pattern, unit, label
/// and definition.
pub const THRUSTER_METRIC: (&str, &str, &str, &str) = (
    "time_saturated_NAME",
    "s",
    "time NAME saturated",
    "Only for a vessel with thrusters, one per thruster NAME: h times the number of periods [t_k, t_k+1), k < N, in which a limit cut what allocation asked of it (BOATS §3): the pseudo-inverse's speed at or beyond n_min or n_max, the QP's thrust on a bound of what the shaft reaches in one period.",
);

/// The list of a run that follows a route (BOATS §4), in `summary.json`'s `metrics`: its key,
/// unit and definition ([`MetricsAccumulator::leg_times`]).
pub const LEG_TIMES_METRIC: (&str, &str, &str) = (
    "time_per_leg",
    "s",
    "Only with a [route]: a list, each leg's time in order, between reaching successive waypoints (the first leg's from the start of the run); empty when no waypoint was reached. Its mean and largest are mean_time_per_leg and max_time_per_leg.",
);

/// One metric, defined once: its key (the `summary.json` key), unit, label, meaning, and
/// where its value is in [`Metrics`]. Tables, JSON, docs and sweeps all read [`METRICS`].
#[derive(Debug, Clone, Copy)]
pub struct MetricDef {
    /// The key.
    pub key: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// A short label for tables and figures.
    pub label: &'static str,
    /// The definition, for the documentation.
    pub doc: &'static str,
    /// The value in a [`Metrics`] (`None` when undefined for the run).
    pub value: fn(&Metrics) -> Option<f64>,
    /// Whether it scores the tracking task's errors `z_e`, `θ_e` (SPEC §12): a run that
    /// follows a route (BOATS §4) is scored on the route's errors instead and leaves these out.
    pub scores_task: bool,
}

/// Every metric, in report order.
pub const METRICS: &[MetricDef] = &[
    MetricDef {
        key: "iae_z_e",
        unit: "m·s",
        label: "IAE of z_e",
        doc: "∫|z_e| dt over the run (trapezoid rule).",
        value: |m| Some(m.iae_z_e),
        scores_task: true,
    },
    MetricDef {
        key: "ise_z_e",
        unit: "m²·s",
        label: "ISE of z_e",
        doc: "∫z_e² dt over the run.",
        value: |m| Some(m.ise_z_e),
        scores_task: true,
    },
    MetricDef {
        key: "itae_z_e",
        unit: "m·s²",
        label: "ITAE of z_e",
        doc: "∫t|z_e| dt over the run.",
        value: |m| Some(m.itae_z_e),
        scores_task: true,
    },
    MetricDef {
        key: "iae_theta_e",
        unit: "rad·s",
        label: "IAE of θ_e",
        doc: "∫|θ_e| dt over the run.",
        value: |m| Some(m.iae_theta_e),
        scores_task: true,
    },
    MetricDef {
        key: "ise_theta_e",
        unit: "rad²·s",
        label: "ISE of θ_e",
        doc: "∫θ_e² dt over the run.",
        value: |m| Some(m.ise_theta_e),
        scores_task: true,
    },
    MetricDef {
        key: "itae_theta_e",
        unit: "rad·s²",
        label: "ITAE of θ_e",
        doc: "∫t|θ_e| dt over the run.",
        value: |m| Some(m.itae_theta_e),
        scores_task: true,
    },
    MetricDef {
        key: "ss_max_abs_z_e",
        unit: "m",
        label: "steady-state max |z_e|",
        doc: "max |z_e| over the steady-state window, the last `metrics.steady_window` seconds (the whole run when shorter).",
        value: |m| m.ss_max_abs_z_e,
        scores_task: true,
    },
    MetricDef {
        key: "ss_max_abs_theta_e",
        unit: "rad",
        label: "steady-state max |θ_e|",
        doc: "max |θ_e| over the steady-state window.",
        value: |m| m.ss_max_abs_theta_e,
        scores_task: true,
    },
    MetricDef {
        key: "settling_time_z_e",
        unit: "s",
        label: "settling time of z_e",
        doc: "The first sample time after which |z_e| stays within `metrics.settle_band_z_e`; null when the last sample is outside.",
        value: |m| m.settling_time_z_e,
        scores_task: true,
    },
    MetricDef {
        key: "settling_time_theta_e",
        unit: "s",
        label: "settling time of θ_e",
        doc: "The same for |θ_e| and `metrics.settle_band_theta_e`.",
        value: |m| m.settling_time_theta_e,
        scores_task: true,
    },
    MetricDef {
        key: "rms_D_u_error",
        unit: "N",
        label: "RMS of D_u − D̂_u",
        doc: "√(∫(D_u − D̂_u)² dt / span) over the samples from `metrics.transient` on; null for a controller that gives no estimate, or with fewer than two samples.",
        value: |m| m.rms_D_u_error,
        scores_task: false,
    },
    MetricDef {
        key: "rms_D_r_error",
        unit: "N·m",
        label: "RMS of D_r − D̂_r",
        doc: "The same for D_r − D̂_r.",
        value: |m| m.rms_D_r_error,
        scores_task: false,
    },
    MetricDef {
        key: "max_abs_tau_u",
        unit: "N",
        label: "max |τ_u|",
        doc: "max |τ_u| over the run.",
        value: |m| Some(m.max_abs_tau_u),
        scores_task: false,
    },
    MetricDef {
        key: "max_abs_tau_r",
        unit: "N·m",
        label: "max |τ_r|",
        doc: "max |τ_r| over the run.",
        value: |m| Some(m.max_abs_tau_r),
        scores_task: false,
    },
    MetricDef {
        key: "int_abs_tau_u",
        unit: "N·s",
        label: "∫|τ_u| dt",
        doc: "∫|τ_u| dt over the run.",
        value: |m| Some(m.int_abs_tau_u),
        scores_task: false,
    },
    MetricDef {
        key: "int_abs_tau_r",
        unit: "N·m·s",
        label: "∫|τ_r| dt",
        doc: "∫|τ_r| dt over the run.",
        value: |m| Some(m.int_abs_tau_r),
        scores_task: false,
    },
];

/// The metrics of the models beyond the paper (WORLD), in report order: each is reported only
/// for a run that has its model (its value is then always defined), and left out otherwise.
pub const WORLD_METRICS: &[MetricDef] = &[
    MetricDef {
        key: "time_saturated_u",
        unit: "s",
        label: "time τ_u saturated",
        doc: "Only with an [actuator]: h times the number of periods [t_k, t_k+1), k < N, whose command τ_u lay outside [tau_u_min, tau_u_max] (WORLD §3).",
        value: |m| m.time_saturated_u,
        scores_task: false,
    },
    MetricDef {
        key: "time_saturated_r",
        unit: "s",
        label: "time τ_r saturated",
        doc: "Only with an [actuator]: the same for τ_r and ±tau_r_max.",
        value: |m| m.time_saturated_r,
        scores_task: false,
    },
];

/// The metrics of a run that follows a route (BOATS §4), in report order: reported only for
/// such a run (then `null` where undefined, as a leg's time before the first waypoint is
/// reached), and left out otherwise.
pub const ROUTE_METRICS: &[MetricDef] = &[
    MetricDef {
        key: "rms_y_e",
        unit: "m",
        label: "RMS of y_e",
        doc: "Only with a [route]: √(∫y_e² dt / span) of the route's cross-track error (BOATS §4) over the samples from `metrics.transient` on (0 with fewer than two).",
        value: |m| m.rms_y_e,
        scores_task: false,
    },
    MetricDef {
        key: "max_abs_y_e",
        unit: "m",
        label: "max |y_e|",
        doc: "Only with a [route]: max |y_e| over the samples from `metrics.transient` on (0 with none).",
        value: |m| m.max_abs_y_e,
        scores_task: false,
    },
    MetricDef {
        key: "waypoints_reached",
        unit: "1",
        label: "waypoints reached",
        doc: "Only with a [route]: how many times the active waypoint switched (d − x_e < R_switch) over the run, on the densified route; n − 1 when every leg's end was reached.",
        value: |m| m.waypoints_reached,
        scores_task: false,
    },
    MetricDef {
        key: "time_last_waypoint",
        unit: "s",
        label: "time to the last waypoint reached",
        doc: "Only with a [route]: the time of the last switch of the active waypoint (0 when none); divided by waypoints_reached, the mean time per leg.",
        value: |m| m.time_last_waypoint,
        scores_task: false,
    },
    MetricDef {
        key: "mean_time_per_leg",
        unit: "s",
        label: "mean time per leg",
        doc: "Only with a [route]: the mean of the legs' times, a leg's time being the time between reaching successive waypoints (the first leg's from the start of the run); null when no waypoint was reached. summary.json lists every leg's time in `time_per_leg`.",
        value: |m| m.mean_time_per_leg,
        scores_task: false,
    },
    MetricDef {
        key: "max_time_per_leg",
        unit: "s",
        label: "max time per leg",
        doc: "Only with a [route]: the longest of the legs' times; null when no waypoint was reached.",
        value: |m| m.max_time_per_leg,
        scores_task: false,
    },
];

impl Metrics {
    /// `(key, value)` for every metric of [`METRICS`], in that order (the metrics every run
    /// reports).
    pub fn entries(&self) -> impl Iterator<Item = (&'static str, Option<f64>)> + '_ {
        METRICS.iter().map(move |d| (d.key, (d.value)(self)))
    }

    /// The metrics of [`WORLD_METRICS`] this run has (its models), in that order.
    pub fn world(&self) -> impl Iterator<Item = &'static MetricDef> + '_ {
        WORLD_METRICS.iter().filter(|d| (d.value)(self).is_some())
    }

    /// Whether the run followed a route (BOATS §4): it is then scored on [`ROUTE_METRICS`]
    /// and not on the tracking task's errors.
    pub fn follows_route(&self) -> bool {
        self.rms_y_e.is_some()
    }

    /// The metrics this run is scored on, in report order: those of [`METRICS`] (without the
    /// ones that score the tracking task when the run follows a route), those of
    /// [`Metrics::world`], then [`ROUTE_METRICS`] when it follows a route.
    pub fn scored(&self) -> impl Iterator<Item = &'static MetricDef> + '_ {
        let route = self.follows_route();
        METRICS
            .iter()
            .filter(move |d| !(route && d.scores_task))
            .chain(self.world())
            .chain(ROUTE_METRICS.iter().filter(move |_| route))
    }

    /// `(key, value)` for every metric this run reports: [`Metrics::scored`], then each
    /// thruster's (`summary.json`'s `metrics`).
    pub fn reported(&self) -> impl Iterator<Item = (&'static str, Option<f64>)> + '_ {
        self.scored()
            .map(|d| (d.key, (d.value)(self)))
            .chain(self.thrusters().map(|(k, v)| (k, Some(v))))
    }

    /// `(time_saturated_NAME, time)` for each thruster of the run (none without thrusters).
    pub fn thrusters(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.time_saturated_thrusters.iter().flatten().copied()
    }

    /// The value of the metric `key`, if it is a metric and defined.
    pub fn get(&self, key: &str) -> Option<f64> {
        metric(key)
            .and_then(|d| (d.value)(self))
            .or_else(|| self.thrusters().find(|(k, _)| *k == key).map(|(_, v)| v))
    }
}

/// The definition of the metric `key` (of [`METRICS`], [`WORLD_METRICS`] or
/// [`ROUTE_METRICS`]).
pub fn metric(key: &str) -> Option<&'static MetricDef> {
    METRICS
        .iter()
        .chain(WORLD_METRICS)
        .chain(ROUTE_METRICS)
        .find(|d| d.key == key)
}

/// Streaming trapezoid integral of a sampled signal.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Trapezoid {
    previous: Option<(f64, f64)>,
    first_t: Option<f64>,
    /// The integral so far.
    pub integral: f64,
}

impl Trapezoid {
    /// Adds the sample `value` at time `t` (times increasing).
    pub fn add(&mut self, t: f64, value: f64) {
        if let Some((t0, v0)) = self.previous {
            self.integral += 0.5 * (t - t0) * (v0 + value);
        } else {
            self.first_t = Some(t);
        }
        self.previous = Some((t, value));
    }

    /// The time span covered so far (0 with fewer than two samples).
    pub fn span(&self) -> f64 {
        match (self.first_t, self.previous) {
            (Some(a), Some((b, _))) => b - a,
            _ => 0.0,
        }
    }
}

/// `N` streaming trapezoid integrals of signals sampled at the same times: each is the
/// [`Trapezoid`] of its signal, bit for bit (the same operations in the same order), with
/// the sample times kept once for all of them (what [`MetricsAccumulator`] adds every step).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TrapezoidBank<const N: usize> {
    /// The last sample's time, once a sample was added.
    last_t: Option<f64>,
    previous: [f64; N],
    integrals: [f64; N],
}

impl<const N: usize> Default for TrapezoidBank<N> {
    fn default() -> Self {
        Self {
            last_t: None,
            previous: [0.0; N],
            integrals: [0.0; N],
        }
    }
}

impl<const N: usize> TrapezoidBank<N> {
    /// Adds the samples `values` at time `t` (times increasing).
    #[inline]
    fn add(&mut self, t: f64, values: [f64; N]) {
        match &mut self.last_t {
            Some(t0) => {
                let half_dt = 0.5 * (t - *t0);
                for ((integral, v0), v) in self.integrals.iter_mut().zip(&self.previous).zip(values)
                {
                    *integral += half_dt * (v0 + v);
                }
                *t0 = t;
            }
            None => self.last_t = Some(t),
        }
        self.previous = values;
    }
}

/// Tracks the first time after which `|e|` stays within a band.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Settling {
    band: f64,
    candidate: Option<f64>,
}

impl Settling {
    fn add(&mut self, t: f64, value: f64) {
        if value.abs() > self.band {
            self.candidate = None;
        } else if self.candidate.is_none() {
            self.candidate = Some(t);
        }
    }
}

/// Accumulates [`Metrics`] from the steps of a run (a [`StepObserver`]).
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    steady_start: usize,
    transient_start: usize,
    /// |z_e|, z_e², t|z_e|, |θ_e|, θ_e², t|θ_e|, |τ_u|, |τ_r|.
    integrals: TrapezoidBank<8>,
    d_u_error_sq: Trapezoid,
    d_r_error_sq: Trapezoid,
    ss_max: [Option<f64>; 2],
    settling: [Settling; 2],
    max_tau: [f64; 2],
    /// The last step `N` (its command is never applied).
    last_step: usize,
    step: f64,
    /// Periods whose command was clipped, per input; `None` until a step with an actuator.
    saturated_periods: Option<[usize; 2]>,
    /// The route's errors and waypoints; `None` until a step that follows a route.
    path: Option<PathAccumulator>,
    /// Per thruster: its metric's key and its saturated periods; `None` past the last one.
    thruster_periods: [Option<(&'static str, usize)>; MAX_THRUSTERS],
    /// The times at which the route's active waypoint switched, in order (sized by
    /// [`MetricsAccumulator::with_route`], so that a step pushes without allocating).
    switches: Vec<f64>,
}

/// The path-following metrics being accumulated.
#[derive(Debug, Clone, Copy)]
struct PathAccumulator {
    y_e_sq: Trapezoid,
    max_abs_y_e: f64,
    /// The active waypoint (from 1: a route starts at its first).
    waypoint: usize,
    last_switch: f64,
    /// The time of the first step that followed the route, where its first leg starts.
    start: f64,
}

impl MetricsAccumulator {
    /// An accumulator for a run of `steps` steps of `step` seconds.
    pub fn new(config: &MetricsConfig, step: f64, steps: usize) -> Self {
        let window_steps = (config.steady_window / step).round() as usize;
        Self {
            steady_start: steps.saturating_sub(window_steps),
            transient_start: (config.transient / step).round() as usize,
            integrals: TrapezoidBank::default(),
            d_u_error_sq: Trapezoid::default(),
            d_r_error_sq: Trapezoid::default(),
            ss_max: [None; 2],
            settling: [
                Settling {
                    band: config.settle_band_z_e,
                    candidate: None,
                },
                Settling {
                    band: config.settle_band_theta_e,
                    candidate: None,
                },
            ],
            max_tau: [0.0; 2],
            last_step: steps,
            step,
            saturated_periods: None,
            path: None,
            thruster_periods: [None; MAX_THRUSTERS],
            switches: Vec::new(),
        }
    }

    /// The accumulator sized for a route of `waypoints` waypoints (densified): the active
    /// waypoint switches at most `waypoints − 1` times, and room for as many switch times is
    /// reserved now, so that no step allocates.
    pub fn with_route(mut self, waypoints: usize) -> Self {
        self.switches.reserve_exact(waypoints.saturating_sub(1));
        self
    }

    /// Each leg's time (s) so far: between reaching successive waypoints, the first leg's
    /// from the run's start; empty for a run that follows no route (`summary.json`'s
    /// `time_per_leg`).
    pub fn leg_times(&self) -> impl Iterator<Item = f64> + '_ {
        let start = self.path.map_or(0.0, |p| p.start);
        let starts = std::iter::once(start).chain(self.switches.iter().copied());
        self.switches
            .iter()
            .zip(starts)
            .map(|(end, start)| end - start)
    }

    /// Adds one step. (Inlined always: a simulation's loop calls it at every step, and a call
    /// out of the loop costs the step more than the work, which is a few dozen operations.)
    #[inline(always)]
    pub fn add(&mut self, record: &StepRecord<'_>) {
        let t = record.t;
        let (z, th) = (record.tracking.z_e, record.tracking.theta_e);
        let (tu, tr) = (record.output.tau_u, record.output.tau_r);
        let values = [
            z.abs(),
            z * z,
            t * z.abs(),
            th.abs(),
            th * th,
            t * th.abs(),
            tu.abs(),
            tr.abs(),
        ];
        self.integrals.add(t, values);
        if record.k >= self.steady_start {
            for (m, v) in self.ss_max.iter_mut().zip([z.abs(), th.abs()]) {
                *m = Some(m.map_or(v, |m: f64| m.max(v)));
            }
        }
        self.settling[0].add(t, z);
        self.settling[1].add(t, th);
        if let Some(estimate) = record.output.estimate
            && record.k >= self.transient_start
        {
            let eu = record.lumped[0] - estimate[0];
            let er = record.lumped[1] - estimate[1];
            self.d_u_error_sq.add(t, eu * eu);
            self.d_r_error_sq.add(t, er * er);
        }
        self.max_tau[0] = self.max_tau[0].max(tu.abs());
        self.max_tau[1] = self.max_tau[1].max(tr.abs());
        if let Some(actuator) = record.actuator {
            let periods = self.saturated_periods.get_or_insert([0; 2]);
            if record.k < self.last_step {
                for (n, saturated) in periods.iter_mut().zip(actuator.saturated) {
                    *n += usize::from(saturated);
                }
            }
        }
        if let Some(sample) = &record.path {
            self.add_path(record.k, t, sample);
        }
        if let Some(thrusters) = record.thrusters {
            self.add_thrusters(record.k, thrusters);
        }
    }

    /// Adds one step's path-following sample (out of line: a tracking run never calls it).
    #[inline(never)]
    fn add_path(&mut self, k: usize, t: f64, sample: &crate::guidance::los::PathSample) {
        let acc = self.path.get_or_insert(PathAccumulator {
            y_e_sq: Trapezoid::default(),
            max_abs_y_e: 0.0,
            waypoint: 1,
            last_switch: 0.0,
            start: t,
        });
        if sample.waypoint != acc.waypoint {
            acc.last_switch = t;
            acc.waypoint = sample.waypoint;
            self.switches.push(t);
        }
        if k >= self.transient_start {
            let y = sample.y_e;
            acc.y_e_sq.add(t, y * y);
            acc.max_abs_y_e = acc.max_abs_y_e.max(y.abs());
        }
    }

    /// A step's thrusters: each one's saturated period counted (the keys named at the first).
    #[cold]
    #[inline(never)]
    fn add_thrusters(&mut self, k: usize, thrusters: &ThrusterRecord) {
        if self.thruster_periods[0].is_none() {
            for (slot, name) in self.thruster_periods.iter_mut().zip(&thrusters.metric_keys) {
                *slot = Some((name, 0));
            }
        }
        if k < self.last_step {
            for (slot, s) in self.thruster_periods.iter_mut().zip(&thrusters.samples) {
                if let Some((_, n)) = slot {
                    *n += usize::from(s.saturated);
                }
            }
        }
    }

    /// The metrics of the steps added so far.
    pub fn finish(&self) -> Metrics {
        let rms = |acc: &Trapezoid| {
            let span = acc.span();
            (span > 0.0).then(|| (acc.integral / span).sqrt())
        };
        let i = &self.integrals.integrals;
        Metrics {
            iae_z_e: i[0],
            ise_z_e: i[1],
            itae_z_e: i[2],
            iae_theta_e: i[3],
            ise_theta_e: i[4],
            itae_theta_e: i[5],
            ss_max_abs_z_e: self.ss_max[0],
            ss_max_abs_theta_e: self.ss_max[1],
            settling_time_z_e: self.settling[0].candidate,
            settling_time_theta_e: self.settling[1].candidate,
            rms_D_u_error: rms(&self.d_u_error_sq),
            rms_D_r_error: rms(&self.d_r_error_sq),
            max_abs_tau_u: self.max_tau[0],
            max_abs_tau_r: self.max_tau[1],
            int_abs_tau_u: i[6],
            int_abs_tau_r: i[7],
            time_saturated_u: self.saturated_periods.map(|n| n[0] as f64 * self.step),
            time_saturated_r: self.saturated_periods.map(|n| n[1] as f64 * self.step),
            rms_y_e: self.path.map(|p| rms(&p.y_e_sq).unwrap_or(0.0)),
            max_abs_y_e: self.path.map(|p| p.max_abs_y_e),
            waypoints_reached: self.path.map(|p| (p.waypoint - 1) as f64),
            time_last_waypoint: self.path.map(|p| p.last_switch),
            mean_time_per_leg: self
                .path
                .filter(|_| !self.switches.is_empty())
                .map(|p| (p.last_switch - p.start) / self.switches.len() as f64),
            max_time_per_leg: self.leg_times().reduce(f64::max),
            time_saturated_thrusters: self
                .thruster_periods
                .map(|slot| slot.map(|(key, n)| (key, n as f64 * self.step))),
        }
    }
}

impl StepObserver for MetricsAccumulator {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.add(record);
        ControlFlow::Continue(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bank_is_each_signals_trapezoid_bit_for_bit() {
        // Uneven steps and signals of unlike scales, so that any change in the order of the
        // operations would show in the last bits.
        let mut bank = TrapezoidBank::<3>::default();
        let mut single = [Trapezoid::default(); 3];
        let mut t = 0.0;
        for k in 0..1000 {
            t += 0.01 + 1e-3 * (k % 7) as f64;
            let x = k as f64;
            let values = [(0.37 * x).sin(), 1e5 * (0.011 * x).cos(), x.sqrt() * 1e-7];
            bank.add(t, values);
            for (acc, v) in single.iter_mut().zip(values) {
                acc.add(t, v);
            }
        }
        for (b, s) in bank.integrals.iter().zip(&single) {
            assert_eq!(b.to_bits(), s.integral.to_bits());
        }
        assert!(bank.integrals.iter().all(|i| *i != 0.0));
    }
}

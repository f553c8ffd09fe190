//! The time-series log of a run: one definition per column.
//!
//! A run's columns are the simulator's own, which every run has, interleaved with what the
//! controller declares ([`Channel`]s and whether it estimates the lumped unknowns), in blocks:
//!
//! 1. time, true state, reference point, the task's errors: `t x y phi u v r x_d y_d z_e theta_e`,
//!    then, for a run with a sensor model (WORLD §4), the measured state
//!    `x_meas y_meas phi_meas u_meas v_meas r_meas`, and for a run with a navigation filter
//!    (CONTROL §2) its estimate `x_hat y_hat phi_hat u_hat v_hat r_hat`, the bias forces
//!    `b_u_hat b_v_hat b_r_hat` when it has them, and its consistency `nis nis_dof`, and for a
//!    run that follows a route (BOATS §4) `psi_ref x_e y_e psi_d r_d waypoint` with
//!    `beta_hat` (ALOS) or `y_int` (ILOS);
//! 2. the controller's [`ChannelGroup::Tracking`] channels (FT-ORDCL: `u_e r_e alpha_u alpha_r`);
//! 3. the inputs `tau_u tau_r` (the command), then, for a run with an actuator (WORLD §3) or
//!    thrusters (BOATS §2, §3), the applied input `tau_u_applied tau_r_applied` (and
//!    `tau_v_applied` for a thruster that pushes sideways), then each thruster's
//!    `n_c_NAME n_NAME f_NAME` (`alpha_NAME` for an azimuth);
//! 4. the lumped unknowns, each followed by the controller's estimate when it gives one:
//!    `D_u [D_u_hat] D_r [D_r_hat]`;
//! 5. the controller's [`ChannelGroup::Internal`] channels (FT-ORDCL: `W_u_norm W_r_norm E_u E_r`);
//! 6. for a run in a sea, its channels: wind (WORLD §7) `V_rw gamma_rw wind_X wind_Y wind_N`,
//!    waves (WORLD §8) `wave_zeta wave_X wave_Y wave_N`.
//!
//! For FT-ORDCL and FT-NN this is exactly the 25 columns of `timeseries.csv` since the first
//! release. [`ChannelGroup::Monitor`] channels are not logged.

use crate::actuator::intern::intern;
use crate::actuator::thruster::{ThrusterKind, ThrusterSpec};
use crate::control::{Channel, ChannelGroup, Controller};
use crate::environment::LoadChannel;
use crate::environment::waves::WAVE_CHANNELS;
use crate::environment::wind::WIND_CHANNELS;
use crate::sim::StepRecord;

/// Where a column's value comes from.
#[derive(Clone, Copy)]
enum Source {
    /// A field of the step record.
    Record(fn(&StepRecord<'_>) -> f64),
    /// Component `i` of the controller's estimate of the lumped unknowns.
    Estimate(usize),
    /// The controller's diagnostic `i`.
    Diagnostic(usize),
    /// The sea's channel `i` (NaN in a record without a sea).
    Sea(usize),
    /// Quantity `q` of [`THRUSTER_COLUMNS`] of thruster `i` (NaN in a record without
    /// thrusters).
    Thruster(usize, usize),
}

/// One logged column.
#[derive(Clone, Copy)]
pub struct Column {
    /// The name (the CSV header).
    pub name: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    source: Source,
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Column")
            .field("name", &self.name)
            .field("unit", &self.unit)
            .finish()
    }
}

impl Column {
    /// The column's value in `record`.
    #[inline]
    pub fn value(&self, record: &StepRecord<'_>) -> f64 {
        match self.source {
            Source::Record(f) => f(record),
            Source::Estimate(i) => record.output.estimate.map_or(f64::NAN, |e| e[i]),
            Source::Diagnostic(i) => record.diagnostics[i],
            Source::Sea(i) => record.sea.map_or(f64::NAN, |s| s.values[i]),
            Source::Thruster(i, q) => record.thrusters.map_or(f64::NAN, |t| {
                let s = &t.samples[i];
                [s.n_c, s.n, s.f, s.alpha][q]
            }),
        }
    }
}

const fn record(
    name: &'static str,
    unit: &'static str,
    doc: &'static str,
    f: fn(&StepRecord<'_>) -> f64,
) -> Column {
    Column {
        name,
        unit,
        doc,
        source: Source::Record(f),
    }
}

/// Block 1: time, true state, reference point, the task's errors.
pub const STATE_COLUMNS: &[Column] = &[
    record("t", "s", "Time t_k = k h.", |r| r.t),
    record("x", "m", "True earth-frame position x.", |r| r.state.x),
    record("y", "m", "True earth-frame position y.", |r| r.state.y),
    record("phi", "rad", "True heading φ (not wrapped).", |r| {
        r.state.phi
    }),
    record("u", "m/s", "True surge velocity u.", |r| r.state.u),
    record("v", "m/s", "True sway velocity v.", |r| r.state.v),
    record("r", "rad/s", "True yaw rate r.", |r| r.state.r),
    record("x_d", "m", "Desired point x_d.", |r| r.reference.x_d),
    record("y_d", "m", "Desired point y_d.", |r| r.reference.y_d),
    record(
        "z_e",
        "m",
        "Distance error z_e = z_s − z0 (4a) of the true state.",
        |r| r.tracking.z_e,
    ),
    record(
        "theta_e",
        "rad",
        "Bearing error θ_e (4b) of the true state.",
        |r| r.tracking.theta_e,
    ),
];

/// Block 1's measured state, for a run with a sensor model (WORLD §4).
pub const MEASURED_COLUMNS: &[Column] = &[
    record(
        "x_meas",
        "m",
        "Measured x the controller saw at t_k (WORLD §4: delayed, biased, noisy, sampled and held).",
        |r| r.measured.map_or(r.state.x, |m| m.x),
    ),
    record("y_meas", "m", "Measured y.", |r| {
        r.measured.map_or(r.state.y, |m| m.y)
    }),
    record(
        "phi_meas",
        "rad",
        "Measured heading φ (continuous with the true heading, not wrapped).",
        |r| r.measured.map_or(r.state.phi, |m| m.phi),
    ),
    record("u_meas", "m/s", "Measured surge velocity u.", |r| {
        r.measured.map_or(r.state.u, |m| m.u)
    }),
    record("v_meas", "m/s", "Measured sway velocity v.", |r| {
        r.measured.map_or(r.state.v, |m| m.v)
    }),
    record("r_meas", "rad/s", "Measured yaw rate r.", |r| {
        r.measured.map_or(r.state.r, |m| m.r)
    }),
];

/// The navigation filter's estimate of `t_k`, after its correction (CONTROL §2).
fn estimate(r: &StepRecord<'_>) -> crate::navigation::NavigationSample {
    r.navigation.unwrap_or(crate::navigation::NavigationSample {
        estimate: r.state,
        bias: [0.0; 3],
        nis: 0.0,
        nis_dof: 0,
    })
}

/// Block 1's navigation estimate, for a run with a navigation filter (CONTROL §2).
pub const NAVIGATION_COLUMNS: &[Column] = &[
    record(
        "x_hat",
        "m",
        "The navigation filter's estimate of x at t_k, after its correction (CONTROL §2): what the controller saw.",
        |r| estimate(r).estimate.x,
    ),
    record("y_hat", "m", "Estimated y.", |r| estimate(r).estimate.y),
    record(
        "phi_hat",
        "rad",
        "Estimated heading φ (continuous, not wrapped).",
        |r| estimate(r).estimate.phi,
    ),
    record("u_hat", "m/s", "Estimated surge velocity u.", |r| {
        estimate(r).estimate.u
    }),
    record("v_hat", "m/s", "Estimated sway velocity v.", |r| {
        estimate(r).estimate.v
    }),
    record("r_hat", "rad/s", "Estimated yaw rate r.", |r| {
        estimate(r).estimate.r
    }),
];

/// The navigation filter's bias-force estimates, for a filter with bias states.
pub const NAVIGATION_BIAS_COLUMNS: &[Column] = &[
    record(
        "b_u_hat",
        "N",
        "The filter's estimate of the body-frame surge bias force b_u (the unknown forces its nominal model lacks; CONTROL §2, Fossen 2021 §13).",
        |r| estimate(r).bias[0],
    ),
    record("b_v_hat", "N", "Estimated sway bias force b_v.", |r| {
        estimate(r).bias[1]
    }),
    record("b_r_hat", "N·m", "Estimated yaw bias moment b_r.", |r| {
        estimate(r).bias[2]
    }),
];

/// The navigation filter's consistency, for a run with a navigation filter.
pub const NAVIGATION_NIS_COLUMNS: &[Column] = &[
    record(
        "nis",
        "1",
        "Normalised innovation squared eᵀ S⁻¹ e of the filter's last correction (χ² with nis_dof degrees of freedom for a consistent filter); held between samples.",
        |r| estimate(r).nis,
    ),
    record(
        "nis_dof",
        "1",
        "The NIS's degrees of freedom at a step with a new sample (the number of measured channels), 0 at a step without one (its nis is the last sample's, held).",
        |r| estimate(r).nis_dof as f64,
    ),
];

/// Block 3's applied input, for a run with an actuator (WORLD §3).
pub const APPLIED_COLUMNS: &[Column] = &[
    record(
        "tau_u_applied",
        "N",
        "Surge force applied to the plant at t_k (WORLD §3: saturated, rate-limited; with a lag its state at t_k, varying over the period; with thrusters, BOATS §3, what their held shaft speeds produce).",
        |r| r.applied()[0],
    ),
    record(
        "tau_r_applied",
        "N·m",
        "Yaw moment applied to the plant at t_k.",
        |r| r.applied()[1],
    ),
];

/// The sway force the thrusters produce, for a vessel with a thruster that pushes sideways
/// (a tunnel thruster or an azimuth; BOATS §2).
pub const SWAY_APPLIED_COLUMN: Column = record(
    "tau_v_applied",
    "N",
    "Sway force the thrusters' held shaft speeds and angles produce at t_k (BOATS §2; only for a vessel with a tunnel thruster or an azimuth).",
    |r| r.thrusters.map_or(0.0, |t| t.applied[1]),
);

/// The columns of each thruster `NAME` (BOATS §2), after the applied input: the name
/// pattern, the unit and what it is; the angle only for an azimuth.
pub const THRUSTER_COLUMNS: [(&str, &str, &str); 4] = [
    (
        "n_c_NAME",
        "rad/s",
        "Shaft speed allocation commands for thruster NAME at t_k (BOATS §3), clipped to [n_min, n_max].",
    ),
    (
        "n_NAME",
        "rad/s",
        "Shaft speed of thruster NAME held over the period from t_k (BOATS §2).",
    ),
    (
        "f_NAME",
        "N",
        "Thrust of thruster NAME over the period from t_k: k_pos n|n| ahead, k_neg n|n| astern.",
    ),
    (
        "alpha_NAME",
        "rad",
        "Angle of azimuth thruster NAME held over the period from t_k (only for an azimuth).",
    ),
];

/// What a run has beyond the paper's ideal world, for its columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WorldColumns {
    /// An actuator chain: log the applied input.
    pub actuator: bool,
    /// A sensor model: log the measured state.
    pub sensor: bool,
    /// A navigation filter (CONTROL §2): log its estimate and NIS.
    pub navigation: bool,
    /// A navigation filter with bias states: log the bias forces too.
    pub navigation_bias: bool,
    /// Wind (WORLD §7): log `V_rw gamma_rw wind_X wind_Y wind_N` (block 6).
    pub wind: bool,
    /// Waves (WORLD §8): log `wave_zeta wave_X wave_Y wave_N` (block 6, after the wind's).
    pub waves: bool,
    /// Path following (BOATS §4): log the route's errors and the guidance (block 1, after
    /// the state's), with the law's own state for ILOS and ALOS.
    pub path: Option<PathColumns>,
}

/// Which law a path-following run logs: its own state's column differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathColumns {
    /// LOS: no state of its own.
    Los,
    /// ILOS: `y_int`.
    Ilos,
    /// ALOS: `beta_hat`.
    Alos,
}

/// The path-following guidance's sample of `t_k` (BOATS §4).
fn path(r: &StepRecord<'_>) -> crate::guidance::los::PathSample {
    r.path.unwrap_or(crate::guidance::los::PathSample {
        psi_ref: f64::NAN,
        x_e: f64::NAN,
        y_e: f64::NAN,
        pi_h: f64::NAN,
        adaptive: f64::NAN,
        psi_d: f64::NAN,
        r_d: f64::NAN,
        waypoint: 0,
    })
}

/// The route's cross-track error (BOATS §4), one of [`PATH_COLUMNS`].
pub const Y_E_COLUMN: Column = record(
    "y_e",
    "m",
    "Cross-track error y_e on the leg followed at t_k (positive to the leg's left, towards +y of a leg along +x).",
    |r| path(r).y_e,
);

/// The LOS observer's desired heading (BOATS §4), one of [`PATH_COLUMNS`].
pub const PSI_D_COLUMN: Column = record(
    "psi_d",
    "rad",
    "The LOS observer's desired heading ψ_d after this step's update: what the autopilot steers to.",
    |r| path(r).psi_d,
);

/// Block 1's path-following columns, for a run that follows a route (BOATS §4).
pub const PATH_COLUMNS: &[Column] = &[
    record(
        "psi_ref",
        "rad",
        "The LOS law's commanded heading ψ_ref at t_k (BOATS §4), from the position the controller saw.",
        |r| path(r).psi_ref,
    ),
    record(
        "x_e",
        "m",
        "Along-track error x_e on the leg followed at t_k (before the step's waypoint switch).",
        |r| path(r).x_e,
    ),
    Y_E_COLUMN,
    PSI_D_COLUMN,
    record(
        "r_d",
        "rad/s",
        "The LOS observer's desired yaw rate r_d after this step's update.",
        |r| path(r).r_d,
    ),
    record(
        "waypoint",
        "1",
        "The active waypoint after this step's switch, counted from 1 on the densified route: the leg from it to the next is followed.",
        |r| path(r).waypoint as f64,
    ),
];

/// ALOS's crab-angle estimate, for a path-following run with ALOS.
pub const ALOS_COLUMN: Column = record(
    "beta_hat",
    "rad",
    "ALOS's crab-angle estimate β̂ as ψ_ref used it at t_k (before its update).",
    |r| path(r).adaptive,
);

/// ILOS's integral, for a path-following run with ILOS.
pub const ILOS_COLUMN: Column = record(
    "y_int",
    "m·s",
    "ILOS's integral state y_int as ψ_ref used it at t_k (before its update).",
    |r| path(r).adaptive,
);

/// Block 3: the inputs.
pub const INPUT_COLUMNS: &[Column] = &[
    record(
        "tau_u",
        "N",
        "Surge force τ_u commanded at t_k (held over the period).",
        |r| r.output.tau_u,
    ),
    record("tau_r", "N·m", "Yaw moment τ_r commanded at t_k.", |r| {
        r.output.tau_r
    }),
];

/// Block 4: the true lumped unknowns (42) and, for a controller that estimates them, its
/// estimates.
pub const UNKNOWN_COLUMNS: [(Column, Column); 2] = [
    (
        record(
            "D_u",
            "N",
            "True lumped surge unknown D_u at t_k: m̂11 u̇ − τ_u for the controller's nominal m̂11 (WORLD §1), (42a) for the supply vessel.",
            |r| r.lumped[0],
        ),
        Column {
            name: "D_u_hat",
            unit: "N",
            doc: "The controller's estimate D̂_u (FT-ORDCL: Ŵ_uᵀΦ + d̂_u); only for a controller that estimates.",
            source: Source::Estimate(0),
        },
    ),
    (
        record(
            "D_r",
            "N·m",
            "True lumped yaw unknown D_r at t_k: m̂33 ṙ − τ_r (WORLD §1), (42b) for the supply vessel.",
            |r| r.lumped[1],
        ),
        Column {
            name: "D_r_hat",
            unit: "N·m",
            doc: "The controller's estimate D̂_r (FT-ORDCL: Ŵ_rᵀΦ + d̂_r); only for a controller that estimates.",
            source: Source::Estimate(1),
        },
    ),
];

/// The columns of one run, in order.
#[derive(Debug, Clone)]
pub struct LogSchema {
    columns: Vec<Column>,
}

impl LogSchema {
    /// The schema for a controller with diagnostic `channels` that does (`estimates`) or does
    /// not estimate the lumped unknowns.
    pub fn new(channels: &[Channel], estimates: bool) -> Self {
        Self::with_world(channels, estimates, WorldColumns::default())
    }

    /// [`LogSchema::new`] for a run with the actuator and sensor models of `world`.
    pub fn with_world(channels: &[Channel], estimates: bool, world: WorldColumns) -> Self {
        let diagnostic = |group: ChannelGroup| {
            channels
                .iter()
                .enumerate()
                .filter(move |(_, c)| c.group == group)
                .map(|(i, c)| Column {
                    name: c.name,
                    unit: c.unit,
                    doc: c.doc,
                    source: Source::Diagnostic(i),
                })
        };
        let mut columns: Vec<Column> = STATE_COLUMNS.to_vec();
        if world.sensor {
            columns.extend_from_slice(MEASURED_COLUMNS);
        }
        if world.navigation {
            columns.extend_from_slice(NAVIGATION_COLUMNS);
            if world.navigation_bias {
                columns.extend_from_slice(NAVIGATION_BIAS_COLUMNS);
            }
            columns.extend_from_slice(NAVIGATION_NIS_COLUMNS);
        }
        if let Some(law) = world.path {
            columns.extend_from_slice(PATH_COLUMNS);
            match law {
                PathColumns::Los => {}
                PathColumns::Ilos => columns.push(ILOS_COLUMN),
                PathColumns::Alos => columns.push(ALOS_COLUMN),
            }
        }
        columns.extend(diagnostic(ChannelGroup::Tracking));
        columns.extend_from_slice(INPUT_COLUMNS);
        if world.actuator {
            columns.extend_from_slice(APPLIED_COLUMNS);
        }
        for (truth, estimate) in UNKNOWN_COLUMNS {
            columns.push(truth);
            if estimates {
                columns.push(estimate);
            }
        }
        columns.extend(diagnostic(ChannelGroup::Internal));
        let mut schema = Self { columns };
        let wind: &[LoadChannel] = if world.wind { &WIND_CHANNELS } else { &[] };
        let waves: &[LoadChannel] = if world.waves { &WAVE_CHANNELS } else { &[] };
        schema.add_sea_channels(&[wind, waves].concat());
        schema
    }

    /// The schema with the channels of a sea (block 6), in [`Sea::channels`](crate::environment::Sea::channels)
    /// order: for a sea with terms of a user's own, whose channels [`WorldColumns`] does not
    /// know. Replaces the sea columns [`LogSchema::with_world`] added.
    pub fn with_sea_channels(mut self, channels: &[LoadChannel]) -> Self {
        self.columns.retain(|c| !matches!(c.source, Source::Sea(_)));
        self.add_sea_channels(channels);
        self
    }

    /// The schema with the columns of the thrusters `thrusters` (BOATS §2, §3) after the
    /// commanded input: the applied input (`tau_u_applied`, `tau_r_applied`, and
    /// `tau_v_applied` when a thruster pushes sideways), then per thruster its
    /// [`THRUSTER_COLUMNS`]. Without thrusters, the schema unchanged.
    pub fn with_thrusters(mut self, thrusters: &[ThrusterSpec]) -> Self {
        if thrusters.is_empty() {
            return self;
        }
        let at = self
            .index("tau_r_applied")
            .or_else(|| self.index("tau_r"))
            .map_or(self.columns.len(), |i| i + 1);
        let mut block = Vec::new();
        if self.index("tau_r_applied").is_none() {
            block.extend_from_slice(APPLIED_COLUMNS);
        }
        if thrusters.iter().any(ThrusterSpec::has_sway) {
            block.push(SWAY_APPLIED_COLUMN);
        }
        for (i, t) in thrusters.iter().enumerate() {
            let azimuth = matches!(t.kind, ThrusterKind::Azimuth { .. });
            for (q, (pattern, unit, doc)) in THRUSTER_COLUMNS.into_iter().enumerate() {
                if q == 3 && !azimuth {
                    continue;
                }
                block.push(Column {
                    name: intern(&pattern.replace("NAME", t.name)),
                    unit,
                    doc,
                    source: Source::Thruster(i, q),
                });
            }
        }
        let tail = self.columns.split_off(at);
        self.columns.extend(block);
        self.columns.extend(tail);
        self
    }

    fn add_sea_channels(&mut self, channels: &[LoadChannel]) {
        self.columns
            .extend(channels.iter().enumerate().map(|(i, c)| Column {
                name: c.name,
                unit: c.unit,
                doc: c.doc,
                source: Source::Sea(i),
            }));
    }

    /// The schema for `controller`.
    pub fn for_controller<C: Controller + ?Sized>(controller: &C) -> Self {
        Self::new(controller.channels(), controller.estimates_unknowns())
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The column names, in order (the CSV header).
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.columns.iter().map(|c| c.name)
    }

    /// The number of columns.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there is no column (never: `t` is always logged).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The index of the column called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// The values of `record`, in column order.
    #[inline]
    pub fn values<'a>(&'a self, record: &'a StepRecord<'_>) -> impl Iterator<Item = f64> + 'a {
        self.columns.iter().map(move |c| c.value(record))
    }
}

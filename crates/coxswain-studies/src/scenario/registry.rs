//! The scenario key registry: every key of a scenario file, defined once (name, type,
//! default, unit, rule, doc). The reader, the range checks, `docs/scenario.md` and the sweep's
//! `[vary]` keys all come from these lists and from the controller and path registries.

use coxswain::current::Current;
use coxswain::params::{Field, Param, Rule};

pub use super::key_kind::{How, Key};
use super::model::{MAX_PLANT_SUBSTEPS, Scenario};
use super::{actuator, observer, path_following, sea, sensor};

/// A number key of [`Scenario`]: `num!("key", unit, rule, doc, field path…)`.
macro_rules! num {
    ($key:literal, $unit:literal, $rule:expr, $doc:literal, $($place:tt)+) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: Field::Number {
                    get: |s: &Scenario| s.$($place)+,
                    set: |s: &mut Scenario, v| s.$($place)+ = v,
                },
            },
            vary: None,
        }
    };
}

/// The same, offered to sweeps under `$name`.
macro_rules! varied {
    ($name:literal, $how:expr, $key:literal, $unit:literal, $rule:expr, $doc:literal, $($place:tt)+) => {
        Key { vary: Some(($name, $how)), ..num!($key, $unit, $rule, $doc, $($place)+) }
    };
}

/// The top-level keys.
pub static TOP: &[Key] = &[
    Key {
        param: Param {
            key: "name",
            unit: "",
            doc: "The scenario's name, in outputs and reports; the file stem by default. Must not be empty.",
            rule: Rule::Any,
            field: Field::Text {
                get: |s| s.name.clone(),
                set: |s, v| s.name = v,
            },
        },
        vary: None,
    },
    num!(
        "duration",
        "s",
        Rule::Positive,
        "Horizon T; at most 10⁹ steps (duration / step ≤ 1e9).",
        duration
    ),
    num!(
        "step",
        "s",
        Rule::Positive,
        "Step h, at most the duration: the controller period and the RK4 step; the run has N = round(duration / step) steps.",
        step
    ),
    Key {
        param: Param {
            key: "plant_substeps",
            unit: "1",
            doc: "RK4 steps of step / n per controller period, the inputs held over all of them (SPEC §9's reference: 1).",
            rule: Rule::IntegerRange {
                min: 1,
                max: MAX_PLANT_SUBSTEPS,
            },
            field: Field::Integer {
                get: |s| s.plant_substeps,
                set: |s, v| s.plant_substeps = v,
            },
        },
        vary: None,
    },
];

/// `[disturbance]`: the plant's uncertainty and disturbance (SPEC §2), after `case`.
pub static DISTURBANCE: &[Key] = &[
    varied!(
        "disturbance_scale",
        How::Scale,
        "disturbance_scale",
        "1",
        Rule::Finite,
        "Factor on every coefficient of τ_eu, τ_ev, τ_er (times the per-axis factors).",
        disturbance.disturbance_scale
    ),
    num!(
        "tau_eu_scale",
        "1",
        Rule::Finite,
        "Factor on every coefficient of τ_eu.",
        disturbance.tau_scale[0]
    ),
    num!(
        "tau_ev_scale",
        "1",
        Rule::Finite,
        "Factor on every coefficient of τ_ev.",
        disturbance.tau_scale[1]
    ),
    num!(
        "tau_er_scale",
        "1",
        Rule::Finite,
        "Factor on every coefficient of τ_er.",
        disturbance.tau_scale[2]
    ),
    varied!(
        "disturbance_phase",
        How::Shift,
        "phase_shift",
        "rad",
        Rule::Finite,
        "Added to the phase of every disturbance sinusoid.",
        disturbance.phase_shift
    ),
    varied!(
        "uncertainty_scale",
        How::Scale,
        "uncertainty_scale",
        "1",
        Rule::Finite,
        "Factor on f_u, f_v, f_r (times the per-axis factors).",
        disturbance.uncertainty_scale
    ),
    num!(
        "f_u_scale",
        "1",
        Rule::Finite,
        "Factor on f_u.",
        disturbance.f_scale[0]
    ),
    num!(
        "f_v_scale",
        "1",
        Rule::Finite,
        "Factor on f_v.",
        disturbance.f_scale[1]
    ),
    num!(
        "f_r_scale",
        "1",
        Rule::Finite,
        "Factor on f_r.",
        disturbance.f_scale[2]
    ),
];

/// A diagonal key of `[vessel]`: `diagonal!(vary name, unit, rule, doc, matrix, index)`
/// (matrix 0 is `M`, 1 is `D_L`).
macro_rules! diagonal {
    ($key:literal, $unit:literal, $rule:expr, $doc:literal, $matrix:literal, $i:literal) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: Field::Number {
                    get: |s: &Scenario| s.vessel.diagonal($matrix, $i),
                    set: |s: &mut Scenario, v| s.vessel.set_diagonal($matrix, $i, v),
                },
            },
            vary: Some(($key, How::Replace)),
        }
    };
}

/// A nonlinear damping coefficient of `[vessel]` (WORLD §1.2, the published derivative's sign).
macro_rules! nonlinear {
    ($key:literal, $unit:literal, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: Rule::Finite,
                field: Field::Number {
                    get: |s: &Scenario| s.vessel.spec.nonlinear.$field,
                    set: |s: &mut Scenario, v| s.vessel.set_nonlinear($key, |n, v| n.$field = v, v),
                },
            },
            vary: None,
        }
    };
}

/// A 3×3 matrix of `[vessel]`: `matrix!(key, unit, doc, index)` (0 is `M`, 1 is `D_L`).
macro_rules! matrix {
    ($key:literal, $unit:literal, $doc:literal, $m:literal) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: Rule::Finite,
                field: Field::Rows {
                    width: 3,
                    get: |s: &Scenario| s.vessel.rows($m),
                    set: |s: &mut Scenario, rows| s.vessel.set_rows($m, rows),
                },
            },
            vary: None,
        }
    };
}

/// `[vessel]`: the plant's vessel (WORLD §1): a model, then any of its data. The controller's
/// nominal `m11`, `m33` follow `M11`, `M33` unless `[controller]` sets its own. Instead of
/// the table, `vessel = "FILE"` reads these keys from a vessel file.
pub static VESSEL: &[Key] = &[
    Key {
        param: Param {
            key: "model",
            unit: "",
            doc: "The vessel the other keys start from: \"supply\" (SPEC §1), \"cybership2\" (WORLD §1.2) or \"custom\" (WORLD §1.3: mass and linear_damping required, nonlinear coefficients 0 unless given).",
            rule: Rule::Any,
            field: Field::Text {
                get: |s| s.vessel.model.clone(),
                set: |s, v| s.vessel.set_model(v),
            },
        },
        vary: None,
    },
    matrix!(
        "mass",
        "kg, kg·m, kg·m²",
        "The inertia M (rigid body + added mass), rows [[m11, m12, m13], [m21, m22, m23], [m31, m32, m33]]: symmetric, positive definite (WORLD §1.3). Not together with m11, m22, m33.",
        0
    ),
    matrix!(
        "linear_damping",
        "kg/s, kg·m/s, kg·m²/s",
        "The linear damping D_L, rows [[d11, d12, d13], …] (WORLD §1.3; need not be symmetric). Not together with d11, d22, d33.",
        1
    ),
    diagonal!("m11", "kg", Rule::Positive, "Surge inertia M11 (1d).", 0, 0),
    diagonal!("m22", "kg", Rule::Positive, "Sway inertia M22 (1e).", 0, 1),
    diagonal!(
        "m33",
        "kg·m²",
        Rule::Positive,
        "Yaw inertia M33 (1f).",
        0,
        2
    ),
    diagonal!(
        "d11",
        "kg/s",
        Rule::NonNegative,
        "Surge damping D_L,11.",
        1,
        0
    ),
    diagonal!(
        "d22",
        "kg/s",
        Rule::NonNegative,
        "Sway damping D_L,22.",
        1,
        1
    ),
    diagonal!(
        "d33",
        "kg·m²/s",
        Rule::NonNegative,
        "Yaw damping D_L,33.",
        1,
        2
    ),
    nonlinear!(
        "x_abs_u_u",
        "kg/m",
        "X_|u|u: d11 += −X_|u|u |u| (WORLD §1.2).",
        x_abs_u_u
    ),
    nonlinear!("x_uuu", "kg·s/m²", "X_uuu: d11 += −X_uuu u².", x_uuu),
    nonlinear!(
        "y_abs_v_v",
        "kg/m",
        "Y_|v|v: d22 += −Y_|v|v |v|.",
        y_abs_v_v
    ),
    nonlinear!("y_abs_r_v", "kg", "Y_|r|v: d22 += −Y_|r|v |r|.", y_abs_r_v),
    nonlinear!("y_abs_v_r", "kg", "Y_|v|r: d23 += −Y_|v|r |v|.", y_abs_v_r),
    nonlinear!(
        "y_abs_r_r",
        "kg·m",
        "Y_|r|r: d23 += −Y_|r|r |r|.",
        y_abs_r_r
    ),
    nonlinear!("n_abs_v_v", "kg", "N_|v|v: d32 += −N_|v|v |v|.", n_abs_v_v),
    nonlinear!(
        "n_abs_r_v",
        "kg·m",
        "N_|r|v: d32 += −N_|r|v |r|.",
        n_abs_r_v
    ),
    nonlinear!(
        "n_abs_v_r",
        "kg·m",
        "N_|v|r: d33 += −N_|v|r |v|.",
        n_abs_v_r
    ),
    nonlinear!(
        "n_abs_r_r",
        "kg·m²",
        "N_|r|r: d33 += −N_|r|r |r|.",
        n_abs_r_r
    ),
];

/// `[current]`: a constant ocean current in the earth frame (WORLD §2); speed 0 (the
/// default) is no current, bit for bit.
pub static CURRENT: &[Key] = &[
    Key {
        param: Param {
            key: "speed",
            unit: "m/s",
            doc: "Speed V of the current V_c = V (cos β, sin β) (relative-velocity model, WORLD §2).",
            rule: Rule::NonNegative,
            field: Field::Number {
                get: |s| s.current.speed(),
                set: |s, v| s.current = Current::new(v, s.current.direction()),
            },
        },
        vary: Some(("current_speed", How::Replace)),
    },
    Key {
        param: Param {
            key: "direction",
            unit: "rad",
            doc: "Direction β the current flows towards, from the x axis towards y (as the heading φ).",
            rule: Rule::Finite,
            field: Field::Number {
                get: |s| s.current.direction(),
                set: |s, v| s.current = Current::new(s.current.speed(), v),
            },
        },
        vary: Some(("current_direction", How::Replace)),
    },
];

/// `[initial]`: the initial state (SPEC §9).
pub static INITIAL: &[Key] = &[
    varied!(
        "initial.x",
        How::Replace,
        "x",
        "m",
        Rule::Finite,
        "Initial x.",
        initial.x
    ),
    varied!(
        "initial.y",
        How::Replace,
        "y",
        "m",
        Rule::Finite,
        "Initial y.",
        initial.y
    ),
    varied!(
        "initial.phi",
        How::Replace,
        "phi",
        "rad",
        Rule::Finite,
        "Initial heading φ.",
        initial.phi
    ),
    varied!(
        "initial.u",
        How::Replace,
        "u",
        "m/s",
        Rule::Finite,
        "Initial surge velocity u.",
        initial.u
    ),
    varied!(
        "initial.v",
        How::Replace,
        "v",
        "m/s",
        Rule::Finite,
        "Initial sway velocity v.",
        initial.v
    ),
    varied!(
        "initial.r",
        How::Replace,
        "r",
        "rad/s",
        Rule::Finite,
        "Initial yaw rate r.",
        initial.r
    ),
];

/// `[controller]` keys that belong to the scenario rather than to a controller family.
pub static CONTROLLER: &[Key] = &[num!(
    "z0",
    "m",
    Rule::Positive,
    "The design distance z0 of the tracking task (4a): every controller is scored on z_e = z_s − z0 (kept in [controller], where the paper's design places it).",
    task.z0
)];

/// `[metrics]`: the choices the metrics leave open (SPEC §12).
pub static METRICS: &[Key] = &[
    num!(
        "steady_window",
        "s",
        Rule::Positive,
        "Length of the steady-state window at the end of the run.",
        metrics.steady_window
    ),
    num!(
        "settle_band_z_e",
        "m",
        Rule::Positive,
        "Settling band of |z_e|.",
        metrics.settle_band_z_e
    ),
    num!(
        "settle_band_theta_e",
        "rad",
        Rule::Positive,
        "Settling band of |θ_e|.",
        metrics.settle_band_theta_e
    ),
    num!(
        "transient",
        "s",
        Rule::NonNegative,
        "Start of the estimation-error RMS, and of the route's rms_y_e and max_abs_y_e (path following).",
        metrics.transient
    ),
];

/// `[limits]`: divergence bounds; a run passing one fails with a divergence error.
pub static LIMITS: &[Key] = &[
    num!(
        "max_speed",
        "m/s",
        Rule::PositiveOrInf,
        "Bound on |u| and |v|.",
        limits.max_speed
    ),
    num!(
        "max_yaw_rate",
        "rad/s",
        Rule::PositiveOrInf,
        "Bound on |r|.",
        limits.max_yaw_rate
    ),
    num!(
        "max_distance",
        "m",
        Rule::PositiveOrInf,
        "Bound on the distance to the desired point.",
        limits.max_distance
    ),
    num!(
        "max_tau_u",
        "N",
        Rule::PositiveOrInf,
        "Bound on |τ_u|.",
        limits.max_tau_u
    ),
    num!(
        "max_tau_r",
        "N·m",
        Rule::PositiveOrInf,
        "Bound on |τ_r|.",
        limits.max_tau_r
    ),
];

/// Every table of core keys, in reading and documentation order, with its name and heading.
pub static SECTIONS: &[(&str, &str, &[Key])] = &[
    ("", "Top level", TOP),
    ("initial", "the initial state (SPEC §9)", INITIAL),
    ("vessel", "the plant's vessel (WORLD §1)", VESSEL),
    ("current", "the ocean current (WORLD §2)", CURRENT),
    (
        "disturbance",
        "uncertainty and disturbance (SPEC §2)",
        DISTURBANCE,
    ),
    ("metrics", "metric choices (SPEC §12)", METRICS),
    ("limits", "divergence bounds", LIMITS),
    (
        "actuator",
        "the actuator chain (WORLD §3; the table's presence configures it)",
        actuator::KEYS,
    ),
    (
        "sensor",
        "the sensor model (WORLD §4; the table's presence configures it)",
        sensor::KEYS,
    ),
    (
        "observer",
        "the navigation filter (CONTROL §2; the table's presence configures it)",
        observer::KEYS,
    ),
    (
        "sea",
        "sea-state presets (WORLD §8: WMO sea-state code, Beaufort number)",
        sea::SEA_KEYS,
    ),
    (
        "wind",
        "wind (WORLD §7; the table's presence configures it)",
        sea::WIND_KEYS,
    ),
    (
        "waves",
        "waves (WORLD §8; the table's presence configures it)",
        sea::WAVE_KEYS,
    ),
    (
        "route",
        "the route of path following (BOATS §4; the table's presence turns it on)",
        path_following::ROUTE_KEYS,
    ),
    (
        "guidance",
        "path-following guidance: LOS, ILOS, ALOS and the LOS observer (BOATS §4)",
        path_following::GUIDANCE_KEYS,
    ),
];

/// The order in which a sweep draws its varied keys: the short-named core keys, disturbance
/// first (the order of the first release, so seeded sweeps draw as they always did; keys
/// added since come after).
pub fn vary_order() -> impl Iterator<Item = &'static Key> {
    [
        DISTURBANCE,
        VESSEL,
        INITIAL,
        CURRENT,
        sea::WIND_KEYS,
        sea::WAVE_KEYS,
    ]
    .into_iter()
    .flatten()
    .filter(|k| k.vary.is_some())
}

/// The key a sweep offers under the short name `name`.
pub fn varied(name: &str) -> Option<&'static Key> {
    vary_order().find(|k| k.vary.is_some_and(|(n, _)| n == name))
}

/// Every core key with its table, in documentation order.
pub fn all() -> impl Iterator<Item = (&'static str, &'static Key)> {
    SECTIONS
        .iter()
        .flat_map(|(section, _, keys)| keys.iter().map(move |k| (*section, k)))
        .chain(CONTROLLER.iter().map(|k| ("controller", k)))
}

/// The full dotted name of `key` in table `section`.
pub fn dotted(section: &str, key: &Key) -> String {
    super::table_reader::join(section, key.param.key)
}

/// The core key with the full dotted name `name`.
pub fn find(name: &str) -> Option<(&'static str, &'static Key)> {
    all().find(|(section, k)| dotted(section, k) == name)
}

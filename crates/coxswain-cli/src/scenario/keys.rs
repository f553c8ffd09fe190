//! The scenario key registry: every key of a scenario file, defined once (name, type,
//! default, unit, rule, doc). The reader, the range checks, `docs/scenario.md` and the sweep's
//! `[vary]` keys all come from these lists and from the controller and path registries.

use coxswain::params::{Field, Param, Rule};

pub use super::key::{How, Key};
use super::model::{MAX_PLANT_SUBSTEPS, Scenario};
use super::{actuator, sensor};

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

/// `[vessel]`: the plant's supply-vessel parameters (SPEC §1). The controller's nominal
/// `m11`, `m33` follow them unless `[controller]` sets its own.
pub static VESSEL: &[Key] = &[
    varied!(
        "m11",
        How::Replace,
        "m11",
        "kg",
        Rule::Positive,
        "Surge inertia m11 (1d).",
        vessel.m11
    ),
    varied!(
        "m22",
        How::Replace,
        "m22",
        "kg",
        Rule::Positive,
        "Sway inertia m22 (1e).",
        vessel.m22
    ),
    varied!(
        "m33",
        How::Replace,
        "m33",
        "kg·m²",
        Rule::Positive,
        "Yaw inertia m33 (1f).",
        vessel.m33
    ),
    varied!(
        "d11",
        How::Replace,
        "d11",
        "kg/s",
        Rule::NonNegative,
        "Surge damping d11.",
        vessel.d11
    ),
    varied!(
        "d22",
        How::Replace,
        "d22",
        "kg/s",
        Rule::NonNegative,
        "Sway damping d22.",
        vessel.d22
    ),
    varied!(
        "d33",
        How::Replace,
        "d33",
        "kg·m²/s",
        Rule::NonNegative,
        "Yaw damping d33.",
        vessel.d33
    ),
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
        "Start of the estimation-error RMS.",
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
    ("vessel", "the plant's vessel (SPEC §1)", VESSEL),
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
];

/// The order in which a sweep draws its varied keys: the short-named core keys, disturbance
/// first (the order of the first release, so seeded sweeps draw as they always did).
pub fn vary_order() -> impl Iterator<Item = &'static Key> {
    [DISTURBANCE, VESSEL, INITIAL]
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
    super::reader::join(section, key.param.key)
}

/// The core key with the full dotted name `name`.
pub fn find(name: &str) -> Option<(&'static str, &'static Key)> {
    all().find(|(section, k)| dotted(section, k) == name)
}

//! `[observer]`: the navigation filter between the sensor and the controller (CONTROL §2): an
//! extended Kalman filter on the nominal vessel model, with the channels it corrects with, its
//! process noise `Q`, its measurement noise `R` (the sensor's `σ²` by default), optional
//! bias-force states and its initial covariance. The table's presence configures it; without it
//! the controller sees the sensor's measurement, bit for bit as before. (Unrelated to
//! FT-ORDCL's `controller.observer`, its disturbance observer.)

use coxswain::params::{Field, Param, Rule};

use super::key_kind::Key;
use super::model::Scenario;
use super::problem::Problem;
use super::world_settings::ObserverConfig;

/// The cross-field rules of `[observer]`: a known kind, a `[sensor]` to correct with, at least
/// one measured channel.
pub fn violations(s: &Scenario, out: &mut Vec<Problem>) {
    let Some(observer) = &s.observer else { return };
    if observer.kind != "ekf" {
        out.push(Problem {
            key: "observer.kind".into(),
            value: format!("{:?}", observer.kind),
            rule: "must be \"ekf\" (the extended Kalman filter of CONTROL §2)".into(),
        });
    }
    if s.sensor.is_none() {
        out.push(Problem {
            key: "observer".into(),
            value: "a table".into(),
            rule: "needs a [sensor] table: the filter corrects with the sensor's samples (an empty [sensor] is an exact sensor)".into(),
        });
    }
    if !observer.measured.iter().any(|m| *m) {
        out.push(Problem {
            key: "observer.measure_*".into(),
            value: "false".into(),
            rule: "at least one channel (measure_x, measure_y, measure_phi, measure_u, measure_v, measure_r) must be true".into(),
        });
    }
}

/// A key of `[observer]`: reading it with the table absent gives the default, setting it
/// creates the table. `observer!(Number|Flag, "key", "unit", rule, "doc", field.path)`.
macro_rules! observer {
    (Number, $key:literal, $unit:literal, $rule:expr, $doc:literal, $($place:tt)+) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: Field::Number {
                    get: |s: &Scenario| s.observer.clone().unwrap_or_default().$($place)+,
                    set: |s: &mut Scenario, v| {
                        s.observer.get_or_insert_with(ObserverConfig::default).$($place)+ = v
                    },
                },
            },
            vary: None,
        }
    };
    (Flag, $key:literal, $doc:literal, $($place:tt)+) => {
        Key {
            param: Param {
                key: $key,
                unit: "",
                doc: $doc,
                rule: Rule::Any,
                field: Field::Flag {
                    get: |s: &Scenario| s.observer.clone().unwrap_or_default().$($place)+,
                    set: |s: &mut Scenario, v| {
                        s.observer.get_or_insert_with(ObserverConfig::default).$($place)+ = v
                    },
                },
            },
            vary: None,
        }
    };
}

/// The `[observer]` keys.
pub static KEYS: &[Key] = &[
    Key {
        param: Param {
            key: "kind",
            unit: "",
            doc: "The filter: \"ekf\", the extended Kalman filter on the nominal 3-DOF model (CONTROL §2; docs/navigation.md).",
            rule: Rule::Any,
            field: Field::Text {
                get: |s| s.observer.clone().unwrap_or_default().kind,
                set: |s, v| s.observer.get_or_insert_with(ObserverConfig::default).kind = v,
            },
        },
        vary: None,
    },
    observer!(
        Flag,
        "measure_x",
        "Correct with the sensor's x (GNSS).",
        measured[0]
    ),
    observer!(
        Flag,
        "measure_y",
        "Correct with the sensor's y (GNSS).",
        measured[1]
    ),
    observer!(
        Flag,
        "measure_phi",
        "Correct with the sensor's heading φ (compass); the innovation wrapped to (−π, π].",
        measured[2]
    ),
    observer!(
        Flag,
        "measure_u",
        "Correct with the sensor's u (DVL/INS).",
        measured[3]
    ),
    observer!(
        Flag,
        "measure_v",
        "Correct with the sensor's v (DVL/INS).",
        measured[4]
    ),
    observer!(
        Flag,
        "measure_r",
        "Correct with the sensor's r (gyro/INS). At least one measure_* must be true.",
        measured[5]
    ),
    observer!(
        Number,
        "r_x",
        "m²",
        Rule::NonNegative,
        "Measurement noise variance R of x; 0: the sensor's noise_x² (σ floored at 5e-3 m, so an exact sensor has R > 0).",
        r[0]
    ),
    observer!(
        Number,
        "r_y",
        "m²",
        Rule::NonNegative,
        "R of y; 0: noise_y² (σ floored at 5e-3 m).",
        r[1]
    ),
    observer!(
        Number,
        "r_phi",
        "rad²",
        Rule::NonNegative,
        "R of φ; 0: noise_phi² (σ floored at 1e-4 rad).",
        r[2]
    ),
    observer!(
        Number,
        "r_u",
        "m²/s²",
        Rule::NonNegative,
        "R of u; 0: noise_u² (σ floored at 5e-4 m/s).",
        r[3]
    ),
    observer!(
        Number,
        "r_v",
        "m²/s²",
        Rule::NonNegative,
        "R of v; 0: noise_v² (σ floored at 5e-4 m/s).",
        r[4]
    ),
    observer!(
        Number,
        "r_r",
        "rad²/s²",
        Rule::NonNegative,
        "R of r; 0: noise_r² (σ floored at 1e-5 rad/s).",
        r[5]
    ),
    observer!(
        Number,
        "q_x",
        "m²/s",
        Rule::Positive,
        "Process noise spectral density Q of x (the period's variance is step × q; Q diagonal, so positive definite iff every q > 0).",
        q[0]
    ),
    observer!(Number, "q_y", "m²/s", Rule::Positive, "Q of y.", q[1]),
    observer!(Number, "q_phi", "rad²/s", Rule::Positive, "Q of φ.", q[2]),
    observer!(
        Number,
        "q_u",
        "m²/s³",
        Rule::Positive,
        "Q of u: white surge acceleration (the forces the nominal model lacks).",
        q[3]
    ),
    observer!(Number, "q_v", "m²/s³", Rule::Positive, "Q of v.", q[4]),
    observer!(Number, "q_r", "rad²/s³", Rule::Positive, "Q of r.", q[5]),
    observer!(
        Number,
        "q_b_u",
        "N²/s",
        Rule::Positive,
        "Q of the surge bias force b_u (with bias = true).",
        q[6]
    ),
    observer!(
        Number,
        "q_b_v",
        "N²/s",
        Rule::Positive,
        "Q of the sway bias force b_v.",
        q[7]
    ),
    observer!(
        Number,
        "q_b_r",
        "N²·m²/s",
        Rule::Positive,
        "Q of the yaw bias moment b_r.",
        q[8]
    ),
    observer!(
        Flag,
        "bias",
        "Estimate three body-frame bias forces b = (b_u, b_v, b_r) with the state (Fossen 2021 §13: ḃ = −b / T_b + w_b), the unknown forces the nominal model lacks (SPEC §2's f and τ_e, the current).",
        bias
    ),
    observer!(
        Number,
        "bias_time_constant",
        "s",
        Rule::PositiveOrInf,
        "The bias's time constant T_b (first-order Gauss–Markov); inf: a random walk.",
        bias_time_constant
    ),
    observer!(
        Number,
        "p0_x",
        "m²",
        Rule::Positive,
        "Initial variance P_0 of x (the estimate starts at [initial]).",
        p0[0]
    ),
    observer!(Number, "p0_y", "m²", Rule::Positive, "P_0 of y.", p0[1]),
    observer!(Number, "p0_phi", "rad²", Rule::Positive, "P_0 of φ.", p0[2]),
    observer!(Number, "p0_u", "m²/s²", Rule::Positive, "P_0 of u.", p0[3]),
    observer!(Number, "p0_v", "m²/s²", Rule::Positive, "P_0 of v.", p0[4]),
    observer!(
        Number,
        "p0_r",
        "rad²/s²",
        Rule::Positive,
        "P_0 of r.",
        p0[5]
    ),
    observer!(
        Number,
        "p0_b_u",
        "N²",
        Rule::Positive,
        "P_0 of b_u (the bias starts at 0).",
        p0[6]
    ),
    observer!(Number, "p0_b_v", "N²", Rule::Positive, "P_0 of b_v.", p0[7]),
    observer!(
        Number,
        "p0_b_r",
        "N²·m²",
        Rule::Positive,
        "P_0 of b_r.",
        p0[8]
    ),
];

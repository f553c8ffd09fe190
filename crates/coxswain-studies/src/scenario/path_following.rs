//! `[route]` and `[guidance]`: path following along a route of waypoints (BOATS §4). A
//! `[route]` table turns it on: the simulator then steps the LOS law of `[guidance]` (its
//! defaults: SIMotter's ALOS case) once per period and hands `ψ_d`, `r_d` to the controller
//! (`scheme = "heading-autopilot"`, BOATS §5); without the table a run is trajectory tracking,
//! bit for bit as before.

use coxswain::params::{Field, Param, Rule};

use super::key_kind::Key;
use super::model::Scenario;
use super::path_config::{KINDS, PathFollowingConfig};
use super::problem::{Problem, number};

/// The table a rule of [`LosSpec::violations`](coxswain::guidance::LosSpec::violations) belongs to.
fn table_of(field: &str) -> &'static str {
    match field {
        "waypoints" | "densify" => "route",
        _ => "guidance",
    }
}

/// The rules of `[route]` and `[guidance]` (BOATS §4): a `[guidance]` needs a `[route]`,
/// `kind` is a law's name, and the library's rules ([`LosSpec::violations`](coxswain::guidance::LosSpec::violations)); a key with a
/// range problem already is left out.
pub fn violations(s: &Scenario, out: &mut Vec<Problem>) {
    let Some(p) = &s.path else { return };
    if !p.route_given {
        out.push(Problem {
            key: "guidance".into(),
            value: String::new(),
            rule: "needs a [route] table (the waypoints to follow, BOATS §4)".into(),
        });
        return;
    }
    if p.law().is_none() {
        out.push(Problem {
            key: "guidance.kind".into(),
            value: format!("{:?}", p.kind),
            rule: format!("must be one of {}", quoted(&KINDS)),
        });
    }
    let reported: Vec<String> = out.iter().map(|p| p.key.clone()).collect();
    for v in p.spec().violations() {
        let key = format!("{}.{}", table_of(&v.field), v.field);
        if !reported.contains(&key) {
            out.push(Problem {
                key,
                value: number(v.value),
                rule: v.rule,
            });
        }
    }
}

fn quoted(names: &[&str]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    q.join(", ")
}

/// The config of `s`, created with its defaults when a key is set.
fn config(s: &mut Scenario) -> &mut PathFollowingConfig {
    s.path.get_or_insert_with(Default::default)
}

/// A number key of `[guidance]`.
macro_rules! guidance {
    ($key:literal, $unit:literal, $rule:expr, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: Field::Number {
                    get: |s| {
                        s.path
                            .as_ref()
                            .map_or_else(|| PathFollowingConfig::default().$field, |p| p.$field)
                    },
                    set: |s, v| config(s).$field = v,
                },
            },
            vary: None,
        }
    };
}

/// The `[route]` keys.
pub static ROUTE_KEYS: &[Key] = &[
    Key {
        param: Param {
            key: "waypoints",
            unit: "m",
            doc: "The route's waypoints [x, y], in order (at least two; no leg, after densifying, shorter than guidance.r_switch). The table's presence turns path following on.",
            rule: Rule::Finite,
            field: Field::Rows {
                width: 2,
                get: |s| {
                    s.path.as_ref().map_or_else(Vec::new, |p| {
                        p.waypoints.iter().map(|w| w.to_vec()).collect()
                    })
                },
                set: |s, rows| config(s).waypoints = rows.iter().map(|r| [r[0], r[1]]).collect(),
            },
        },
        vary: None,
    },
    Key {
        param: Param {
            key: "densify",
            unit: "1",
            doc: "Multiplier m of MSS's addIntermediateWaypoints: m − 1 evenly spaced waypoints inserted on each leg (1: the route as given).",
            rule: Rule::IntegerRange { min: 1, max: 1000 },
            field: Field::Integer {
                get: |s| s.path.as_ref().map_or(1, |p| p.densify),
                set: |s, v| config(s).densify = v,
            },
        },
        vary: None,
    },
];

/// The `[guidance]` keys.
pub static GUIDANCE_KEYS: &[Key] = &[
    Key {
        param: Param {
            key: "kind",
            unit: "",
            doc: "The law (BOATS §4): \"los\" (ψ_ref = π_h − atan(y_e/Δ)), \"ilos\" (with the integral y_int, gain kappa) or \"alos\" (with the crab-angle estimate β̂, gain gamma).",
            rule: Rule::Any,
            field: Field::Text {
                get: |s| {
                    s.path
                        .as_ref()
                        .map_or_else(|| "alos".into(), |p| p.kind.clone())
                },
                set: |s, v| config(s).kind = v,
            },
        },
        vary: None,
    },
    guidance!(
        "delta",
        "m",
        Rule::Positive,
        "Look-ahead distance Δ.",
        delta
    ),
    guidance!(
        "kappa",
        "1",
        Rule::NonNegative,
        "ILOS's integral gain κ: ψ_ref = π_h − atan((y_e + κ y_int)/Δ).",
        kappa
    ),
    guidance!(
        "gamma",
        "1/(m·s)",
        Rule::NonNegative,
        "ALOS's adaptation gain γ: β̂ ← β̂ + h γ Δ y_e / √(Δ² + y_e²).",
        gamma
    ),
    guidance!(
        "r_switch",
        "m",
        Rule::Positive,
        "Radius of the circle of acceptance: the next leg is taken when d − x_e < R_switch; at most the shortest leg.",
        r_switch
    ),
    guidance!(
        "k_f",
        "1/s",
        Rule::Positive,
        "Gain K_f of the LOS observer that gives ψ_d, r_d from ψ_ref (MSS's LOSobserver).",
        k_f
    ),
];

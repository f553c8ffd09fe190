//! A vessel's thrusters (`[[thruster]]` tables of its vessel file, `[[vessel.thruster]]` in a
//! scenario; BOATS §2) and the scenario's thrust allocation (`[allocation]`, BOATS §3): their
//! keys, how they are read and their rules.
//!
//! The thrusters are the boat's, so they live with its hull in the vessel file; the allocation
//! is the vessel computer's choice, so it lives in the scenario, where two scenarios compare
//! two allocators on one boat. A vessel with thrusters and no `[allocation]` allocates as MSS
//! does (the pseudo-inverse). Without thrusters the vessel takes `τ_u`, `τ_r` as before, bit
//! for bit.

use coxswain::actuator::intern::intern;
use coxswain::actuator::{
    ActuatorSpec, AllocationKind, AllocationSpec, ThrusterKind, ThrusterSet, ThrusterSpec,
};
use toml::{Table, Value};

use super::model::Scenario;
use super::problem::{Problem, number};
use super::table_reader::{Reader, shown};

/// The array of thruster tables in the vessel table.
pub const THRUSTER_TABLE: &str = "thruster";

/// The scenario's allocation table.
pub const ALLOCATION_TABLE: &str = "allocation";

/// The rule of `kind` in a thruster table.
const KIND_RULE: &str = "must be \"propeller\", \"tunnel\" or \"azimuth\" (BOATS §2)";

/// The rule of `allocation.kind`.
const ALLOCATION_KIND_RULE: &str = "must be \"pseudo-inverse\" or \"qp\" (BOATS §3)";

/// A thruster table's keys: key, unit, what it is (for docs/scenario.md).
#[rustfmt::skip]
pub const THRUSTER_KEYS: &[(&str, &str, &str)] = &[
    ("name", "", "The thruster's name (required, distinct): its columns are n_c_NAME, n_NAME, f_NAME and its metric time_saturated_NAME."),
    ("kind", "", "\"propeller\" (a fixed propeller along x), \"tunnel\" (a tunnel thruster along y) or \"azimuth\" (required; BOATS §2)."),
    ("l_x", "m", "Position forward of the body origin (default 0)."),
    ("l_y", "m", "Position to starboard of the body origin (default 0): a propeller at l_y < 0 (port) turns the bow to starboard."),
    ("k_pos", "N·s²", "Thrust coefficient ahead: f = k_pos n² for n > 0 (required, > 0)."),
    ("k_neg", "N·s²", "Thrust coefficient astern: f = −k_neg n² for n ≤ 0 (required, > 0)."),
    ("n_min", "rad/s", "Lowest shaft speed (required, < n_max)."),
    ("n_max", "rad/s", "Highest shaft speed (required, > n_min)."),
    ("T_n", "s", "Shaft time constant: after each period n ← sat(n + (h/T_n)(n_c − n)); 0 (the default) for none, else at least the step h."),
    ("sector", "rad", "An azimuth's sector [alpha_min, alpha_max], alpha_min < alpha_max (required for an azimuth)."),
    ("rate", "rad/s", "An azimuth's turning rate limit (default inf: none)."),
    ("initial_angle", "rad", "An azimuth's angle at t = 0, inside its sector (default 0)."),
];

/// The `[allocation]` keys: key, unit, what it is.
#[rustfmt::skip]
pub const ALLOCATION_KEYS: &[(&str, &str, &str)] = &[
    ("kind", "", "\"pseudo-inverse\" (MSS's: f = B⁺τ_c, n_c = sign(f)√|f/k_pos|, clipped; the default) or \"qp\" (min ‖W(Bf − τ_c)‖² + ε‖f‖² + ρ‖f − f_prev‖² within the thrust bounds the shafts reach in one period, on clarabel; no azimuths)."),
    ("w_X", "1/N", "The QP's surge weight (default 1)."),
    ("w_Y", "1/N", "The QP's sway weight (default 1)."),
    ("w_N", "1/(N·m)", "The QP's yaw weight (default 100: yaw above surge, so a saturated allocation gives up speed, not heading)."),
    ("epsilon", "1/N²", "The QP's thrust penalty ε (default 1e-6, > 0)."),
    ("rho", "1/N²", "The QP's rate penalty ρ on f − f_prev (default 0, >= 0)."),
];

/// What `docs/scenario.md` says of thrusters and allocation, before their keys.
pub const THRUSTERS_DOC: &str = "\nA vessel's thrusters (BOATS §2) are `[[thruster]]` tables of its vessel file \
(`[[vessel.thruster]]` in a scenario), one per thruster, at most 8. Its controller's `τ_u`, `τ_r` \
then pass through thrust allocation (BOATS §3), chosen by the scenario's `[allocation]` table \
(the pseudo-inverse without one), and the plant receives what the thrusters' held shaft speeds \
produce: the columns `tau_u_applied`, `tau_r_applied` (and `tau_v_applied` with a tunnel \
thruster or an azimuth), `n_c_NAME`, `n_NAME`, `f_NAME` per thruster, and the metric \
`time_saturated_NAME`. Every anti-windup sees `τ_applied − τ_c`. A vessel with thrusters takes \
no `[actuator]`; an `[allocation]` needs thrusters; a tunnel thruster or an azimuth needs \
`plant_substeps = 1` (docs/thrusters.md).\n";

/// A thruster table being read: every number the rules will report until given.
fn unset(name: &'static str) -> ThrusterSpec {
    ThrusterSpec {
        name,
        kind: ThrusterKind::Propeller,
        l_x: 0.0,
        l_y: 0.0,
        k_pos: f64::NAN,
        k_neg: f64::NAN,
        n_min: f64::NAN,
        n_max: f64::NAN,
        time_constant: 0.0,
    }
}

/// A thruster table's single-number keys, which a sweep can vary as
/// `vessel.thruster.NAME.KEY` ([`thruster_number`]).
pub const THRUSTER_NUMBERS: [&str; 7] = ["l_x", "l_y", "k_pos", "k_neg", "n_min", "n_max", "T_n"];

/// The value of the single-number key `key` of a thruster ([`THRUSTER_NUMBERS`]), to read or
/// set; `None` for any other key.
pub fn thruster_number<'a>(spec: &'a mut ThrusterSpec, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "l_x" => &mut spec.l_x,
        "l_y" => &mut spec.l_y,
        "k_pos" => &mut spec.k_pos,
        "k_neg" => &mut spec.k_neg,
        "n_min" => &mut spec.n_min,
        "n_max" => &mut spec.n_max,
        "T_n" => &mut spec.time_constant,
        _ => return None,
    })
}

/// The key a thruster's problem is named under: `vessel.thruster.NAME.KEY`, or by its index
/// when it has no name.
fn thruster_key(spec: Option<&ThrusterSpec>, index: usize, key: &str) -> String {
    match spec.map(|s| s.name).filter(|n| !n.is_empty()) {
        Some(name) => format!("vessel.{THRUSTER_TABLE}.{name}.{key}"),
        None => format!("vessel.{THRUSTER_TABLE}[{index}].{key}"),
    }
}

impl Scenario {
    /// Reads the vessel table's `[[thruster]]` tables out of `t`.
    pub(super) fn apply_thrusters(&mut self, r: &mut Reader, t: &mut Table) {
        let Some(value) = t.remove(THRUSTER_TABLE) else {
            return;
        };
        let Value::Array(items) = value else {
            r.problem(
                format!("vessel.{THRUSTER_TABLE}"),
                shown(&value),
                "must be an array of tables ([[thruster]] in a vessel file)",
            );
            return;
        };
        self.thrusters.clear();
        for (i, item) in items.into_iter().enumerate() {
            let Value::Table(mut sub) = item else {
                r.problem(
                    format!("vessel.{THRUSTER_TABLE}[{i}]"),
                    shown(&item),
                    "must be a table",
                );
                continue;
            };
            let name = r.string(&mut sub, &format!("vessel.{THRUSTER_TABLE}[{i}]"), "name");
            let name = match name {
                Some(n)
                    if !n.is_empty()
                        && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') =>
                {
                    intern(&n)
                }
                Some(n) => {
                    r.problem(
                        format!("vessel.{THRUSTER_TABLE}[{i}].name"),
                        format!("{n:?}"),
                        "must be a non-empty name of letters, digits and _ (it names columns)",
                    );
                    ""
                }
                None => {
                    r.problem(
                        format!("vessel.{THRUSTER_TABLE}[{i}].name"),
                        "(missing)".into(),
                        "is required in a [[thruster]] table",
                    );
                    ""
                }
            };
            let mut spec = unset(name);
            let prefix = thruster_key(Some(&spec), i, "");
            let prefix = prefix.trim_end_matches('.').to_string();
            let kind = r.string(&mut sub, &prefix, "kind");
            let mut sector = None;
            for key in THRUSTER_NUMBERS {
                if let (Some(v), Some(slot)) = (
                    r.number(&mut sub, &prefix, key),
                    thruster_number(&mut spec, key),
                ) {
                    *slot = v;
                }
            }
            if let Some(v) = r.numbers(&mut sub, &prefix, "sector") {
                if v.len() == 2 {
                    sector = Some([v[0], v[1]]);
                } else {
                    r.problem(
                        format!("{prefix}.sector"),
                        format!("{} numbers", v.len()),
                        "must be [alpha_min, alpha_max]",
                    );
                }
            }
            let rate = r.number(&mut sub, &prefix, "rate");
            let initial = r.number(&mut sub, &prefix, "initial_angle");
            match kind.as_deref() {
                Some("propeller") => spec.kind = ThrusterKind::Propeller,
                Some("tunnel") => spec.kind = ThrusterKind::Tunnel,
                Some("azimuth") => {
                    let Some(sector) = sector else {
                        r.problem(
                            format!("{prefix}.sector"),
                            "(missing)".into(),
                            "is required for an azimuth: [alpha_min, alpha_max] in rad",
                        );
                        continue;
                    };
                    spec.kind = ThrusterKind::Azimuth {
                        sector,
                        rate: rate.unwrap_or(f64::INFINITY),
                        initial: initial.unwrap_or(0.0),
                    };
                }
                Some(other) => r.problem(format!("{prefix}.kind"), format!("{other:?}"), KIND_RULE),
                None => r.problem(
                    format!("{prefix}.kind"),
                    "(missing)".into(),
                    format!("is required in a [[thruster]] table: {KIND_RULE}"),
                ),
            }
            if !matches!(spec.kind, ThrusterKind::Azimuth { .. }) {
                for (key, given) in [
                    ("sector", sector.is_some()),
                    ("rate", rate.is_some()),
                    ("initial_angle", initial.is_some()),
                ] {
                    if given {
                        r.problem(
                            format!("{prefix}.{key}"),
                            String::new(),
                            format!("is an azimuth's key, not a {}'s", spec.kind.name()),
                        );
                    }
                }
            }
            for key in ["k_pos", "k_neg", "n_min", "n_max"] {
                let missing = match key {
                    "k_pos" => spec.k_pos.is_nan(),
                    "k_neg" => spec.k_neg.is_nan(),
                    "n_min" => spec.n_min.is_nan(),
                    _ => spec.n_max.is_nan(),
                };
                if missing
                    && !r
                        .problems
                        .iter()
                        .any(|p| p.key == format!("{prefix}.{key}"))
                {
                    r.problem(
                        format!("{prefix}.{key}"),
                        "(missing)".into(),
                        "is required in a [[thruster]] table",
                    );
                }
            }
            let known: Vec<&str> = THRUSTER_KEYS.iter().map(|k| k.0).collect();
            r.unknown(sub, &prefix, &known);
            self.thrusters.push(spec);
        }
    }

    /// Reads the scenario's `[allocation]` table.
    pub(super) fn apply_allocation(&mut self, r: &mut Reader, mut t: Table) {
        let mut spec = AllocationSpec::default();
        let p = ALLOCATION_TABLE;
        match r.string(&mut t, p, "kind").as_deref() {
            Some("pseudo-inverse") | None => spec.kind = AllocationKind::PseudoInverse,
            Some("qp") => spec.kind = AllocationKind::Qp,
            Some(other) => r.problem(
                format!("{p}.kind"),
                format!("{other:?}"),
                ALLOCATION_KIND_RULE,
            ),
        }
        for (i, key) in ["w_X", "w_Y", "w_N"].into_iter().enumerate() {
            if let Some(v) = r.number(&mut t, p, key) {
                spec.weights[i] = v;
            }
        }
        if let Some(v) = r.number(&mut t, p, "epsilon") {
            spec.epsilon = v;
        }
        if let Some(v) = r.number(&mut t, p, "rho") {
            spec.rho = v;
        }
        let known: Vec<&str> = ALLOCATION_KEYS.iter().map(|k| k.0).collect();
        r.unknown(t, p, &known);
        self.allocation = Some(spec);
    }

    /// The vessel's thrusters with the scenario's allocation, when it has thrusters.
    pub fn thruster_set(&self) -> Option<ThrusterSet> {
        (!self.thrusters.is_empty()).then(|| ThrusterSet {
            thrusters: self.thrusters.clone(),
            allocation: self.allocation.unwrap_or_default(),
        })
    }

    /// The generalised-force box the thrusters span, as actuator limits (for the keys that
    /// follow the world: an anti-windup's or the MPC's limits, when not given): `τ_u` between
    /// the sums of each thruster's least and greatest surge, `|τ_r|` up to the lesser of the
    /// sums of its greatest yaw either way. An azimuth counts as a propeller at its initial
    /// angle.
    pub fn thruster_limits(&self) -> Option<ActuatorSpec> {
        if self.thrusters.is_empty() {
            return None;
        }
        let (mut u, mut r) = ([0.0, 0.0], [0.0, 0.0]);
        for t in &self.thrusters {
            let alpha = match t.kind {
                ThrusterKind::Azimuth { initial, .. } => initial,
                _ => 0.0,
            };
            let c = t.column(alpha);
            let ends = [t.f_min(), t.f_max()];
            let x = ends.map(|f| c[0] * f);
            let n = ends.map(|f| c[2] * f);
            u[0] += x[0].min(x[1]);
            u[1] += x[0].max(x[1]);
            r[0] += n[0].min(n[1]);
            r[1] += n[0].max(n[1]);
        }
        let tau_r_max = (-r[0]).min(r[1]);
        Some(ActuatorSpec {
            tau_u_min: u[0].min(0.0),
            tau_u_max: if u[1] > 0.0 { u[1] } else { f64::INFINITY },
            tau_r_max: if tau_r_max > 0.0 {
                tau_r_max
            } else {
                f64::INFINITY
            },
            ..ActuatorSpec::default()
        })
    }

    /// The thrusters' and the allocation's rules (the library's, each under its key and
    /// naming the vessel file), and the scenario's around them: an `[allocation]` needs
    /// thrusters, thrusters take no `[actuator]`, and a thruster that pushes sideways needs
    /// `plant_substeps = 1`. `step` is the controller period (0 when it is itself invalid).
    pub(super) fn thruster_violations(&self, step: f64, out: &mut Vec<Problem>) {
        let place = |rule: String| match &self.vessel.file {
            Some(f) => format!("{rule} (in the vessel file {f})"),
            None => rule,
        };
        if self.thrusters.is_empty() {
            if self.allocation.is_some() {
                out.push(Problem {
                    key: ALLOCATION_TABLE.into(),
                    value: String::new(),
                    rule: "needs a vessel with thrusters ([[thruster]] tables in its vessel file, BOATS §2)".into(),
                });
            }
            return;
        }
        if self.actuator.is_some() {
            out.push(Problem {
                key: "actuator".into(),
                value: String::new(),
                rule: "cannot be given for a vessel with thrusters: its thrusters are its actuators (BOATS §2)".into(),
            });
        }
        if self.plant_substeps > 1 && self.thrusters.iter().any(ThrusterSpec::has_sway) {
            out.push(Problem {
                key: "plant_substeps".into(),
                value: self.plant_substeps.to_string(),
                rule: "must be 1 for a vessel with a tunnel thruster or an azimuth (its sway force is held over the period)".into(),
            });
        }
        let Some(set) = self.thruster_set() else {
            return;
        };
        let already: Vec<String> = out.iter().map(|p| p.key.clone()).collect();
        for (index, v) in set.violations(step.max(f64::MIN_POSITIVE)) {
            let allocation_key =
                ["kind", "w_X", "w_Y", "w_N", "epsilon", "rho"].contains(&v.field.as_str());
            let (key, rule) = match index {
                Some(i) => (
                    thruster_key(self.thrusters.get(i), i, &v.field),
                    place(v.rule),
                ),
                None if allocation_key => (format!("{ALLOCATION_TABLE}.{}", v.field), v.rule),
                None => (format!("vessel.{THRUSTER_TABLE}"), place(v.rule)),
            };
            // A number still unset was reported missing by the reader.
            if v.value.is_nan() && already.iter().any(|k| k.starts_with(&key)) {
                continue;
            }
            if already.contains(&key) {
                continue;
            }
            let value = match v.field.as_str() {
                "name" | "kind" => String::new(),
                _ => number(v.value),
            };
            out.push(Problem { key, value, rule });
        }
    }
}

//! The vessel file's `[crossflow]` table (`[vessel.crossflow]` in a scenario): the hull's
//! strip-theory cross-flow drag of BOATS §1.2, its keys, how it is read and its rules. Its
//! presence puts the term on the plant's vessel; without it the vessel is as before, bit for
//! bit.

use coxswain::params::{Field, Param, Rule};
use coxswain::vessel::{CrossFlowSpec, DragCoefficient, SEA_WATER_DENSITY};
use toml::{Table, Value};

use super::key_kind::Key;
use super::model::Scenario;
use super::problem::{Problem, number};
use super::table_reader::{Reader, shown};

/// The table's name in the vessel file.
pub const TABLE: &str = "crossflow";

/// The key of the drag coefficient (a number or `"hoerner"`, read apart from the number keys).
pub const DRAG_KEY: &str = "C_d";

/// The rule of `crossflow.C_d`.
pub const DRAG_RULE: &str = "must be a number > 0 or \"hoerner\" (BOATS §1.2)";

/// The keys a `[crossflow]` table must give.
const REQUIRED: [&str; 4] = ["L", "B", "T", DRAG_KEY];

/// What `docs/scenario.md` says under `[vessel]` of the cross-flow table, before its keys.
pub const VESSEL_CROSSFLOW_DOC: &str = "\nA hull's cross-flow drag (BOATS §1.2) is a `[crossflow]` table of its file \
(`[vessel.crossflow]`): the dissipative sway and yaw drag of strip theory, summed over 21 \
stations along `L`, with `C_d` a number or `\"hoerner\"` (Hoerner's coefficient of a section of \
beam `B` and draft `T`). `L`, `B`, `T` and `C_d` are required; without the table the vessel has \
no such term. It acts at the velocity through the water, and it is the plant's: the navigation \
filter's and the MPC's nominal models leave it out (docs/world.md, \"Hull cross-flow drag\"; \
`vessels/supply-crossflow.toml` is the supply vessel with it).\n";

/// A number key of the table.
macro_rules! dimension {
    ($key:literal, $unit:literal, $doc:literal, $field:ident, $absent:expr) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: Rule::Positive,
                field: Field::Number {
                    get: |s| s.vessel.spec.crossflow.map_or($absent, |c| c.$field),
                    set: |s, v| s.vessel.spec.crossflow.get_or_insert_with(unset).$field = v,
                },
            },
            vary: None,
        }
    };
}

/// The `[crossflow]` number keys (besides `C_d`, a number or a string).
#[rustfmt::skip]
pub static VESSEL_CROSSFLOW_KEYS: &[Key] = &[
    dimension!("L", "m", "Length the strips cover: 21 stations x_i = −L/2 + i L/20, each of width L/20 (required).", length, f64::NAN),
    dimension!("B", "m", "Beam, for Hoerner's C_d (required).", beam, f64::NAN),
    dimension!("T", "m", "Draft: the depth of each strip (required).", draft, f64::NAN),
    dimension!("rho", "kg/m³", "Water density ρ.", density, SEA_WATER_DENSITY),
];

/// A table being read: every dimension unset (the table's required keys are reported when
/// missing), sea water.
fn unset() -> CrossFlowSpec {
    CrossFlowSpec::new(
        f64::NAN,
        f64::NAN,
        f64::NAN,
        DragCoefficient::Value(f64::NAN),
    )
}

impl Scenario {
    /// Reads the vessel table's `[crossflow]` sub-table out of `t`.
    pub(super) fn apply_crossflow(&mut self, r: &mut Reader, t: &mut Table) {
        if !t.contains_key(TABLE) {
            return;
        }
        let prefix = format!("vessel.{TABLE}");
        let mut sub = r.table(t, "vessel", TABLE);
        let missing: Vec<&str> = REQUIRED
            .into_iter()
            .filter(|k| !sub.contains_key(*k))
            .collect();
        let spec = self.vessel.spec.crossflow.get_or_insert_with(unset);
        match sub.remove(DRAG_KEY) {
            Some(Value::String(s)) if s == "hoerner" => spec.drag = DragCoefficient::Hoerner,
            Some(Value::Float(c)) => spec.drag = DragCoefficient::Value(c),
            Some(Value::Integer(c)) => spec.drag = DragCoefficient::Value(c as f64),
            Some(other) => r.problem(format!("{prefix}.{DRAG_KEY}"), shown(&other), DRAG_RULE),
            None => {}
        }
        let params: Vec<_> = VESSEL_CROSSFLOW_KEYS.iter().map(|k| &k.param).collect();
        r.apply(&mut sub, &prefix, params, self);
        for key in missing {
            r.problem(
                format!("{prefix}.{key}"),
                "(missing)".into(),
                "is required in [crossflow] (L, B, T in m, finite and > 0; C_d a number > 0 or \"hoerner\"; BOATS §1.2)",
            );
        }
        let mut known: Vec<&str> = VESSEL_CROSSFLOW_KEYS.iter().map(|k| k.param.key).collect();
        known.insert(3, DRAG_KEY);
        r.unknown(sub, &prefix, &known);
    }

    /// The table's rules (the library's [`CrossFlowSpec::violations`]: every dimension, `C_d`
    /// and `rho` finite and > 0), each under `vessel.crossflow.<key>` and naming the vessel
    /// file.
    pub(super) fn crossflow_violations(&self, out: &mut Vec<Problem>) {
        let Some(spec) = &self.vessel.spec.crossflow else {
            return;
        };
        for v in spec.violations() {
            let rule = match &self.vessel.file {
                Some(f) => format!("{} (in the vessel file {f})", v.rule),
                None => v.rule,
            };
            out.push(Problem {
                key: format!("vessel.{}", v.field),
                value: number(v.value),
                rule,
            });
        }
    }
}

//! The vessel file's `[force_rao]` table (WORLD §8: a vessel's own force RAOs in MSS's
//! `forceRAO` layout, and optionally its mean drift): its keys, how it is read, and its rules.
//! With it the waves take their first-order loads (and drift, when given) from the table
//! instead of the box approximations of `[hull]` (docs/world.md, "Waves").

use coxswain::environment::rao_table::{ForceRaoTable, GRID_FIELDS};
use coxswain::params::{Field, Param, Rule};
use toml::Table;

use super::key_kind::Key;
use super::model::Scenario;
use super::problem::{Problem, number};
use super::table_reader::Reader;

/// The table's name in the vessel file (`[vessel.force_rao]` in a scenario).
pub const TABLE: &str = "force_rao";

/// What `docs/scenario.md` says under `[vessel]` of the force-RAO table, before its keys.
pub const VESSEL_RAO_DOC: &str = "\nA vessel's own force RAOs (WORLD §8) are a `[force_rao]` table of its file \
(`[vessel.force_rao]`), in MSS's `forceRAO` layout: `frequencies` and `headings`, and per degree \
of freedom a grid of amplitudes and one of phases, one row per frequency and one value per \
heading; optionally the mean drift grids. With it the waves' first-order loads come from the \
table, interpolated linearly in frequency (the end values held beyond it) and heading (real and \
imaginary parts, as MSS does), instead of the box approximation of `[hull]`; the drift comes \
from its drift grids, else from `[hull]`'s box (then required). Conventions and an example: \
docs/world.md, \"Waves\". Every broken rule names its key and exits with code 2.\n";

/// A list key of the table.
macro_rules! list {
    ($key:literal, $unit:literal, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: Rule::Any,
                field: Field::Numbers {
                    len: None,
                    get: |s| {
                        s.vessel_sea
                            .force_rao
                            .as_ref()
                            .map_or_else(Vec::new, |t| t.$field.clone())
                    },
                    set: |s, v| {
                        s.vessel_sea
                            .force_rao
                            .get_or_insert_with(Default::default)
                            .$field = v
                    },
                },
            },
            vary: None,
        }
    };
}

/// A grid key of the table: `$get` and `$set` reach its grid in a [`ForceRaoSpec`].
macro_rules! grid {
    ($key:literal, $unit:literal, $doc:literal, |$t:ident| $place:expr, $optional:tt) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: Rule::Any,
                field: Field::Grid {
                    get: |s| {
                        s.vessel_sea.force_rao.as_ref().map_or_else(Vec::new, |$t| {
                            grid!(@get $place, $optional)
                        })
                    },
                    set: |s, v| {
                        let $t = s.vessel_sea.force_rao.get_or_insert_with(Default::default);
                        grid!(@set $place, v, $optional)
                    },
                },
            },
            vary: None,
        }
    };
    (@get $place:expr, false) => { $place.clone() };
    (@get $place:expr, true) => { $place.clone().unwrap_or_default() };
    (@set $place:expr, $v:ident, false) => { $place = $v };
    (@set $place:expr, $v:ident, true) => { $place = Some($v) };
}

/// The `[force_rao]` keys of a vessel file, in MSS's layout (`vessel.forceRAO.w`,
/// `vessel.headings`, `amp{1,2,6}`, `phase{1,2,6}`; `vessel.driftfrc.amp{1,2}`): every grid one
/// row per frequency, one value per heading.
#[rustfmt::skip]
pub static VESSEL_RAO_KEYS: &[Key] = &[
    list!("frequencies", "rad/s", "Wave frequencies ω of the table's rows: > 0, strictly increasing, at least 2 (MSS forceRAO.w).", frequencies),
    list!("headings", "rad", "Relative wave directions β of the table's columns (the direction the waves travel to relative to the bow: 0 following, π head sea): in [0, 2π), strictly increasing, at least 2; ending at or before π, a half table from 0 to π mirrored by port–starboard symmetry.", headings),
    grid!("surge_amp", "N/m", "Surge force RAO amplitude |F_X| per metre of wave amplitude, ≥ 0.", |t| t.amplitude[0], false),
    grid!("surge_phase", "rad", "Surge force RAO phase ∠F_X: τ_X = A |F_X| cos(Φ + ∠F_X), Φ the wave's phase at the vessel's origin.", |t| t.phase[0], false),
    grid!("sway_amp", "N/m", "Sway force RAO amplitude |F_Y|, ≥ 0.", |t| t.amplitude[1], false),
    grid!("sway_phase", "rad", "Sway force RAO phase ∠F_Y.", |t| t.phase[1], false),
    grid!("yaw_amp", "N·m/m", "Yaw moment RAO amplitude |F_N|, ≥ 0.", |t| t.amplitude[2], false),
    grid!("yaw_phase", "rad", "Yaw moment RAO phase ∠F_N.", |t| t.phase[2], false),
    grid!("surge_drift", "N/m²", "Mean surge drift per unit amplitude squared T_X (optional, with sway_drift; MSS driftfrc.amp{1}); without both, the box drift of [hull].", |t| t.drift[0], true),
    grid!("sway_drift", "N/m²", "Mean sway drift per unit amplitude squared T_Y (optional, with surge_drift).", |t| t.drift[1], true),
];

impl Scenario {
    /// Reads the vessel table's `[force_rao]` sub-table out of `t`.
    pub(super) fn apply_force_rao(&mut self, r: &mut Reader, t: &mut Table) {
        if !t.contains_key(TABLE) {
            return;
        }
        let mut sub = r.table(t, "vessel", TABLE);
        self.vessel_sea
            .force_rao
            .get_or_insert_with(Default::default);
        let prefix = format!("vessel.{TABLE}");
        let params: Vec<_> = VESSEL_RAO_KEYS.iter().map(|k| &k.param).collect();
        r.apply(&mut sub, &prefix, params, self);
        let known: Vec<_> = VESSEL_RAO_KEYS.iter().map(|k| k.param.key).collect();
        r.unknown(sub, &prefix, &known);
    }

    /// The table's rules (every one broken, each naming its key): the library's
    /// ([`ForceRaoSpec::violations`]: finite, monotone frequencies, the heading range, the
    /// grids' shapes, amplitudes ≥ 0, both drift grids or neither).
    pub(super) fn force_rao_violations(&self, out: &mut Vec<Problem>) {
        let Some(spec) = &self.vessel_sea.force_rao else {
            return;
        };
        for v in spec.violations() {
            let value = if v.value.is_nan() && GRID_FIELDS[6..].contains(&v.field.as_str()) {
                "(missing)".into()
            } else {
                number(v.value)
            };
            out.push(Problem {
                key: format!("vessel.{TABLE}.{}", v.field),
                value,
                rule: v.rule,
            });
        }
    }

    /// The vessel's force-RAO table, checked, with the box drift of its hull when the table
    /// has none (a checked scenario's: `None` without the table).
    pub fn force_rao(&self) -> Option<ForceRaoTable> {
        let table = self.vessel_sea.force_rao.as_ref()?.check().ok()?;
        Some(match self.hull() {
            Some(hull) if !table.has_drift() => table.with_box_drift(hull),
            _ => table,
        })
    }

    /// Whether the vessel's RAO table brings its own drift (then `[hull]` is not needed).
    pub(super) fn force_rao_has_drift(&self) -> bool {
        self.vessel_sea
            .force_rao
            .as_ref()
            .is_some_and(|t| t.drift.iter().all(Option::is_some))
    }
}

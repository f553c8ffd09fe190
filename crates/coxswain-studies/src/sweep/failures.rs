//! Why each run failed: the failure columns of `runs.csv` (one definition,
//! [`FAILURE_COLUMNS`]), their cells ([`FailureCells`]: a fault's [`FailureKind`], or
//! `invalid_draw` for a draw that broke a rule) and the counts by kind the summaries show
//! ([`kind_table`]; `summary.md`'s section is [`kind_table_md`], the report's a front end's).

use std::fmt::Write as _;

use coxswain::sim::{FailureKind, SimError};
use serde_json::{Value, json};

use crate::scenario::problem::Problem;

/// The kind of a run whose drawn scenario broke a rule of the scenario file (it was never
/// simulated).
pub const INVALID_DRAW: &str = "invalid_draw";

/// What [`INVALID_DRAW`] means, and what its quantity and value name.
pub const INVALID_DRAW_DOC: &str = "the drawn scenario broke a rule (it was not simulated); the quantity is the first broken rule's key, the value its value when a number.";

/// `runs.csv`'s failure columns, after the metrics: `(name, definition)`. Empty for a
/// completed run.
pub const FAILURE_COLUMNS: [(&str, &str); 4] = [
    (
        "failure_kind",
        "Why the run failed: the first bound or check it tripped, one of the kinds of docs/sweeps.md's \"Why runs fail\".",
    ),
    (
        "failure_quantity",
        "The quantity that tripped it (`v`, `tau_r`, `cos_theta_e`, a channel's name, a broken rule's key).",
    ),
    (
        "failure_value",
        "That quantity's value: the magnitude for a bound it passed; empty when not finite (a non-finite value) or not a number.",
    ),
    (
        "failure_time",
        "The time of the fault (s); empty for an invalid draw.",
    ),
];

/// Every kind a `failure_kind` cell may hold, in the order reports list them: the faults'
/// ([`FailureKind::ALL`]), then [`INVALID_DRAW`].
pub fn kind_names() -> impl Iterator<Item = &'static str> {
    FailureKind::ALL
        .into_iter()
        .map(FailureKind::name)
        .chain([INVALID_DRAW])
}

/// Every kind with its definition, for the docs.
pub fn kind_docs() -> impl Iterator<Item = (&'static str, &'static str)> {
    FailureKind::ALL
        .into_iter()
        .map(|k| (k.name(), k.doc()))
        .chain([(INVALID_DRAW, INVALID_DRAW_DOC)])
}

/// The number of kinds [`kind_names`] lists.
pub fn kind_count() -> usize {
    FailureKind::ALL.len() + 1
}

/// The index of `kind` in [`kind_names`].
fn kind_index(kind: &str) -> Option<usize> {
    kind_names().position(|k| k == kind)
}

/// Why a row's failure cells are not what a sweep writes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CellsError {
    /// Not the four failure columns.
    #[error("wrong number of fields")]
    Fields,
    /// A value or time that is not a number.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// A completed run with a failure cell.
    #[error("a completed run has no failure_kind, quantity, value or time")]
    Completed,
    /// A failed run's kind that is none of [`kind_names`].
    #[error("failure_kind `{0}` is not one of {kinds}", kinds = kind_names().collect::<Vec<_>>().join(", "))]
    Kind(String),
}

/// One row's failure cells: all empty for a completed run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FailureCells {
    /// `failure_kind`: a name of [`kind_names`], or empty.
    pub kind: String,
    /// `failure_quantity`.
    pub quantity: String,
    /// `failure_value` (`None`: empty).
    pub value: Option<f64>,
    /// `failure_time` (s; `None`: empty).
    pub time: Option<f64>,
}

impl FailureCells {
    /// The cells of fault `e` ([`SimError::failure`]).
    pub fn of_fault(e: &SimError) -> Self {
        let f = e.failure();
        Self {
            kind: f.kind.name().into(),
            quantity: f.quantity.into(),
            value: Some(f.value).filter(|x| x.is_finite()),
            time: Some(f.t).filter(|x| x.is_finite()),
        }
    }

    /// The cells of an invalid draw that broke `problems`: the first rule's key and value.
    pub fn of_invalid_draw(problems: &[Problem]) -> Self {
        let first = problems.first();
        Self {
            kind: INVALID_DRAW.into(),
            quantity: first.map(|p| p.key.clone()).unwrap_or_default(),
            value: first
                .and_then(|p| p.value.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite()),
            time: None,
        }
    }

    /// An invalid draw whose broken rule is not known (a part of a checked scenario that
    /// could not be set up).
    pub fn invalid_draw() -> Self {
        Self {
            kind: INVALID_DRAW.into(),
            ..Self::default()
        }
    }

    /// Reads the four fields (as `runs.csv` holds them, unquoted) of a row whose
    /// status is `completed` or not; the problem, when they are not what a sweep writes.
    pub fn parse(fields: &[String], completed: bool) -> Result<Self, CellsError> {
        let [kind, quantity, value, time] = fields else {
            return Err(CellsError::Fields);
        };
        let num = |s: &str| -> Result<Option<f64>, CellsError> {
            if s.is_empty() {
                Ok(None)
            } else {
                s.parse::<f64>()
                    .map(Some)
                    .map_err(|_| CellsError::NotANumber(s.into()))
            }
        };
        let cells = Self {
            kind: kind.clone(),
            quantity: quantity.clone(),
            value: num(value)?,
            time: num(time)?,
        };
        if completed && cells != Self::default() {
            return Err(CellsError::Completed);
        }
        if !completed && kind_index(kind).is_none() {
            return Err(CellsError::Kind(kind.clone()));
        }
        Ok(cells)
    }
}

/// One variant's failed runs counted by kind ([`kind_names`] order).
#[derive(Debug, Clone, PartialEq)]
pub struct KindCounts(pub Vec<usize>);

impl Default for KindCounts {
    fn default() -> Self {
        Self(vec![0; kind_count()])
    }
}

impl KindCounts {
    /// Counts one failed run of `kind` (a kind outside [`kind_names`], which a read-back
    /// `runs.csv` cannot hold, is not counted).
    pub fn add(&mut self, kind: &str) {
        if let Some(i) = kind_index(kind) {
            self.0[i] += 1;
        }
    }

    /// The kinds with at least one run, with their counts.
    pub fn nonzero(&self) -> impl Iterator<Item = (&'static str, usize)> + '_ {
        kind_names()
            .zip(&self.0)
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| (k, *n))
    }

    /// `summary.json`'s `failures_by_kind`: every kind with at least one run.
    pub fn to_json(&self) -> Value {
        let map: serde_json::Map<String, Value> = self
            .nonzero()
            .map(|(k, n)| (k.to_string(), json!(n)))
            .collect();
        Value::Object(map)
    }
}

/// The kinds a [`kind_table`] shows, and per variant its name and counts of them.
pub type KindTable<'a> = (Vec<&'static str>, Vec<(&'a str, Vec<usize>)>);

/// The table of failed runs by variant (rows) and kind (columns, only the kinds that occur),
/// for `summary.md` and the report: the header cells, then per variant its name and counts.
/// `None` when no run failed.
pub fn kind_table<'a>(
    variants: impl Iterator<Item = (&'a str, &'a KindCounts)> + Clone,
) -> Option<KindTable<'a>> {
    let used: Vec<usize> = (0..kind_count())
        .filter(|&i| variants.clone().any(|(_, c)| c.0[i] > 0))
        .collect();
    if used.is_empty() {
        return None;
    }
    let names: Vec<&'static str> = kind_names().collect();
    let head = used.iter().map(|&i| names[i]).collect();
    let rows = variants
        .map(|(v, c)| (v, used.iter().map(|&i| c.0[i]).collect()))
        .collect();
    Some((head, rows))
}

/// `summary.md`'s section "Failures by kind": the [`kind_table`] in Markdown, or nothing.
pub fn kind_table_md<'a>(
    variants: impl Iterator<Item = (&'a str, &'a KindCounts)> + Clone,
) -> String {
    let Some((head, rows)) = kind_table(variants) else {
        return String::new();
    };
    let mut o = String::from(
        "\n## Failures by kind\n\nFailed runs by variant and by the first bound or check they tripped (the `failure_kind` column of runs.csv; docs/sweeps.md, \"Why runs fail\").\n\n| variant |",
    );
    for k in &head {
        let _ = write!(o, " {k} |");
    }
    o.push_str("\n|---|");
    o.push_str(&"---|".repeat(head.len()));
    o.push('\n');
    for (v, counts) in rows {
        let _ = write!(o, "| {v} |");
        for n in counts {
            let _ = write!(o, " {n} |");
        }
        o.push('\n');
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain::sim::Bound;
    use coxswain::vessel::VesselState;

    #[test]
    fn cells_read_back_as_written() {
        let e = SimError::Divergence {
            t: 12.5,
            quantity: Bound::Distance,
            value: 1.5e5,
            bound: 1e5,
            state: VesselState::default(),
        };
        let cells = FailureCells::of_fault(&e);
        assert_eq!(
            (cells.kind.as_str(), cells.quantity.as_str()),
            ("distance", "distance to the desired point")
        );
        assert_eq!((cells.value, cells.time), (Some(1.5e5), Some(12.5)));
        let fields = [
            "distance",
            "distance to the desired point",
            "150000",
            "12.5",
        ]
        .map(String::from);
        assert_eq!(FailureCells::parse(&fields, false), Ok(cells));
    }

    #[test]
    fn a_non_finite_value_is_an_empty_cell() {
        let e = SimError::NonFiniteState {
            t: 3.0,
            state: VesselState {
                r: f64::NAN,
                ..VesselState::default()
            },
        };
        let cells = FailureCells::of_fault(&e);
        assert_eq!(
            (cells.kind.as_str(), cells.quantity.as_str()),
            ("non_finite_state", "r")
        );
        assert_eq!((cells.value, cells.time), (None, Some(3.0)));
    }

    #[test]
    fn an_invalid_draw_names_its_first_rule() {
        let problems = [
            Problem::new("actuator.tau_r_max", "-3", "must be > 0"),
            Problem::new("m11", "x", "must be > 0"),
        ];
        let cells = FailureCells::of_invalid_draw(&problems);
        assert_eq!(
            (
                cells.kind.as_str(),
                cells.quantity.as_str(),
                cells.value,
                cells.time
            ),
            (INVALID_DRAW, "actuator.tau_r_max", Some(-3.0), None)
        );
    }

    #[test]
    fn parse_refuses_what_a_sweep_does_not_write() {
        let f = |v: [&str; 4]| v.map(String::from).to_vec();
        assert!(FailureCells::parse(&f(["", "", "", ""]), true).is_ok());
        assert!(FailureCells::parse(&f(["sway_escape", "v", "101", "3"]), true).is_err());
        assert!(FailureCells::parse(&f(["", "", "", ""]), false).is_err());
        assert!(FailureCells::parse(&f(["sway", "v", "101", "3"]), false).is_err());
        assert!(FailureCells::parse(&f(["sway_escape", "v", "fast", "3"]), false).is_err());
    }

    #[test]
    fn counts_by_kind_in_a_table_of_the_kinds_that_occur() {
        let mut a = KindCounts::default();
        let mut b = KindCounts::default();
        a.add("sway_escape");
        a.add("sway_escape");
        b.add(INVALID_DRAW);
        assert_eq!(a.to_json(), json!({"sway_escape": 2}));
        let md = kind_table_md([("a", &a), ("b", &b)].into_iter());
        assert!(md.contains("| variant | sway_escape | invalid_draw |\n|---|---|---|\n| a | 2 | 0 |\n| b | 0 | 1 |\n"), "{md}");
        let none = KindCounts::default();
        assert_eq!(kind_table_md([("a", &none)].into_iter()), "");
    }
}

//! Named parameters, defined once: key, type, unit, range rule and documentation, read and
//! written through accessor functions.
//!
//! A component (a controller, a reference path, a vessel) lists its parameters as a
//! `&'static [Param<P>]` beside its parameter struct `P`. Everything else derives from that
//! list: a scenario reader sets values by key, the generic range check
//! ([`rule_violations`]) reports every broken rule, and documentation tables are generated
//! from it (defaults are read from `P::default()`). Cross-field rules stay with the component,
//! next to the parameter struct.
//!
//! ```
//! use coxswain::params::{Field, Param, Rule, rule_violations};
//!
//! #[derive(Default)]
//! struct Gains { k: f64 }
//! const GAINS: &[Param<Gains>] = &[Param {
//!     key: "k",
//!     unit: "1",
//!     doc: "A gain.",
//!     rule: Rule::NonNegative,
//!     field: Field::Number { get: |g| g.k, set: |g, v| g.k = v },
//! }];
//! let mut violations = Vec::new();
//! rule_violations(GAINS, &Gains { k: -1.0 }, &mut violations);
//! assert_eq!(violations[0].to_string(), "k = -1: must be finite and >= 0");
//! ```

/// How a parameter is stored and read.
pub enum Field<P: 'static> {
    /// A floating-point number (integers in a file are accepted).
    Number {
        /// Reads the value.
        get: fn(&P) -> f64,
        /// Writes the value.
        set: fn(&mut P, f64),
    },
    /// A whole number.
    Integer {
        /// Reads the value.
        get: fn(&P) -> i64,
        /// Writes the value.
        set: fn(&mut P, i64),
    },
    /// `true` or `false`.
    Flag {
        /// Reads the value.
        get: fn(&P) -> bool,
        /// Writes the value.
        set: fn(&mut P, bool),
    },
    /// A list of numbers, of exactly `len` items when `len` is given.
    Numbers {
        /// The required length, if any.
        len: Option<usize>,
        /// Reads the values.
        get: fn(&P) -> Vec<f64>,
        /// Writes the values (the reader has checked the length).
        set: fn(&mut P, Vec<f64>),
    },
    /// A list of rows of exactly `width` numbers each (a table of data: waypoints `[x, y]`, a
    /// schedule `[t, τ_u, τ_r]`), written in a file as an array of arrays.
    Rows {
        /// The number of values in every row.
        width: usize,
        /// Reads the rows.
        get: fn(&P) -> Vec<Vec<f64>>,
        /// Writes the rows (the reader has checked every row's width).
        set: fn(&mut P, Vec<Vec<f64>>),
    },
    /// A table of numbers by two variables (a force-RAO table: one row per frequency, one
    /// value per heading), written as an array of arrays of numbers; its shape is a rule
    /// between keys, checked with them.
    Grid {
        /// Reads the rows.
        get: fn(&P) -> Vec<Vec<f64>>,
        /// Writes the rows.
        set: fn(&mut P, Vec<Vec<f64>>),
    },
    /// A string.
    Text {
        /// Reads the value.
        get: fn(&P) -> String,
        /// Writes the value.
        set: fn(&mut P, String),
    },
}

impl<P> Field<P> {
    /// The type's name in documentation and errors: `number`, `integer`, `boolean`,
    /// `array of numbers` (with its length), `string`.
    pub fn type_name(&self) -> String {
        match self {
            Self::Number { .. } => "number".into(),
            Self::Integer { .. } => "integer".into(),
            Self::Flag { .. } => "boolean".into(),
            Self::Numbers { len: None, .. } => "array of numbers".into(),
            Self::Numbers { len: Some(n), .. } => format!("array of {n} numbers"),
            Self::Rows { width, .. } => format!("array of rows of {width} numbers"),
            Self::Grid { .. } => "array of rows of numbers".into(),
            Self::Text { .. } => "string".into(),
        }
    }

    /// The value of `p`, as written in a TOML file (shortest round-trip numbers).
    pub fn show(&self, p: &P) -> String {
        match self {
            Self::Number { get, .. } => show_number(get(p)),
            Self::Integer { get, .. } => get(p).to_string(),
            Self::Flag { get, .. } => get(p).to_string(),
            Self::Numbers { get, .. } => {
                let items: Vec<String> = get(p).into_iter().map(show_number).collect();
                format!("[{}]", items.join(", "))
            }
            Self::Rows { get, .. } | Self::Grid { get, .. } => {
                let rows: Vec<String> = get(p)
                    .into_iter()
                    .map(|row| {
                        let items: Vec<String> = row.into_iter().map(show_number).collect();
                        format!("[{}]", items.join(", "))
                    })
                    .collect();
                format!("[{}]", rows.join(", "))
            }
            Self::Text { get, .. } => format!("{:?}", get(p)),
        }
    }
}

/// A number as a TOML file may hold it, exactly (shortest round-trip digits): plain within
/// `[10⁻³, 10⁵)` (`0.02`, `6500`), with an exponent outside (`3.18e6`, `1e-4`), and `inf`,
/// `-inf`, `nan`.
pub fn show_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The range rule of a parameter (of every item, for a list).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// No rule.
    Any,
    /// Finite.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// > 0, `inf` allowed (a bound that may be switched off).
    PositiveOrInf,
    /// Finite and from `min` to `max`, a physical range, with where it comes from.
    Range {
        /// The smallest allowed value.
        min: f64,
        /// The largest allowed value.
        max: f64,
        /// Where the range comes from (a clause: `the largest significant wave height
        /// recorded, 19 m`).
        source: &'static str,
    },
    /// An integer from `min` to `max`.
    IntegerRange {
        /// The smallest allowed value.
        min: i64,
        /// The largest allowed value.
        max: i64,
    },
}

impl Rule {
    /// The rule's text, phrased to follow the key: `must be finite and > 0`.
    pub fn text(&self) -> String {
        match self {
            Self::Any => String::new(),
            Self::Finite => "must be finite".into(),
            Self::Positive => "must be finite and > 0".into(),
            Self::NonNegative => "must be finite and >= 0".into(),
            Self::PositiveOrInf => "must be > 0 (inf for no bound)".into(),
            Self::Range { min, max, source } => {
                format!("must be from {} to {} ({source})", show(*min), show(*max))
            }
            Self::IntegerRange { min, max } => format!("must be an integer from {min} to {max}"),
        }
    }

    /// Whether the number `v` obeys the rule.
    // `!(v > 0.0)` style comparisons are deliberate: a NaN must break the rules.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn admits(&self, v: f64) -> bool {
        match self {
            Self::Any => true,
            Self::Finite => v.is_finite(),
            Self::Positive => v.is_finite() && v > 0.0,
            Self::NonNegative => v.is_finite() && v >= 0.0,
            Self::PositiveOrInf => v > 0.0,
            Self::Range { min, max, .. } => v.is_finite() && v >= *min && v <= *max,
            Self::IntegerRange { min, max } => v >= *min as f64 && v <= *max as f64,
        }
    }
}

/// A number [`Param`] of the field `$field` of struct `$P`:
/// `number_param!(FtOrdclParams, k_u1, "N", Rule::NonNegative, "…")`.
macro_rules! number_param {
    // A key of a parameter group held in field `$outer` of `$P` (the shared virtual controls,
    // the anti-windup keys): `number_param!(FtOrdclParams, guidance.k_z1, …)`.
    ($P:ty, $outer:ident . $field:ident, $unit:expr, $rule:expr, $doc:expr) => {
        $crate::params::Param {
            key: stringify!($field),
            unit: $unit,
            doc: $doc,
            rule: $rule,
            field: $crate::params::Field::Number {
                get: |p: &$P| p.$outer.$field,
                set: |p: &mut $P, v| p.$outer.$field = v,
            },
        }
    };
    ($P:ty, $field:ident, $unit:expr, $rule:expr, $doc:expr) => {
        $crate::params::Param {
            key: stringify!($field),
            unit: $unit,
            doc: $doc,
            rule: $rule,
            field: $crate::params::Field::Number {
                get: |p: &$P| p.$field,
                set: |p: &mut $P, v| p.$field = v,
            },
        }
    };
}
pub(crate) use number_param;

/// One named parameter of a parameter struct `P`.
pub struct Param<P: 'static> {
    /// The key, relative to its table (`k_z1`; a dotted key such as `rbf.width` lives in a
    /// sub-table).
    pub key: &'static str,
    /// The unit (`1` for a pure number, empty where none applies).
    pub unit: &'static str,
    /// One sentence (or two) on what it is, citing the equation.
    pub doc: &'static str,
    /// The range rule.
    pub rule: Rule,
    /// How it is stored.
    pub field: Field<P>,
}

impl<P> Param<P> {
    /// Records a violation of the range rule by the value in `p`, if any.
    pub fn check(&self, p: &P, out: &mut Vec<Violation>) {
        let text = || self.rule.text();
        match &self.field {
            Field::Number { get, .. } => {
                let v = get(p);
                if !self.rule.admits(v) {
                    out.push(Violation::new(self.key, v, text()));
                }
            }
            Field::Integer { get, .. } => {
                let v = get(p) as f64;
                if !self.rule.admits(v) {
                    out.push(Violation::new(self.key, v, text()));
                }
            }
            Field::Numbers { get, .. } => {
                if let Some(&v) = get(p).iter().find(|v| !self.rule.admits(**v)) {
                    out.push(Violation::new(self.key, v, text()));
                }
            }
            Field::Rows { get, .. } | Field::Grid { get, .. } => {
                if let Some(&v) = get(p).iter().flatten().find(|v| !self.rule.admits(**v)) {
                    out.push(Violation::new(self.key, v, text()));
                }
            }
            Field::Flag { .. } | Field::Text { .. } => {}
        }
    }
}

/// Records every range-rule violation of `p` against its parameter list, in list order.
pub fn rule_violations<P>(params: &[Param<P>], p: &P, out: &mut Vec<Violation>) {
    for param in params {
        param.check(p, out);
    }
}

/// The parameter called `key` in `params`.
pub fn find<'a, P>(params: &'a [Param<P>], key: &str) -> Option<&'a Param<P>> {
    params.iter().find(|p| p.key == key)
}

/// A parameter struct with its key definitions, in groups (a group may be shared between
/// components, such as the virtual-control gains of FT-ORDCL and the PID baseline).
pub trait Parameters: Sized + 'static {
    /// The key definitions, group by group, in documentation order.
    const GROUPS: &'static [&'static [Param<Self>]];

    /// Every key definition, in documentation order.
    fn params() -> impl Iterator<Item = &'static Param<Self>> {
        Self::GROUPS.iter().flat_map(|g| g.iter())
    }

    /// The definition of `key`.
    fn param(key: &str) -> Option<&'static Param<Self>> {
        Self::params().find(|p| p.key == key)
    }
}

/// One broken rule of a parameter: which field, its value, and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The parameter's name (as in scenario files, relative to its table).
    pub field: String,
    /// The offending value.
    pub value: f64,
    /// The rule, phrased to follow "must".
    pub rule: String,
}

/// A number for a rule's text: its shortest round-trip form, in exponent form (`1e300`) when
/// plain digits would run long (|v| ≥ 10¹⁶ or below 10⁻⁵), non-finite values as `nan`, `inf`.
pub fn show(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        (if v > 0.0 { "inf" } else { "-inf" }).into()
    } else if v != 0.0 && !(1e-5..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl Violation {
    /// A violation of `rule` by `field = value`.
    pub fn new(field: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value,
            rule: rule.into(),
        }
    }

    /// Records a violation unless `value` is finite and > 0.
    pub fn check_positive(out: &mut Vec<Self>, field: &str, value: f64) {
        if !(value.is_finite() && value > 0.0) {
            out.push(Self::new(field, value, "must be finite and > 0"));
        }
    }

    /// Records a violation unless `value` is finite and ≥ 0.
    pub fn check_non_negative(out: &mut Vec<Self>, field: &str, value: f64) {
        if !(value.is_finite() && value >= 0.0) {
            out.push(Self::new(field, value, "must be finite and >= 0"));
        }
    }

    /// Records a violation unless `value` is finite.
    pub fn check_finite(out: &mut Vec<Self>, field: &str, value: f64) {
        if !value.is_finite() {
            out.push(Self::new(field, value, "must be finite"));
        }
    }
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.rule)
    }
}

/// The violations joined by `; `, for one-line error messages.
pub(crate) fn join_violations(v: &[Violation]) -> String {
    v.iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ")
}

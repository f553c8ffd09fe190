//! The tune file's `objective`: a weighted sum of aggregates of metrics over the training
//! draws, e.g. `mean(iae_z_e)`, `quantile(ss_max_abs_z_e, 0.9) + 0.5 * mean(iae_theta_e)`.
//!
//! ```text
//! objective := term (("+" | "-") term)*
//! term      := [number "*"] aggregate
//! aggregate := ("mean" | "median" | "max" | "min") "(" metric ")"
//!            | "quantile" "(" metric "," number ")"      (0 ≤ p ≤ 1)
//!            | "cvar" "(" metric "," number ")"          (0 < β < 1)
//! metric    := a key of coxswain::metrics::METRICS (docs/outputs.md)
//! ```
//!
//! An aggregate is taken over the runs that completed with the metric defined (a failed run
//! counts through the file's `failure_penalty` instead); one with no such run is `+inf`.

use coxswain::metrics::METRICS;

use crate::sweep::stats::quantile;

/// How one metric is aggregated over the runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Aggregate {
    /// The arithmetic mean (summed in run order).
    Mean,
    /// The median (type-7 quantile 0.5).
    Median,
    /// The largest value.
    Max,
    /// The smallest value.
    Min,
    /// The type-7 quantile `p` (as the sweep statistics compute it).
    Quantile(f64),
    /// The conditional value at risk at level `β` (0 < β < 1): the mean of the worst
    /// `⌈(1 − β) n⌉` of the `n` values (the largest: metrics are costs), the tail beyond the
    /// `β` quantile (Rockafellar and Uryasev's CVaR of the empirical distribution, with the
    /// tail rounded up to whole runs).
    Cvar(f64),
}

/// The CVaR at level `beta` of `values` (sorted here): the mean of the `⌈(1 − β) n⌉` largest.
pub fn cvar(values: &mut [f64], beta: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let tail = (((1.0 - beta) * n as f64).ceil() as usize).clamp(1, n);
    values[n - tail..].iter().sum::<f64>() / tail as f64
}

/// One term `weight · aggregate(metric)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The factor (negative for a subtracted term).
    pub weight: f64,
    /// The aggregate.
    pub aggregate: Aggregate,
    /// The metric's index in [`METRICS`].
    pub metric: usize,
}

/// A parsed objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// The terms, summed.
    pub terms: Vec<Term>,
    /// The text it was parsed from.
    pub text: String,
}

/// Why an objective does not parse: what was expected where (a byte offset).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} at position {at}")]
pub struct ObjectiveError {
    /// What is wrong.
    pub what: String,
    /// The byte offset in the text (0-based).
    pub at: usize,
}

struct Parser<'a> {
    s: &'a str,
    at: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        while self.s[self.at..].starts_with(char::is_whitespace) {
            self.at += 1;
        }
    }

    fn fail<T>(&self, what: impl Into<String>) -> Result<T, ObjectiveError> {
        Err(ObjectiveError {
            what: what.into(),
            at: self.at,
        })
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip();
        if self.s[self.at..].starts_with(c) {
            self.at += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn expect(&mut self, c: char) -> Result<(), ObjectiveError> {
        if self.eat(c) {
            Ok(())
        } else {
            self.fail(format!("expected `{c}`"))
        }
    }

    fn word(&mut self) -> &str {
        self.skip();
        let start = self.at;
        let rest = &self.s[start..];
        let len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        self.at += len;
        &self.s[start..start + len]
    }

    fn number(&mut self) -> Option<f64> {
        self.skip();
        let rest = &self.s[self.at..];
        let len = rest
            .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
            .unwrap_or(rest.len());
        // The longest prefix that is a number (`2e-3` but not the `-` of `2 - mean(…)`).
        let (len, x) = (1..=len)
            .rev()
            .find_map(|l| rest[..l].parse::<f64>().ok().map(|x| (l, x)))?;
        if !x.is_finite() || rest.starts_with(['+', '-']) {
            return None;
        }
        self.at += len;
        Some(x)
    }

    /// The number at the position when it is too large for an `f64` (`1e400` reads as
    /// infinity), as written.
    fn out_of_range(&self) -> Option<&str> {
        let rest = &self.s[self.at..];
        let len = rest
            .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
            .unwrap_or(rest.len());
        (1..=len)
            .rev()
            .find_map(|l| rest[..l].parse::<f64>().ok().map(|x| (l, x)))
            .filter(|(_, x)| x.is_infinite())
            .map(|(l, _)| &rest[..l])
    }

    fn term(&mut self, sign: f64) -> Result<Term, ObjectiveError> {
        self.skip();
        let mut weight = sign;
        if self.s[self.at..].starts_with(|c: char| c.is_ascii_digit() || c == '.') {
            let Some(x) = self.number() else {
                if let Some(text) = self.out_of_range() {
                    return self.fail(format!(
                        "the weight `{text}` is out of range: a weight is a finite number, at \
                         most {:e} in magnitude",
                        f64::MAX
                    ));
                }
                return self.fail("expected a number");
            };
            self.expect('*')?;
            weight *= x;
        }
        let at = self.at;
        let name = self.word().to_string();
        let aggregate = match name.as_str() {
            "mean" => Aggregate::Mean,
            "median" => Aggregate::Median,
            "max" => Aggregate::Max,
            "min" => Aggregate::Min,
            "quantile" => Aggregate::Quantile(0.0),
            "cvar" => Aggregate::Cvar(0.0),
            "" => {
                return self.fail("expected an aggregate (mean, median, max, min, quantile, cvar)");
            }
            other => {
                self.at = at;
                return self.fail(format!(
                    "unknown aggregate `{other}` (expected mean, median, max, min, quantile or cvar)"
                ));
            }
        };
        self.expect('(')?;
        let at = self.at;
        let key = self.word().to_string();
        let Some(metric) = METRICS.iter().position(|d| d.key == key) else {
            self.at = at;
            self.skip();
            let keys: Vec<&str> = METRICS.iter().map(|d| d.key).collect();
            return self.fail(format!(
                "unknown metric `{key}` (expected one of: {})",
                keys.join(", ")
            ));
        };
        let aggregate = match aggregate {
            Aggregate::Quantile(_) => {
                self.expect(',')?;
                match self.number() {
                    Some(p) if (0.0..=1.0).contains(&p) => Aggregate::Quantile(p),
                    _ => return self.fail("expected a quantile p with 0 <= p <= 1"),
                }
            }
            Aggregate::Cvar(_) => {
                self.expect(',')?;
                match self.number() {
                    Some(b) if b > 0.0 && b < 1.0 => Aggregate::Cvar(b),
                    _ => {
                        return self.fail(
                            "expected a CVaR level with 0 < level < 1 (0.9: the mean of the worst 10 %)",
                        );
                    }
                }
            }
            other => other,
        };
        self.expect(')')?;
        Ok(Term {
            weight,
            aggregate,
            metric,
        })
    }
}

impl Objective {
    /// Parses `text` (the grammar above).
    pub fn parse(text: &str) -> Result<Self, ObjectiveError> {
        let mut p = Parser { s: text, at: 0 };
        let mut terms = vec![p.term(1.0)?];
        loop {
            p.skip();
            if p.at == text.len() {
                break;
            }
            let sign = if p.eat('+') {
                1.0
            } else if p.eat('-') {
                -1.0
            } else {
                return p.fail("expected `+`, `-` or the end");
            };
            terms.push(p.term(sign)?);
        }
        Ok(Self {
            terms,
            text: text.into(),
        })
    }

    /// The objective's value: each term over `values(metric)` (the values of the runs that
    /// completed with the metric defined, in run order), plus `penalty · failures`.
    pub fn value(
        &self,
        mut values: impl FnMut(usize) -> Vec<f64>,
        failures: usize,
        penalty: f64,
    ) -> f64 {
        let mut total = 0.0;
        for t in &self.terms {
            let mut v = values(t.metric);
            if v.is_empty() {
                return f64::INFINITY;
            }
            let a = match t.aggregate {
                Aggregate::Mean => v.iter().sum::<f64>() / v.len() as f64,
                Aggregate::Max => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                Aggregate::Min => v.iter().copied().fold(f64::INFINITY, f64::min),
                Aggregate::Median | Aggregate::Quantile(_) => {
                    v.sort_by(f64::total_cmp);
                    let p = match t.aggregate {
                        Aggregate::Quantile(p) => p,
                        _ => 0.5,
                    };
                    quantile(&v, p)
                }
                Aggregate::Cvar(beta) => cvar(&mut v, beta),
            };
            total += t.weight * a;
        }
        total + penalty * failures as f64
    }

    /// The objective's value over weighted runs (stratified training draws,
    /// [`super::strata`]): each term over `values(metric)` (each completed run's value and
    /// weight), the aggregates those of the weighted empirical distribution (mean, quantile,
    /// CVaR; max and min as unweighted), plus `penalty · failures` (`failures` a weighted
    /// count, the failures an unweighted sample at that rate would show).
    pub fn weighted_value(
        &self,
        mut values: impl FnMut(usize) -> Vec<(f64, f64)>,
        failures: f64,
        penalty: f64,
    ) -> f64 {
        use super::strata::{weighted_cvar, weighted_mean, weighted_quantile};
        let mut total = 0.0;
        for t in &self.terms {
            let mut v = values(t.metric);
            if v.is_empty() {
                return f64::INFINITY;
            }
            let a = match t.aggregate {
                Aggregate::Mean => weighted_mean(&v),
                Aggregate::Max => v.iter().map(|x| x.0).fold(f64::NEG_INFINITY, f64::max),
                Aggregate::Min => v.iter().map(|x| x.0).fold(f64::INFINITY, f64::min),
                Aggregate::Median => weighted_quantile(&mut v, 0.5),
                Aggregate::Quantile(p) => weighted_quantile(&mut v, p),
                Aggregate::Cvar(beta) => weighted_cvar(&mut v, beta),
            };
            total += t.weight * a;
        }
        total + penalty * failures
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn index(key: &str) -> usize {
        METRICS.iter().position(|d| d.key == key).unwrap()
    }

    #[test]
    fn parses_weighted_sums_of_aggregates() {
        let o = Objective::parse(
            "quantile(ss_max_abs_z_e, 0.9) + 0.5*mean(iae_z_e) - 2e-3 * max(iae_theta_e)",
        )
        .unwrap();
        assert_eq!(
            o.terms,
            vec![
                Term {
                    weight: 1.0,
                    aggregate: Aggregate::Quantile(0.9),
                    metric: index("ss_max_abs_z_e")
                },
                Term {
                    weight: 0.5,
                    aggregate: Aggregate::Mean,
                    metric: index("iae_z_e")
                },
                Term {
                    weight: -2e-3,
                    aggregate: Aggregate::Max,
                    metric: index("iae_theta_e")
                },
            ]
        );
        assert_eq!(
            Objective::parse(" median( iae_z_e ) ").unwrap().terms[0].aggregate,
            Aggregate::Median
        );
    }

    #[test]
    fn names_what_is_wrong_and_where() {
        let e = Objective::parse("mean(iae_zz)").unwrap_err();
        assert!(e.what.starts_with("unknown metric `iae_zz`"), "{e}");
        assert_eq!(e.at, 5);
        assert!(
            Objective::parse("avg(iae_z_e)")
                .unwrap_err()
                .what
                .contains("unknown aggregate `avg`")
        );
        assert!(
            Objective::parse("quantile(iae_z_e, 1.5)")
                .unwrap_err()
                .what
                .contains("0 <= p <= 1")
        );
        assert!(
            Objective::parse("quantile(iae_z_e)")
                .unwrap_err()
                .what
                .contains("`,`")
        );
        assert!(
            Objective::parse("mean(iae_z_e) mean(iae_z_e)")
                .unwrap_err()
                .what
                .contains("`+`")
        );
        assert!(Objective::parse("").is_err());
        assert!(
            Objective::parse("2 mean(iae_z_e)")
                .unwrap_err()
                .what
                .contains("`*`")
        );
    }

    /// Values 1, 2, 3, 4: mean 2.5, median 2.5, type-7 quantile 0.9 = 3 + 0.7 = 3.7, max 4;
    /// with 2 failures at penalty 10, +20.
    #[test]
    fn evaluates_aggregates_and_the_penalty() {
        let v = |_: usize| vec![4.0, 1.0, 3.0, 2.0];
        let f = |s: &str| Objective::parse(s).unwrap().value(v, 2, 10.0);
        assert_eq!(f("mean(iae_z_e)"), 22.5);
        assert_eq!(f("median(iae_z_e)"), 22.5);
        assert!((f("quantile(iae_z_e, 0.9)") - 23.7).abs() < 1e-12);
        assert_eq!(f("max(iae_z_e) - 0.5 * min(iae_z_e)"), 23.5);
        // CVaR 0.5 of 4 values: the mean of the worst ⌈0.5 · 4⌉ = 2, (3 + 4) / 2; at 0.9 the
        // worst ⌈0.4⌉ = 1, 4; at 0.6 the worst ⌈1.6⌉ = 2 again.
        assert_eq!(f("cvar(iae_z_e, 0.5)"), 23.5);
        assert_eq!(f("cvar(iae_z_e, 0.9)"), 24.0);
        assert_eq!(f("cvar(iae_z_e, 0.6)"), 23.5);
        for bad in ["cvar(iae_z_e, 1)", "cvar(iae_z_e, 0)", "cvar(iae_z_e, 1.5)"] {
            let e = Objective::parse(bad).unwrap_err();
            assert!(e.what.contains("0 < level < 1"), "{bad}: {e}");
        }
        let none = Objective::parse("mean(iae_z_e)")
            .unwrap()
            .value(|_| vec![], 4, 1.0);
        assert_eq!(none, f64::INFINITY);
    }
}

//! A scenario's problems: one line each, naming the file, the key, the value and the rule.

use std::fmt;

/// One problem of a scenario: the key (dotted path), the value as written, and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted key path, e.g. `controller.k_z1`; empty for the whole file.
    pub key: String,
    /// The offending value, as written or computed.
    pub value: String,
    /// The rule broken.
    pub rule: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.rule)
        } else if self.value.is_empty() {
            write!(f, "key `{}`: {}", self.key, self.rule)
        } else {
            write!(f, "key `{}` = {}: {}", self.key, self.value, self.rule)
        }
    }
}

/// A number as a message shows it: the shortest form that reads back as the same `f64`, in
/// exponent form (`1e300`, `2.5e-7`) when plain digits would run long (|v| ≥ 10¹⁶ or below
/// 10⁻⁵), and the non-finite values spelt as TOML spells them: `nan`, `inf`, `-inf`.
pub fn number(v: f64) -> String {
    coxswain::params::show(v)
}

/// `count` and `noun`, in the plural unless `count` is 1: `1 row`, `0 rows`, `3 rows`.
pub fn plural(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}

/// Every problem of one scenario file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The file, as named on the command line.
    pub file: String,
    /// The problems, in file order, at least one.
    pub problems: Vec<Problem>,
}

impl fmt::Display for ScenarioError {
    /// One line per problem, each prefixed with the file.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{}: {p}", self.file)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_non_finite_values_spelt_once() {
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(5e299), "5e299");
        assert_eq!(number(-2.5e-7), "-2.5e-7");
        assert_eq!(number(0.01), "0.01");
        assert_eq!(number(300.0), "300");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(f64::NAN), "nan");
        assert_eq!(number(f64::NEG_INFINITY), "-inf");
        // Round trip: what is shown reads back as the same number.
        for v in [1e300, 0.1 + 0.2, 1.0 / 3.0, 123456.789, 3e-9] {
            assert_eq!(number(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(plural(1, "row"), "1 row");
        assert_eq!(plural(0, "row"), "0 rows");
        assert_eq!(plural(2, "row"), "2 rows");
    }
}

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

impl Problem {
    /// The problem of `key` (dotted) = `value` (as written) breaking `rule`.
    pub fn new(key: &str, value: impl Into<String>, rule: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            value: value.into(),
            rule: rule.into(),
        }
    }
}

impl fmt::Display for Problem {
    /// The key and the value shortened by [`shorten`], so that a line stays a line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let key = shorten(&self.key);
        if self.key.is_empty() {
            write!(f, "{}", self.rule)
        } else if self.value.is_empty() {
            write!(f, "key `{key}`: {}", self.rule)
        } else {
            write!(f, "key `{key}` = {}: {}", shorten(&self.value), self.rule)
        }
    }
}

/// The longest text [`shorten`] shows whole (characters).
pub const SHORTEN_ABOVE: usize = 64;

/// `text` as a message quotes it: whole up to [`SHORTEN_ABOVE`] characters, else its first 40
/// and last 16 characters around `…` and its length, `aaaa…aaaa (10000 characters)`, so that a
/// pasted blob or a runaway key cannot flood a terminal or a log.
pub fn shorten(text: &str) -> std::borrow::Cow<'_, str> {
    let count = text.chars().count();
    if count <= SHORTEN_ABOVE {
        return std::borrow::Cow::Borrowed(text);
    }
    let head: String = text.chars().take(40).collect();
    let tail: String = text.chars().skip(count - 16).collect();
    std::borrow::Cow::Owned(format!("{head}…{tail} ({count} characters)"))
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
    fn long_keys_and_values_are_quoted_shortened_with_their_length() {
        let key = format!("k{}", "a".repeat(9_999));
        let value = format!("\"{}z\"", "x".repeat(9_997));
        let p = Problem {
            key: key.clone(),
            value,
            rule: "unknown key".into(),
        };
        let line = p.to_string();
        // 40 + 1 + 16 characters of each, their lengths, the rule: well under one screen line
        // of 200 characters each.
        assert!(line.chars().count() < 200, "{line}");
        assert!(
            line.starts_with(&format!("key `k{}…", "a".repeat(39))),
            "{line}"
        );
        assert!(line.contains("(10000 characters)"), "{line}");
        assert!(line.contains("xz\" (10000 characters)"), "{line}");
        assert!(line.ends_with(": unknown key"), "{line}");
        // At the limit a text is shown whole.
        let whole = "b".repeat(SHORTEN_ABOVE);
        assert_eq!(shorten(&whole), whole.as_str());
        // Characters, not bytes: multi-byte text is cut on character boundaries.
        let wide = "é".repeat(100);
        assert!(shorten(&wide).starts_with(&"é".repeat(40)));
    }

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

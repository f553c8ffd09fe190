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

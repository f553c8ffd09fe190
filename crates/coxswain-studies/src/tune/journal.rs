//! The tune journal, `OUT/tune.journal`: what makes `coxswain tune --resume` continue to the
//! same result, byte for byte. Its first line names the study (hash, parameters, population,
//! budget); then one line per evaluation, exactly its `history.csv` line (index, generation,
//! the parameters, objective, failures), each generation appended and `fsync`ed at once.
//!
//! Resuming replays the optimizer: the candidates are asked again (the optimizer is seeded and
//! its state depends on nothing but the objective values told), each is checked against the
//! journal's parameters, written as shortest round-trip decimals, and the journaled objective
//! is told instead of running the candidate again. An incomplete generation is dropped and
//! evaluated anew. The journal is removed once every output is written. The file's mechanics
//! (header, whole lines, `fsync`, the cut line) are [`crate::journal`]'s, shared with the
//! sweep's progress log.

use std::path::Path;

use crate::journal::OpenError;

/// The journal's name inside the output directory.
pub const JOURNAL: &str = "tune.journal";

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The evaluation's index (0-based, in the order asked).
    pub index: usize,
    /// The optimizer's generation.
    pub generation: usize,
    /// The parameter values, in the tune file's order.
    pub values: Vec<f64>,
    /// The objective (`inf` when no training run completed with a metric the objective
    /// needs).
    pub objective: f64,
    /// Failed training runs.
    pub failures: usize,
}

/// A number as the journal and `history.csv` write it: the shortest decimal that reads back
/// as the same `f64` (`inf` for infinity).
pub fn number(x: f64) -> String {
    format!("{x:?}")
}

impl Evaluation {
    /// The `history.csv` line (without the newline).
    pub fn line(&self) -> String {
        let mut s = format!("{},{}", self.index, self.generation);
        for v in &self.values {
            s.push(',');
            s.push_str(&number(*v));
        }
        s.push_str(&format!(",{},{}", number(self.objective), self.failures));
        s
    }

    fn parse(text: &str, n: usize) -> Option<Self> {
        let cells: Vec<&str> = text.split(',').collect();
        if cells.len() != n + 4 {
            return None;
        }
        let values: Option<Vec<f64>> = cells[2..2 + n].iter().map(|c| c.parse().ok()).collect();
        Some(Self {
            index: cells[0].parse().ok()?,
            generation: cells[1].parse().ok()?,
            values: values?,
            objective: cells[n + 2].parse().ok()?,
            failures: cells[n + 3].parse().ok()?,
        })
    }
}

/// Why the journal cannot be continued.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// A journal is there and neither `--resume` nor `--fresh` was given.
    #[error(
        "{path}: a partial tune is in this directory: --resume continues it, --fresh discards it"
    )]
    Exists {
        /// The journal.
        path: String,
    },
    /// The journal belongs to another study.
    #[error(
        "{path}: the journal of another tune file (`{found}`, expected `{expected}`): resume it with its own file, or discard it with --fresh"
    )]
    Mismatch {
        /// The journal.
        path: String,
        /// Its first line.
        found: String,
        /// The line this study writes.
        expected: String,
    },
    /// A line is not what this study writes.
    #[error("{path}: line {line}: {what}: the journal is damaged; discard it with --fresh")]
    Damaged {
        /// The journal.
        path: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// Reading or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The journal.
        path: String,
        /// The error.
        source: std::io::Error,
    },
}

/// An open journal.
pub struct Journal {
    journal: crate::journal::Journal,
    /// The byte length after each recorded evaluation (to drop an incomplete generation).
    ends: Vec<u64>,
}

impl Journal {
    /// Opens the journal in `dir` whose first line is `header` (starting one when absent or
    /// with `fresh`), with `n` parameters; returns it with the evaluations recorded.
    pub fn open(
        dir: &Path,
        header: &str,
        n: usize,
        resume: bool,
        fresh: bool,
    ) -> Result<(Self, Vec<Evaluation>), JournalError> {
        let path = dir.join(JOURNAL);
        let shown = path.display().to_string();
        if !fresh && !resume && path.exists() {
            return Err(JournalError::Exists { path: shown });
        }
        let mut found = Vec::new();
        let mut ends = Vec::new();
        let journal = crate::journal::Journal::open(path, header, fresh, "tune journal", {
            |_, text, end| {
                let e = Evaluation::parse(text, n)
                    .filter(|e| e.index == found.len())
                    .ok_or_else(|| format!("expected evaluation {}", found.len()))?;
                found.push(e);
                ends.push(end);
                Ok::<_, String>(())
            }
        })
        .map_err(|e| match e {
            OpenError::Mismatch { found } => JournalError::Mismatch {
                path: shown.clone(),
                found,
                expected: header.into(),
            },
            OpenError::Record { line, error } => JournalError::Damaged {
                path: shown.clone(),
                line,
                what: error,
            },
            OpenError::Io(source) => JournalError::Io {
                path: shown.clone(),
                source,
            },
        })?;
        Ok((Self { journal, ends }, found))
    }

    /// Keeps the first `n` recorded evaluations only.
    pub fn truncate(&mut self, n: usize) -> std::io::Result<()> {
        let len = if n == 0 {
            self.journal.header_len()
        } else {
            self.ends[n - 1]
        };
        self.ends.truncate(n);
        self.journal.truncate(len)
    }

    /// Appends one generation's evaluations and syncs them to disk.
    pub fn append(&mut self, evaluations: &[Evaluation]) -> std::io::Result<()> {
        let mut text = String::new();
        for e in evaluations {
            text.push_str(&e.line());
            text.push('\n');
        }
        self.journal.append(&text)?;
        // What `truncate` needs: the end of each evaluation appended.
        let mut end = self.journal.len() - text.len() as u64;
        for line in text.split_inclusive('\n') {
            end += line.len() as u64;
            self.ends.push(end);
        }
        Ok(())
    }

    /// The journal file.
    pub fn path(&self) -> &Path {
        self.journal.path()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_reads_back_bit_for_bit() {
        let e = Evaluation {
            index: 7,
            generation: 1,
            values: vec![0.1 + 0.2, 1e-7, 12345.678],
            objective: f64::INFINITY,
            failures: 3,
        };
        let back = Evaluation::parse(&e.line(), 3).unwrap();
        assert_eq!(back, e);
        for (a, b) in back.values.iter().zip(&e.values) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert!(Evaluation::parse("1,2,3", 3).is_none());
    }
}

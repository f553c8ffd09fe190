//! The tune journal, `OUT/tune.journal`: what makes `coxswain tune --resume` continue to the
//! same result, byte for byte. Its first line names the study (hash, parameters, population,
//! budget); then one line per evaluation, exactly its `history.csv` line (index, generation,
//! the parameters, objective, failures), each generation appended and `fsync`ed at once.
//!
//! Resuming replays the optimizer: the candidates are asked again (the optimizer is seeded and
//! its state depends on nothing but the objective values told), each is checked against the
//! journal's parameters, written as shortest round-trip decimals, and the journaled objective
//! is told instead of running the candidate again. An incomplete generation is dropped and
//! evaluated anew. The journal is removed once every output is written.

use std::fs::{File, OpenOptions};
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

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
    file: File,
    path: PathBuf,
    /// The byte length after each recorded evaluation (to drop an incomplete generation).
    ends: Vec<u64>,
    header_len: u64,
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
        let io = |source| JournalError::Io {
            path: shown.clone(),
            source,
        };
        if fresh {
            match std::fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io(e)),
                _ => {}
            }
        }
        let mut found = Vec::new();
        let mut ends = Vec::new();
        let mut keep = 0u64;
        let mut header_len = 0u64;
        match File::open(&path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(io(e)),
            Ok(f) => {
                if !resume {
                    return Err(JournalError::Exists { path: shown });
                }
                let mut r = BufReader::new(f);
                let mut line = String::new();
                let mut number = 0usize;
                loop {
                    line.clear();
                    let len =
                        crate::bounded::read_line(&mut r, &mut line, "tune journal").map_err(io)?;
                    if len == 0 || !line.ends_with('\n') {
                        break; // the end, or a line cut short: dropped
                    }
                    number += 1;
                    let text = &line[..line.len() - 1];
                    keep += len as u64;
                    if number == 1 {
                        if text != header {
                            return Err(JournalError::Mismatch {
                                path: shown,
                                found: text.into(),
                                expected: header.into(),
                            });
                        }
                        header_len = keep;
                        continue;
                    }
                    let e = Evaluation::parse(text, n)
                        .filter(|e| e.index == found.len())
                        .ok_or_else(|| JournalError::Damaged {
                            path: shown.clone(),
                            line: number,
                            what: format!("expected evaluation {}", found.len()),
                        })?;
                    found.push(e);
                    ends.push(keep);
                }
            }
        }
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io)?;
        if header_len == 0 {
            file.set_len(0).map_err(io)?;
            file.write_all(format!("{header}\n").as_bytes())
                .and_then(|()| file.sync_data())
                .map_err(io)?;
            header_len = header.len() as u64 + 1;
            found.clear();
            ends.clear();
        } else {
            file.set_len(keep).map_err(io)?;
        }
        Ok((
            Self {
                file,
                path,
                ends,
                header_len,
            },
            found,
        ))
    }

    /// Keeps the first `n` recorded evaluations only.
    pub fn truncate(&mut self, n: usize) -> std::io::Result<()> {
        let len = if n == 0 {
            self.header_len
        } else {
            self.ends[n - 1]
        };
        self.ends.truncate(n);
        self.file.set_len(len)?;
        self.file.sync_data()
    }

    /// Appends one generation's evaluations and syncs them to disk.
    pub fn append(&mut self, evaluations: &[Evaluation]) -> std::io::Result<()> {
        let mut text = String::new();
        for e in evaluations {
            text.push_str(&e.line());
            text.push('\n');
        }
        self.file.write_all(text.as_bytes())?;
        self.file.sync_data()
    }

    /// The journal file.
    pub fn path(&self) -> &Path {
        &self.path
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

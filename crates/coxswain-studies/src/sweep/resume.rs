//! The progress log of a sweep or shard, `OUT/progress.log`: what makes a sweep resumable
//! after any death (SIGKILL, a node's crash, Slurm's `--requeue`). Its first line names the
//! sweep (hash, shard, runs, variants); then one line per completed run, in run order: that
//! run's `runs.csv` rows (one per variant) joined by a tab. Lines are appended and the file
//! is `fsync`ed after each batch (at most one `fsync` per written batch: runs that complete
//! while the previous batch is being synced go in the next one), so a line in the log is a
//! finished run. Started again on the same directory, the sweep checks the first line, drops
//! an incomplete last line, and continues after the last recorded run; `--fresh` deletes the
//! log first. The log is removed once every output is written. The file's mechanics (header,
//! whole lines, `fsync`, the cut line) are [`crate::journal`]'s, shared with the tune journal.

use std::path::Path;

use super::table::{Manifest, MergeError, Row, parse_rows, runs_csv_line};
use crate::journal::{Journal, OpenError};

/// The log's name inside the output directory.
pub const PROGRESS_LOG: &str = "progress.log";

/// An open progress log.
pub struct ProgressLog {
    journal: Journal,
    /// Runs recorded.
    pub done: usize,
}

/// The first line: which sweep and shard the log belongs to.
fn header(m: &Manifest) -> String {
    format!(
        "coxswain sweep progress: hash {} shard {}/{} runs {} variants {} vary {}",
        m.hash,
        m.shard_index,
        m.shard_count,
        m.runs,
        m.variants.join(","),
        m.vary.join(",")
    )
}

/// Why a progress log cannot be continued.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// The log belongs to another sweep or shard.
    #[error(
        "{path}: a partial result of another sweep or shard (`{found}`, expected `{expected}`): resume it with its own sweep file and --shard, or discard it with --fresh"
    )]
    Mismatch {
        /// The log.
        path: String,
        /// Its first line.
        found: String,
        /// The first line this sweep would write.
        expected: String,
    },
    /// A line is not what this sweep writes.
    #[error("{path}: line {line}: {what}: the log is damaged; discard it with --fresh")]
    Damaged {
        /// The log.
        path: String,
        /// The line number (1-based).
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// Reading or writing the log failed.
    #[error("{path}: {source}")]
    Io {
        /// The log.
        path: String,
        /// The error.
        source: std::io::Error,
    },
}

impl ProgressLog {
    /// Opens (or, with `fresh` or when absent, starts) the log of manifest `m` in `dir`;
    /// every recorded line must parse as rows of `m`, and an incomplete last line is dropped.
    pub fn open(dir: &Path, m: &Manifest, fresh: bool) -> Result<Self, ResumeError> {
        let path = dir.join(PROGRESS_LOG);
        let shown = path.display().to_string();
        let expected = header(m);
        let mut done = 0usize;
        let journal = Journal::open(path, &expected, fresh, "progress log", |number, text, _| {
            parse_rows(m, text.split('\t'), number, &shown)?;
            done += 1;
            Ok::<_, MergeError>(())
        })
        .map_err(|e| match e {
            OpenError::Mismatch { found } => ResumeError::Mismatch {
                path: shown.clone(),
                found,
                expected,
            },
            OpenError::Record { line, error } => ResumeError::Damaged {
                path: shown.clone(),
                line,
                what: error.to_string(),
            },
            OpenError::Io(source) => ResumeError::Io {
                path: shown.clone(),
                source,
            },
        })?;
        Ok(Self { journal, done })
    }

    /// The log's line for one run's rows.
    pub fn line(m: &Manifest, rows: &[Row]) -> String {
        let mut line = rows
            .iter()
            .map(|r| runs_csv_line(m, r))
            .collect::<Vec<_>>()
            .join("\t");
        line.push('\n');
        line
    }

    /// Appends `lines` (whole lines of [`ProgressLog::line`]) and syncs them to disk.
    pub fn append(&mut self, lines: &str, runs: usize) -> std::io::Result<()> {
        self.journal.append(lines)?;
        self.done += runs;
        Ok(())
    }

    /// The log file.
    pub fn path(&self) -> &Path {
        self.journal.path()
    }

    /// Calls `f` on every recorded run's rows, in order (a fresh read of the file).
    pub fn for_each_run(
        &self,
        m: &Manifest,
        mut f: impl FnMut(Vec<Row>) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        let shown = self.path().display().to_string();
        self.journal.for_each_record("progress log", |text| {
            f(parse_rows(m, text.split('\t'), 0, &shown)?)
        })
    }
}

//! The resumable journal every long study keeps in its output directory: a sweep's (and an
//! envelope's) `progress.log` ([`crate::sweep::resume`]) and a tune's `tune.journal`
//! ([`crate::tune::journal`]) are both this file with their own header and record lines.
//!
//! The file is a header line naming the study, then one line per finished record, appended in
//! whole lines and `fsync`ed at each append: a line in the journal is a finished record, and
//! after any death (SIGKILL, a node's crash, Slurm's `--requeue`) the file ends in whole records
//! and at most one line cut short. Opening it again checks the header, hands each complete
//! record line to the study's parser, drops an incomplete last line, and appends after the last
//! record; `fresh` deletes the file first. What a record means, and every message a user sees
//! about it, stay with the study: this module knows lines and bytes only.

use std::fs::{File, OpenOptions};
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};

/// Why a journal could not be opened, with the study's own record error `E`.
#[derive(Debug)]
pub enum OpenError<E> {
    /// The first line is not the header this study writes.
    Mismatch {
        /// The first line found.
        found: String,
    },
    /// A complete record line was refused by the study's parser.
    Record {
        /// The line number (1-based; the header is line 1).
        line: usize,
        /// The parser's error.
        error: E,
    },
    /// Reading, truncating or writing the file failed.
    Io(std::io::Error),
}

/// An open journal, positioned after its last complete record.
#[derive(Debug)]
pub struct Journal {
    file: File,
    path: PathBuf,
    len: u64,
    header_len: u64,
}

impl Journal {
    /// Opens the journal at `path` whose first line must be `header`, or starts it (writing and
    /// syncing the header) when it is absent, when `fresh` is set (the file is deleted first),
    /// or when not even its header line is complete. Each complete record line is passed to
    /// `record` with its line number and the file's byte length up to and including it, in
    /// order; an error there stops the opening. `what` names the file in a line-length error
    /// ([`crate::bounded::read_line`]).
    pub fn open<E>(
        path: PathBuf,
        header: &str,
        fresh: bool,
        what: &str,
        mut record: impl FnMut(usize, &str, u64) -> Result<(), E>,
    ) -> Result<Self, OpenError<E>> {
        if fresh {
            match std::fs::remove_file(&path) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(OpenError::Io(e));
                }
                _ => {}
            }
        }
        let mut keep = 0u64;
        let mut header_len = 0u64;
        match File::open(&path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(OpenError::Io(e)),
            Ok(f) => {
                let mut r = BufReader::new(f);
                let mut line = String::new();
                let mut number = 0usize;
                loop {
                    let n = crate::bounded::read_line(&mut r, &mut line, what)
                        .map_err(OpenError::Io)?;
                    if n == 0 || !line.ends_with('\n') {
                        break; // the end, or a line cut short by a death: dropped
                    }
                    number += 1;
                    keep += n as u64;
                    let text = &line[..line.len() - 1];
                    if number == 1 {
                        if text != header {
                            return Err(OpenError::Mismatch { found: text.into() });
                        }
                        header_len = keep;
                    } else {
                        record(number, text, keep).map_err(|error| OpenError::Record {
                            line: number,
                            error,
                        })?;
                    }
                }
            }
        }
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(OpenError::Io)?;
        if header_len == 0 {
            file.set_len(0).map_err(OpenError::Io)?;
            file.write_all(format!("{header}\n").as_bytes())
                .and_then(|()| file.sync_data())
                .map_err(OpenError::Io)?;
            header_len = header.len() as u64 + 1;
            keep = header_len;
        } else {
            // Drop an incomplete last line before appending.
            file.set_len(keep).map_err(OpenError::Io)?;
        }
        Ok(Self {
            file,
            path,
            len: keep,
            header_len,
        })
    }

    /// Appends `lines` (whole lines, each ending in `\n`) and syncs them to disk.
    pub fn append(&mut self, lines: &str) -> std::io::Result<()> {
        self.file.write_all(lines.as_bytes())?;
        self.file.sync_data()?;
        self.len += lines.len() as u64;
        Ok(())
    }

    /// Cuts the file back to `len` bytes (a record end [`Journal::open`] reported, or
    /// [`Journal::header_len`]) and syncs it.
    pub fn truncate(&mut self, len: u64) -> std::io::Result<()> {
        self.file.set_len(len)?;
        self.file.sync_data()?;
        self.len = len;
        Ok(())
    }

    /// The file's length in bytes: its header and every complete record.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the journal holds no record yet (only its header).
    pub fn is_empty(&self) -> bool {
        self.len == self.header_len
    }

    /// The length of the header line, newline included: where the first record starts.
    pub fn header_len(&self) -> u64 {
        self.header_len
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Calls `f` on every record line (without its newline), in order, from a fresh read of the
    /// file.
    pub fn for_each_record(
        &self,
        what: &str,
        mut f: impl FnMut(&str) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        let mut r = BufReader::with_capacity(1 << 16, File::open(&self.path)?);
        let mut line = String::new();
        crate::bounded::read_line(&mut r, &mut line, what)?;
        loop {
            if crate::bounded::read_line(&mut r, &mut line, what)? == 0 {
                return Ok(());
            }
            f(line.trim_end_matches('\n'))?;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Opens `path` with header `h`, collecting the records and their ends.
    fn open(path: &Path, h: &str, fresh: bool) -> (Journal, Vec<(String, u64)>) {
        let mut seen = Vec::new();
        let j = Journal::open(path.to_path_buf(), h, fresh, "test journal", |_, t, end| {
            seen.push((t.to_string(), end));
            Ok::<_, ()>(())
        })
        .unwrap();
        (j, seen)
    }

    #[test]
    fn records_survive_a_reopen_and_a_cut_line_is_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j");
        let (mut j, seen) = open(&path, "head", false);
        assert!(seen.is_empty() && j.is_empty());
        // "head\n" is 5 bytes.
        assert_eq!((j.len(), j.header_len()), (5, 5));
        j.append("a\nbb\n").unwrap();
        assert_eq!(j.len(), 10);
        drop(j);
        // A death in the middle of a write leaves a line without its newline.
        std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap()
            .write_all(b"cu")
            .unwrap();
        let (mut j, seen) = open(&path, "head", false);
        assert_eq!(seen, [("a".to_string(), 7), ("bb".to_string(), 10)]);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "head\na\nbb\n");
        j.truncate(seen[0].1).unwrap();
        let mut lines = Vec::new();
        j.for_each_record("test journal", |t| {
            lines.push(t.to_string());
            Ok(())
        })
        .unwrap();
        assert_eq!(lines, ["a"]);
    }

    #[test]
    fn another_header_is_refused_and_fresh_starts_over() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j");
        open(&path, "one", false).0.append("x\n").unwrap();
        let e = Journal::open(path.clone(), "two", false, "t", |_, _, _| Ok::<_, ()>(()));
        assert!(matches!(e, Err(OpenError::Mismatch { found }) if found == "one"));
        let (j, seen) = open(&path, "two", true);
        assert!(seen.is_empty() && j.is_empty());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two\n");
    }

    #[test]
    fn a_refused_record_names_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j");
        open(&path, "h", false).0.append("ok\nbad\n").unwrap();
        let e = Journal::open(path, "h", false, "t", |_, t, _| {
            if t == "bad" { Err("no") } else { Ok(()) }
        });
        assert!(matches!(
            e,
            Err(OpenError::Record {
                line: 3,
                error: "no"
            })
        ));
    }
}

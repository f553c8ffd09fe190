//! `coxswain merge`, streamed: the shards' `runs.csv` files are checked in one pass (every
//! problem named) and then read again together, row by row in `(run, variant)` order, by a
//! k-way merge. Nothing of a shard is held but its current row, so memory is independent of
//! the number of runs (a byte per `(run, variant)` counts the rows seen, for the duplicate and
//! missing checks).

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::table::{Manifest, MergeError, Row, parse_rows};

/// One problem with one shard file, a line naming it.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Problem(String);

/// Shards that passed every check, ready to be read in run order.
#[derive(Debug)]
pub struct Shards {
    /// The merged sweep's manifest (shard `0/1`).
    pub manifest: Manifest,
    /// Each shard's `runs.csv`.
    files: Vec<PathBuf>,
}

/// One shard's `runs.csv` being read: its data lines, parsed one at a time.
struct Reader {
    file: String,
    reader: BufReader<File>,
    /// The line number of the next line (the header is line 1).
    next_line: usize,
}

impl Reader {
    fn open(path: &Path) -> Result<Self, Problem> {
        let file = path.display().to_string();
        let f = File::open(path).map_err(|e| Problem(format!("{file}: cannot read: {e}")))?;
        Ok(Self {
            file,
            reader: BufReader::with_capacity(1 << 16, f),
            next_line: 1,
        })
    }

    /// The header line, checked against `m`'s.
    fn header(&mut self, m: &Manifest) -> Result<(), Problem> {
        let header = self.next_text()?.unwrap_or_default();
        if header != m.header() {
            return Err(Problem(format!(
                "{}: the header does not match the manifest's (expected `{}`)",
                self.file,
                m.header()
            )));
        }
        Ok(())
    }

    fn next_text(&mut self) -> Result<Option<String>, Problem> {
        let mut line = String::new();
        let n =
            crate::bounded::read_line(&mut self.reader, &mut line, "runs.csv").map_err(|e| {
                Problem(format!(
                    "{}: line {}: cannot read: {e}",
                    self.file, self.next_line
                ))
            })?;
        self.next_line += 1;
        if n == 0 {
            return Ok(None);
        }
        // The line without its ending (`\n` or `\r\n`), as `BufRead::lines` gives it.
        if line.ends_with('\n') {
            line.pop();
            if line.ends_with('\r') {
                line.pop();
            }
        }
        Ok(Some(line))
    }

    /// The next data row, parsed.
    fn next_row(&mut self, m: &Manifest) -> Result<Option<Row>, Problem> {
        let number = self.next_line;
        let Some(line) = self.next_text()? else {
            return Ok(None);
        };
        let mut rows = parse_rows(m, std::iter::once(line.as_str()), number, &self.file)
            .map_err(|e| Problem(e.to_string()))?;
        Ok(rows.pop())
    }
}

fn read_manifest(dir: &Path) -> Result<Manifest, Problem> {
    let path = dir.join("manifest.json");
    let text = crate::bounded::read_text(&path, crate::bounded::TOML_LIMIT, "manifest")
        .map_err(|e| Problem(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str::<Value>(&text)
        .ok()
        .as_ref()
        .and_then(Manifest::from_json)
        .ok_or_else(|| Problem(format!("{}: not a sweep manifest", path.display())))
}

/// Checks the shards in `dirs`: one sweep's manifests, well-formed `runs.csv` files with rows
/// in `(run, variant)` order, every `(run, variant)` of the sweep exactly once. Reads each file
/// once, a line at a time; every problem is listed.
pub fn check(dirs: &[PathBuf]) -> Result<Shards, MergeError> {
    let mut problems = Vec::new();
    let mut first: Option<Manifest> = None;
    let mut shards = Vec::new();
    // The (folder, I, N) of each shard accepted so far.
    let mut splits: Vec<(PathBuf, usize, usize)> = Vec::new();
    for dir in dirs {
        let m = match read_manifest(dir) {
            Ok(m) => m,
            Err(e) => {
                problems.push(e.0);
                continue;
            }
        };
        if let Some(f) = &first {
            if f.hash != m.hash || f.vary != m.vary || f.variants != m.variants || f.runs != m.runs
            {
                problems.push(format!(
                    "{}: from a different sweep (hash {} of {} vs hash {} of {}): every shard must come from the same sweep file, base scenario and coxswain version",
                    dir.join("manifest.json").display(),
                    m.hash,
                    m.sweep_file,
                    f.hash,
                    f.sweep_file
                ));
                continue;
            }
        } else {
            first = Some(m.clone());
        }
        if let Some(line) = split_problem(&splits, dir, &m) {
            // One line says it all: the rows' duplicates or gaps follow from it.
            problems.push(line);
            return Err(MergeError { lines: problems });
        }
        splits.push((dir.clone(), m.shard_index, m.shard_count));
        shards.push(dir.join("runs.csv"));
    }
    let Some(mut m) = first else {
        return Err(MergeError { lines: problems });
    };
    let nv = m.variants.len();
    // How often each (run, variant) was seen (saturating at 255).
    let mut seen = vec![0u8; m.runs.saturating_mul(nv)];
    for path in &shards {
        if let Err(e) = scan(path, &m, &mut seen) {
            problems.push(e.0);
        }
    }
    let (mut missing, mut repeated) = (0usize, 0usize);
    let (mut shown, mut shown_repeated) = (Vec::new(), Vec::new());
    let mut most = 0u8;
    for (i, &n) in seen.iter().enumerate() {
        let (run, variant) = (i / nv, &m.variants[i % nv]);
        if n == 0 {
            missing += 1;
            if shown.len() < 10 {
                shown.push(format!("{run}/{variant}"));
            }
        } else if n > 1 {
            repeated += 1;
            most = most.max(n);
            if shown_repeated.len() < 10 {
                shown_repeated.push(format!("{run}/{variant}"));
            }
        }
    }
    if repeated > 0 {
        let times = if most == u8::MAX {
            "255 or more".to_owned()
        } else {
            most.to_string()
        };
        problems.push(format!(
            "{repeated} (run/variant) present more than once (up to {times} times), e.g. {}: \
             merge each run of the sweep once",
            shown_repeated.join(", ")
        ));
    }
    if missing > 0 {
        problems.push(format!(
            "{missing} (run/variant) missing, e.g. {}: merge every shard of the sweep",
            shown.join(", ")
        ));
    }
    if !problems.is_empty() {
        return Err(MergeError { lines: problems });
    }
    m.shard_index = 0;
    m.shard_count = 1;
    Ok(Shards {
        manifest: m,
        files: shards,
    })
}

/// The one line that says `dir` (shard `m.shard_index`/`m.shard_count`) does not belong with
/// the shards `splits` already accepted: a split into a different number of shards, or a shard
/// given twice (the same folder, or a copy of the same `--shard I/N`).
fn split_problem(splits: &[(PathBuf, usize, usize)], dir: &Path, m: &Manifest) -> Option<String> {
    let (i, n) = (m.shard_index, m.shard_count);
    if let Some((other, oi, on)) = splits.iter().find(|s| s.2 != n) {
        return Some(format!(
            "{}: shard {i}/{n}, but {} is shard {oi}/{on}: shards of different N (--shard I/N) \
             split the runs differently; merge the N shards of one split",
            dir.display(),
            other.display()
        ));
    }
    let (other, ..) = splits.iter().find(|s| s.1 == i)?;
    let what = if other == dir {
        "the same folder given twice".to_owned()
    } else {
        format!("{} is shard {i}/{n} too", other.display())
    };
    Some(format!(
        "{}: shard {i}/{n} given twice ({what}); merge each of the {n} shards once",
        dir.display()
    ))
}

/// One pass over a shard's `runs.csv`: header, rows, order, membership (counted in `seen`).
/// The first problem of the file, one line.
fn scan(path: &Path, m: &Manifest, seen: &mut [u8]) -> Result<(), Problem> {
    let nv = m.variants.len();
    let mut reader = Reader::open(path)?;
    reader.header(m)?;
    let mut last: Option<(usize, usize)> = None;
    while let Some(row) = reader.next_row(m)? {
        let Some(v) = m.variants.iter().position(|v| *v == row.variant) else {
            return Err(not_in_sweep(m, &row));
        };
        if row.run >= m.runs {
            return Err(not_in_sweep(m, &row));
        }
        let key = (row.run, v);
        if last.is_some_and(|l| l >= key) {
            return Err(Problem(format!(
                "{}: line {}: run {} variant {} is out of (run, variant) order",
                reader.file,
                reader.next_line - 1,
                row.run,
                row.variant
            )));
        }
        last = Some(key);
        let slot = &mut seen[row.run * nv + v];
        *slot = slot.saturating_add(1);
    }
    Ok(())
}

fn not_in_sweep(m: &Manifest, row: &Row) -> Problem {
    Problem(format!(
        "run {} variant {}: not part of the sweep ({} runs, variants {})",
        row.run,
        row.variant,
        m.runs,
        m.variants.join(", ")
    ))
}

impl Shards {
    /// Calls `sink` on every row of every shard, in `(run, variant)` order, holding one row
    /// per shard.
    pub fn for_each_row(
        &self,
        sink: &mut dyn FnMut(Row) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        let m = &self.manifest;
        let order = |row: &Row| {
            let v = m.variants.iter().position(|v| *v == row.variant);
            (row.run, v.unwrap_or(usize::MAX))
        };
        let mut readers = Vec::with_capacity(self.files.len());
        let mut heads: Vec<Option<Row>> = Vec::with_capacity(self.files.len());
        let mut heap = BinaryHeap::new();
        for path in &self.files {
            let mut r = Reader::open(path).map_err(anyhow::Error::new)?;
            r.header(m).map_err(anyhow::Error::new)?;
            let head = r.next_row(m).map_err(anyhow::Error::new)?;
            if let Some(row) = &head {
                heap.push(Reverse((order(row), readers.len())));
            }
            readers.push(r);
            heads.push(head);
        }
        while let Some(Reverse((_, i))) = heap.pop() {
            let row = heads[i].take().expect("a queued shard has a current row");
            let next = readers[i].next_row(m).map_err(anyhow::Error::new)?;
            if let Some(r) = &next {
                heap.push(Reverse((order(r), i)));
            }
            heads[i] = next;
            sink(row)?;
        }
        Ok(())
    }
}

//! The sweep's tables: `runs.csv` rows (written and read back byte for byte), `manifest.json`,
//! and the merge of shard outputs. The statistics computed from them are in
//! [`stats`](super::stats).

use std::fmt::Write as _;
use std::path::PathBuf;

use coxswain::metrics::METRICS;
use serde_json::{Value, json};

use crate::output::push_float;
use crate::runner::RunOutcome;

// The plots name the statistics they draw from this module.
pub use super::stats::{
    MAIN_METRICS, Summary, fmt_num, median_p5_p95, metric_index, metric_info, metric_info_at,
    stats_cells,
};

/// One `(run, variant)` result: a line of `runs.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The run index.
    pub run: usize,
    /// The variant name.
    pub variant: String,
    /// The drawn values, in the manifest's `vary` order.
    pub draws: Vec<f64>,
    /// Empty for a completed run; the fault (or the broken rule of an invalid draw) otherwise.
    pub error: String,
    /// Steps completed.
    pub steps: usize,
    /// The 16 metrics in [`METRICS`] order; all `None` for a failed run.
    pub metrics: Vec<Option<f64>>,
}

impl Row {
    /// A row for a run that could not be done or failed before its end.
    pub fn failed(run: usize, variant: String, draws: Vec<f64>, error: String) -> Self {
        Self {
            run,
            variant,
            draws,
            // One line of runs.csv, one field of the progress log's tab-joined line.
            error: error.replace(['\n', '\r', '\t'], " "),
            steps: 0,
            metrics: vec![None; METRICS.len()],
        }
    }

    /// The row of a finished simulation (metrics are kept only when it completed).
    pub fn from_outcome(run: usize, variant: String, draws: Vec<f64>, o: &RunOutcome) -> Self {
        match &o.error {
            Some(e) => Self {
                steps: o.steps,
                ..Self::failed(run, variant, draws, e.to_string())
            },
            None => Self {
                run,
                variant,
                draws,
                error: String::new(),
                steps: o.steps,
                metrics: o
                    .metrics
                    .entries()
                    .map(|(_, v)| v.filter(|x| x.is_finite()))
                    .collect(),
            },
        }
    }

    /// Whether the run completed.
    pub fn completed(&self) -> bool {
        self.error.is_empty()
    }

    /// `completed` or `failed`.
    pub fn status(&self) -> &'static str {
        if self.completed() {
            "completed"
        } else {
            "failed"
        }
    }
}

/// What identifies a sweep and a shard of it (`manifest.json`).
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The sweep's name.
    pub sweep: String,
    /// The sweep file as named on the command line.
    pub sweep_file: String,
    /// The base scenario file.
    pub base_file: String,
    /// Hash of the coxswain version, the sweep file text and the base scenario text.
    pub hash: String,
    /// Runs of the whole sweep.
    pub runs: usize,
    /// The seed.
    pub seed: u64,
    /// The varied keys, in drawing order (the draw columns of `runs.csv`).
    pub vary: Vec<String>,
    /// The variant names, in order.
    pub variants: Vec<String>,
    /// This shard's index `I` (runs with `index % N == I`).
    pub shard_index: usize,
    /// The shard count `N` (1 for a whole sweep).
    pub shard_count: usize,
}

impl Manifest {
    /// The JSON form.
    pub fn to_json(&self) -> Value {
        json!({
            "sweep": self.sweep,
            "sweep_file": self.sweep_file,
            "base_file": self.base_file,
            "hash": self.hash,
            "runs": self.runs,
            "seed": self.seed,
            "vary": self.vary,
            "variants": self.variants,
            "shard": {"index": self.shard_index, "count": self.shard_count},
            "coxswain_version": env!("CARGO_PKG_VERSION"),
        })
    }

    /// Reads the JSON form.
    pub fn from_json(v: &Value) -> Option<Self> {
        let s = |k: &str| v.get(k)?.as_str().map(String::from);
        let list = |k: &str| -> Option<Vec<String>> {
            v.get(k)?
                .as_array()?
                .iter()
                .map(|x| x.as_str().map(String::from))
                .collect()
        };
        let shard = v.get("shard")?;
        Some(Self {
            sweep: s("sweep")?,
            sweep_file: s("sweep_file")?,
            base_file: s("base_file")?,
            hash: s("hash")?,
            runs: v.get("runs")?.as_u64()? as usize,
            seed: v.get("seed")?.as_u64()?,
            vary: list("vary")?,
            variants: list("variants")?,
            shard_index: shard.get("index")?.as_u64()? as usize,
            shard_count: shard.get("count")?.as_u64()? as usize,
        })
    }

    /// The `runs.csv` header.
    pub fn header(&self) -> String {
        let mut cols: Vec<&str> = vec!["run", "variant"];
        cols.extend(self.vary.iter().map(String::as_str));
        cols.extend(["status", "error", "steps"]);
        cols.extend(METRICS.iter().map(|d| d.key));
        cols.join(",")
    }
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The whole `runs.csv` text: the header, then `rows` as given.
pub fn runs_csv(m: &Manifest, rows: &[Row]) -> String {
    let mut out = m.header();
    out.push('\n');
    for r in rows {
        push_row(&mut out, r);
        out.push('\n');
    }
    out
}

/// One `runs.csv` line of `r` (without its newline).
pub fn runs_csv_line(_m: &Manifest, r: &Row) -> String {
    let mut out = String::new();
    push_row(&mut out, r);
    out
}

fn push_row(out: &mut String, r: &Row) {
    let mut buf = zmij::Buffer::new();
    write!(out, "{},{}", r.run, quote(&r.variant)).expect("writing to a String");
    for &d in &r.draws {
        out.push(',');
        push_float(out, &mut buf, d);
    }
    write!(out, ",{},{},{}", r.status(), quote(&r.error), r.steps).expect("writing to a String");
    for v in &r.metrics {
        out.push(',');
        if let Some(x) = v {
            push_float(out, &mut buf, *x);
        }
    }
}

/// Splits one CSV line (fields may be double-quoted, `""` inside quotes is a quote).
fn split_csv(line: &str) -> Vec<String> {
    let mut fields = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (false, '"') => quoted = true,
            (false, ',') => fields.push(std::mem::take(&mut cur)),
            (_, c) => cur.push(c),
        }
    }
    fields.push(cur);
    fields
}

/// Why shard outputs cannot be merged (or a `runs.csv` read back): every problem, one line
/// each. Displayed as those lines joined by `\n`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .lines.join("\n"))]
pub struct MergeError {
    /// The problems, in the order the shards were given, then the missing or repeated runs.
    pub lines: Vec<String>,
}

impl MergeError {
    fn line(line: String) -> Self {
        Self { lines: vec![line] }
    }
}

/// Parses `runs.csv` text written for manifest `m`; `file` names it in errors (the first
/// problem found, one line).
pub fn parse_runs_csv(m: &Manifest, text: &str, file: &str) -> Result<Vec<Row>, MergeError> {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    if header != m.header() {
        return Err(MergeError::line(format!(
            "{file}: the header does not match the manifest's (expected `{}`)",
            m.header()
        )));
    }
    parse_rows(m, lines, 2, file)
}

/// Parses `runs.csv` data lines (the first being line `first` of `file`, for errors).
pub fn parse_rows<'a>(
    m: &Manifest,
    lines: impl Iterator<Item = &'a str>,
    first: usize,
    file: &str,
) -> Result<Vec<Row>, MergeError> {
    let nd = m.vary.len();
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let bad = |what: &str| MergeError::line(format!("{file}: line {}: {what}", i + first));
        let f = split_csv(line);
        if f.len() != 2 + nd + 3 + 16 {
            return Err(bad("wrong number of fields"));
        }
        let num = |s: &str| -> Result<Option<f64>, MergeError> {
            if s.is_empty() {
                Ok(None)
            } else {
                s.parse::<f64>()
                    .map(Some)
                    .map_err(|_| bad(&format!("`{s}` is not a number")))
            }
        };
        let run = f[0].parse().map_err(|_| bad("bad run index"))?;
        let mut draws = Vec::with_capacity(nd);
        for s in &f[2..2 + nd] {
            draws.push(num(s)?.unwrap_or(f64::NAN));
        }
        let status = &f[2 + nd];
        let error = f[3 + nd].clone();
        if (status == "completed") != error.is_empty()
            || !matches!(status.as_str(), "completed" | "failed")
        {
            return Err(bad(
                "status must be `completed` with no error or `failed` with one",
            ));
        }
        let steps = f[4 + nd].parse().map_err(|_| bad("bad steps"))?;
        let mut metrics = vec![None; METRICS.len()];
        for (slot, s) in metrics.iter_mut().zip(&f[5 + nd..]) {
            *slot = num(s)?;
        }
        rows.push(Row {
            run,
            variant: f[1].clone(),
            draws,
            error,
            steps,
            metrics,
        });
    }
    Ok(rows)
}

/// Reads shard directories and combines them into the rows one machine would have written.
/// Fails (one line per problem) when the shards come from different sweeps, or a run is
/// missing or present twice.
pub fn merge(dirs: &[PathBuf]) -> Result<(Manifest, Vec<Row>), MergeError> {
    let mut problems = Vec::new();
    let mut first: Option<Manifest> = None;
    let mut rows = Vec::new();
    for dir in dirs {
        let mpath = dir.join("manifest.json");
        let m = match std::fs::read_to_string(&mpath) {
            Err(e) => {
                problems.push(format!("{}: cannot read: {e}", mpath.display()));
                continue;
            }
            Ok(t) => match serde_json::from_str::<Value>(&t)
                .ok()
                .as_ref()
                .and_then(Manifest::from_json)
            {
                Some(m) => m,
                None => {
                    problems.push(format!("{}: not a sweep manifest", mpath.display()));
                    continue;
                }
            },
        };
        if let Some(f) = &first {
            if f.hash != m.hash || f.vary != m.vary || f.variants != m.variants || f.runs != m.runs
            {
                problems.push(format!(
                    "{}: from a different sweep (hash {} of {} vs hash {} of {}): every shard must come from the same sweep file, base scenario and coxswain version",
                    mpath.display(),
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
        let cpath = dir.join("runs.csv");
        match std::fs::read_to_string(&cpath) {
            Err(e) => problems.push(format!("{}: cannot read: {e}", cpath.display())),
            Ok(t) => match parse_runs_csv(&m, &t, &cpath.display().to_string()) {
                Ok(r) => rows.extend(r),
                Err(e) => problems.extend(e.lines),
            },
        }
    }
    let Some(mut m) = first else {
        return Err(MergeError { lines: problems });
    };
    let nv = m.variants.len();
    let vidx = |name: &str| m.variants.iter().position(|v| v == name);
    let mut seen = vec![vec![0usize; nv]; m.runs];
    for r in &rows {
        match vidx(&r.variant) {
            Some(i) if r.run < m.runs => seen[r.run][i] += 1,
            _ => problems.push(format!(
                "run {} variant {}: not part of the sweep ({} runs, variants {})",
                r.run,
                r.variant,
                m.runs,
                m.variants.join(", ")
            )),
        }
    }
    let mut missing = Vec::new();
    for (run, per) in seen.iter().enumerate() {
        for (i, &n) in per.iter().enumerate() {
            if n == 0 {
                missing.push(format!("{run}/{}", m.variants[i]));
            } else if n > 1 {
                problems.push(format!(
                    "run {run} variant {}: present {n} times",
                    m.variants[i]
                ));
            }
        }
    }
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(10).map(String::as_str).collect();
        problems.push(format!(
            "{} (run/variant) missing, e.g. {}: merge every shard of the sweep",
            missing.len(),
            shown.join(", ")
        ));
    }
    if !problems.is_empty() {
        return Err(MergeError { lines: problems });
    }
    rows.sort_by_key(|r| (r.run, vidx(&r.variant)));
    m.shard_index = 0;
    m.shard_count = 1;
    Ok((m, rows))
}

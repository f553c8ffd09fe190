//! The sweep's tables: `runs.csv` rows (written and read back byte for byte), `manifest.json`,
//! and the merge of shard outputs. The statistics computed from them are in
//! [`stats`](super::stats).

use std::fmt::Write as _;

use coxswain::metrics::METRICS;
use serde_json::{Value, json};

use super::failures::{FAILURE_COLUMNS, FailureCells};
use crate::output::push_float;
use crate::runner::RunOutcome;
use crate::scenario::problem::Problem;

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
    /// Why it failed (empty for a completed run).
    pub failure: FailureCells,
}

impl Row {
    /// A row for a run that could not be done (kind `invalid_draw`, its rule unknown; a
    /// fault's row is [`Row::from_outcome`]'s, a broken rule's [`Row::invalid_draw`]'s).
    pub fn failed(run: usize, variant: String, draws: Vec<f64>, error: String) -> Self {
        Self {
            run,
            variant,
            draws,
            // One line of runs.csv, one field of the progress log's tab-joined line.
            error: error.replace(['\n', '\r', '\t'], " "),
            steps: 0,
            metrics: vec![None; METRICS.len()],
            failure: FailureCells::invalid_draw(),
        }
    }

    /// The row of a draw that broke `problems` (kind `invalid_draw`, naming the first rule),
    /// with the message `error`.
    pub fn invalid_draw(
        run: usize,
        variant: String,
        draws: Vec<f64>,
        error: String,
        problems: &[Problem],
    ) -> Self {
        Self {
            failure: FailureCells::of_invalid_draw(problems),
            ..Self::failed(run, variant, draws, error)
        }
    }

    /// The row of a finished simulation (metrics are kept only when it completed).
    pub fn from_outcome(run: usize, variant: String, draws: Vec<f64>, o: &RunOutcome) -> Self {
        match &o.error {
            Some(e) => Self {
                steps: o.steps,
                failure: FailureCells::of_fault(e),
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
                failure: FailureCells::default(),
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

/// The quantile bins of each varied key's failure rate without a `bins` key in the sweep
/// file.
pub const DEFAULT_BINS: usize = 5;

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
    /// The baseline variant (the sweep file's `baseline`, default the first).
    pub baseline: String,
    /// Whether every pair of variants is compared (`pairs = "all"`, `--all-pairs`).
    pub all_pairs: bool,
    /// The seeds, one per replicate (one for a sweep that is not replicated); run `k` is
    /// drawn with seed `seeds[k / runs_per_seed]` on stream `k % runs_per_seed`.
    pub seeds: Vec<u64>,
    /// Runs per seed (`runs` when not replicated).
    pub runs_per_seed: usize,
    /// The quantile bins of each varied key's failure rate (the sweep file's `bins`).
    pub bins: usize,
}

impl Manifest {
    /// Whether the study has more than one seed (then `runs.csv` has a `seed` column).
    pub fn replicated(&self) -> bool {
        self.seeds.len() > 1
    }

    /// The seed run `run` is drawn with.
    pub fn seed_of(&self, run: usize) -> u64 {
        self.seeds[(run / self.runs_per_seed.max(1)).min(self.seeds.len() - 1)]
    }

    /// The baseline's index among the variants (0 when it is not one: never, once checked).
    pub fn baseline_index(&self) -> usize {
        self.variants
            .iter()
            .position(|v| *v == self.baseline)
            .unwrap_or(0)
    }

    /// The JSON form: the keys of every sweep, then `baseline` when it is not the first
    /// variant, `pairs = "all"` when every pair is compared, and `seeds` with
    /// `runs_per_seed` when replicated, and `bins` when not the default (absent otherwise,
    /// so that a sweep without them writes what it always wrote).
    pub fn to_json(&self) -> Value {
        let mut v = self.base_json();
        let o = v.as_object_mut().expect("an object");
        if self.variants.first() != Some(&self.baseline) {
            o.insert("baseline".into(), json!(self.baseline));
        }
        if self.all_pairs {
            o.insert("pairs".into(), json!("all"));
        }
        if self.replicated() {
            o.insert("seeds".into(), json!(self.seeds));
            o.insert("runs_per_seed".into(), json!(self.runs_per_seed));
        }
        if self.bins != DEFAULT_BINS {
            o.insert("bins".into(), json!(self.bins));
        }
        v
    }

    fn base_json(&self) -> Value {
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
        let variants = list("variants")?;
        let runs = v.get("runs")?.as_u64()? as usize;
        let seed = v.get("seed")?.as_u64()?;
        let seeds = match v.get("seeds") {
            None => vec![seed],
            Some(s) => s
                .as_array()?
                .iter()
                .map(Value::as_u64)
                .collect::<Option<Vec<u64>>>()?,
        };
        let runs_per_seed = match v.get("runs_per_seed") {
            None => runs,
            Some(n) => n.as_u64()? as usize,
        };
        Some(Self {
            sweep: s("sweep")?,
            sweep_file: s("sweep_file")?,
            base_file: s("base_file")?,
            hash: s("hash")?,
            runs,
            seed,
            vary: list("vary")?,
            baseline: s("baseline")
                .or_else(|| variants.first().cloned())
                .unwrap_or_default(),
            all_pairs: v.get("pairs").and_then(Value::as_str) == Some("all"),
            variants,
            shard_index: shard.get("index")?.as_u64()? as usize,
            shard_count: shard.get("count")?.as_u64()? as usize,
            seeds,
            runs_per_seed,
            bins: match v.get("bins") {
                None => DEFAULT_BINS,
                Some(b) => b.as_u64().filter(|&b| b >= 1)? as usize,
            },
        })
    }

    /// The `runs.csv` header.
    pub fn header(&self) -> String {
        let mut cols: Vec<&str> = vec!["run"];
        if self.replicated() {
            cols.push("seed");
        }
        cols.push("variant");
        cols.extend(self.vary.iter().map(String::as_str));
        cols.extend(["status", "error", "steps"]);
        cols.extend(METRICS.iter().map(|d| d.key));
        cols.extend(FAILURE_COLUMNS.map(|(name, _)| name));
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
        push_row(&mut out, m, r);
        out.push('\n');
    }
    out
}

/// One `runs.csv` line of `r` (without its newline).
pub fn runs_csv_line(m: &Manifest, r: &Row) -> String {
    let mut out = String::new();
    push_row(&mut out, m, r);
    out
}

fn push_row(out: &mut String, m: &Manifest, r: &Row) {
    let mut buf = zmij::Buffer::new();
    if m.replicated() {
        write!(out, "{},{},{}", r.run, m.seed_of(r.run), quote(&r.variant))
    } else {
        write!(out, "{},{}", r.run, quote(&r.variant))
    }
    .expect("writing to a String");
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
    let f = &r.failure;
    write!(out, ",{},{},", f.kind, quote(&f.quantity)).expect("writing to a String");
    if let Some(x) = f.value {
        push_float(out, &mut buf, x);
    }
    out.push(',');
    if let Some(x) = f.time {
        push_float(out, &mut buf, x);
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
        let mut f = split_csv(line);
        if m.replicated() {
            // The seed column, checked against the run's seed and set aside.
            if f.len() < 2 {
                return Err(bad("wrong number of fields"));
            }
            let seed = f.remove(1);
            let run: usize = f[0].parse().map_err(|_| bad("bad run index"))?;
            if run < m.runs && seed != m.seed_of(run).to_string() {
                return Err(bad(&format!(
                    "seed {seed}: run {run} is drawn with seed {}",
                    m.seed_of(run)
                )));
            }
        }
        let nm = METRICS.len();
        if f.len() != 2 + nd + 3 + nm + FAILURE_COLUMNS.len() {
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
        for (slot, s) in metrics.iter_mut().zip(&f[5 + nd..5 + nd + nm]) {
            *slot = num(s)?;
        }
        let failure = FailureCells::parse(&f[5 + nd + nm..], status == "completed")
            .map_err(|e| bad(&e.to_string()))?;
        rows.push(Row {
            run,
            variant: f[1].clone(),
            draws,
            error,
            steps,
            metrics,
            failure,
        });
    }
    Ok(rows)
}

//! The sweep's tables: `runs.csv` rows (written and read back byte for byte), `manifest.json`,
//! the per-variant statistics and paired comparisons of `summary.json` / `summary.md`, and the
//! merge of shard outputs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use coxswain::metrics::METRIC_INFO;
use serde_json::{Value, json};

use crate::output::{json_number, push_float, to_pretty, write_atomic};
use crate::runner::RunOutcome;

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
    /// The 16 metrics in [`METRIC_INFO`] order; all `None` for a failed run.
    pub metrics: [Option<f64>; 16],
}

impl Row {
    /// A row for a run that could not be done or failed before its end.
    pub fn failed(run: usize, variant: String, draws: Vec<f64>, error: String) -> Self {
        Self {
            run,
            variant,
            draws,
            error: error.replace(['\n', '\r'], " "),
            steps: 0,
            metrics: [None; 16],
        }
    }

    /// The row of a finished simulation (metrics are kept only when it completed).
    pub fn from_outcome(run: usize, variant: String, draws: Vec<f64>, o: &RunOutcome) -> Self {
        match &o.error {
            Some(e) => Self {
                steps: o.steps(),
                ..Self::failed(run, variant, draws, e.to_string())
            },
            None => Self {
                run,
                variant,
                draws,
                error: String::new(),
                steps: o.steps(),
                metrics: o
                    .metrics
                    .entries()
                    .map(|(_, v)| v.filter(|x| x.is_finite())),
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
        cols.extend(METRIC_INFO.iter().map(|(k, _, _)| *k));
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
    let mut buf = zmij::Buffer::new();
    for r in rows {
        write!(out, "{},{}", r.run, quote(&r.variant)).expect("writing to a String");
        for &d in &r.draws {
            out.push(',');
            push_float(&mut out, &mut buf, d);
        }
        write!(out, ",{},{},{}", r.status(), quote(&r.error), r.steps)
            .expect("writing to a String");
        for v in r.metrics {
            out.push(',');
            if let Some(x) = v {
                push_float(&mut out, &mut buf, x);
            }
        }
        out.push('\n');
    }
    out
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

/// Parses `runs.csv` text written for manifest `m`; `file` names it in errors.
pub fn parse_runs_csv(m: &Manifest, text: &str, file: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    if header != m.header() {
        return Err(format!(
            "{file}: the header does not match the manifest's (expected `{}`)",
            m.header()
        ));
    }
    let nd = m.vary.len();
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let bad = |what: &str| format!("{file}: line {}: {what}", i + 2);
        let f = split_csv(line);
        if f.len() != 2 + nd + 3 + 16 {
            return Err(bad("wrong number of fields"));
        }
        let num = |s: &str| -> Result<Option<f64>, String> {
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
        let mut metrics = [None; 16];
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

/// Statistics of one metric of one variant over its completed runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (`None` for fewer than two values).
    pub std: Option<f64>,
    /// Smallest value.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// 25th percentile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// 75th percentile.
    pub q3: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub max: f64,
}

/// The `p` quantile of sorted values, linear between order statistics (type 7).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

impl Stats {
    /// Statistics of `values` (in run order; `None` when empty).
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = (n > 1).then(|| {
            (values.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        });
        let mut s = values.to_vec();
        s.sort_by(f64::total_cmp);
        Some(Self {
            n,
            mean,
            std,
            min: s[0],
            p5: quantile(&s, 0.05),
            q1: quantile(&s, 0.25),
            median: quantile(&s, 0.5),
            q3: quantile(&s, 0.75),
            p95: quantile(&s, 0.95),
            max: s[n - 1],
        })
    }
}

/// One variant's results.
#[derive(Debug, Clone)]
pub struct VariantSummary {
    /// The variant's name.
    pub name: String,
    /// Runs done.
    pub runs: usize,
    /// Runs that failed (fault or invalid draw).
    pub failed: usize,
    /// The failed run indices.
    pub failed_runs: Vec<usize>,
    /// Per metric ([`METRIC_INFO`] order): the statistics over completed runs.
    pub stats: Vec<Option<Stats>>,
    /// Per metric: the values over completed runs (for the plots).
    pub values: Vec<Vec<f64>>,
}

/// A paired comparison of two variants on one metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStat {
    /// Runs where both completed with the metric defined.
    pub n: usize,
    /// Fraction of those where A's value is lower than B's.
    pub win_rate_a: Option<f64>,
    /// Fraction of those where B's value is lower than A's.
    pub win_rate_b: Option<f64>,
    /// Median of A/B over those (with B ≠ 0).
    pub median_ratio: Option<f64>,
}

/// Everything `summary.json` holds.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Per variant, in manifest order.
    pub variants: Vec<VariantSummary>,
    /// Per pair `(a, b)` with `a` before `b`: per metric.
    pub pairs: Vec<(usize, usize, Vec<PairStat>)>,
}

/// Computes the summary of `rows` (sorted by run then variant).
pub fn summarize(m: &Manifest, rows: &[Row]) -> Summary {
    let nv = m.variants.len();
    let idx = |name: &str| m.variants.iter().position(|v| v == name);
    let mut variants: Vec<VariantSummary> = m
        .variants
        .iter()
        .map(|name| VariantSummary {
            name: name.clone(),
            runs: 0,
            failed: 0,
            failed_runs: Vec::new(),
            stats: Vec::new(),
            values: vec![Vec::new(); 16],
        })
        .collect();
    // by_run[run][variant] = metrics of completed runs.
    let mut by_run: std::collections::BTreeMap<usize, Vec<Option<[Option<f64>; 16]>>> =
        std::collections::BTreeMap::new();
    for r in rows {
        let Some(i) = idx(&r.variant) else { continue };
        let v = &mut variants[i];
        v.runs += 1;
        if r.completed() {
            for (vals, x) in v.values.iter_mut().zip(r.metrics) {
                if let Some(x) = x {
                    vals.push(x);
                }
            }
        } else {
            v.failed += 1;
            v.failed_runs.push(r.run);
        }
        by_run.entry(r.run).or_insert_with(|| vec![None; nv])[i] =
            r.completed().then_some(r.metrics);
    }
    for v in &mut variants {
        v.stats = v.values.iter().map(|vals| Stats::of(vals)).collect();
    }
    let mut pairs = Vec::new();
    for a in 0..nv {
        for b in a + 1..nv {
            let stats = (0..16)
                .map(|k| {
                    let (mut n, mut wa, mut wb, mut ratios) = (0usize, 0usize, 0usize, Vec::new());
                    for per in by_run.values() {
                        if let (Some(Some(ma)), Some(Some(mb))) =
                            (per[a].map(|m| m[k]), per[b].map(|m| m[k]))
                        {
                            n += 1;
                            wa += usize::from(ma < mb);
                            wb += usize::from(mb < ma);
                            if mb != 0.0 {
                                ratios.push(ma / mb);
                            }
                        }
                    }
                    ratios.retain(|x: &f64| x.is_finite());
                    ratios.sort_by(f64::total_cmp);
                    PairStat {
                        n,
                        win_rate_a: (n > 0).then(|| wa as f64 / n as f64),
                        win_rate_b: (n > 0).then(|| wb as f64 / n as f64),
                        median_ratio: (!ratios.is_empty()).then(|| quantile(&ratios, 0.5)),
                    }
                })
                .collect();
            pairs.push((a, b, stats));
        }
    }
    Summary { variants, pairs }
}

/// `summary.json`.
pub fn summary_json(m: &Manifest, s: &Summary) -> Value {
    let variants: Vec<Value> = s
        .variants
        .iter()
        .map(|v| {
            let mut metrics = serde_json::Map::new();
            for ((key, unit, _), st) in METRIC_INFO.iter().zip(&v.stats) {
                let value = match st {
                    None => json!({"unit": unit, "n": 0}),
                    Some(st) => json!({
                        "unit": unit,
                        "n": st.n,
                        "mean": json_number(Some(st.mean)),
                        "std": json_number(st.std),
                        "min": json_number(Some(st.min)),
                        "p5": json_number(Some(st.p5)),
                        "median": json_number(Some(st.median)),
                        "p95": json_number(Some(st.p95)),
                        "max": json_number(Some(st.max)),
                    }),
                };
                metrics.insert(key.to_string(), value);
            }
            json!({
                "name": v.name,
                "runs": v.runs,
                "completed": v.runs - v.failed,
                "failed": v.failed,
                "failed_runs": v.failed_runs,
                "metrics": metrics,
            })
        })
        .collect();
    let pairs: Vec<Value> = s
        .pairs
        .iter()
        .map(|(a, b, stats)| {
            let mut metrics = serde_json::Map::new();
            for ((key, _, _), p) in METRIC_INFO.iter().zip(stats) {
                metrics.insert(
                    key.to_string(),
                    json!({
                        "n": p.n,
                        "win_rate_a": json_number(p.win_rate_a),
                        "win_rate_b": json_number(p.win_rate_b),
                        "median_ratio_a_over_b": json_number(p.median_ratio),
                    }),
                );
            }
            json!({"a": m.variants[*a], "b": m.variants[*b], "metrics": metrics})
        })
        .collect();
    json!({
        "sweep": m.sweep,
        "hash": m.hash,
        "runs": m.runs,
        "seed": m.seed,
        "vary": m.vary,
        "variants": variants,
        "pairs": pairs,
        "coxswain_version": env!("CARGO_PKG_VERSION"),
    })
}

/// The metrics shown in the short tables, the plots and the console summary.
pub const MAIN_METRICS: [&str; 6] = [
    "iae_z_e",
    "ss_max_abs_z_e",
    "rms_D_u_error",
    "rms_D_r_error",
    "iae_theta_e",
    "max_abs_tau_u",
];

/// The index of metric `key` in [`METRIC_INFO`].
pub fn metric_index(key: &str) -> usize {
    METRIC_INFO
        .iter()
        .position(|(k, _, _)| *k == key)
        .expect("a metric key")
}

pub use crate::output::format_significant as fmt_num;

/// The cells n, mean, std, median, p5, p95 of a statistic ("0" and "–" when no run defines
/// it), for the Markdown and HTML tables alike.
pub fn stats_cells(st: Option<&Stats>) -> [String; 6] {
    match st {
        Some(st) => [
            st.n.to_string(),
            fmt_num(Some(st.mean)),
            fmt_num(st.std),
            fmt_num(Some(st.median)),
            fmt_num(Some(st.p5)),
            fmt_num(Some(st.p95)),
        ],
        None => [
            "0".into(),
            "–".into(),
            "–".into(),
            "–".into(),
            "–".into(),
            "–".into(),
        ],
    }
}

/// A statistic as "median [p5, p95]", or "–" when no run defines it.
pub fn median_p5_p95(st: Option<&Stats>) -> String {
    match st {
        Some(st) => format!(
            "{} [{}, {}]",
            fmt_num(Some(st.median)),
            fmt_num(Some(st.p5)),
            fmt_num(Some(st.p95))
        ),
        None => "–".into(),
    }
}

fn pct(x: Option<f64>) -> String {
    x.map_or("–".into(), |x| format!("{:.1} %", 100.0 * x))
}

/// `summary.md`: per-variant table of the main metrics (median [p5, p95]), failures, the
/// paired comparisons, then every metric's statistics.
pub fn summary_md(m: &Manifest, s: &Summary) -> String {
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(w, "# Sweep `{}`\n", m.sweep);
    let _ = writeln!(
        w,
        "{} runs × {} variants, seed {}, varied: {}. Hash `{}`.\n",
        m.runs,
        m.variants.len(),
        m.seed,
        if m.vary.is_empty() {
            "nothing".into()
        } else {
            m.vary.join(", ")
        },
        m.hash
    );
    let _ = writeln!(w, "## Main metrics: median [p5, p95] over completed runs\n");
    let mut head = "| variant | failed |".to_string();
    let mut rule = "|---|---|".to_string();
    for key in MAIN_METRICS {
        let (_, unit, _) = METRIC_INFO[metric_index(key)];
        let _ = write!(head, " {key} ({unit}) |");
        rule.push_str("---|");
    }
    let _ = writeln!(w, "{head}\n{rule}");
    for v in &s.variants {
        let _ = write!(w, "| {} | {} / {} |", v.name, v.failed, v.runs);
        for key in MAIN_METRICS {
            let _ = write!(
                w,
                " {} |",
                median_p5_p95(v.stats[metric_index(key)].as_ref())
            );
        }
        w.push('\n');
    }
    if !s.pairs.is_empty() {
        let _ = writeln!(
            w,
            "\n## Paired comparisons (same draws)\n\nWin rate: fraction of runs (both completed) where A's metric is lower than B's. Ratio: median of A/B.\n"
        );
        let mut head = "| A vs B |".to_string();
        let mut rule = "|---|".to_string();
        for key in MAIN_METRICS {
            let _ = write!(head, " {key}: A wins / ratio |");
            rule.push_str("---|");
        }
        let _ = writeln!(w, "{head}\n{rule}");
        for (a, b, stats) in &s.pairs {
            let _ = write!(w, "| {} vs {} |", m.variants[*a], m.variants[*b]);
            for key in MAIN_METRICS {
                let p = stats[metric_index(key)];
                let _ = write!(w, " {} / {} |", pct(p.win_rate_a), fmt_num(p.median_ratio));
            }
            w.push('\n');
        }
    }
    let _ = writeln!(w, "\n## Every metric\n");
    let _ = writeln!(
        w,
        "| variant | metric | n | mean | std | median | p5 | p95 |\n|---|---|---|---|---|---|---|---|"
    );
    for v in &s.variants {
        for ((key, unit, _), st) in METRIC_INFO.iter().zip(&v.stats) {
            let _ = writeln!(
                w,
                "| {} | {key} ({unit}) | {} |",
                v.name,
                stats_cells(st.as_ref()).join(" | ")
            );
        }
    }
    let failed: Vec<String> = s
        .variants
        .iter()
        .filter(|v| v.failed > 0)
        .map(|v| {
            let shown: Vec<String> = v
                .failed_runs
                .iter()
                .take(20)
                .map(ToString::to_string)
                .collect();
            format!(
                "- {}: {} failed (runs {}{})",
                v.name,
                v.failed,
                shown.join(", "),
                if v.failed_runs.len() > 20 {
                    ", …"
                } else {
                    ""
                }
            )
        })
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(
            w,
            "\n## Failures\n\n{}\n\nSee the `error` column of runs.csv; re-run one with `coxswain sweep SWEEP --rerun K --out DIR`.",
            failed.join("\n")
        );
    }
    o
}

/// A few lines for the terminal: per variant, failures and the median of the main metrics.
pub fn console_summary(m: &Manifest, rows: &[Row]) -> String {
    let s = summarize(m, rows);
    let mut o = String::new();
    for v in &s.variants {
        let _ = write!(o, "  {:<16} failed {:>4}/{:<5}", v.name, v.failed, v.runs);
        for key in &MAIN_METRICS[..3] {
            let med = v.stats[metric_index(key)].map(|st| st.median);
            let _ = write!(o, "  median {key} {}", fmt_num(med));
        }
        o.push('\n');
    }
    o
}

/// Writes a shard's `runs.csv` and `manifest.json`.
pub fn write_shard(dir: &Path, m: &Manifest, rows: &[Row]) -> anyhow::Result<()> {
    write_atomic(&dir.join("runs.csv"), runs_csv(m, rows).as_bytes())?;
    write_atomic(&dir.join("manifest.json"), &to_pretty(&m.to_json()))
}

/// Reads shard directories and combines them into the rows one machine would have written.
/// Fails (one line per problem) when the shards come from different sweeps, or a run is
/// missing or present twice.
pub fn merge(dirs: &[PathBuf]) -> Result<(Manifest, Vec<Row>), String> {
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
                Err(e) => problems.push(e),
            },
        }
    }
    let Some(mut m) = first else {
        return Err(problems.join("\n"));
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
        return Err(problems.join("\n"));
    }
    rows.sort_by_key(|r| (r.run, vidx(&r.variant)));
    m.shard_index = 0;
    m.shard_count = 1;
    Ok((m, rows))
}

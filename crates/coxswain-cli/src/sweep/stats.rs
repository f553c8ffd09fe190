//! The sweep's statistics: per variant and metric over the completed runs ([`Stats`]), the
//! paired comparisons of the variants on the same draws ([`PairStat`]), `summary.json`,
//! `summary.md` and the few lines printed at the end of a sweep.

use std::fmt::Write as _;

use coxswain::metrics::METRICS;
use serde_json::{Value, json};

use std::path::Path;

use super::spill::{Column, IN_MEMORY, order_statistics};
use super::table::{Manifest, Row};
pub use crate::output::format_significant as fmt_num;
use crate::output::json_number;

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
    /// Per metric ([`METRICS`] order): the statistics over completed runs.
    pub stats: Vec<Option<Stats>>,
    /// Per metric: the values beyond the 5th and 95th percentiles, in run order (the dots of
    /// the box plots; kept for [`MAIN_METRICS`] only, empty for the others).
    pub beyond: Vec<Vec<f64>>,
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

/// Computes the summary of `rows` (sorted by run then variant), in memory.
pub fn summarize(m: &Manifest, rows: &[Row]) -> Summary {
    let mut s = Summarizer::in_memory(m);
    for r in rows {
        s.add(r).expect("in-memory columns cannot fail");
    }
    s.finish().expect("in-memory columns cannot fail")
}

/// The summary of rows given one at a time, sorted by run then variant, in memory that does
/// not grow with the number of runs when spilled ([`Summarizer::spilled`]): the metrics go to
/// one column file per metric (8 bytes per run and variant), read back one metric at a time;
/// what stays in memory is the failed run indices and the box plots' dots (the values
/// beyond the 5th and 95th percentiles of the [`MAIN_METRICS`]: 10 % of the completed runs,
/// 8 bytes each, per main metric and variant).
pub struct Summarizer {
    names: Vec<String>,
    variants: Vec<VariantSummary>,
    /// One column per metric: per run, every variant's value (`NaN` when not completed or
    /// undefined).
    columns: Vec<Column>,
    /// The run being gathered and its values (`variant * 16 + metric`).
    current: Option<usize>,
    pending: Vec<f64>,
}

impl Summarizer {
    fn with_columns(m: &Manifest, columns: Vec<Column>) -> Self {
        let nv = m.variants.len();
        Self {
            names: m.variants.clone(),
            variants: m
                .variants
                .iter()
                .map(|name| VariantSummary {
                    name: name.clone(),
                    runs: 0,
                    failed: 0,
                    failed_runs: Vec::new(),
                    stats: Vec::new(),
                    beyond: vec![Vec::new(); METRICS.len()],
                })
                .collect(),
            columns,
            current: None,
            pending: vec![f64::NAN; nv * METRICS.len()],
        }
    }

    /// A summarizer keeping its columns in memory.
    pub fn in_memory(m: &Manifest) -> Self {
        let columns = METRICS.iter().map(|_| Column::Memory(Vec::new())).collect();
        Self::with_columns(m, columns)
    }

    /// A summarizer spilling its columns to temporary files in `dir`.
    pub fn spilled(m: &Manifest, dir: &Path) -> std::io::Result<Self> {
        let columns = METRICS
            .iter()
            .map(|d| Column::in_dir(dir, &format!("stats-{}", d.key)))
            .collect::<std::io::Result<_>>()?;
        Ok(Self::with_columns(m, columns))
    }

    fn flush_run(&mut self) -> std::io::Result<()> {
        if self.current.take().is_none() {
            return Ok(());
        }
        let nv = self.variants.len();
        let nm = METRICS.len();
        for (k, column) in self.columns.iter_mut().enumerate() {
            for i in 0..nv {
                column.push(self.pending[i * nm + k])?;
            }
        }
        self.pending.iter_mut().for_each(|x| *x = f64::NAN);
        Ok(())
    }

    /// Adds one row (rows sorted by run, then variant).
    pub fn add(&mut self, r: &Row) -> std::io::Result<()> {
        let Some(i) = self.names.iter().position(|v| *v == r.variant) else {
            return Ok(());
        };
        if self.current != Some(r.run) {
            self.flush_run()?;
            self.current = Some(r.run);
        }
        let v = &mut self.variants[i];
        v.runs += 1;
        if r.completed() {
            let nm = METRICS.len();
            for (k, x) in r.metrics.iter().enumerate() {
                self.pending[i * nm + k] = x.unwrap_or(f64::NAN);
            }
        } else {
            v.failed += 1;
            v.failed_runs.push(r.run);
        }
        Ok(())
    }

    /// Computes the statistics, one metric at a time.
    pub fn finish(mut self) -> std::io::Result<Summary> {
        self.flush_run()?;
        let nv = self.variants.len();
        let mut pair_stats: Vec<(usize, usize, Vec<PairStat>)> = (0..nv)
            .flat_map(|a| (a + 1..nv).map(move |b| (a, b, Vec::new())))
            .collect();
        for (k, (column, def)) in self.columns.iter_mut().zip(METRICS).enumerate() {
            let main = MAIN_METRICS.contains(&def.key);
            for i in 0..nv {
                let st = variant_stats(column, nv, i)?;
                if main && let Some(st) = st {
                    let mut beyond = Vec::new();
                    each_of(column, nv, i, |x| {
                        if x < st.p5 || x > st.p95 {
                            beyond.push(x);
                        }
                    })?;
                    self.variants[i].beyond[k] = beyond;
                }
                self.variants[i].stats.push(st);
            }
            for (a, b, stats) in &mut pair_stats {
                stats.push(pair_stat(column, nv, *a, *b)?);
            }
        }
        Ok(Summary {
            variants: self.variants,
            pairs: pair_stats,
        })
    }
}

/// Calls `f` on variant `i`'s defined values of a column, in run order.
fn each_of(
    column: &mut Column,
    nv: usize,
    i: usize,
    mut f: impl FnMut(f64),
) -> std::io::Result<()> {
    let mut j = 0usize;
    column.for_each(|x| {
        if j % nv == i && !x.is_nan() {
            f(x);
        }
        j += 1;
    })
}

/// [`Stats::of`] variant `i`'s values of a column, without holding them: the sums in run
/// order (so the same rounding), then the order statistics ([`order_statistics`]).
fn variant_stats(column: &mut Column, nv: usize, i: usize) -> std::io::Result<Option<Stats>> {
    let (mut n, mut sum) = (0usize, 0.0);
    each_of(column, nv, i, |x| {
        n += 1;
        sum += x;
    })?;
    if n == 0 {
        return Ok(None);
    }
    let mean = sum / n as f64;
    let mut squares = 0.0;
    each_of(column, nv, i, |x| squares += (x - mean) * (x - mean))?;
    let std = (n > 1).then(|| (squares / (n - 1) as f64).sqrt());
    let ps = [0.05, 0.25, 0.5, 0.75, 0.95];
    let mut ranks = vec![0, n - 1];
    for p in ps {
        let (lo, hi) = quantile_ranks(n, p);
        ranks.extend([lo, hi]);
    }
    let at = order_statistics(n, &ranks, IN_MEMORY, |f| each_of(column, nv, i, f))?;
    let q = |j: usize| quantile_of(n, ps[j], at[2 + 2 * j], at[3 + 2 * j]);
    Ok(Some(Stats {
        n,
        mean,
        std,
        min: at[0],
        p5: q(0),
        q1: q(1),
        median: q(2),
        q3: q(3),
        p95: q(4),
        max: at[1],
    }))
}

/// The order statistics [`quantile`] interpolates between, for `n` values.
fn quantile_ranks(n: usize, p: f64) -> (usize, usize) {
    let lo = ((n - 1) as f64 * p).floor() as usize;
    (lo, (lo + 1).min(n - 1))
}

/// [`quantile`] from its two order statistics.
fn quantile_of(n: usize, p: f64, lo_value: f64, hi_value: f64) -> f64 {
    let h = (n - 1) as f64 * p;
    lo_value + (h - h.floor()) * (hi_value - lo_value)
}

/// The paired comparison of variants `a` and `b` on one column.
fn pair_stat(column: &mut Column, nv: usize, a: usize, b: usize) -> std::io::Result<PairStat> {
    // Each run's (a, b) values, in run order, to `f`.
    let pairs = |column: &mut Column, f: &mut dyn FnMut(f64, f64)| {
        let (mut j, mut ma) = (0usize, f64::NAN);
        column.for_each(|x| {
            if j % nv == a {
                ma = x;
            } else if j % nv == b && !ma.is_nan() && !x.is_nan() {
                f(ma, x);
            }
            if j % nv == nv - 1 {
                ma = f64::NAN;
            }
            j += 1;
        })
    };
    let (mut n, mut wa, mut wb, mut finite) = (0usize, 0usize, 0usize, 0usize);
    pairs(column, &mut |ma, mb| {
        n += 1;
        wa += usize::from(ma < mb);
        wb += usize::from(mb < ma);
        finite += usize::from(mb != 0.0 && (ma / mb).is_finite());
    })?;
    let median_ratio = if finite == 0 {
        None
    } else {
        let (lo, hi) = quantile_ranks(finite, 0.5);
        let at = order_statistics(finite, &[lo, hi], IN_MEMORY, |f| {
            pairs(column, &mut |ma, mb| {
                let r = ma / mb;
                if mb != 0.0 && r.is_finite() {
                    f(r);
                }
            })
        })?;
        Some(quantile_of(finite, 0.5, at[0], at[1]))
    };
    Ok(PairStat {
        n,
        win_rate_a: (n > 0).then(|| wa as f64 / n as f64),
        win_rate_b: (n > 0).then(|| wb as f64 / n as f64),
        median_ratio,
    })
}

/// `summary.json`.
pub fn summary_json(m: &Manifest, s: &Summary) -> Value {
    let variants: Vec<Value> = s
        .variants
        .iter()
        .map(|v| {
            let mut metrics = serde_json::Map::new();
            for ((key, unit, _), st) in metric_info().zip(&v.stats) {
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
            for ((key, _, _), p) in metric_info().zip(stats) {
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

/// `(key, unit, label)` of every metric, in [`METRICS`] order.
pub fn metric_info() -> impl Iterator<Item = (&'static str, &'static str, &'static str)> {
    METRICS.iter().map(|d| (d.key, d.unit, d.label))
}

/// `(key, unit, label)` of metric `i` of [`METRICS`].
pub fn metric_info_at(i: usize) -> (&'static str, &'static str, &'static str) {
    let d = &METRICS[i];
    (d.key, d.unit, d.label)
}

/// The index of metric `key` in [`METRICS`].
pub fn metric_index(key: &str) -> usize {
    METRICS
        .iter()
        .position(|d| d.key == key)
        .expect("a metric key")
}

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
        let (_, unit, _) = metric_info_at(metric_index(key));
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
        for ((key, unit, _), st) in metric_info().zip(&v.stats) {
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
pub fn console_summary(s: &Summary) -> String {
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

//! The sweep's statistics: per variant, its failures (with their Clopper–Pearson interval,
//! per seed when replicated) and per metric the statistics over the completed runs
//! ([`Stats`]) and the median with the failed runs ranked worst ([`Ranked`]); then the paired
//! comparisons of [`compare`](super::compare), one metric at a time, in bounded memory
//! ([`Summarizer`]). `summary.json`, `summary.md` and the printed lines are
//! [`summary`](super::summary)'s.

use coxswain::metrics::METRICS;

use std::path::Path;

use super::compare::{PairStat, failure_test, pair_list, pair_stat};
use super::factors::{FactorCollector, VariantFactors};
use super::failures::KindCounts;
use super::spill::{Column, IN_MEMORY, order_statistics, quantile_of, quantile_ranks};
use super::table::{Manifest, Row};
pub use crate::output::format_significant as fmt_num;
use crate::statistics::ranked::{Needs, ranked_median_needs};
use crate::statistics::{Interval, McNemar, Ranked, clopper_pearson};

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
    /// The failed runs by kind (`failure_kind`).
    pub by_kind: KindCounts,
    /// Per metric ([`METRICS`] order): the statistics over completed runs.
    pub stats: Vec<Option<Stats>>,
    /// Per metric: the values beyond the 5th and 95th percentiles, in run order (the dots of
    /// the box plots; kept for [`MAIN_METRICS`] only, empty for the others).
    pub beyond: Vec<Vec<f64>>,
    /// Per metric: the median over every run with the failed ones ranked worst (`None` when
    /// no run completed with the metric defined and none failed, or when completed runs
    /// exist but none defines it).
    pub ranked: Vec<Option<Ranked>>,
    /// Per seed of a replicated study (one entry otherwise): its runs and failures.
    pub per_seed: Vec<(usize, usize)>,
}

impl VariantSummary {
    /// The Clopper–Pearson 95 % interval of the failure rate (`None` before any run).
    pub fn failure_interval(&self) -> Option<Interval> {
        clopper_pearson(self.failed as u64, self.runs as u64).ok()
    }

    /// The fewest and most failures of one seed.
    pub fn seed_spread(&self) -> (usize, usize) {
        let counts = self.per_seed.iter().map(|s| s.1);
        (counts.clone().min().unwrap_or(0), counts.max().unwrap_or(0))
    }
}

/// Everything `summary.json` holds.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Per variant, in manifest order.
    pub variants: Vec<VariantSummary>,
    /// Per compared pair `(a, b)` with `a` before `b` (against the baseline, or all): per
    /// metric.
    pub pairs: Vec<(usize, usize, Vec<PairStat>)>,
    /// Per compared pair, in the order of `pairs`: the exact McNemar test of the failures.
    pub failure_tests: Vec<McNemar>,
    /// The baseline variant's index.
    pub baseline: usize,
    /// Whether every pair is compared (else the pairs with the baseline).
    pub all_pairs: bool,
    /// The seeds (one unless replicated).
    pub seeds: Vec<u64>,
    /// Per variant: where it fails (the varied keys ranked, their quantile bins).
    pub factors: Vec<VariantFactors>,
    /// The varied keys (the manifest's `vary`), which the factors index.
    pub vary: Vec<String>,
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
    baseline: usize,
    all_pairs: bool,
    seeds: Vec<u64>,
    /// Runs per seed (all the runs when not replicated).
    runs_per_seed: usize,
    /// One column per metric: per run, every variant's value (`NaN` when not completed or
    /// undefined).
    columns: Vec<Column>,
    /// The run being gathered and its values (`variant * 16 + metric`).
    current: Option<usize>,
    pending: Vec<f64>,
    /// The draws and failures for [`Summary::factors`].
    factors: FactorCollector,
    vary: Vec<String>,
}

impl Summarizer {
    fn with_columns(m: &Manifest, columns: Vec<Column>, draws: Vec<Column>) -> Self {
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
                    by_kind: KindCounts::default(),
                    stats: Vec::new(),
                    beyond: vec![Vec::new(); METRICS.len()],
                    ranked: Vec::new(),
                    per_seed: vec![(0, 0); m.seeds.len()],
                })
                .collect(),
            baseline: m.baseline_index(),
            all_pairs: m.all_pairs,
            seeds: m.seeds.clone(),
            runs_per_seed: m.runs_per_seed.max(1),
            columns,
            current: None,
            pending: vec![f64::NAN; nv * METRICS.len()],
            factors: FactorCollector::new(&m.variants, draws, m.bins),
            vary: m.vary.clone(),
        }
    }

    /// A summarizer keeping its columns in memory.
    pub fn in_memory(m: &Manifest) -> Self {
        let columns = METRICS.iter().map(|_| Column::Memory(Vec::new())).collect();
        let draws = m.vary.iter().map(|_| Column::Memory(Vec::new())).collect();
        Self::with_columns(m, columns, draws)
    }

    /// A summarizer spilling its columns to temporary files in `dir`.
    pub fn spilled(m: &Manifest, dir: &Path) -> std::io::Result<Self> {
        let columns = METRICS
            .iter()
            .map(|d| Column::in_dir(dir, &format!("stats-{}", d.key)))
            .collect::<std::io::Result<_>>()?;
        let draws = (0..m.vary.len())
            .map(|k| Column::in_dir(dir, &format!("draws-{k}")))
            .collect::<std::io::Result<_>>()?;
        Ok(Self::with_columns(m, columns, draws))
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
        self.factors.add(r)?;
        if self.current != Some(r.run) {
            self.flush_run()?;
            self.current = Some(r.run);
        }
        let seed = (r.run / self.runs_per_seed).min(self.seeds.len() - 1);
        let v = &mut self.variants[i];
        v.runs += 1;
        v.per_seed[seed].0 += 1;
        if r.completed() {
            let nm = METRICS.len();
            for (k, x) in r.metrics.iter().enumerate() {
                self.pending[i * nm + k] = x.unwrap_or(f64::NAN);
            }
        } else {
            v.failed += 1;
            v.per_seed[seed].1 += 1;
            v.failed_runs.push(r.run);
            v.by_kind.add(&r.failure.kind);
        }
        Ok(())
    }

    /// Computes the statistics, one metric at a time.
    pub fn finish(mut self) -> std::io::Result<Summary> {
        self.flush_run()?;
        let nv = self.variants.len();
        let mut pair_stats: Vec<(usize, usize, Vec<PairStat>)> =
            pair_list(nv, self.baseline, self.all_pairs)
                .into_iter()
                .map(|(a, b)| (a, b, Vec::new()))
                .collect();
        let failure_tests = pair_stats
            .iter()
            .map(|(a, b, _)| {
                failure_test(
                    &self.variants[*a].failed_runs,
                    &self.variants[*b].failed_runs,
                )
            })
            .collect();
        for (k, (column, def)) in self.columns.iter_mut().zip(METRICS).enumerate() {
            let main = MAIN_METRICS.contains(&def.key);
            for i in 0..nv {
                let (st, ranked) = variant_stats(column, nv, i, self.variants[i].failed)?;
                let ranked = match st {
                    // Completed runs, none defining the metric: nothing to rank them by.
                    None if self.variants[i].failed < self.variants[i].runs => None,
                    _ => ranked,
                };
                self.variants[i].ranked.push(ranked);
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
                stats.push(pair_stat(column, nv, (*a, *b), main)?);
            }
        }
        Ok(Summary {
            variants: self.variants,
            pairs: pair_stats,
            failure_tests,
            baseline: self.baseline,
            all_pairs: self.all_pairs,
            seeds: self.seeds,
            factors: self.factors.finish()?,
            vary: self.vary,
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
/// order (so the same rounding), then the order statistics ([`order_statistics`]); and the
/// median with its `failed` runs ranked worst (its order statistics found in the same pass).
fn variant_stats(
    column: &mut Column,
    nv: usize,
    i: usize,
    failed: usize,
) -> std::io::Result<(Option<Stats>, Option<Ranked>)> {
    let (mut n, mut sum) = (0usize, 0.0);
    each_of(column, nv, i, |x| {
        n += 1;
        sum += x;
    })?;
    if n == 0 {
        return Ok((None, ranked_median_needs(0, failed).value(0.0, 0.0)));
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
    // The ranked median's two order statistics (when it is a number) in the same passes.
    let needs = ranked_median_needs(n, failed);
    if let Needs::Ranks(lo, hi, _) = needs {
        ranks.extend([lo, hi]);
    }
    let at = order_statistics(n, &ranks, IN_MEMORY, |f| each_of(column, nv, i, f))?;
    let ranked = match needs {
        Needs::Ranks(..) => needs.value(at[12], at[13]),
        Needs::Nothing(_) => needs.value(0.0, 0.0),
    };
    let q = |j: usize| quantile_of(n, ps[j], at[2 + 2 * j], at[3 + 2 * j]);
    let stats = Stats {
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
    };
    Ok((Some(stats), ranked))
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

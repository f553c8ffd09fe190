//! Where a sweep fails: per variant and varied key, the failure rate in quantile bins of the
//! key's drawn values, each with its exact Clopper–Pearson 95 % interval, and the keys ranked
//! by their association with failure. The intervals are
//! [`clopper_pearson`]'s, the one every failure count is shown with.
//!
//! The association is the AUC of the key as a classifier of failure: the probability that a
//! failed run's value is above a completed run's (ties counted one half), which is the
//! Mann–Whitney U divided by `n_failed · n_completed`. 0.5 is no association; 1 (or 0) means
//! every failure lies above (or below) every completed run. The keys are ranked by
//! `|AUC − 0.5|`. It is rank-based: a monotone transform of a key leaves it unchanged, and an
//! outlying draw weighs no more than any other.
//!
//! Bounded memory: the draws are spilled like the metrics (one column per key, 8 bytes per
//! run), the failed runs' positions are kept (as the failed run indices are), and the AUC
//! holds the smaller of the failed and the completed runs' values of one key at a time.

use toml::Table;

use super::spill::{Column, IN_MEMORY, order_statistics};
use super::table::{DEFAULT_BINS, Row};
use crate::scenario::Reader;
use crate::statistics::{Interval, clopper_pearson};

/// A sweep file's `bins` (taken from `t`; [`DEFAULT_BINS`] without it): a count of at least
/// 1, else a problem naming the key.
pub fn read_bins(r: &mut Reader, t: &mut Table) -> usize {
    match r.integer(t, "", "bins") {
        Some(n) if n >= 1 => n as usize,
        Some(n) => {
            let rule = "must be >= 1 (the quantile bins of each varied key's failure rate)";
            r.problem("bins".into(), n.to_string(), rule);
            DEFAULT_BINS
        }
        None => DEFAULT_BINS,
    }
}

/// One quantile bin of a key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    /// The lowest value of the bin (a quantile of the drawn values).
    pub lo: f64,
    /// The highest (the next quantile; the bin holds values below it, the last bin its end).
    pub hi: f64,
    /// The runs in the bin.
    pub n: usize,
    /// Those that failed.
    pub failed: usize,
    /// The failure rate's Clopper–Pearson 95 % interval (`None` for an empty bin).
    pub interval: Option<Interval>,
}

impl Bin {
    /// The failure rate (`None` for an empty bin).
    pub fn rate(&self) -> Option<f64> {
        (self.n > 0).then(|| self.failed as f64 / self.n as f64)
    }
}

/// One varied key of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    /// The key's index in the manifest's `vary`.
    pub key: usize,
    /// The AUC of the key as a classifier of failure (`None` without both failed and
    /// completed runs).
    pub auc: Option<f64>,
    /// The quantile bins, lowest first.
    pub bins: Vec<Bin>,
}

impl Factor {
    /// `|AUC − 0.5|`, the ranking statistic (0 when the AUC is undefined).
    pub fn association(&self) -> f64 {
        self.auc.map_or(0.0, |a| (a - 0.5).abs())
    }
}

/// The runs a failure map draws at most: the first ones, in run order.
pub const MAP_RUNS: usize = 2000;

/// The runs of a variant at their values of its two most influential keys.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureMap {
    /// The two keys (indices in the manifest's `vary`): the x and the y of the map.
    pub keys: (usize, usize),
    /// The runs of the sweep.
    pub runs: usize,
    /// The first [`MAP_RUNS`] runs: (x, y, failed).
    pub points: Vec<(f64, f64, bool)>,
}

/// One variant's factors, ranked: the most associated with failure first (ties in `vary`
/// order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VariantFactors {
    /// The factors, ranked.
    pub ranked: Vec<Factor>,
    /// The map of the top two factors (with two varied keys or more and a failed run).
    pub map: Option<FailureMap>,
}

/// Gathers the draws and the failures of rows given in run order.
pub struct FactorCollector {
    bins: usize,
    /// One column per varied key: each run's value.
    columns: Vec<Column>,
    /// Per variant: the positions (0-based, in the order runs arrive) of its failed runs.
    failed: Vec<Vec<usize>>,
    variants: Vec<String>,
    current: Option<usize>,
    runs: usize,
}

impl FactorCollector {
    /// A collector for `variants` and `columns` (one per varied key, empty), with `bins`
    /// quantile bins.
    pub fn new(variants: &[String], columns: Vec<Column>, bins: usize) -> Self {
        Self {
            bins: bins.max(1),
            columns,
            failed: vec![Vec::new(); variants.len()],
            variants: variants.to_vec(),
            current: None,
            runs: 0,
        }
    }

    /// Adds one row (rows sorted by run, then variant).
    pub fn add(&mut self, r: &Row) -> std::io::Result<()> {
        let Some(i) = self.variants.iter().position(|v| *v == r.variant) else {
            return Ok(());
        };
        if self.current != Some(r.run) {
            self.current = Some(r.run);
            for (column, &x) in self.columns.iter_mut().zip(&r.draws) {
                column.push(x)?;
            }
            self.runs += 1;
        }
        if !r.completed() {
            self.failed[i].push(self.runs - 1);
        }
        Ok(())
    }

    /// The factors of every variant, in manifest order.
    pub fn finish(mut self) -> std::io::Result<Vec<VariantFactors>> {
        let nv = self.variants.len();
        let mut out: Vec<Vec<Factor>> = vec![Vec::new(); nv];
        for key in 0..self.columns.len() {
            let column = &mut self.columns[key];
            let bins = bin_counts(column, &self.failed, self.bins)?;
            for (i, bins) in bins.into_iter().enumerate() {
                let auc = auc(column, &self.failed[i])?;
                out[i].push(Factor { key, auc, bins });
            }
        }
        let mut result = Vec::with_capacity(nv);
        for (i, mut ranked) in out.into_iter().enumerate() {
            // A stable sort keeps `vary` order among equal associations.
            ranked.sort_by(|a, b| b.association().total_cmp(&a.association()));
            let map = match ranked.get(..2) {
                Some([a, b]) if !self.failed[i].is_empty() => Some(self.map(i, (a.key, b.key))?),
                _ => None,
            };
            result.push(VariantFactors { ranked, map });
        }
        Ok(result)
    }

    /// The [`FailureMap`] of variant `i` on `keys`.
    fn map(&mut self, i: usize, keys: (usize, usize)) -> std::io::Result<FailureMap> {
        let mut first = |key: usize| -> std::io::Result<Vec<f64>> {
            let mut values = Vec::with_capacity(MAP_RUNS.min(self.runs));
            self.columns[key].for_each(|x| {
                if values.len() < MAP_RUNS {
                    values.push(x);
                }
            })?;
            Ok(values)
        };
        let (xs, ys) = (first(keys.0)?, first(keys.1)?);
        let failed = &self.failed[i];
        let points = xs
            .into_iter()
            .zip(ys)
            .enumerate()
            .filter(|(_, (x, y))| x.is_finite() && y.is_finite())
            .map(|(k, (x, y))| (x, y, failed.binary_search(&k).is_ok()))
            .collect();
        Ok(FailureMap {
            keys,
            runs: self.runs,
            points,
        })
    }
}

/// Calls `f(value, failed)` for each finite value of `column` in order, `failed` saying
/// whether its position is in the sorted `failed_at`.
fn each_with_outcome(
    column: &mut Column,
    failed_at: &[usize],
    mut f: impl FnMut(f64, bool),
) -> std::io::Result<()> {
    let (mut position, mut next) = (0usize, 0usize);
    column.for_each(|x| {
        let failed = failed_at.get(next) == Some(&position);
        next += usize::from(failed);
        if x.is_finite() {
            f(x, failed);
        }
        position += 1;
    })
}

/// The quantile bins of `column` (edges at the `j / bins` quantiles of its finite values)
/// and, per variant, each bin's runs and failures.
fn bin_counts(
    column: &mut Column,
    failed: &[Vec<usize>],
    bins: usize,
) -> std::io::Result<Vec<Vec<Bin>>> {
    let mut n = 0usize;
    column.for_each(|x| n += usize::from(x.is_finite()))?;
    if n == 0 {
        return Ok(vec![Vec::new(); failed.len()]);
    }
    // The edges by the rule of `stats::quantile` (type 7), from the order statistics it
    // interpolates between.
    let ps: Vec<f64> = (0..=bins).map(|j| j as f64 / bins as f64).collect();
    let ranks: Vec<usize> = ps
        .iter()
        .flat_map(|&p| {
            let lo = ((n - 1) as f64 * p).floor() as usize;
            [lo, (lo + 1).min(n - 1)]
        })
        .collect();
    let at = order_statistics(n, &ranks, IN_MEMORY, |f| {
        column.for_each(|x| {
            if x.is_finite() {
                f(x)
            }
        })
    })?;
    let edges: Vec<f64> = ps
        .iter()
        .enumerate()
        .map(|(j, &p)| {
            let h = (n - 1) as f64 * p;
            at[2 * j] + (h - h.floor()) * (at[2 * j + 1] - at[2 * j])
        })
        .collect();
    let interior = &edges[1..bins];
    let mut out = Vec::with_capacity(failed.len());
    for failed_at in failed {
        let mut counts = vec![(0usize, 0usize); bins];
        each_with_outcome(column, failed_at, |x, failed| {
            let j = interior.partition_point(|&e| e <= x);
            counts[j].0 += 1;
            counts[j].1 += usize::from(failed);
        })?;
        out.push(
            counts
                .into_iter()
                .enumerate()
                .map(|(j, (n, k))| Bin {
                    lo: edges[j],
                    hi: edges[j + 1],
                    n,
                    failed: k,
                    interval: clopper_pearson(k as u64, n as u64).ok(),
                })
                .collect(),
        );
    }
    Ok(out)
}

/// The AUC of `column` as a classifier of the failures at `failed_at`: `P(failed value >
/// completed value) + P(equal) / 2`, exactly, holding the smaller group's values sorted.
fn auc(column: &mut Column, failed_at: &[usize]) -> std::io::Result<Option<f64>> {
    let (mut nf, mut nc) = (0usize, 0usize);
    each_with_outcome(
        column,
        failed_at,
        |_, failed| {
            if failed { nf += 1 } else { nc += 1 }
        },
    )?;
    if nf == 0 || nc == 0 {
        return Ok(None);
    }
    let keep_failed = nf <= nc;
    let mut kept = Vec::with_capacity(nf.min(nc));
    each_with_outcome(column, failed_at, |x, failed| {
        if failed == keep_failed {
            kept.push(x);
        }
    })?;
    kept.sort_by(f64::total_cmp);
    // Twice U, in integers: each pair counts 2 when the failed value is above, 1 when equal.
    let mut twice_u: u128 = 0;
    each_with_outcome(column, failed_at, |x, failed| {
        if failed != keep_failed {
            let below = kept.partition_point(|&y| y < x);
            let not_above = kept.partition_point(|&y| y <= x);
            let above = kept.len() - not_above;
            let equal = not_above - below;
            // x is a completed value against the kept failed ones, or the other way round.
            let wins = if keep_failed { above } else { below };
            twice_u += (2 * wins + equal) as u128;
        }
    })?;
    Ok(Some(twice_u as f64 / (2.0 * nf as f64 * nc as f64)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain::metrics::METRICS;

    fn row(run: usize, variant: &str, draws: Vec<f64>, failed: bool) -> Row {
        if failed {
            Row::failed(run, variant.into(), draws, "fault".into())
        } else {
            Row {
                run,
                variant: variant.into(),
                draws,
                error: String::new(),
                steps: 1,
                metrics: vec![None; METRICS.len()],
                failure: Default::default(),
            }
        }
    }

    /// Runs 0..n with two keys: `a` = run, `b` = (7 run) mod n (a scramble); variant `x`
    /// fails when `a ≥ threshold`, variant `y` never.
    fn factors(n: usize, threshold: usize, bins: usize, spilled: bool) -> Vec<VariantFactors> {
        let dir = tempfile::tempdir().unwrap();
        let column = |name: &str| {
            if spilled {
                Column::in_dir(dir.path(), name).unwrap()
            } else {
                Column::Memory(Vec::new())
            }
        };
        let variants = ["x".to_string(), "y".to_string()];
        let mut c = FactorCollector::new(&variants, vec![column("a"), column("b")], bins);
        for k in 0..n {
            let draws = vec![k as f64, ((7 * k) % n) as f64];
            c.add(&row(k, "x", draws.clone(), k >= threshold)).unwrap();
            c.add(&row(k, "y", draws, false)).unwrap();
        }
        c.finish().unwrap()
    }

    #[test]
    fn a_threshold_in_one_key_ranks_it_first_with_an_auc_of_one() {
        for spilled in [false, true] {
            let f = factors(100, 80, 5, spilled);
            let x = &f[0].ranked;
            // Every failure (a = 80..99) lies above every completed run (a = 0..79).
            assert_eq!((x[0].key, x[0].auc), (0, Some(1.0)));
            assert!(x[1].association() < 0.5 && x[1].key == 1);
            // Quantile edges of 0..99 at 0, 19.8, 39.6, 59.4, 79.2, 99: 20 runs each; the
            // failures (80..99) fill the last bin.
            let counts: Vec<(usize, usize)> = x[0].bins.iter().map(|b| (b.n, b.failed)).collect();
            assert_eq!(counts, [(20, 0), (20, 0), (20, 0), (20, 0), (20, 20)]);
            // No failure in 20: [0, 1 − 0.025^(1/20)] = [0, 0.1684]; 20 in 20 mirrors it:
            // [0.025^(1/20), 1] = [0.8316, 1].
            let (none, all) = (
                x[0].bins[0].interval.unwrap(),
                x[0].bins[4].interval.unwrap(),
            );
            let edge = 0.025f64.powf(1.0 / 20.0);
            assert_eq!(none.lo, 0.0);
            assert!((none.hi - (1.0 - edge)).abs() < 1e-12 && (none.hi - 0.1684).abs() < 1e-4);
            assert!((all.lo - edge).abs() < 1e-12 && all.hi == 1.0);
            assert!((x[0].bins[1].lo - 19.8).abs() < 1e-12);
            // No failure: no AUC, every bin at 0.
            let y = &f[1].ranked;
            assert!(y.iter().all(|f| f.auc.is_none()));
            assert!(y[0].bins.iter().all(|b| b.failed == 0));
        }
    }

    #[test]
    fn auc_counts_ties_one_half_and_either_group_may_be_kept() {
        // Values 0, 0, 1, 1 with the failures at one 0 and one 1: the pairs (failed, completed)
        // are (0,0) tie, (0,1) loss, (1,0) win, (1,1) tie: (1 + 0.5 + 0.5) / 4 = 0.5.
        let mut c = Column::Memory(vec![0.0, 0.0, 1.0, 1.0]);
        assert_eq!(auc(&mut c, &[0, 2]).unwrap(), Some(0.5));
        // Three failures (more than the completed runs, so those are kept) at 1, 2, 3 against
        // a completed 2: wins 1 (3 > 2), ties 1 (2 = 2), so (1 + 0.5) / 3 = 0.5.
        let mut c = Column::Memory(vec![1.0, 2.0, 3.0, 2.0]);
        assert_eq!(auc(&mut c, &[0, 1, 2]).unwrap(), Some(0.5));
        // The failures below every completed run: 0.
        let mut c = Column::Memory(vec![1.0, 2.0, 3.0, 4.0]);
        assert_eq!(auc(&mut c, &[0, 1]).unwrap(), Some(0.0));
    }
}

//! Hard-corner sampling (docs/tune.md, "Hard-corner sampling"): the training draws stratified
//! over one drawn factor (`[strata]`), so that the search sees the corner where the failures
//! live (the lower range of `actuator.tau_r_max`) more often than the distribution draws it,
//! with the weights accounted for in every estimate.
//!
//! Stratum `h` is the factor's drawn range cut at `edges[h]..edges[h + 1]`; it holds `runs[h]`
//! of the training draws (in order: draws `0..runs[0]` are the first stratum's) and has
//! probability `weights[h]` (by default the drawn distribution's mass of it,
//! `(b_h − a_h) / (b − a)` for the factor's `uniform = [a, b]`). In its draws the factor is
//! drawn uniformly in the stratum, from the same uniform number the plain draw uses (so the
//! rest of the draw is unchanged), which is the factor's distribution conditioned on the
//! stratum. Each training run of stratum `h` carries the weight `weights[h] / runs[h]`; the
//! weights sum to 1, and an estimate over the runs is the stratified estimate
//! `Σ_h weights[h] · (the estimate over stratum h)`.
//!
//! The certification and the validation run on plain draws of the true distribution: the
//! Clopper–Pearson bound holds for a binomial count of independent draws of one distribution,
//! which a weighted count of strata drawn in other proportions is not.

use toml::{Table, Value};

use crate::scenario::Problem;
use crate::scenario::problem::number as shown;
use crate::sweep::file::{Dist, Sweep};

/// The stratification of the training draws over one drawn factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Strata {
    /// The factor's `[vary]` name.
    pub factor: String,
    /// Its position in the sweep's `vary`.
    pub index: usize,
    /// The strata's edges, increasing, from the drawn range's lower end to its upper end.
    pub edges: Vec<f64>,
    /// The training draws of each stratum (each at least 1; they sum to `train_runs`).
    pub runs: Vec<usize>,
    /// Each stratum's probability (each >= 0; they sum to 1).
    pub weights: Vec<f64>,
}

/// Relative tolerance on the weights' sum and the edges' ends.
const TOLERANCE: f64 = 1e-9;

impl Strata {
    /// Reads `[strata]` (`None` when absent) against the training sweep `sweep` of
    /// `train_runs` draws, recording problems under `strata.KEY`.
    pub fn read(
        mut table: Table,
        sweep: &Sweep,
        train_runs: usize,
        problems: &mut Vec<Problem>,
    ) -> Option<Self> {
        if table.is_empty() {
            return None;
        }
        let before = problems.len();
        let mut bad = |key: &str, value: String, rule: String| {
            problems.push(Problem::new(&format!("strata.{key}"), value, rule));
        };
        let factor = match table.remove("factor") {
            Some(Value::String(s)) => Some(s),
            Some(other) => {
                bad("factor", other.to_string(), "must be a string".into());
                None
            }
            None => {
                bad("factor", String::new(), "is required".into());
                None
            }
        };
        let numbers = |v: Option<Value>| -> Option<Option<Vec<f64>>> {
            match v {
                None => Some(None),
                Some(Value::Array(items)) => items
                    .iter()
                    .map(|x| match x {
                        Value::Float(f) => Some(*f),
                        Value::Integer(i) => Some(*i as f64),
                        _ => None,
                    })
                    .collect::<Option<Vec<f64>>>()
                    .map(Some),
                Some(_) => None,
            }
        };
        let edges_value = table.remove("edges");
        let edges_shown = edges_value
            .as_ref()
            .map_or_else(String::new, Value::to_string);
        let edges = match numbers(edges_value) {
            Some(Some(e)) => Some(e),
            Some(None) => {
                bad("edges", String::new(), "is required".into());
                None
            }
            None => {
                bad(
                    "edges",
                    edges_shown.clone(),
                    "must be an array of numbers".into(),
                );
                None
            }
        };
        let runs = match table.remove("runs") {
            Some(Value::Array(items)) => {
                let r: Option<Vec<i64>> = items
                    .iter()
                    .map(|x| match x {
                        Value::Integer(i) => Some(*i),
                        _ => None,
                    })
                    .collect();
                if r.is_none() {
                    bad(
                        "runs",
                        Value::Array(items).to_string(),
                        "must be an array of integers".into(),
                    );
                }
                r
            }
            Some(other) => {
                bad(
                    "runs",
                    other.to_string(),
                    "must be an array of integers".into(),
                );
                None
            }
            None => {
                bad("runs", String::new(), "is required".into());
                None
            }
        };
        let weights_value = table.remove("weights");
        let weights_shown = weights_value
            .as_ref()
            .map_or_else(String::new, Value::to_string);
        let weights = match numbers(weights_value) {
            Some(w) => w,
            None => {
                bad(
                    "weights",
                    weights_shown.clone(),
                    "must be an array of numbers".into(),
                );
                None
            }
        };
        for key in table.keys() {
            bad(
                key,
                String::new(),
                "unknown key (expected one of: factor, edges, runs, weights)".into(),
            );
        }
        let factor = factor?;
        // The factor: a key drawn in [vary], uniformly.
        let Some(index) = sweep.vary.iter().position(|(k, _)| k.name() == factor) else {
            bad(
                "factor",
                format!("{factor:?}"),
                "is not a drawn key: it must be one of the [vary] keys".into(),
            );
            return None;
        };
        let Dist::Uniform(lo, hi) = sweep.vary[index].1 else {
            bad(
                "factor",
                format!("{factor:?}"),
                format!(
                    "must be drawn `uniform = [a, b]` to be stratified, not {}",
                    sweep.vary[index].1
                ),
            );
            return None;
        };
        let (edges, runs) = (edges?, runs?);
        let span = (hi - lo).abs().max(f64::MIN_POSITIVE);
        let near = |a: f64, b: f64| (a - b).abs() <= TOLERANCE * span;
        if edges.len() < 3
            || !edges.windows(2).all(|w| w[0] < w[1])
            || !near(edges[0], lo)
            || !near(edges[edges.len() - 1], hi)
        {
            bad(
                "edges",
                edges_shown,
                format!(
                    "must increase from the drawn range's {} to its {} with at least one edge between (two strata or more)",
                    shown(lo),
                    shown(hi)
                ),
            );
            return None;
        }
        let strata = edges.len() - 1;
        let runs_shown = format!("{runs:?}");
        if runs.len() != strata {
            bad(
                "runs",
                runs_shown,
                format!("must give one count per stratum ({strata})"),
            );
            return None;
        }
        if let Some(h) = runs.iter().position(|&n| n < 1) {
            bad(
                "runs",
                runs_shown,
                format!(
                    "stratum {h} ({}–{}) has no draws: every stratum needs at least 1",
                    shown(edges[h]),
                    shown(edges[h + 1])
                ),
            );
            return None;
        }
        let total: i64 = runs.iter().sum();
        if total != train_runs as i64 {
            bad(
                "runs",
                runs_shown,
                format!("must sum to train_runs = {train_runs}, not {total}"),
            );
            return None;
        }
        let weights = match weights {
            None => edges
                .windows(2)
                .map(|w| (w[1] - w[0]) / (hi - lo))
                .collect(),
            Some(w) => {
                let sum: f64 = w.iter().sum();
                if w.len() != strata {
                    bad(
                        "weights",
                        weights_shown,
                        format!("must give one weight per stratum ({strata})"),
                    );
                    return None;
                }
                if w.iter().any(|x| !x.is_finite() || *x < 0.0) {
                    bad(
                        "weights",
                        weights_shown,
                        "must be finite and >= 0 (each stratum's probability)".into(),
                    );
                    return None;
                }
                if (sum - 1.0).abs() > 1e-9 {
                    bad(
                        "weights",
                        weights_shown,
                        format!("must sum to 1, not {}", shown(sum)),
                    );
                    return None;
                }
                w
            }
        };
        (problems.len() == before).then(|| Self {
            factor,
            index,
            edges,
            runs: runs.into_iter().map(|n| n as usize).collect(),
            weights,
        })
    }

    /// The stratum of training draw `run`.
    pub fn stratum(&self, run: usize) -> usize {
        let mut end = 0;
        for (h, &n) in self.runs.iter().enumerate() {
            end += n;
            if run < end {
                return h;
            }
        }
        self.runs.len() - 1
    }

    /// Training draw `run`'s weight: its stratum's probability over its stratum's draws.
    pub fn weight(&self, run: usize) -> f64 {
        let h = self.stratum(run);
        self.weights[h] / self.runs[h] as f64
    }

    /// `sweep` with the factor drawn uniformly in stratum `h`.
    pub fn sweep(&self, sweep: &Sweep, h: usize) -> Sweep {
        let mut sw = sweep.clone();
        sw.vary[self.index].1 = Dist::Uniform(self.edges[h], self.edges[h + 1]);
        sw
    }
}

/// The weighted mean of `(value, weight)` pairs: `Σ w v / Σ w` (`inf` without weight).
pub fn weighted_mean(v: &[(f64, f64)]) -> f64 {
    let w: f64 = v.iter().map(|p| p.1).sum();
    if w > 0.0 {
        v.iter().map(|p| p.0 * p.1).sum::<f64>() / w
    } else {
        f64::INFINITY
    }
}

/// The `p` quantile of the weighted empirical distribution of `v` (sorted here): the smallest
/// value whose cumulative weight reaches `p` of the total.
pub fn weighted_quantile(v: &mut [(f64, f64)], p: f64) -> f64 {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = v.iter().map(|x| x.1).sum();
    let mut acc = 0.0;
    for &(x, w) in v.iter() {
        acc += w;
        if acc >= p * total * (1.0 - 1e-12) && w > 0.0 {
            return x;
        }
    }
    v.last().map_or(f64::INFINITY, |x| x.0)
}

/// The CVaR at level `beta` of the weighted empirical distribution of `v` (sorted here): the
/// mean of its worst `1 − β` of the weight, the value at the tail's edge taken with the
/// part of its weight that falls in the tail (Rockafellar and Uryasev's CVaR of a discrete
/// distribution).
pub fn weighted_cvar(v: &mut [(f64, f64)], beta: f64) -> f64 {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = v.iter().map(|x| x.1).sum();
    let tail = (1.0 - beta) * total;
    let (mut mass, mut sum) = (0.0, 0.0);
    for &(x, w) in v.iter().rev() {
        let take = w.min(tail - mass);
        if take <= 0.0 {
            break;
        }
        mass += take;
        sum += take * x;
    }
    if mass > 0.0 {
        sum / mass
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strata of 2 and 3 runs with probabilities 0.25 and 0.75: runs 0, 1 carry 0.25 / 2 and
    /// runs 2, 3, 4 carry 0.75 / 3, and the weighted mean of the five values is the weighted
    /// stratum means, 0.25 · mean(1, 3) + 0.75 · mean(10, 20, 30) = 0.5 + 15 = 15.5.
    #[test]
    fn a_stratified_mean_is_the_weighted_stratum_means() {
        let s = Strata {
            factor: "actuator.tau_r_max".into(),
            index: 0,
            edges: vec![0.0, 1.0, 4.0],
            runs: vec![2, 3],
            weights: vec![0.25, 0.75],
        };
        assert_eq!(
            (0..5).map(|k| s.stratum(k)).collect::<Vec<_>>(),
            [0, 0, 1, 1, 1]
        );
        let values = [1.0, 3.0, 10.0, 20.0, 30.0];
        let v: Vec<(f64, f64)> = values
            .iter()
            .enumerate()
            .map(|(k, &x)| (x, s.weight(k)))
            .collect();
        assert!(((0..5).map(|k| s.weight(k)).sum::<f64>() - 1.0).abs() < 1e-15);
        let by_strata = 0.25 * (1.0 + 3.0) / 2.0 + 0.75 * (10.0 + 20.0 + 30.0) / 3.0;
        assert!((weighted_mean(&v) - by_strata).abs() < 1e-12);
        assert!((by_strata - 15.5).abs() < 1e-12);
    }

    /// The weighted distribution above puts 0.125 on 1 and on 3 and 0.25 on 10, 20 and 30:
    /// its cumulative weights are 0.125, 0.25, 0.5, 0.75, 1, so its median (0.5) is 10 and
    /// its 0.3 quantile is 10, its 0.2 quantile 3. Its CVaR at 0.6 is the mean of the worst
    /// 0.4 of the weight: 0.25 at 30 and 0.15 of the 0.25 at 20, (7.5 + 3) / 0.4 = 26.25.
    /// With equal weights the CVaR is the unweighted one's when (1 − β) n is whole: the mean
    /// of the worst 2 of 5 at β = 0.6 (objective.rs's `cvar`).
    #[test]
    fn weighted_quantiles_and_cvar_follow_the_weighted_distribution() {
        let w = [0.125, 0.125, 0.25, 0.25, 0.25];
        let x = [1.0, 3.0, 10.0, 20.0, 30.0];
        let mut v: Vec<(f64, f64)> = x.iter().copied().zip(w).collect();
        assert_eq!(weighted_quantile(&mut v, 0.5), 10.0);
        assert_eq!(weighted_quantile(&mut v, 0.3), 10.0);
        assert_eq!(weighted_quantile(&mut v, 0.2), 3.0);
        assert!((weighted_cvar(&mut v, 0.6) - 26.25).abs() < 1e-12);
        let mut equal: Vec<(f64, f64)> = x.iter().map(|&x| (x, 0.2)).collect();
        // The unweighted CVaR at 0.6 of five values: the mean of the ⌈0.4 · 5⌉ = 2 largest.
        assert!((weighted_cvar(&mut equal, 0.6) - (20.0 + 30.0) / 2.0).abs() < 1e-12);
    }
}

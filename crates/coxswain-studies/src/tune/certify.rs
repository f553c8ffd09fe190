//! The certification race of a chance-constrained tune ([`certify`]): the search's best
//! candidates, in order of training objective, each run on the certification draws in chunks
//! of [`CHUNK`] and dropped once its failures exceed what can still certify ε
//! ([`super::chance`]).

use rayon::prelude::*;

use super::chance::{CHUNK, Certificate, Chance, Raced, contenders, most_failures};
use super::file::Tune;
use super::journal::Evaluation;
use super::search::training_run;
use crate::stop;
use crate::sweep::file::Variant;

/// Runs the certification race of `tune` (which has a chance constraint) over `history` and
/// the defaults (`defaults`: the base scenario's values, as an evaluation whose index is
/// `history.len()`); `None` when a stop signal arrived. The defaults always enter the race,
/// at their place by training objective among the search's contenders: if they certify
/// before any better-scoring candidate, they are the winner.
pub fn certify(
    tune: &Tune,
    chance: &Chance,
    history: &[Evaluation],
    defaults: &Evaluation,
    pool: &rayon::ThreadPool,
) -> Option<Certificate> {
    let n = chance.certify_runs;
    let most = most_failures(chance.epsilon, n as u64);
    let mut raced = Vec::new();
    let mut winner = None;
    let mut all = history.to_vec();
    all.push(defaults.clone());
    let mut order = contenders(history, chance);
    order.retain(|&i| history[i].values != defaults.values);
    let at = order
        .iter()
        .position(|&i| history[i].objective.total_cmp(&defaults.objective).is_gt())
        .unwrap_or(order.len());
    order.insert(at, history.len());
    let history = &all;
    for index in order {
        let mut sw = tune.sweep.clone();
        sw.seed = chance.certify_seed;
        sw.seeds = vec![chance.certify_seed];
        sw.runs = n;
        sw.variants = vec![Variant {
            name: "candidate".into(),
            scenario: tune.with_values(&history[index].values),
        }];
        let (mut draws, mut failures) = (0, 0);
        let mut out = false;
        while draws < n && !out {
            let end = (draws + CHUNK).min(n);
            let failed: usize = pool.install(|| {
                (draws..end)
                    .into_par_iter()
                    .map(|k| {
                        if stop::stop_requested() {
                            return 0;
                        }
                        let (row, margins) = training_run(tune, &sw, k);
                        usize::from(!row.completed() || tune.margins.violated(&margins))
                    })
                    .sum()
            });
            if stop::stop_requested() {
                return None;
            }
            draws = end;
            failures += failed;
            out = most.is_none_or(|m| failures as u64 > m);
        }
        let certified = !out;
        raced.push(Raced {
            index,
            defaults: index == history.len() - 1,
            draws,
            failures,
            certified,
        });
        if certified {
            winner = Some(raced.len() - 1);
            break;
        }
    }
    // Uncertified, the winner is the search's best (the defaults only when alone).
    let winner = winner
        .or_else(|| raced.iter().position(|r| !r.defaults))
        .unwrap_or(0);
    Some(Certificate {
        chance: *chance,
        most_failures: most,
        raced,
        winner,
    })
}

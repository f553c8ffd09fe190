//! The search: candidates from the optimizer, each evaluated on every training draw (the
//! runs of a generation spread over the worker threads, the results gathered in order, so the
//! objective does not depend on the thread count), told back in generations; and the
//! validation of default against tuned on the validation draws, streamed to the sweep
//! writer.

use std::path::Path;

use anyhow::Context;
use rayon::prelude::*;

use super::file::Tune;
use super::journal::{Evaluation, number};
use super::optimizer::Cmaes;
use super::present::TunePresenter;
use super::strata::Strata;
use crate::progress::Progress;
use crate::stop;
use crate::sweep::file::{Sweep, Variant};
use crate::sweep::stats::{Summary, summarize};
use crate::sweep::table::Row;
use crate::sweep::write_outputs;

/// Objective and failures of each candidate (parameter values) over the training draws, or
/// `None` when a stop signal arrived (the results are then incomplete).
pub fn evaluate(
    tune: &Tune,
    candidates: &[Vec<f64>],
    pool: &rayon::ThreadPool,
) -> Option<Vec<(f64, usize)>> {
    let runs = tune.train_runs();
    let sweeps: Vec<Sweep> = candidates
        .iter()
        .map(|values| {
            let mut sw = tune.sweep.clone();
            sw.variants = vec![Variant {
                name: "candidate".into(),
                scenario: tune.with_values(values),
            }];
            sw
        })
        .collect();
    // With strata, each candidate's sweep once per stratum (the factor drawn in it).
    let strata: Vec<Vec<Sweep>> = match &tune.strata {
        None => Vec::new(),
        Some(st) => sweeps
            .iter()
            .map(|sw| (0..st.runs.len()).map(|h| st.sweep(sw, h)).collect())
            .collect(),
    };
    let rows: Vec<(Row, Vec<f64>)> = pool.install(|| {
        (0..candidates.len() * runs)
            .into_par_iter()
            .map(|j| {
                if stop::stop_requested() {
                    let row = Row::failed(j % runs, String::new(), Vec::new(), "stopped".into());
                    return (row, Vec::new());
                }
                let (c, k) = (j / runs, j % runs);
                match &tune.strata {
                    None => training_run(tune, &sweeps[c], k),
                    Some(st) => training_run(tune, &strata[c][st.stratum(k)], k),
                }
            })
            .collect()
    });
    if stop::stop_requested() {
        return None;
    }
    Some(
        rows.chunks(runs)
            .map(|rows| {
                // A run past a constraint margin counts as failed.
                let ok = |(r, v): &&(Row, Vec<f64>)| r.completed() && !tune.margins.violated(v);
                let failures = rows.iter().filter(|x| !ok(x)).count();
                if let Some(st) = &tune.strata {
                    return (stratified(tune, st, rows, &ok), failures);
                }
                let margins: Vec<&[f64]> =
                    rows.iter().filter(ok).map(|(_, v)| v.as_slice()).collect();
                let rows: Vec<&Row> = rows.iter().filter(ok).map(|(r, _)| r).collect();
                // Under a chance constraint the failures it allows pay nothing.
                let paid = match &tune.chance {
                    Some(c) => failures.saturating_sub(c.allowed(runs)),
                    None => failures,
                };
                let objective = tune.objective.value(
                    |m| rows.iter().filter_map(|r| r.metrics[m]).collect(),
                    paid,
                    tune.failure_penalty,
                ) + tune.margins.penalty(&margins);
                (objective, failures)
            })
            .collect(),
    )
}

/// A training run: its row and its margins' values.
type Training = (Row, Vec<f64>);

/// A candidate's objective over its stratified training `rows` (in draw order; `ok`: the
/// run completed within its constraint margins): each run weighs its stratum's
/// `weight / runs`, and the failures a chance constraint allows are compared with the
/// weighted failure count `n · Σ_failed weight`.
fn stratified(tune: &Tune, st: &Strata, rows: &[Training], ok: &dyn Fn(&&Training) -> bool) -> f64 {
    let n = rows.len();
    let rate: f64 = (0..n)
        .filter(|&k| !ok(&&rows[k]))
        .map(|k| st.weight(k))
        .sum();
    let weighted = rate * n as f64;
    let paid = match &tune.chance {
        // Within a rounding error of the allowance counts as the allowance.
        Some(c) => {
            let allowed = c.allowed(n) as f64;
            if weighted <= allowed + 1e-9 {
                0.0
            } else {
                weighted - allowed
            }
        }
        None => weighted,
    };
    let kept: Vec<usize> = (0..n).filter(|&k| ok(&&rows[k])).collect();
    let margins: Vec<(&[f64], f64)> = kept
        .iter()
        .map(|&k| (rows[k].1.as_slice(), st.weight(k)))
        .collect();
    tune.objective.weighted_value(
        |m| {
            kept.iter()
                .filter_map(|&k| rows[k].0.metrics[m].map(|x| (x, st.weight(k))))
                .collect()
        },
        paid,
        tune.failure_penalty,
    ) + tune.margins.weighted_penalty(&margins)
}

/// Training draw `run` of `sweep` (one variant): the sweep's own run without margins (bit
/// for bit), else with the margins' observer; the row and the margins' values.
pub fn training_run(tune: &Tune, sweep: &Sweep, run: usize) -> (Row, Vec<f64>) {
    if tune.margins.is_empty() {
        (sweep.run(run).swap_remove(0), Vec::new())
    } else {
        tune.margins.run(sweep, run)
    }
}

/// How a search ended.
#[derive(Debug)]
pub enum Searched {
    /// Every evaluation of the budget, in order, and the optimizer's step size σ of each
    /// generation (in the parameters' unit coordinates).
    Complete(Vec<Evaluation>, Vec<f64>),
    /// A stop signal arrived: the evaluations of the generations finished before it.
    Interrupted(usize),
}

/// Runs the optimizer for `tune.budget` evaluations. The first evaluations are `journaled`
/// (whole generations): their candidates are asked again and checked against it, their
/// objectives told without running them. Each generation evaluated anew is given to `record`
/// (the journal) before the next one is asked; `progress` is told the evaluations done.
pub fn search(
    tune: &Tune,
    pool: &rayon::ThreadPool,
    journaled: &[Evaluation],
    mut record: impl FnMut(&[Evaluation]) -> anyhow::Result<()>,
    mut progress: impl FnMut(usize, f64),
) -> anyhow::Result<Searched> {
    let mean: Vec<f64> = tune.params.iter().map(|p| p.unit(p.default)).collect();
    let ends = tune.restart_ends();
    let mut restart = 0;
    let mut es = Cmaes::new(mean.clone(), tune.sigma0, tune.population, tune.seed);
    let mut offset = 0;
    let mut history: Vec<Evaluation> = Vec::with_capacity(tune.budget);
    let mut best = f64::INFINITY;
    let mut sigmas = Vec::new();
    while history.len() < tune.budget {
        if history.len() == ends[restart] {
            // A plain restart: the same start and step size, the next seed.
            restart += 1;
            offset += es.generation();
            es = Cmaes::new(
                mean.clone(),
                tune.sigma0,
                tune.population,
                tune.seed.wrapping_add(restart as u64),
            );
        }
        let generation = offset + es.generation();
        sigmas.push(es.sigma());
        let units = es.ask();
        let count = units.len().min(ends[restart] - history.len());
        let values: Vec<Vec<f64>> = units[..count]
            .iter()
            .map(|u| {
                tune.params
                    .iter()
                    .zip(u)
                    .map(|(p, &x)| p.value(x))
                    .collect()
            })
            .collect();
        let start = history.len();
        let results: Vec<(f64, usize)> = if start + count <= journaled.len() {
            let old = &journaled[start..start + count];
            for (e, v) in old.iter().zip(&values) {
                let same = e.generation == generation
                    && e.values.len() == v.len()
                    && e.values
                        .iter()
                        .zip(v)
                        .all(|(a, b)| number(*a) == number(*b));
                anyhow::ensure!(
                    same,
                    "the journal's evaluation {} is not the candidate this tune file asks for: the journal is damaged or of another build; discard it with --fresh",
                    e.index
                );
            }
            old.iter().map(|e| (e.objective, e.failures)).collect()
        } else {
            match evaluate(tune, &values, pool) {
                Some(r) => r,
                None => return Ok(Searched::Interrupted(start)),
            }
        };
        let fresh: Vec<Evaluation> = values
            .into_iter()
            .zip(&results)
            .enumerate()
            .map(|(i, (values, &(objective, failures)))| Evaluation {
                index: start + i,
                generation,
                values,
                objective,
                failures,
            })
            .collect();
        if start + count > journaled.len() {
            record(&fresh).context("cannot write the tune journal")?;
        }
        for e in &fresh {
            best = best.min(e.objective);
        }
        history.extend(fresh);
        progress(history.len(), best);
        if count == units.len() {
            let f: Vec<f64> = results.iter().map(|r| r.0).collect();
            es.tell(&units, &f);
        }
    }
    Ok(Searched::Complete(history, sigmas))
}

/// The best evaluation: the lowest objective, the first of equals.
pub fn best(history: &[Evaluation]) -> &Evaluation {
    history
        .iter()
        .reduce(|a, b| if b.objective < a.objective { b } else { a })
        .expect("a budget of at least one evaluation")
}

/// Runs default and tuned (`values`) on the validation draws. With `dir`, writes what
/// a sweep writes for them there (runs.csv, the summary, and what `present` draws), in chunks
/// of runs so that memory does not grow with the draws; without, summarises them in memory.
/// `None` when a stop signal arrived. `progress` is told each validation draw done.
pub fn validate(
    tune: &Tune,
    values: &[f64],
    dir: Option<&Path>,
    present: &dyn TunePresenter,
    pool: &rayon::ThreadPool,
    progress: &Progress,
) -> anyhow::Result<Option<Summary>> {
    let sw = validation_sweep(tune, values);
    let manifest = sw.manifest(0, 1);
    let mut stopped = false;
    let mut feed = |sink: &mut dyn FnMut(Row) -> anyhow::Result<()>| -> anyhow::Result<()> {
        const CHUNK: usize = 1024;
        for start in (0..sw.runs).step_by(CHUNK) {
            let end = (start + CHUNK).min(sw.runs);
            let rows: Vec<Vec<Row>> = pool.install(|| {
                (start..end)
                    .into_par_iter()
                    .map(|k| {
                        let rows = sw.run(k);
                        progress.inc(1);
                        rows
                    })
                    .collect()
            });
            if stop::stop_requested() {
                stopped = true;
                anyhow::bail!("stopped");
            }
            for r in rows.into_iter().flatten() {
                sink(r)?;
            }
        }
        Ok(())
    };
    let result = match dir {
        Some(dir) => {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            write_outputs(dir, &manifest, true, present, |sink| feed(sink)).map(|(s, _)| s)
        }
        None => {
            let mut all = Vec::new();
            feed(&mut |r| {
                all.push(r);
                Ok(())
            })
            .map(|()| Some(summarize(&manifest, &all)))
        }
    };
    match result {
        Err(_) if stopped => Ok(None),
        Err(e) => Err(e),
        Ok(summary) => Ok(summary),
    }
}

/// The validation sweep: the training sweep's scenario and draws with the validation seed
/// and runs, and the variants `default` and `tuned`.
pub fn validation_sweep(tune: &Tune, values: &[f64]) -> Sweep {
    let mut sw = tune.sweep.clone();
    sw.name = format!("{}-validation", tune.name);
    sw.seed = tune.validate_seed;
    sw.seeds = vec![tune.validate_seed];
    sw.runs = tune.validate_runs;
    sw.hash = tune.hash.clone();
    let default = sw.variants[0].scenario.clone();
    let mut tuned = tune.with_values(values);
    tuned.name = format!("{}-tuned", tune.sweep.base.name);
    sw.variants = vec![
        Variant {
            name: "default".into(),
            scenario: default,
        },
        Variant {
            name: "tuned".into(),
            scenario: tuned,
        },
    ];
    sw
}

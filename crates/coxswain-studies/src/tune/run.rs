//! The tune's library entry, [`run`]: the search, journalled, then default against tuned on
//! the validation draws, and every output written.

use std::path::Path;

use anyhow::Context;

use super::certify::certify;
use super::chance::Certificate;
use super::file::Tune;
use super::journal::{Evaluation, JOURNAL, Journal};
use super::outputs::{Outcome, Study, best_toml, history_csv, summary_json};
use super::present::TunePresenter;
use super::search::{Searched, best, evaluate, search, validate};
use crate::output::{to_pretty, write_atomic};
use crate::progress::Progress;
use crate::sweep::stats::Summary;
use crate::warn_line;

/// A finished tune: every evaluation and the best one's values.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// Every evaluation, in order.
    pub history: Vec<Evaluation>,
    /// The winner's index in `history` (`history.len()` when the defaults won the
    /// certification race).
    pub best: usize,
    /// The winner: the best evaluation (under a chance constraint the certified one, which
    /// may be the defaults).
    pub winner: Evaluation,
    /// The defaults' objective and failures over the training draws.
    pub default: (f64, usize),
    /// Default against tuned on the validation draws.
    pub validation: Summary,
    /// The winner's certificate (with a chance constraint).
    pub certificate: Option<Certificate>,
}

/// Why [`run`] did not finish.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A stop signal arrived; `done` evaluations are in the journal (if any).
    #[error("interrupted after {done} evaluations")]
    Interrupted {
        /// Evaluations recorded.
        done: usize,
    },
    /// Anything else (the journal, an output file).
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

/// The worker pool: `threads`, or one per core.
pub fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    let n = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    rayon::ThreadPoolBuilder::new()
        .num_threads(n.max(1))
        .build()
        .context("cannot start the worker threads")
}

/// The journal's first line for `tune`.
pub fn journal_header(tune: &Tune) -> String {
    let names: Vec<&str> = tune.params.iter().map(|p| p.key.name()).collect();
    format!(
        "coxswain tune journal: hash {} params {} population {} budget {}",
        tune.hash,
        names.join(","),
        tune.population,
        tune.budget
    )
}

/// Runs `tune` on `threads` worker threads; with `out`, journals into it (continuing a
/// journal there with `resume`, discarding it with `fresh`) and writes every output (the data
/// files, and what `present` draws). `report` is told after each generation the evaluations
/// done and the best objective so far. The caller holds `out`'s lock.
pub fn run(
    tune: &Tune,
    out: Option<&Path>,
    threads: Option<usize>,
    resume: bool,
    fresh: bool,
    present: &dyn TunePresenter,
    report: impl FnMut(usize, f64),
) -> Result<Tuned, TuneError> {
    let pool = pool(threads)?;
    let n = tune.params.len();
    let (mut journal, mut journaled) = match out {
        None => (None, Vec::new()),
        Some(dir) => {
            let (j, found) = Journal::open(dir, &journal_header(tune), n, resume, fresh)
                .map_err(anyhow::Error::new)?;
            (Some(j), found)
        }
    };
    // Whole generations only: an incomplete last one is evaluated again.
    let keep = if journaled.len() >= tune.budget {
        tune.budget
    } else {
        journaled.len() - journaled.len() % tune.population
    };
    if keep < journaled.len()
        && let Some(j) = &mut journal
    {
        j.truncate(keep)
            .with_context(|| format!("cannot write {}", j.path().display()))?;
    }
    journaled.truncate(keep);
    if keep > 0 {
        warn_line!(
            "resuming {}: {keep} of {} evaluations already done",
            out.map_or_else(String::new, |d| d.join(JOURNAL).display().to_string()),
            tune.budget
        );
    }
    let searched = search(
        tune,
        &pool,
        &journaled,
        |generation| match &mut journal {
            Some(j) => j.append(generation).map_err(anyhow::Error::new),
            None => Ok(()),
        },
        report,
    )?;
    let (history, sigmas) = match searched {
        Searched::Complete(h, sigmas) => (h, sigmas),
        Searched::Interrupted(done) => return Err(TuneError::Interrupted { done }),
    };
    let defaults: Vec<f64> = tune.params.iter().map(|p| p.default).collect();
    let default = evaluate(tune, std::slice::from_ref(&defaults), &pool)
        .ok_or(TuneError::Interrupted {
            done: history.len(),
        })?
        .remove(0);
    let default_eval = Evaluation {
        index: history.len(),
        generation: 0,
        values: defaults,
        objective: default.0,
        failures: default.1,
    };
    // Under a chance constraint the winner is the first candidate of the certification race
    // that is certified, the defaults among them (else the search's best, uncertified).
    let certificate = match &tune.chance {
        None => None,
        Some(chance) => {
            warn_line!(
                "{}: certifying P(fail) <= {} on {} fresh draws (seed {})",
                tune.name,
                chance.epsilon,
                chance.certify_runs,
                chance.certify_seed
            );
            Some(certify(tune, chance, &history, &default_eval, &pool).ok_or(
                TuneError::Interrupted {
                    done: history.len(),
                },
            )?)
        }
    };
    let best_eval = match &certificate {
        Some(c) if c.raced[c.winner].defaults => default_eval.clone(),
        Some(c) => history[c.raced[c.winner].index].clone(),
        None => best(&history).clone(),
    };
    // The validation runs default and tuned on fresh draws: as long as many evaluations, so
    // its progress is shown as the search's is.
    warn_line!(
        "{}: validating default against tuned (evaluation {}) on {} draws",
        tune.name,
        best_eval.index,
        tune.validate_runs
    );
    let progress = Progress::new(
        &format!("{}: validation", tune.name),
        tune.validate_runs as u64,
        "draws",
    );
    let validation = validate(
        tune,
        &best_eval.values,
        out.map(|d| d.join("validation")).as_deref(),
        present,
        &pool,
        &progress,
    );
    progress.finish();
    let validation = validation?.ok_or(TuneError::Interrupted {
        done: history.len(),
    })?;
    let outcome = Outcome {
        history: &history,
        best: &best_eval,
        default,
        validation: &validation,
        certificate: certificate.as_ref(),
    };
    if let Some(dir) = out {
        let study = Study {
            objective: &tune.objective.text,
            penalty: tune.failure_penalty,
            train_runs: tune.train_runs(),
            names: tune
                .params
                .iter()
                .map(|p| p.key.name().to_owned())
                .collect(),
            units: history
                .iter()
                .map(|e| {
                    tune.params
                        .iter()
                        .zip(&e.values)
                        .map(|(p, &v)| p.unit(v))
                        .collect()
                })
                .collect(),
            sigmas,
        };
        write_atomic(
            &dir.join("history.csv"),
            history_csv(tune, &history).as_bytes(),
        )?;
        write_atomic(
            &dir.join("summary.json"),
            &to_pretty(&summary_json(tune, &outcome)),
        )?;
        present.tune(dir, tune, &outcome, &study)?;
        write_atomic(
            &dir.join("best.toml"),
            best_toml(tune, &best_eval, default, certificate.as_ref()).as_bytes(),
        )?;
        if let Some(j) = journal {
            let path = j.path().to_path_buf();
            drop(j);
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(Tuned {
        best: best_eval.index,
        winner: best_eval.clone(),
        history,
        default,
        validation,
        certificate,
    })
}

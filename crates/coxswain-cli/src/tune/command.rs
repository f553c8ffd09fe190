//! `coxswain tune TUNEFILE --out DIR`: checks the file (nothing written on a problem), locks
//! `DIR`, continues or starts the journal, searches, validates, writes the outputs, removes
//! the journal.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

use super::figure::{Study, convergence};
use super::file::Tune;
use super::journal::{Evaluation, JOURNAL, Journal};
use super::report::{Outcome, best_toml, history_csv, report_html, summary_json};
use super::search::{Searched, best, evaluate, search, validate};
use crate::failure::Failure;
use crate::output::{to_pretty, write_atomic};
use crate::rundir::claim_out_dir;
use crate::sweep::stats::Summary;
use crate::{say, warn_line};

/// `coxswain tune` arguments.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// The tune file (TOML; see docs/tune.md).
    pub tune: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Continue the partial tune in --out (its tune.journal) to the result an uninterrupted
    /// run gives.
    #[arg(long, conflicts_with = "fresh")]
    pub resume: bool,
    /// Discard a partial tune in --out (its tune.journal) and start over.
    #[arg(long)]
    pub fresh: bool,
    /// The figure's width (`--figure-width`).
    #[command(flatten)]
    pub figures: crate::figures::FigureArgs,
}

/// A finished tune: every evaluation and the best one's values.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// Every evaluation, in order.
    pub history: Vec<Evaluation>,
    /// The best evaluation's index in `history`.
    pub best: usize,
    /// The defaults' objective and failures over the training draws.
    pub default: (f64, usize),
    /// Default against tuned on the validation draws.
    pub validation: Summary,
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

/// Progress on stderr: a bar on a terminal, otherwise a line at each tenth of the budget.
fn reporter(tune: &Tune) -> impl FnMut(usize, f64) {
    let terminal = std::io::stderr().is_terminal();
    let bar = if terminal {
        indicatif::ProgressBar::new(tune.budget as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} evaluations  {msg}  elapsed {elapsed_precise}  ETA {eta_precise}",
    ) {
        bar.set_style(style);
    }
    let (budget, name) = (tune.budget, tune.name.clone());
    let mut shown = 0usize;
    move |done, best| {
        bar.set_position(done as u64);
        bar.set_message(format!("best {}", crate::sweep::stats::fmt_num(Some(best))));
        if done == budget {
            bar.finish_and_clear();
        }
        let tenth = done * 10 / budget;
        if !terminal && tenth > shown {
            shown = tenth;
            warn_line!(
                "{name}: {done}/{budget} evaluations, best objective {}",
                crate::sweep::stats::fmt_num(Some(best))
            );
        }
    }
}

/// Runs `tune` on `threads` worker threads; with `out`, journals into it (continuing a
/// journal there with `resume`, discarding it with `fresh`) and writes every output. The
/// caller holds `out`'s lock.
pub fn run(
    tune: &Tune,
    out: Option<&Path>,
    threads: Option<usize>,
    resume: bool,
    fresh: bool,
    width: Option<crate::figures::FigureWidth>,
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
        reporter(tune),
    )?;
    let (history, sigmas) = match searched {
        Searched::Complete(h, sigmas) => (h, sigmas),
        Searched::Interrupted(done) => return Err(TuneError::Interrupted { done }),
    };
    let best_eval = best(&history).clone();
    let defaults: Vec<f64> = tune.params.iter().map(|p| p.default).collect();
    let default = evaluate(tune, &[defaults], &pool)
        .ok_or(TuneError::Interrupted {
            done: history.len(),
        })?
        .remove(0);
    // The validation runs default and tuned on fresh draws: as long as many evaluations, so
    // its progress is shown as the search's is.
    warn_line!(
        "{}: validating default against tuned (evaluation {}) on {} draws",
        tune.name,
        best_eval.index,
        tune.validate_runs
    );
    let progress = crate::progress::Progress::new(
        &format!("{}: validation", tune.name),
        tune.validate_runs as u64,
        "draws",
    );
    let validation = validate(
        tune,
        &best_eval.values,
        out.map(|d| d.join("validation")).as_deref(),
        width,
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
        let figure = convergence(&history, &study, &dir.join("convergence"), width)
            .context("drawing the convergence figure")?;
        write_atomic(
            &dir.join("history.csv"),
            history_csv(tune, &history).as_bytes(),
        )?;
        write_atomic(
            &dir.join("summary.json"),
            &to_pretty(&summary_json(tune, &outcome)),
        )?;
        write_atomic(
            &dir.join("report.html"),
            report_html(tune, &outcome, (&figure.0, &figure.1, &figure.2)).as_bytes(),
        )?;
        write_atomic(
            &dir.join("best.toml"),
            best_toml(tune, &best_eval, default).as_bytes(),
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
        history,
        default,
        validation,
    })
}

/// `coxswain tune`.
pub fn tune_command(args: &TuneArgs) -> Result<ExitCode, Failure> {
    let tune = Tune::load(&args.tune).map_err(Failure::input)?;
    let _lock = claim_out_dir(&args.out, "--out")?;
    let start = std::time::Instant::now();
    let result = run(
        &tune,
        Some(&args.out),
        args.threads.map(|t| t as usize),
        args.resume,
        args.fresh,
        args.figures.figure_width,
    );
    let tuned = match result {
        Ok(t) => t,
        Err(TuneError::Interrupted { done }) => {
            return Err(Failure::interrupted_with(&format!(
                "{} records {done} of {} evaluations: run the same command with --resume to continue (--fresh starts over)",
                args.out.join(JOURNAL).display(),
                tune.budget
            )));
        }
        Err(TuneError::Other(e)) => {
            let journal_problem = e.downcast_ref::<super::journal::JournalError>().is_some()
                || e.chain().any(|c| c.to_string().contains("--fresh"));
            return Err(if journal_problem {
                Failure::input_chain(e)
            } else {
                Failure::runtime(e)
            });
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    let best = &tuned.history[tuned.best];
    let v = &tuned.validation.variants;
    say!(
        "{}: {} evaluations x {} training runs in {elapsed:.1} s; best objective {} (defaults {}), evaluation {} -> {}",
        tune.name,
        tune.budget,
        tune.train_runs(),
        crate::sweep::stats::fmt_num(Some(best.objective)),
        crate::sweep::stats::fmt_num(Some(tuned.default.0)),
        best.index,
        args.out.display()
    );
    say!(
        "validation ({} draws): failed default {} / tuned {}",
        tune.validate_runs,
        v[0].failed,
        v[1].failed
    );
    Ok(ExitCode::SUCCESS)
}

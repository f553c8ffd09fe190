//! `coxswain tune TUNEFILE --out DIR`: checks the file (nothing written on a problem), locks
//! `DIR`, and runs [`coxswain_studies::tune::run()`] (which continues or starts the journal,
//! searches, validates, writes the outputs and removes the journal) with the search's progress
//! on stderr and the command line's figure and report.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use coxswain_studies::failure::Failure;
use coxswain_studies::rundir::claim_out_dir;
use coxswain_studies::sweep::stats::fmt_num;
use coxswain_studies::sweep::summary::p_text;
use coxswain_studies::tune::journal::{JOURNAL, JournalError};
use coxswain_studies::tune::outputs::{certificate_text, verdict};
use coxswain_studies::tune::{Tune, TuneError, run};
use coxswain_studies::{say, warn_line};

use super::drawn::DrawnTune;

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
        bar.set_message(format!("best {}", fmt_num(Some(best))));
        if done == budget {
            bar.finish_and_clear();
        }
        let tenth = done * 10 / budget;
        if !terminal && tenth > shown {
            shown = tenth;
            warn_line!(
                "{name}: {done}/{budget} evaluations, best objective {}",
                fmt_num(Some(best))
            );
        }
    }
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
        &DrawnTune {
            width: args.figures.figure_width,
        },
        reporter(&tune),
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
            let journal_problem = e.downcast_ref::<JournalError>().is_some()
                || e.chain().any(|c| c.to_string().contains("--fresh"));
            return Err(if journal_problem {
                Failure::input_chain(e)
            } else {
                Failure::runtime(e)
            });
        }
    };
    let elapsed = start.elapsed().as_secs_f64();
    let best = &tuned.winner;
    let which = if best.index == tuned.history.len() {
        "the defaults".to_owned()
    } else {
        format!("evaluation {}", best.index)
    };
    let v = &tuned.validation.variants;
    say!(
        "{}: {} evaluations x {} training runs in {elapsed:.1} s; best objective {} (defaults {}), {} -> {}",
        tune.name,
        tune.budget,
        tune.train_runs(),
        fmt_num(Some(best.objective)),
        fmt_num(Some(tuned.default.0)),
        which,
        args.out.display()
    );
    if let Some(c) = &tuned.certificate {
        say!("{}", certificate_text(c));
    }
    match tuned.validation.failure_tests.first() {
        Some(t) => say!(
            "validation ({} draws): failed default {} / tuned {}; paired, only default {} / only tuned {}, McNemar p {}: {}",
            tune.validate_runs,
            v[0].failed,
            v[1].failed,
            t.b,
            t.c,
            p_text(Some(t.p)),
            verdict(t)
        ),
        None => say!(
            "validation ({} draws): failed default {} / tuned {}",
            tune.validate_runs,
            v[0].failed,
            v[1].failed
        ),
    }
    Ok(ExitCode::SUCCESS)
}

//! Command-line parsing and the dispatch to the subcommands; the exit codes are
//! [`Failure`]'s: 0 (success), 1 (a run failed: singularity, non-finite value, divergence),
//! 2 (bad input: arguments, files, keys, values, an output directory in use), 130/143/129
//! (stopped by SIGINT/SIGTERM/SIGHUP), 141 (standard output closed).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::PossibleValuesParser;
use clap::{Parser, Subcommand};

pub use coxswain_studies::failure::Failure;
use coxswain_studies::rundir::{RunRequest, run_command};
pub use coxswain_studies::rundir::{
    claim_out_dir, create_out_dir, run_to_dir, run_to_dir_with, with_scheme,
};
use coxswain_studies::scenario::controllers;
use coxswain_studies::warn_line;

use crate::signals;

/// The command line: `--help` opens with [`tagline`].
#[derive(Debug, Parser)]
#[command(name = "coxswain", version, about = tagline(), long_about = None)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// What `coxswain --help` says first: the tool and its registered tracking controllers (the
/// open-loop schedule, which tracks nothing, aside), from the scheme registry.
pub fn tagline() -> String {
    let labels: Vec<&str> = controllers::CONTROLLERS
        .iter()
        .filter(|k| k.scheme != "open-loop")
        .map(|k| k.label)
        .collect();
    format!(
        "Simulate, compare and reproduce trajectory-tracking controllers for underactuated \
         marine surface vessels ({} and your own).",
        labels.join(", ")
    )
}

/// The registered schemes, for `--controller`.
fn scheme_parser() -> PossibleValuesParser {
    PossibleValuesParser::new(controllers::CONTROLLERS.iter().map(|k| k.scheme))
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario file; write DIR/timeseries.csv and DIR/summary.json (and, with
    /// --record, an MCAP recording).
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Override the scenario's controller.scheme.
        #[arg(long, value_parser = scheme_parser())]
        controller: Option<String>,
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Keep every K-th row of the time series (metrics still use every step).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
        log_every: u64,
        /// The recording (`--record`, `--force`).
        #[command(flatten)]
        record: crate::record::RecordArgs,
    },
    /// Check files without running them: scenarios, sweep, tune, envelope, controller and
    /// vessel files, told apart by their top-level keys (first match: `train_runs` a tune
    /// file, `sweep` an envelope file, `base` a sweep file, `scheme` a controller file, `model`, `mass` or `linear_damping` a vessel
    /// file, otherwise a scenario); each validated as its command reads it (a controller or
    /// vessel file in the default scenario). Prints one ok line per good file, with its kind,
    /// and every problem of the others (exit code 2).
    Check {
        /// The files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
    },
    /// Compare controllers on one scenario: every run's files, figures, one metrics table
    /// (metrics.md, metrics.json) and report.html.
    Compare(crate::compare::CompareArgs),
    /// Reproduce the paper: Case 1 and 2 with both schemes, Figures 1–16, metrics, Theorem 1's
    /// certificate, the claims, report.
    Reproduce {
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// The figures' width (`--figure-width`).
        #[command(flatten)]
        figures: crate::figures::FigureArgs,
        /// The settling bands of |z_e| the claims are checked at (m, comma-separated, each
        /// positive).
        #[arg(long, default_value = "0.5,0.2,0.1,0.05")]
        bands: String,
    },
    /// Robustness sweep: many runs of a base scenario with drawn values, every variant on the
    /// same draws; writes runs.csv, summary.json/md, plots and report.html (docs/sweeps.md).
    Sweep(crate::sweep::SweepArgs),
    /// Combine the outputs of `sweep --shard I/N` into what one machine would have written.
    Merge(crate::sweep::MergeArgs),
    /// Operating envelope: the critical value of one key a sweep varies where each variant's
    /// failure probability crosses p*, with its interval; writes envelope.csv/json/md, a
    /// figure and report.html (docs/envelope.md).
    Envelope(crate::envelope::EnvelopeArgs),
    /// Tune gains over drawn conditions (CMA-ES), validated on held-out draws; writes
    /// best.toml, history.csv, summary.json, a convergence figure and report.html
    /// (docs/tune.md).
    Tune(crate::tune::TuneArgs),
}

/// Parses the process arguments, runs the subcommand and maps the result to an exit code.
pub fn main() -> ExitCode {
    crate::progress::install();
    if let Err(e) = signals::install() {
        warn_line!("warning: cannot install the signal handlers: {e}");
    }
    let cli = Cli::parse();
    // A signal that arrived after the last simulation step (while figures or reports were
    // written) still ends the process with its code, once every file is complete.
    let result = dispatch(cli).and_then(|code| match coxswain_studies::stop::received() {
        Some(_) => Err(Failure::interrupted()),
        None => Ok(code),
    });
    match result {
        Ok(code) => code,
        Err(f) => {
            for line in f.message.lines() {
                warn_line!("error: {line}");
            }
            ExitCode::from(f.code)
        }
    }
}

/// Runs a parsed command line.
pub fn dispatch(cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command {
        Command::Run {
            scenario,
            controller,
            out,
            log_every,
            record,
        } => run_command(
            &scenario,
            controller.as_deref(),
            &out,
            &RunRequest {
                log_every: log_every as usize,
                record: record.record.as_deref(),
                force: record.force,
            },
        ),
        Command::Check { scenarios } => crate::check::check_command(&scenarios),
        Command::Compare(args) => crate::compare::compare_command(&args),
        Command::Reproduce {
            out,
            figures,
            bands,
        } => {
            let bands =
                coxswain_studies::theory::bands::parse_bands(&bands).map_err(Failure::input)?;
            crate::reproduce::reproduce(&out, figures.figure_width, &bands)
        }
        Command::Sweep(args) => crate::sweep::sweep_command(&args),
        Command::Merge(args) => crate::sweep::merge_command(&args),
        Command::Tune(args) => crate::tune::tune_command(&args),
        Command::Envelope(args) => crate::envelope::envelope_command(&args),
    }
}

//! `coxswain sweep` and `coxswain merge`: the commands over the sweeps of
//! [`coxswain_studies::sweep`], and the sweep's figures ([`plot`]: the box plots;
//! [`factors_plot`]: where each variant fails) and report ([`report`], with
//! [`failures_report`]'s sections).
//!
//! This module holds the commands: it runs the indices, then writes the outputs.

pub mod drawn;
pub mod factors_plot;
pub mod failures_report;
pub mod plot;
pub mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use coxswain::sim::Discard;

use coxswain_studies::failure::Failure;
use coxswain_studies::output::write_atomic;
use coxswain_studies::rundir::{claim_out_dir, create_out_dir, run_to_dir};
use coxswain_studies::sweep::resume::ProgressLog;
use coxswain_studies::sweep::stream::{Ended, run_positions, shard_len};
use coxswain_studies::sweep::table::{Manifest, Row, runs_csv};
use coxswain_studies::sweep::{MAX_RUNS, Sweep, checked_draw, merge, summary, write_outputs};
use coxswain_studies::{say, warn_line};

use drawn::DrawnSweep;

/// `coxswain sweep` arguments.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (TOML; see docs/sweeps.md).
    pub sweep: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Run only the runs with index % N == I and write runs.csv + manifest.json for them
    /// (combine the shards with `coxswain merge`). `auto` takes I and N from a Slurm job
    /// array (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT) or from a
    /// Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with N from --shards).
    #[arg(long, value_name = "I/N|auto", conflicts_with = "rerun")]
    pub shard: Option<String>,
    /// The shard count N for `--shard auto` in a Kubernetes Indexed Job (its `completions`),
    /// or under Slurm for a shard submitted alone (then I = SLURM_ARRAY_TASK_ID).
    #[arg(long, value_name = "N", requires = "shard", value_parser = clap::value_parser!(u64).range(1..))]
    pub shards: Option<u64>,
    /// Discard a previous partial result in --out (its progress.log) and start over.
    #[arg(long, conflicts_with = "rerun")]
    pub fresh: bool,
    /// Re-run run K alone with every variant, writing `DIR/run-K-<variant>/` time series.
    #[arg(long, value_name = "K")]
    pub rerun: Option<usize>,
    /// Run the study on these seeds, one replicate each (instead of the sweep file's `seed`
    /// and `replicates`).
    #[arg(long, value_name = "S1,S2,...", value_delimiter = ',', num_args = 1..)]
    pub seeds: Option<Vec<u64>>,
    /// Compare every pair of variants, not only each against the baseline.
    #[arg(long)]
    pub all_pairs: bool,
    /// The plots' width (`--figure-width`).
    #[command(flatten)]
    pub figures: crate::figures::FigureArgs,
}

/// `coxswain merge` arguments.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Compare every pair of variants, not only each against the baseline.
    #[arg(long)]
    pub all_pairs: bool,
    /// The plots' width (`--figure-width`).
    #[command(flatten)]
    pub figures: crate::figures::FigureArgs,
}

/// A `--shard` value that is not `I/N` with `0 <= I < N`, or an `auto` that cannot be
/// resolved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardError {
    /// Not `I/N` with `0 <= I < N` (nor `auto`).
    #[error("--shard {shard}: must be I/N with integers 0 <= I < N, or auto")]
    Syntax {
        /// The value given.
        shard: String,
    },
    /// `--shard auto` found no scheduler's variables, or bad ones.
    #[error("--shard auto: {0}")]
    Auto(String),
    /// `--shards` without `--shard auto`.
    #[error("--shards {0}: only with --shard auto")]
    ShardsWithoutAuto(u64),
}

/// Parses `I/N` with `0 <= I < N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), ShardError> {
    let bad = || ShardError::Syntax { shard: s.into() };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Resolves `--shard` (`I/N` or `auto`) and `--shards`; `env` reads an environment variable.
/// `auto`: under Slurm (SLURM_ARRAY_TASK_ID set), I = SLURM_ARRAY_TASK_ID −
/// SLURM_ARRAY_TASK_MIN (0 when unset) and N = SLURM_ARRAY_TASK_COUNT (a contiguous array
/// such as `--array=0-3`), or, with `--shards N`, I = SLURM_ARRAY_TASK_ID (one shard
/// submitted again alone, `--array=2`); in a Kubernetes Indexed Job, I =
/// JOB_COMPLETION_INDEX and N = `--shards`.
pub fn resolve_shard(
    shard: &str,
    shards: Option<u64>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<(usize, usize), ShardError> {
    if shard.trim() != "auto" {
        if let Some(n) = shards {
            return Err(ShardError::ShardsWithoutAuto(n));
        }
        return parse_shard(shard);
    }
    let auto = |m: String| ShardError::Auto(m);
    let number = |name: &str| -> Result<Option<usize>, ShardError> {
        match env(name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse()
                .map(Some)
                .map_err(|_| auto(format!("{name}={v:?} is not a non-negative integer"))),
        }
    };
    let (i, n) = if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
        if let Some(n) = shards {
            // One shard re-submitted by hand (`--array=2`): the task ID is the shard.
            (id, n as usize)
        } else {
            let n = number("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                auto("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not".into())
            })?;
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let i = id.checked_sub(min).filter(|&i| i < n).ok_or_else(|| {
                auto(format!(
                    "SLURM_ARRAY_TASK_ID={id} with SLURM_ARRAY_TASK_MIN={min} and SLURM_ARRAY_TASK_COUNT={n}: the array must be contiguous, such as --array=0-{}",
                    n.saturating_sub(1)
                ))
            })?;
            (i, n)
        }
    } else if let Some(i) = number("JOB_COMPLETION_INDEX")? {
        let n = shards.ok_or_else(|| {
            auto("JOB_COMPLETION_INDEX is set: give the shard count (the Job's completions) with --shards N".into())
        })? as usize;
        (i, n)
    } else {
        return Err(auto(
            "neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set"
                .into(),
        ));
    };
    if i >= n {
        return Err(auto(format!("shard {i} is not below the shard count {n}")));
    }
    Ok((i, n))
}

/// The worker threads: `--threads`, or one per core.
fn thread_count(threads: Option<u64>) -> usize {
    threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        |n| n as usize,
    )
}

/// `coxswain sweep`.
pub fn sweep_command(args: &SweepArgs) -> Result<ExitCode, Failure> {
    let mut sweep = Sweep::load(&args.sweep).map_err(Failure::input)?;
    if let Some(seeds) = &args.seeds {
        sweep = sweep.with_seeds(seeds).map_err(Failure::input)?;
    }
    sweep.all_pairs |= args.all_pairs;
    let shard = match &args.shard {
        Some(s) => {
            Some(resolve_shard(s, args.shards, |k| std::env::var(k).ok()).map_err(Failure::input)?)
        }
        None => None,
    };
    if sweep.runs > MAX_RUNS {
        return Err(Failure::input(format!(
            "{}: key `runs` = {}: must be at most {MAX_RUNS} (split a larger study into several sweeps with different seeds)",
            sweep.file, sweep.runs
        )));
    }
    if sweep.total_runs() > MAX_RUNS {
        return Err(Failure::input(format!(
            "{}: key `runs` = {} on {} seeds: {} runs in all, at most {MAX_RUNS} (run fewer replicates at once)",
            sweep.file,
            sweep.runs,
            sweep.seeds.len(),
            sweep.total_runs()
        )));
    }
    if let Some(k) = args.rerun {
        return rerun(&sweep, k, &args.out);
    }
    let (index, count) = shard.unwrap_or((0, 1));
    let _lock = claim_out_dir(&args.out, "--out")?;
    let manifest = sweep.manifest(index, count);
    let total = shard_len(sweep.total_runs(), index, count);
    let nv = sweep.variants.len();
    let mut log = ProgressLog::open(&args.out, &manifest, args.fresh).map_err(Failure::input)?;
    check_log(&log, &manifest, (index, count), nv).map_err(Failure::input_chain)?;
    let resumed = log.done;
    if resumed > 0 && resumed < total {
        warn_line!(
            "resuming {}: {resumed} of {total} runs already done",
            log.path().display()
        );
    }
    let start = std::time::Instant::now();
    let ended = run_positions(
        &sweep,
        &manifest,
        (index, count),
        total,
        &mut log,
        thread_count(args.threads),
    )
    .map_err(Failure::runtime)?;
    if let Ended::Interrupted = ended {
        return Err(Failure::interrupted_with(&format!(
            "{} records {} of {total} runs: run the same command again to resume (--fresh starts over)",
            log.path().display(),
            log.done
        )));
    }
    let elapsed = start.elapsed().as_secs_f64();
    let (summary, failed) = write_outputs(
        &args.out,
        &manifest,
        count == 1,
        &DrawnSweep {
            width: args.figures.figure_width,
        },
        |f| log.for_each_run(&manifest, |rows| rows.into_iter().try_for_each(&mut *f)),
    )
    .map_err(Failure::runtime)?;
    std::fs::remove_file(log.path())
        .with_context(|| format!("cannot remove {}", log.path().display()))
        .map_err(Failure::runtime)?;
    say!(
        "{}: {} runs x {} variants in {elapsed:.1} s ({failed} failed{}) -> {}",
        sweep.name,
        total,
        nv,
        if resumed > 0 {
            format!(", {resumed} runs from an earlier attempt")
        } else {
            String::new()
        },
        args.out.display()
    );
    if let Some(s) = summary {
        coxswain_studies::failure::write_stdout(format_args!("{}", summary::console_summary(&s)))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Checks that the progress log holds runs `index, index + count, …` in order, each with
/// every variant.
fn check_log(
    log: &ProgressLog,
    m: &Manifest,
    (index, count): (usize, usize),
    nv: usize,
) -> anyhow::Result<()> {
    let mut p = 0usize;
    log.for_each_run(m, |rows| {
        let run = index + p * count;
        let ok = rows.len() == nv
            && rows
                .iter()
                .zip(&m.variants)
                .all(|(r, v)| r.run == run && r.variant == *v);
        anyhow::ensure!(
            ok,
            "{}: line {}: expected run {run} with variants {}: the log is damaged; discard it with --fresh",
            log.path().display(),
            p + 2,
            m.variants.join(", ")
        );
        p += 1;
        Ok(())
    })
}

fn rerun(sweep: &Sweep, k: usize, out: &Path) -> Result<ExitCode, Failure> {
    if k >= sweep.total_runs() {
        return Err(Failure::input(format!(
            "--rerun {k}: the sweep has runs 0..{} only",
            sweep.total_runs()
        )));
    }
    let _lock = claim_out_dir(out, "--out")?;
    let draws = sweep.draw(k);
    let mut rows = Vec::new();
    for (i, v) in sweep.variants.iter().enumerate() {
        let s = sweep.scenario(i, k, &draws);
        let row = match checked_draw(s) {
            Err(e) => {
                Row::invalid_draw(k, v.name.clone(), draws.clone(), e.to_string(), &e.problems)
            }
            Ok(s) => {
                let dir = out.join(format!("run-{k}-{}", v.name));
                create_out_dir(&dir)?;
                let o = run_to_dir(&s, &dir, 1, Discard)?;
                Row::from_outcome(k, v.name.clone(), draws.clone(), &o)
            }
        };
        say!(
            "run {k} {}: {}{}",
            v.name,
            row.status(),
            if row.error.is_empty() {
                String::new()
            } else {
                format!(": {}", row.error)
            }
        );
        rows.push(row);
    }
    let manifest = sweep.manifest(0, 1);
    let csv = runs_csv(&manifest, &rows);
    write_atomic(&out.join(format!("run-{k}.csv")), csv.as_bytes()).map_err(Failure::runtime)?;
    for ((key, _), x) in sweep.vary.iter().zip(&draws) {
        say!("  {} = {x}", key.name());
    }
    if rows.iter().all(Row::completed) {
        Ok(ExitCode::SUCCESS)
    } else {
        Ok(ExitCode::from(1))
    }
}

/// `coxswain merge`.
pub fn merge_command(args: &MergeArgs) -> Result<ExitCode, Failure> {
    let mut shards = merge::check(&args.dirs).map_err(Failure::input)?;
    shards.manifest.all_pairs |= args.all_pairs;
    let manifest = &shards.manifest;
    let _lock = claim_out_dir(&args.out, "--out")?;
    let (summary, failed) = write_outputs(
        &args.out,
        manifest,
        true,
        &DrawnSweep {
            width: args.figures.figure_width,
        },
        |f| shards.for_each_row(f),
    )
    .map_err(Failure::runtime)?;
    say!(
        "{}: merged {} shard(s), {} runs x {} variants ({failed} failed) -> {}",
        manifest.sweep,
        args.dirs.len(),
        manifest.runs,
        manifest.variants.len(),
        args.out.display()
    );
    if let Some(s) = summary {
        coxswain_studies::failure::write_stdout(format_args!("{}", summary::console_summary(&s)))?;
    }
    Ok(ExitCode::SUCCESS)
}

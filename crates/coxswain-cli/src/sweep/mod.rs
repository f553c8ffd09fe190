//! Robustness sweeps (`coxswain sweep`, `coxswain merge`): many runs of one base scenario with
//! randomly drawn disturbances, uncertainties, plant-parameter errors and initial states, each
//! run done with every variant (controller configuration) on the same draws.
//!
//! The sweep file format, the outputs and the sharding scheme are documented in
//! `docs/sweeps.md`. In short:
//! - [`Sweep::load`] reads and checks a sweep file and its base scenario (every problem is
//!   reported, one line each; nothing is run or written when there is one);
//! - [`Sweep::draw`] draws run `k`'s values from `ChaCha8Rng` seeded with `seed` on stream `k`,
//!   so a run depends on `(seed, k)` alone, whatever the thread count or shard;
//! - [`Sweep::run`] runs one index with every variant and returns one [`Row`] per variant;
//! - [`mod@file`] is the sweep file ([`Sweep`], [`Dist`], [`Variant`]), [`vary`] what it may vary;
//! - [`table`] writes and reads `runs.csv` and `manifest.json` and merges shards;
//! - [`plot`] draws the box plots and the HTML report.
//!
//! This module holds the commands: it runs the indices, then writes the outputs.

pub mod file;
pub mod plot;
pub mod stats;
pub mod table;
pub mod vary;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::Ordering;

use anyhow::Context;
use coxswain::sim::Discard;
use rayon::prelude::*;

use crate::failure::Failure;
use crate::output::{to_pretty, write_atomic};
use crate::rundir::{create_out_dir, run_to_dir};
use crate::runner::INTERRUPTED;
use file::checked_draw;
pub use file::{Dist, InvalidDraw, Sweep, SweepFileError, Variant, fnv1a};
pub use table::MergeError;
use table::{Manifest, Row, runs_csv};
pub use vary::VaryKey;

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
    /// (combine the shards with `coxswain merge`).
    #[arg(long, value_name = "I/N", conflicts_with = "rerun")]
    pub shard: Option<String>,
    /// Re-run run K alone with every variant, writing `DIR/run-K-<variant>/` time series.
    #[arg(long, value_name = "K")]
    pub rerun: Option<usize>,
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
    /// The plots' width (`--figure-width`).
    #[command(flatten)]
    pub figures: crate::figures::FigureArgs,
}

/// A `--shard` value that is not `I/N` with `0 <= I < N`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--shard {shard}: must be I/N with integers 0 <= I < N")]
pub struct ShardError {
    /// The value given.
    pub shard: String,
}

/// Parses `I/N` with `0 <= I < N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), ShardError> {
    let bad = || ShardError { shard: s.into() };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Runs `indices` (in parallel on `threads` threads, default all cores) with a progress bar on
/// a terminal; rows sorted by run index then variant order.
pub fn run_indices(
    sweep: &Sweep,
    indices: &[usize],
    threads: Option<usize>,
) -> Result<Vec<Row>, Failure> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::runtime(anyhow::anyhow!("cannot start the worker threads: {e}")))?;
    let target = if std::io::stderr().is_terminal() {
        indicatif::ProgressDrawTarget::stderr()
    } else {
        indicatif::ProgressDrawTarget::hidden()
    };
    let bar = indicatif::ProgressBar::with_draw_target(Some(indices.len() as u64), target);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} runs  elapsed {elapsed_precise}  ETA {eta_precise}",
    ) {
        bar.set_style(style);
    }
    let rows: Vec<Vec<Row>> = pool.install(|| {
        indices
            .par_iter()
            .map(|&k| {
                let rows = if INTERRUPTED.load(Ordering::Relaxed) {
                    Vec::new()
                } else {
                    sweep.run(k)
                };
                bar.inc(1);
                rows
            })
            .collect()
    });
    bar.finish_and_clear();
    if INTERRUPTED.load(Ordering::Relaxed) {
        return Err(Failure::interrupted());
    }
    Ok(rows.into_iter().flatten().collect())
}

/// `coxswain sweep`.
pub fn sweep_command(args: &SweepArgs) -> Result<ExitCode, Failure> {
    let sweep = Sweep::load(&args.sweep).map_err(Failure::input)?;
    let shard = match &args.shard {
        Some(s) => Some(parse_shard(s).map_err(Failure::input)?),
        None => None,
    };
    let threads = args.threads.map(|n| n as usize);
    if let Some(k) = args.rerun {
        return rerun(&sweep, k, &args.out);
    }
    let (index, count) = shard.unwrap_or((0, 1));
    create_out_dir(&args.out)?;
    let indices: Vec<usize> = (0..sweep.runs).filter(|k| k % count == index).collect();
    let start = std::time::Instant::now();
    let rows = run_indices(&sweep, &indices, threads)?;
    let elapsed = start.elapsed().as_secs_f64();
    let manifest = sweep.manifest(index, count);
    if count == 1 {
        write_all(&args.out, &manifest, &rows, args.figures.figure_width)
            .map_err(Failure::runtime)?;
    } else {
        write_shard(&args.out, &manifest, &rows).map_err(Failure::runtime)?;
    }
    let failed = rows.iter().filter(|r| !r.completed()).count();
    println!(
        "{}: {} runs x {} variants in {elapsed:.1} s ({failed} failed) -> {}",
        sweep.name,
        indices.len(),
        sweep.variants.len(),
        args.out.display()
    );
    if count == 1 {
        print!("{}", stats::console_summary(&manifest, &rows));
    }
    Ok(ExitCode::SUCCESS)
}

fn rerun(sweep: &Sweep, k: usize, out: &Path) -> Result<ExitCode, Failure> {
    if k >= sweep.runs {
        return Err(Failure::input(format!(
            "--rerun {k}: the sweep has runs 0..{} only",
            sweep.runs
        )));
    }
    create_out_dir(out)?;
    let draws = sweep.draw(k);
    let mut rows = Vec::new();
    for (i, v) in sweep.variants.iter().enumerate() {
        let s = sweep.scenario(i, k, &draws);
        let row = match checked_draw(s) {
            Err(e) => Row::failed(k, v.name.clone(), draws.clone(), e.to_string()),
            Ok(s) => {
                let dir = out.join(format!("run-{k}-{}", v.name));
                create_out_dir(&dir)?;
                let o = run_to_dir(&s, &dir, 1, Discard)?;
                Row::from_outcome(k, v.name.clone(), draws.clone(), &o)
            }
        };
        println!(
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
        println!("  {} = {x}", key.name());
    }
    if rows.iter().all(Row::completed) {
        Ok(ExitCode::SUCCESS)
    } else {
        Ok(ExitCode::from(1))
    }
}

/// `coxswain merge`.
pub fn merge_command(args: &MergeArgs) -> Result<ExitCode, Failure> {
    let (manifest, rows) = table::merge(&args.dirs).map_err(Failure::input)?;
    create_out_dir(&args.out)?;
    write_all(&args.out, &manifest, &rows, args.figures.figure_width).map_err(Failure::runtime)?;
    let failed = rows.iter().filter(|r| !r.completed()).count();
    println!(
        "{}: merged {} shard(s), {} runs x {} variants ({failed} failed) -> {}",
        manifest.sweep,
        args.dirs.len(),
        manifest.runs,
        manifest.variants.len(),
        args.out.display()
    );
    print!("{}", stats::console_summary(&manifest, &rows));
    Ok(ExitCode::SUCCESS)
}

/// Writes a shard's `runs.csv` and `manifest.json`.
pub fn write_shard(dir: &Path, m: &Manifest, rows: &[Row]) -> anyhow::Result<()> {
    write_atomic(&dir.join("runs.csv"), runs_csv(m, rows).as_bytes())?;
    write_atomic(&dir.join("manifest.json"), &to_pretty(&m.to_json()))
}

/// Writes every output of a whole sweep: `runs.csv`, `manifest.json`, `summary.json`,
/// `summary.md`, `plots/*.{svg,png,pdf}` (`width` wide, `None`: their default) and
/// `report.html`.
pub fn write_all(
    dir: &Path,
    m: &Manifest,
    rows: &[Row],
    width: Option<crate::figures::FigureWidth>,
) -> anyhow::Result<()> {
    let s = stats::summarize(m, rows);
    let plots =
        plot::render_all(&dir.join("plots"), &s, width).context("drawing the sweep plots")?;
    write_atomic(
        &dir.join("summary.json"),
        &to_pretty(&stats::summary_json(m, &s)),
    )?;
    write_atomic(&dir.join("summary.md"), stats::summary_md(m, &s).as_bytes())?;
    write_atomic(
        &dir.join("report.html"),
        plot::report_html(m, &s, &plots).as_bytes(),
    )?;
    write_shard(dir, m, rows)
}

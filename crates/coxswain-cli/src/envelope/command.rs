//! `coxswain envelope FILE --out DIR`: the (level, draw) positions on the sweep's worker pool
//! into the sweep's progress log (so a stopped or killed study resumes where it stopped, and
//! `--fresh` starts over), then the outputs, each written atomically: `runs.csv` (every run,
//! the sweep's columns: `run` is the position, the key's column holds the level),
//! `envelope.csv`, `envelope.json`, `envelope.md`, `plots/envelope.{svg,png,pdf}`,
//! `report.html`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;

use coxswain_studies::envelope::Envelope;
use coxswain_studies::envelope::analysis::{Analysis, analyse};
use coxswain_studies::envelope::outputs as tables;
use coxswain_studies::failure::Failure;
use coxswain_studies::output::{to_pretty, write_atomic};
use coxswain_studies::rundir::claim_out_dir;
use coxswain_studies::sweep::resume::ProgressLog;
use coxswain_studies::sweep::stream::{Ended, run_jobs};
use coxswain_studies::sweep::table::{Manifest, Row, runs_csv_line};
use coxswain_studies::{say, warn_line};

use super::{figure, report};

/// `coxswain envelope` arguments.
#[derive(Debug, clap::Args)]
pub struct EnvelopeArgs {
    /// The envelope file (TOML; see docs/envelope.md).
    pub envelope: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Discard a previous partial result in --out (its progress.log) and start over.
    #[arg(long)]
    pub fresh: bool,
    /// The figure's width (`--figure-width`).
    #[command(flatten)]
    pub figures: crate::figures::FigureArgs,
}

/// `coxswain envelope`.
pub fn envelope_command(args: &EnvelopeArgs) -> Result<ExitCode, Failure> {
    let env = Envelope::load(&args.envelope).map_err(Failure::input)?;
    let _lock = claim_out_dir(&args.out, "--out")?;
    let manifest = env.manifest();
    let total = env.positions();
    let mut log = ProgressLog::open(&args.out, &manifest, args.fresh).map_err(Failure::input)?;
    let resumed = log.done;
    if resumed > 0 && resumed < total {
        warn_line!(
            "resuming {}: {resumed} of {total} positions already done",
            log.path().display()
        );
    }
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        |n| n as usize,
    );
    let start = std::time::Instant::now();
    let job = |p: usize| env.run(p);
    let ended = run_jobs(&job, &manifest, total, &mut log, threads, "envelope")
        .map_err(Failure::runtime)?;
    if let Ended::Interrupted = ended {
        return Err(Failure::interrupted_with(&format!(
            "{} records {} of {total} positions: run the same command again to resume (--fresh starts over)",
            log.path().display(),
            log.done
        )));
    }
    let elapsed = start.elapsed().as_secs_f64();
    let fails = read_back(&env, &manifest, &log, &args.out).map_err(Failure::runtime)?;
    let analysis = analyse(&env, &fails);
    write_outputs(&args.out, &env, &analysis, args.figures.figure_width)
        .map_err(Failure::runtime)?;
    std::fs::remove_file(log.path())
        .with_context(|| format!("cannot remove {}", log.path().display()))
        .map_err(Failure::runtime)?;
    say!(
        "{}: {} levels x {} draws x {} variants in {elapsed:.1} s{} -> {}",
        env.name,
        env.levels.len(),
        env.draws,
        env.variants.len(),
        if resumed > 0 {
            format!(" ({resumed} positions from an earlier attempt)")
        } else {
            String::new()
        },
        args.out.display()
    );
    coxswain_studies::failure::write_stdout(format_args!("{}", tables::console(&env, &analysis)))?;
    Ok(ExitCode::SUCCESS)
}

/// Reads the log back in position order, streaming `runs.csv` (placed under its name when
/// complete), into `fails[variant][level][draw]`.
fn read_back(
    env: &Envelope,
    m: &Manifest,
    log: &ProgressLog,
    dir: &Path,
) -> anyhow::Result<Vec<Vec<Vec<bool>>>> {
    use std::io::Write as _;
    let names = env.variant_names();
    let mut fails = vec![vec![vec![false; env.draws]; env.levels.len()]; names.len()];
    let csv_path = dir.join("runs.csv");
    let (pending, file) = coxswain_studies::output::PendingFile::create(&csv_path)?;
    let mut csv = std::io::BufWriter::with_capacity(1 << 16, file);
    let write_err =
        |e| anyhow::Error::new(e).context(format!("cannot write {}", csv_path.display()));
    writeln!(csv, "{}", m.header()).map_err(write_err)?;
    let mut p = 0usize;
    log.for_each_run(m, |rows: Vec<Row>| {
        let ok = rows.len() == names.len()
            && rows
                .iter()
                .zip(&names)
                .all(|(r, n)| r.run == p && r.variant == *n);
        anyhow::ensure!(
            ok,
            "{}: line {}: expected position {p} with variants {}: the log is damaged; discard it with --fresh",
            log.path().display(),
            p + 2,
            names.join(", ")
        );
        let (level, draw) = env.level_and_draw(p);
        for (v, r) in rows.iter().enumerate() {
            fails[v][level][draw] = !r.completed();
            writeln!(csv, "{}", runs_csv_line(m, r)).map_err(write_err)?;
        }
        p += 1;
        Ok(())
    })?;
    anyhow::ensure!(
        p == env.positions(),
        "{}: {p} positions of {}",
        log.path().display(),
        env.positions()
    );
    let file = csv
        .into_inner()
        .map_err(|e| anyhow::Error::new(e.into_error()))
        .and_then(|f| f.sync_data().map(|()| f).map_err(anyhow::Error::new))
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    drop(file);
    pending.commit()?;
    Ok(fails)
}

/// Writes the envelope's outputs into `dir`.
pub fn write_outputs(
    dir: &Path,
    env: &Envelope,
    a: &Analysis,
    width: Option<crate::figures::FigureWidth>,
) -> anyhow::Result<()> {
    let (svg, caption) =
        figure::render(&dir.join("plots"), env, a, width).context("drawing the envelope figure")?;
    write_atomic(
        &dir.join("envelope.csv"),
        tables::envelope_csv(a).as_bytes(),
    )?;
    write_atomic(
        &dir.join("envelope.json"),
        &to_pretty(&tables::envelope_json(env, a)),
    )?;
    write_atomic(
        &dir.join("envelope.md"),
        tables::envelope_md(env, a).as_bytes(),
    )?;
    write_atomic(
        &dir.join("report.html"),
        report::report_html(env, a, &svg, &caption).as_bytes(),
    )
}

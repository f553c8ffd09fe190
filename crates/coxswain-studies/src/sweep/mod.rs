//! Robustness sweeps: many runs of one base scenario with randomly drawn disturbances,
//! uncertainties, plant-parameter errors and initial states, each run done with every variant
//! (controller configuration) on the same draws.
//!
//! The sweep file format, the outputs and the sharding scheme are documented in
//! `docs/sweeps.md`. In short:
//! - [`Sweep::load`] reads and checks a sweep file and its base scenario (every problem is
//!   reported, one line each; nothing is run or written when there is one);
//! - [`Sweep::draw`] draws run `k`'s values from `ChaCha8Rng` seeded with `seed` on stream `k`,
//!   so a run depends on `(seed, k)` alone, whatever the thread count or shard;
//! - [`Sweep::run`] runs one index with every variant and returns one [`Row`] per variant;
//! - [`mod@file`] is the sweep file ([`Sweep`], [`Dist`], [`Variant`]), [`vary`] what it may vary;
//! - [`table`] writes and reads `runs.csv` and `manifest.json`, [`merge`] checks shards;
//! - [`stream`] runs a shard's indices in bounded memory into the progress log of [`resume`];
//! - [`spill`], [`stats`] and [`compare`] summarise any number of runs in bounded memory
//!   (with the statistics of [`crate::statistics`]), [`summary`] writes the summaries;
//! - [`failures`] is why each run failed (`runs.csv`'s failure columns, the counts by kind),
//!   [`factors`] where a sweep fails (per varied key the failure rate in quantile bins, the
//!   keys ranked by their AUC), [`factors_summary`] that written out.
//!
//! This module writes a sweep's data files ([`write_outputs`]); its figures and report are a
//! front end's ([`SweepPresenter`]).

pub mod compare;
pub mod factors;
pub mod factors_summary;
pub mod failures;
pub mod file;
pub mod merge;
pub mod present;
pub mod resume;
pub mod spill;
pub mod stats;
pub mod stream;
pub mod summary;
pub mod table;
pub mod vary;

use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::Context;

use crate::output::{PendingFile, to_pretty, write_atomic};
pub use file::{
    Dist, InvalidDraw, SeedsError, Sweep, SweepFileError, Variant, checked_draw, fnv1a,
};
pub use present::SweepPresenter;
use stats::{Summarizer, Summary};
pub use table::MergeError;
use table::{Manifest, Row, runs_csv};
pub use vary::VaryKey;

/// The most runs a sweep may have (`runs`): 10⁷. Memory does not grow with the runs except
/// for the box plots' dots and the failed runs' indices (see [`stats::Summarizer`]), which
/// this keeps under 100 MB with two variants; runs.csv takes about 300 bytes per run and
/// variant.
pub const MAX_RUNS: usize = 10_000_000;

/// Writes a shard's `runs.csv` and `manifest.json`.
pub fn write_shard(dir: &Path, m: &Manifest, rows: &[Row]) -> anyhow::Result<()> {
    write_atomic(&dir.join("runs.csv"), runs_csv(m, rows).as_bytes())?;
    write_atomic(&dir.join("manifest.json"), &to_pretty(&m.to_json()))
}

/// Writes every output of a whole sweep: `runs.csv`, `manifest.json`, `summary.json`,
/// `summary.md`, and what `present` draws (the command line's: `plots/*.{svg,png,pdf}` and
/// `report.html`).
pub fn write_all(
    dir: &Path,
    m: &Manifest,
    rows: &[Row],
    present: &dyn SweepPresenter,
) -> anyhow::Result<()> {
    write_outputs(dir, m, true, present, |f| {
        rows.iter().cloned().try_for_each(&mut *f)
    })
    .map(|_| ())
}

/// A source of rows in run order: it calls its argument on each.
type RowSink<'a> = &'a mut dyn FnMut(Row) -> anyhow::Result<()>;

/// Writes a shard's outputs (`runs.csv`, `manifest.json`) or, with `whole`, every output of
/// a sweep (with what `present` draws), reading the rows once from `rows` (sorted by run, then variant) and holding none
/// of them: `runs.csv` is streamed to its temporary file and the summary's values spilled
/// ([`Summarizer::spilled`]). `runs.csv` and `manifest.json` are placed last. Returns the
/// summary (of a whole sweep) and the number of failed rows.
pub fn write_outputs(
    dir: &Path,
    m: &Manifest,
    whole: bool,
    present: &dyn SweepPresenter,
    rows: impl FnOnce(RowSink<'_>) -> anyhow::Result<()>,
) -> anyhow::Result<(Option<Summary>, usize)> {
    let csv_path = dir.join("runs.csv");
    let (pending, file) = PendingFile::create(&csv_path)?;
    let mut csv = BufWriter::with_capacity(1 << 16, file);
    let mut summarizer = if whole {
        Some(Summarizer::spilled(m, dir).context("cannot write the summary's temporary files")?)
    } else {
        None
    };
    let mut failed = 0usize;
    let write_err =
        |e| anyhow::Error::new(e).context(format!("cannot write {}", csv_path.display()));
    writeln!(csv, "{}", m.header()).map_err(write_err)?;
    rows(&mut |r: Row| {
        failed += usize::from(!r.completed());
        writeln!(csv, "{}", table::runs_csv_line(m, &r)).map_err(write_err)?;
        if let Some(s) = &mut summarizer {
            s.add(&r)
                .context("cannot write the summary's temporary files")?;
        }
        Ok(())
    })?;
    let file = csv
        .into_inner()
        .map_err(|e| anyhow::Error::new(e.into_error()))
        .and_then(|f| f.sync_data().map(|()| f).map_err(anyhow::Error::new))
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    drop(file);
    let summary = match summarizer {
        None => None,
        Some(s) => {
            let s = s
                .finish()
                .context("cannot read the summary's temporary files")?;
            write_atomic(
                &dir.join("summary.json"),
                &to_pretty(&summary::summary_json(m, &s)),
            )?;
            write_atomic(
                &dir.join("summary.md"),
                summary::summary_md(m, &s).as_bytes(),
            )?;
            present.sweep(dir, m, &s)?;
            Some(s)
        }
    };
    pending.commit()?;
    write_atomic(&dir.join("manifest.json"), &to_pretty(&m.to_json()))?;
    Ok((summary, failed))
}

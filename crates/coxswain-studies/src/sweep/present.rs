//! What a front end draws beside a sweep's data files: the command line's box plots, failure
//! figures and `report.html`. The sweep writes its data (CSV, JSON, Markdown) itself and hands
//! what it summarised to a [`SweepPresenter`].

use std::path::Path;

use super::stats::Summary;
use super::table::Manifest;

/// A front end's figures and report of a whole sweep.
pub trait SweepPresenter: Sync {
    /// A whole sweep's figures and report, into `dir` (its data files are written).
    fn sweep(&self, dir: &Path, manifest: &Manifest, summary: &Summary) -> anyhow::Result<()>;
}

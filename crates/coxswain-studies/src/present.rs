//! What a front end draws beside a study's data files: a sweep's plots and report, a tune's
//! convergence figure and report. The studies write their data (CSV, JSON, Markdown, TOML)
//! themselves and hand what they summarised to a [`Present`]; the command line's draws
//! figures and writes HTML reports, [`DataOnly`] draws nothing (the Python package's).

use std::path::Path;

use crate::sweep::stats::Summary;
use crate::sweep::table::Manifest;
use crate::tune::Tune;
use crate::tune::outputs::{Outcome, Study};

/// A front end's figures and reports of the studies.
pub trait Present: Sync {
    /// A whole sweep's figures and report, into `dir` (its data files are written).
    fn sweep(&self, dir: &Path, manifest: &Manifest, summary: &Summary) -> anyhow::Result<()>;

    /// A tune's figures and report, into `dir` (its data files are written).
    fn tune(
        &self,
        dir: &Path,
        tune: &Tune,
        outcome: &Outcome<'_>,
        study: &Study<'_>,
    ) -> anyhow::Result<()>;
}

/// No figure and no report: the data files only.
#[derive(Debug, Clone, Copy, Default)]
pub struct DataOnly;

impl Present for DataOnly {
    fn sweep(&self, _: &Path, _: &Manifest, _: &Summary) -> anyhow::Result<()> {
        Ok(())
    }

    fn tune(&self, _: &Path, _: &Tune, _: &Outcome<'_>, _: &Study<'_>) -> anyhow::Result<()> {
        Ok(())
    }
}

//! The command line's [`TunePresenter`]: a tune's convergence figure and `report.html`, and its
//! validation sweep's plots and report as [`DrawnSweep`] draws them.

use std::path::Path;

use anyhow::Context;
use coxswain_studies::output::write_atomic;
use coxswain_studies::sweep::SweepPresenter;
use coxswain_studies::sweep::stats::Summary;
use coxswain_studies::sweep::table::Manifest;
use coxswain_studies::tune::outputs::{Outcome, Study};
use coxswain_studies::tune::{Tune, TunePresenter};

use super::{figure, report};
use crate::figures::FigureWidth;
use crate::sweep::drawn::DrawnSweep;

/// A tune's convergence figure `width` wide (`None`: its default) and its HTML report.
#[derive(Debug, Clone, Copy, Default)]
pub struct DrawnTune {
    /// The figure's width.
    pub width: Option<FigureWidth>,
}

impl SweepPresenter for DrawnTune {
    fn sweep(&self, dir: &Path, manifest: &Manifest, summary: &Summary) -> anyhow::Result<()> {
        DrawnSweep { width: self.width }.sweep(dir, manifest, summary)
    }
}

impl TunePresenter for DrawnTune {
    fn tune(
        &self,
        dir: &Path,
        tune: &Tune,
        outcome: &Outcome<'_>,
        study: &Study<'_>,
    ) -> anyhow::Result<()> {
        let (title, caption, svg) =
            figure::convergence(outcome.history, study, &dir.join("convergence"), self.width)
                .context("drawing the convergence figure")?;
        write_atomic(
            &dir.join("report.html"),
            report::report_html(tune, outcome, (&title, &caption, &svg)).as_bytes(),
        )
    }
}

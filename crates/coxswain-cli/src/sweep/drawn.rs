//! The command line's [`SweepPresenter`]: a sweep's box plots, failure figures and
//! `report.html`.

use std::path::Path;

use anyhow::Context;
use coxswain_studies::output::write_atomic;
use coxswain_studies::sweep::SweepPresenter;
use coxswain_studies::sweep::stats::Summary;
use coxswain_studies::sweep::table::Manifest;

use super::{factors_plot, plot, report};
use crate::figures::FigureWidth;

/// A sweep's figures `width` wide (`None`: each its default) and its HTML report.
#[derive(Debug, Clone, Copy, Default)]
pub struct DrawnSweep {
    /// The figures' width.
    pub width: Option<FigureWidth>,
}

impl SweepPresenter for DrawnSweep {
    fn sweep(&self, dir: &Path, manifest: &Manifest, summary: &Summary) -> anyhow::Result<()> {
        let plots = plot::render_all(&dir.join("plots"), summary, self.width)
            .context("drawing the sweep plots")?;
        let failure_plots = factors_plot::render_failures(&dir.join("plots"), summary, self.width)
            .context("drawing the sweep's failure figures")?;
        write_atomic(
            &dir.join("report.html"),
            report::report_html(manifest, summary, &plots, &failure_plots).as_bytes(),
        )
    }
}

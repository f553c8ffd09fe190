//! The command line's [`Present`]: a sweep's box plots, failure figures and `report.html`, a tune's
//! convergence figure and `report.html`.

use std::path::Path;

use anyhow::Context;
use coxswain_studies::output::write_atomic;
use coxswain_studies::present::Present;
use coxswain_studies::sweep::stats::Summary;
use coxswain_studies::sweep::table::Manifest;
use coxswain_studies::tune::Tune;
use coxswain_studies::tune::outputs::{Outcome, Study};

use crate::figures::FigureWidth;
use crate::sweep::{factors_plot, plot, report};
use crate::tune::{figure, report as tune_report};

/// Figures `width` wide (`None`: each its default) and the HTML reports.
#[derive(Debug, Clone, Copy, Default)]
pub struct Drawn {
    /// The figures' width.
    pub width: Option<FigureWidth>,
}

impl Drawn {
    /// Figures `width` wide.
    pub fn new(width: Option<FigureWidth>) -> Self {
        Self { width }
    }
}

impl Present for Drawn {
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
            tune_report::report_html(tune, outcome, (&title, &caption, &svg)).as_bytes(),
        )
    }
}

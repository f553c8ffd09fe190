//! The front end that draws nothing: [`DataOnly`] presents a sweep and a tune by their data
//! files alone (the Python package's). The command line's figures and reports implement the
//! same hooks, [`crate::sweep::SweepPresenter`] and [`crate::tune::TunePresenter`].

use std::path::Path;

use crate::sweep::SweepPresenter;
use crate::sweep::stats::Summary;
use crate::sweep::table::Manifest;
use crate::tune::outputs::{Outcome, Study};
use crate::tune::{Tune, TunePresenter};

/// No figure and no report: the data files only.
#[derive(Debug, Clone, Copy, Default)]
pub struct DataOnly;

impl SweepPresenter for DataOnly {
    fn sweep(&self, _: &Path, _: &Manifest, _: &Summary) -> anyhow::Result<()> {
        Ok(())
    }
}

impl TunePresenter for DataOnly {
    fn tune(&self, _: &Path, _: &Tune, _: &Outcome<'_>, _: &Study<'_>) -> anyhow::Result<()> {
        Ok(())
    }
}

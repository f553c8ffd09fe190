//! What a front end draws beside a tune's data files: the command line's convergence figure and
//! `report.html`. The tune writes its data (CSV, JSON, TOML) itself and hands what it found to
//! a [`TunePresenter`], which presents its validation sweep as a sweep's presenter does.

use std::path::Path;

use super::file::Tune;
use super::outputs::{Outcome, Study};
use crate::sweep::SweepPresenter;

/// A front end's figures and report of a tune (and, as a [`SweepPresenter`], of its validation
/// sweep).
pub trait TunePresenter: SweepPresenter {
    /// A tune's figures and report, into `dir` (its data files are written).
    fn tune(
        &self,
        dir: &Path,
        tune: &Tune,
        outcome: &Outcome<'_>,
        study: &Study<'_>,
    ) -> anyhow::Result<()>;
}

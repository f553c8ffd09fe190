//! The `--record` and `--force` flags of `coxswain run` and `coxswain compare`: an MCAP
//! recording for Foxglove and Lichtblick (docs/foxglove.md), written by the studies'
//! [`coxswain_studies::record`].

use std::path::PathBuf;

/// The recording's flags.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RecordArgs {
    /// Also record the run into this MCAP file (ending in .mcap, in an existing folder), for
    /// Foxglove or Lichtblick: every logged column, the pose, the hull, the reference path and
    /// the track (docs/foxglove.md). `compare` records every run into the one file, each
    /// under `/<label>/`.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Replace an existing --record file (without it, an existing file is an error).
    #[arg(long)]
    pub force: bool,
}

//! `coxswain tune` (docs/tune.md): the command over [`coxswain_studies::tune`], with the
//! convergence figure ([`figure`]) and the report ([`report`]).

pub mod command;
pub mod drawn;
pub mod figure;
pub mod report;

pub use command::{TuneArgs, tune_command};

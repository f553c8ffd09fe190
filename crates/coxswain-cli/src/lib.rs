//! The `coxswain` command-line tool: scenario files, runs, CSV/JSON outputs, figures, reports,
//! sweeps. The simulation itself is the `coxswain` library crate; this crate only reads,
//! writes and draws.

pub mod assemble;
pub mod bounded;
pub mod check;
pub mod claims;
pub mod cli;
pub mod compare;
pub mod envelope;
pub mod failure;
pub mod figures;
pub mod file_kind;
mod html;
pub mod lock;
pub mod output;
pub mod output_docs;
pub mod progress;
pub mod report;
pub mod reproduce;
pub mod rundir;
pub mod runner;
pub mod scenario;
pub mod signals;
pub mod stale;
pub mod statistics;
pub mod sweep;
pub mod theory;
pub mod trace;
pub mod tune;

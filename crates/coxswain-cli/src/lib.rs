//! The `coxswain` command line: argument parsing, figures, HTML reports, progress on stderr and
//! signal handling, over the application layer (`coxswain_studies`: scenario files, runs and
//! studies) and the simulation library (`coxswain`).

pub mod check;
pub mod cli;
pub mod compare;
pub mod envelope;
pub mod figures;
mod html;
pub mod progress;
pub mod record;
pub mod reproduce;
pub mod signals;
pub mod sweep;
pub mod theory;
pub mod tune;

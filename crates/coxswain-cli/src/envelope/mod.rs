//! `coxswain envelope`: the command over [`coxswain_studies::envelope`], on the sweep's worker
//! pool and progress log, with the envelope's figure ([`figure`]) and report ([`report`]).

pub mod command;
pub mod figure;
pub mod report;

pub use command::{EnvelopeArgs, envelope_command};

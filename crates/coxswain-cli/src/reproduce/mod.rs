//! `coxswain reproduce`: the command ([`command`]), the paper's claims each checked against
//! the measured numbers ([`claims`]) and the report page ([`report`]).

pub mod claims;
pub mod command;
pub mod report;

pub use command::*;

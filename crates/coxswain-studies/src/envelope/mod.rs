//! Operating envelopes: for one key a sweep varies over a uniform range (such as
//! `actuator.tau_r_max`) and each chosen variant, the critical value where the failure
//! probability over the sweep's draws of every other key crosses p*.
//!
//! The key is set to each of a few levels over its range, and every level runs the same
//! draws of the other keys (common random numbers), so that the failure rates of two levels
//! differ by the key alone. docs/envelope.md documents the file, the method and the outputs.
//!
//! - [`mod@file`]: the envelope file ([`Envelope`]) and its keys ([`ENVELOPE_KEYS`]);
//! - [`fit`]: Clopper–Pearson, the logistic fit, its crossing of p*, the bootstrap;
//! - [`analysis`]: each variant's envelope from the failures;
//! - [`outputs`]: the tables.

pub mod analysis;
pub mod file;
pub mod fit;
pub mod outputs;

pub use file::{ENVELOPE_KEYS, Envelope, EnvelopeFileError};

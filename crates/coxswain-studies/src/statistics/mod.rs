//! The statistics of studies: pure functions, no I/O, one implementation for `sweep` and
//! `tune`'s validation (and, through the Python package, for checking against scipy.stats).
//!
//! - [`binomial`]: binomial probabilities (Loader's saddle-point form), the exact
//!   Clopper–Pearson interval of a failure rate ([`clopper_pearson`]) and the exact McNemar
//!   test of paired failures ([`mcnemar`]);
//! - [`signed_rank`]: the Wilcoxon signed-rank test of paired differences ([`wilcoxon`], with
//!   scipy.stats.wilcoxon's default rules) and its null distribution;
//! - [`walsh`]: the Hodges–Lehmann estimate of a paired difference and its distribution-free
//!   interval ([`hodges_lehmann`]), selected among the Walsh averages without listing them;
//! - [`ranked`]: the median over every run with the failed runs ranked worst
//!   ([`ranked_median`]).
//!
//! Every confidence level is 95 %, two-sided (2.5 % in each tail).

pub mod binomial;
pub mod ranked;
pub mod signed_rank;
pub mod walsh;

pub use binomial::{Interval, McNemar, StatsError, clopper_pearson, mcnemar};
pub use ranked::{Ranked, ranked_median};
pub use signed_rank::{SignedRank, SignedRankMethod, wilcoxon};
pub use walsh::{HodgesLehmann, hodges_lehmann};

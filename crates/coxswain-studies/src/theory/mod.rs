//! What the paper's theory and its simulations support, measured on the runs: Theorem 1's
//! certificate (SPEC §13) and the run without the finite-time terms ([`certificate`]), the
//! convergence type of a logged error ([`convergence`]), settling at several bands and the time
//! to a fraction of the initial error ([`bands`]).

pub mod bands;
pub mod certificate;
pub mod convergence;

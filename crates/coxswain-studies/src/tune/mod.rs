//! Robust gain tuning (docs/tune.md): a controller's (or scenario's) number keys searched by
//! CMA-ES to minimise an aggregate of metrics over drawn training conditions, then default and
//! tuned compared on validation draws the search never saw.
//!
//! - [`chance`] is the chance constraint P(fail) ≤ ε and its certificate, [`certify`] the
//!   winner's certification race;
//! - [`designer`] says which keys may be tuned (the designer's, not the conditions');
//! - [`mod@file`] reads the tune file (its sweep part through the sweep file reader) and
//!   checks it against [`keys`], which lists every key ([`TUNE_KEYS`]);
//! - [`margins`] measures how near a run came to failing (constraints or penalties);
//! - [`strata`] stratifies the training draws over a drawn factor (hard-corner sampling);
//! - [`objective`] parses and evaluates the objective;
//! - [`optimizer`] is the seeded ask/tell CMA-ES;
//! - [`search`] evaluates candidates over the training draws and validates the best;
//! - [`journal`] records each generation, so that `resume` replays the search;
//! - [`outputs`] writes the data outputs, [`present`] is what a front end draws beside them, and [`mod@run`] is the library entry, [`fn@run`].

pub mod certify;
pub mod chance;
pub mod designer;
pub mod file;
pub mod journal;
pub mod keys;
pub mod margins;
pub mod objective;
pub mod optimizer;
pub mod outputs;
pub mod present;
pub mod run;
pub mod search;
pub mod strata;

pub use file::{Scale, Tune, TuneFileError, TuneParam};
pub use journal::Evaluation;
pub use keys::TUNE_KEYS;
pub use objective::{Objective, ObjectiveError};
pub use present::TunePresenter;
pub use run::{TuneError, Tuned, run};

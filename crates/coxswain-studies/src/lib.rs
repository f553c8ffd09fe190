//! The coxswain application layer, between the simulation library (`coxswain`) and its front
//! ends (the `coxswain` command line, the Python package): the files a user writes and the
//! studies run on them, with no argument parser, figure, report, progress bar or signal
//! handler of its own.
//!
//! - Files: [`scenario`] (scenario, vessel and controller files, their key registries and
//!   checks), the sweep, tune and envelope files ([`sweep::file`], [`tune::file`],
//!   [`envelope::file`]), every read bounded ([`bounded`]) and recognised ([`file_kind`]);
//! - a run: [`assemble`] builds the simulation of a checked scenario, [`runner`] runs it into
//!   step observers ([`trace`], [`output`]'s CSV, [`record`]'s MCAP), [`rundir`] into an output directory (locked
//!   by [`lock`], its leftovers cleaned by [`stale`]);
//! - studies: [`compare`], [`sweep`], [`tune`], [`envelope`] and [`theory`], with the
//!   statistics of [`statistics`], the long ones resumable through one [`journal`];
//! - the front ends' hooks: what they draw ([`present`]), their progress display
//!   ([`progress`]) and stop requests ([`stop`]); [`failure`] is the error every study ends
//!   with, carrying its exit code.

pub mod assemble;
pub mod bounded;
pub mod compare;
pub mod envelope;
pub mod failure;
pub mod file_kind;
pub mod journal;
pub mod lock;
pub mod output;
pub mod output_docs;
pub mod present;
pub mod progress;
pub mod record;
pub mod rows;
pub mod rundir;
pub mod runner;
pub mod scenario;
pub mod stale;
pub mod statistics;
pub mod stop;
pub mod sweep;
pub mod theory;
pub mod trace;
pub mod tune;

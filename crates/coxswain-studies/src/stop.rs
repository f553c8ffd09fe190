//! Stopping: a process-wide request that every running simulation stop at its next step (and
//! a study start no new run), and the record of the files placed under their final names, so
//! that what an interrupted study kept can be said truthfully ([`kept_sentence`]).
//!
//! The request is made by [`request_stop`] or by a front end's signal handler: the command
//! line's stores the signal's number in [`signal_slot`] and sets [`stop_flag`] (both atomics,
//! so that a handler stays async-signal-safe). This crate handles no signal itself.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// SIGINT's number (2 on every POSIX system).
pub const SIGINT: i32 = 2;
/// SIGTERM's number (15 on every POSIX system).
pub const SIGTERM: i32 = 15;
/// SIGHUP's number (1 on every POSIX system).
pub const SIGHUP: i32 = 1;

/// Set by a stop request.
static STOP: AtomicBool = AtomicBool::new(false);
/// The number of the signal that asked to stop (0: none recorded).
static WHICH: AtomicUsize = AtomicUsize::new(0);

/// The flag a front end's signal handler sets to ask everything to stop.
pub fn stop_flag() -> &'static AtomicBool {
    &STOP
}

/// Where a front end's signal handler stores the number of the signal that asked to stop.
pub fn signal_slot() -> &'static AtomicUsize {
    &WHICH
}

/// Whether a stop was requested: simulations stop at their next step.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// Asks everything running to stop, as a SIGINT would (for library callers and tests).
pub fn request_stop() {
    WHICH
        .compare_exchange(0, SIGINT as usize, Ordering::SeqCst, Ordering::SeqCst)
        .ok();
    STOP.store(true, Ordering::SeqCst);
}

/// The signal that asked to stop ([`SIGINT`] when stopped by [`request_stop`]), if any.
pub fn received() -> Option<i32> {
    if !stop_requested() {
        return None;
    }
    match WHICH.load(Ordering::SeqCst) {
        0 => Some(SIGINT),
        s => Some(s as i32),
    }
}

/// The conventional name of a stop signal.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGTERM => "SIGTERM",
        SIGHUP => "SIGHUP",
        _ => "SIGINT",
    }
}

/// Files this process has placed under their final names, in order.
static KEPT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Records that `path` now stands complete under its final name.
pub fn record_kept(path: &Path) {
    if let Ok(mut kept) = KEPT.lock() {
        kept.push(path.to_path_buf());
    }
}

/// The files this process placed under their final names so far.
pub fn kept_files() -> Vec<PathBuf> {
    KEPT.lock().map(|k| k.clone()).unwrap_or_default()
}

/// What an interrupted subcommand kept, in one sentence: the complete files it wrote (at most
/// a few named, then a count) or that it left none.
pub fn kept_sentence() -> String {
    let kept = kept_files();
    if kept.is_empty() {
        return "no output file was placed under its final name and no temporary file is left"
            .into();
    }
    let shown: Vec<String> = kept
        .iter()
        .take(4)
        .map(|p| p.display().to_string())
        .collect();
    let more = if kept.len() > shown.len() {
        format!(" and {} more", kept.len() - shown.len())
    } else {
        String::new()
    };
    format!(
        "kept {} complete file(s) it had finished ({}{more}); no partial or temporary file is left",
        kept.len(),
        shown.join(", ")
    )
}

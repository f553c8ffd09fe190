//! SIGINT, SIGTERM and SIGHUP: the first one asks every running simulation to stop at its
//! next step (and a sweep to start no new run); the subcommand then unwinds, its temporary
//! files are removed, and it exits with 128 + the signal's number (130, 143, 129). A second
//! signal of any of the three ends the process at once (with the same code); what that leaves
//! behind is removed by the next coxswain process writing into the directory
//! ([`crate::stale`]).
//!
//! It also records which files this process placed under their final names, so that the
//! message after an interrupt says truthfully what was kept ([`kept_files`]).

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The signals that stop a subcommand.
pub const STOP_SIGNALS: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// Set by the first stop signal (and by [`request_stop`]).
static STOP: AtomicBool = AtomicBool::new(false);
/// The number of the first stop signal received (0: none).
static WHICH: AtomicUsize = AtomicUsize::new(0);

/// Installs the handlers (once, from `main`). A handler only stores into atomics
/// (async-signal-safe); a second signal `_exit`s with 128 + its number.
pub fn install() -> std::io::Result<()> {
    for sig in STOP_SIGNALS {
        // Registered first, so it sees the flag as the previous signal left it.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, &STOP)?;
        signal_hook::flag::register_usize(sig, &WHICH, sig as usize)?;
        signal_hook::flag::register(sig, &STOP)?;
    }
    Ok(())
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

/// The signal that asked to stop (`SIGINT` when stopped by [`request_stop`]), if any.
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

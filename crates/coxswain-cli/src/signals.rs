//! SIGINT, SIGTERM and SIGHUP: the first one asks every running simulation to stop at its
//! next step (and a sweep to start no new run), through the stop request of
//! [`coxswain_studies::stop`]; the subcommand then unwinds, its temporary files are removed,
//! and it exits with 128 + the signal's number (130, 143, 129). A second signal of any of the
//! three ends the process at once (with the same code); what that leaves behind is removed by
//! the next coxswain process writing into the directory ([`coxswain_studies::stale`]).

use coxswain_studies::stop::{signal_slot, stop_flag};
use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The signals that stop a subcommand.
pub const STOP_SIGNALS: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// Installs the handlers (once, from `main`). A handler only stores into atomics
/// (async-signal-safe); a second signal `_exit`s with 128 + its number.
pub fn install() -> std::io::Result<()> {
    for sig in STOP_SIGNALS {
        // Registered first, so it sees the flag as the previous signal left it.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, stop_flag())?;
        signal_hook::flag::register_usize(sig, signal_slot(), sig as usize)?;
        signal_hook::flag::register(sig, stop_flag())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain_studies::stop;

    #[test]
    fn the_library_s_signal_numbers_are_the_system_s() {
        // The studies crate names the three signals without a signal crate: its numbers must
        // be this system's, or an interrupted run would report the wrong signal and exit code.
        assert_eq!(
            [stop::SIGINT, stop::SIGTERM, stop::SIGHUP],
            [SIGINT, SIGTERM, SIGHUP]
        );
        assert_eq!(stop::name(SIGTERM), "SIGTERM");
        assert_eq!(stop::name(SIGHUP), "SIGHUP");
        assert_eq!(stop::name(SIGINT), "SIGINT");
    }
}

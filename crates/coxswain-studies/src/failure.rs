//! The error every subcommand ends with, and its exit code: 0 (success), 1 (a run failed:
//! singularity, non-finite value, divergence), 2 (bad input: arguments, files, keys, values,
//! an output directory in use), 128 + the signal's number when stopped by a signal (130
//! SIGINT, 143 SIGTERM, 129 SIGHUP), 141 when standard output was closed (a closed pipe).

use crate::stop;

/// The exit code when standard output is a closed pipe: 128 + SIGPIPE (13), what a shell
/// reports for a process ended by SIGPIPE.
pub const CLOSED_PIPE: u8 = 141;

/// An error with its exit code.
#[derive(Debug)]
pub struct Failure {
    /// 1 for a failed run, 2 for bad input, 128 + N for signal N, 141 for a closed pipe.
    pub code: u8,
    /// What to print, one problem per line (nothing when empty).
    pub message: String,
}

impl Failure {
    /// Bad input (exit code 2).
    pub fn input(e: impl std::fmt::Display) -> Self {
        Self {
            code: 2,
            message: e.to_string(),
        }
    }

    /// Bad input with an anyhow chain (exit code 2).
    pub fn input_chain(e: anyhow::Error) -> Self {
        Self {
            code: 2,
            message: format!("{e:#}"),
        }
    }

    /// Anything else that went wrong while writing outputs (exit code 1).
    pub fn runtime(e: anyhow::Error) -> Self {
        Self {
            code: 1,
            message: format!("{e:#}"),
        }
    }

    /// Stopped by a signal (exit code 128 + its number): which signal, and what was kept
    /// ([`stop::kept_sentence`]).
    pub fn interrupted() -> Self {
        Self::interrupted_with("")
    }

    /// [`Failure::interrupted`] with a further sentence (e.g. how to resume a sweep).
    pub fn interrupted_with(note: &str) -> Self {
        let sig = stop::received().unwrap_or(stop::SIGINT);
        let mut message = format!(
            "interrupted by {}: stopped at the next step; {}",
            stop::name(sig),
            stop::kept_sentence()
        );
        if !note.is_empty() {
            message.push_str("; ");
            message.push_str(note);
        }
        Self {
            code: (128 + sig) as u8,
            message,
        }
    }

    /// Standard output is a closed pipe: stop quietly (exit code [`CLOSED_PIPE`], no message).
    pub fn closed_pipe() -> Self {
        Self {
            code: CLOSED_PIPE,
            message: String::new(),
        }
    }
}

/// Writes a line to standard output; a closed pipe (or any write error) becomes
/// [`Failure::closed_pipe`], so the subcommand stops writing and unwinds.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::failure::write_stdout(format_args!("{}\n", format_args!($($arg)*)))?
    };
}

/// Writes to standard output (see [`say!`]).
pub fn write_stdout(args: std::fmt::Arguments<'_>) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.flush())
        .map_err(|_| Failure::closed_pipe())
}

/// Writes a line to standard error, ignoring a closed pipe (never a panic).
#[macro_export]
macro_rules! warn_line {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        // Formatted first, then written whole: one system call per line (stderr is
        // unbuffered, so `writeln!` straight to it writes each fragment on its own).
        let line = format!("{}\n", format_args!($($arg)*));
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    }};
}

//! The error every subcommand ends with, and its exit code: 0 (success), 1 (a run failed:
//! singularity, non-finite value, divergence), 2 (bad input: arguments, files, keys, values),
//! 130 (interrupted).

/// An error with its exit code.
#[derive(Debug)]
pub struct Failure {
    /// 1 for a failed run, 2 for bad input, 130 for an interrupt.
    pub code: u8,
    /// What to print, one problem per line.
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

    /// The run was interrupted (exit code 130).
    pub fn interrupted() -> Self {
        Self {
            code: 130,
            message: "interrupted: no output was left under its final name".into(),
        }
    }
}

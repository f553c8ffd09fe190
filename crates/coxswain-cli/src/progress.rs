//! Progress on stderr for the long commands (`run`, `sweep`, `compare`, `reproduce`): a bar
//! on a terminal; off a terminal (a batch job's log, a pipe), one plain line at each 10 % of
//! the work, `sweep: 30 % (60 of 200 runs)` (the smallest count that reaches each tenth).
//! `compare` and `reproduce` count the figures and the report as work too ([`FIGURE_WORK`],
//! [`REPORT_WORK`]) and show percentages only. Nothing is written to stdout.
//!
//! The studies report their progress through [`coxswain_studies::progress`]; [`install`]
//! makes this module's [`Display`] their meter.

use std::io::IsTerminal;
use std::sync::{Arc, Mutex};

use coxswain_studies::progress::Meter;
use coxswain_studies::warn_line;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The work units of drawing one figure, in simulated steps: about what a figure costs against
/// a step of the reference scenario (an estimate; it only spreads the bar's motion).
pub const FIGURE_WORK: u64 = 10_000;

/// The work units of writing a report (its figures embedded), in simulated steps.
pub const REPORT_WORK: u64 = 2 * FIGURE_WORK;

/// The plain lines' state: the work done and the last tenth printed.
#[derive(Debug)]
struct Plain {
    what: String,
    unit: String,
    total: u64,
    /// (work done, tenths printed).
    state: Mutex<(u64, u64)>,
}

/// The display of one command's work (`total` units), shared between threads.
#[derive(Debug, Clone)]
pub struct Display {
    bar: ProgressBar,
    plain: Option<Arc<Plain>>,
}

/// Makes this module's [`Display`] the studies' meter (once, from `main`).
pub fn install() {
    coxswain_studies::progress::install(|what, total, unit| {
        Arc::new(Display::new(what, total, unit))
    });
}

impl Meter for Display {
    fn inc(&self, n: u64) {
        Display::inc(self, n);
    }
    fn finish(&self) {
        Display::finish(self);
    }
    fn suspend(&self, f: &mut dyn FnMut()) {
        self.bar.suspend(f);
    }
}

impl Display {
    /// `total` units of `unit` (`steps`, `runs`; empty: the work is shown in percent only) of
    /// `what` (the command): a bar when stderr is a terminal, the plain lines otherwise.
    pub fn new(what: &str, total: u64, unit: &str) -> Self {
        if std::io::stderr().is_terminal() {
            Self::bar(what, total, unit)
        } else {
            Self::lines(what, total, unit)
        }
    }

    /// No progress shown.
    pub fn hidden() -> Self {
        Self {
            bar: ProgressBar::hidden(),
            plain: None,
        }
    }

    /// A bar on stderr.
    fn bar(what: &str, total: u64, unit: &str) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        let counts = if unit.is_empty() {
            String::new()
        } else {
            format!(" ({{human_pos}}/{{human_len}} {unit})")
        };
        let template =
            format!("{{spinner}} {what} [{{bar:40}}] {{percent:>3}}%{counts} eta {{eta}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style.progress_chars("=> "));
        }
        // Cleared however the command ends (an error's early return too).
        let bar = bar.with_finish(indicatif::ProgressFinish::AndClear);
        Self { bar, plain: None }
    }

    /// The plain lines, one at each 10 % of `total`.
    pub fn lines(what: &str, total: u64, unit: &str) -> Self {
        Self {
            bar: ProgressBar::hidden(),
            plain: Some(Arc::new(Plain {
                what: what.to_owned(),
                unit: unit.to_owned(),
                total: total.max(1),
                state: Mutex::new((0, 0)),
            })),
        }
    }

    /// `n` more units done.
    pub fn inc(&self, n: u64) {
        self.bar.inc(n);
        let Some(p) = &self.plain else {
            return;
        };
        let mut state = p.state.lock().unwrap_or_else(|e| e.into_inner());
        state.0 = (state.0 + n).min(p.total);
        let tenths = state.0 * 10 / p.total;
        // Printed under the lock, so that the lines come in order.
        while state.1 < tenths {
            state.1 += 1;
            let done = if state.1 == 10 {
                p.total
            } else {
                (p.total * state.1).div_ceil(10)
            };
            if p.unit.is_empty() {
                warn_line!("{}: {} %", p.what, state.1 * 10);
            } else {
                warn_line!(
                    "{}: {} % ({done} of {} {})",
                    p.what,
                    state.1 * 10,
                    p.total,
                    p.unit
                );
            }
        }
    }

    /// The work is over: the bar is cleared (the plain lines stop where the work stopped).
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lines_count_tenths_of_the_total() {
        let p = Display::lines("test", 7, "runs");
        let Some(plain) = &p.plain else {
            panic!("plain lines")
        };
        for _ in 0..7 {
            p.inc(1);
        }
        // 7 units: after each one the tenths reached are 1, 2, 4, 5, 7, 8, 10.
        assert_eq!(*plain.state.lock().unwrap(), (7, 10));
        p.inc(5);
        assert_eq!(
            *plain.state.lock().unwrap(),
            (7, 10),
            "never past the total"
        );
    }
}

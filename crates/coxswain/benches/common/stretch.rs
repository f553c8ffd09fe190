//! The stretch timer of the step-floor benchmarks (`benches/step_floor.rs` and the command
//! line's `benches/cli_step_floor.rs`): every [`STRETCH`] steps of a run after the recorded
//! window has filled (step 2,000) are timed, and the fastest stretch is kept, in ns per step.

use std::ops::ControlFlow;
use std::time::Instant;

use coxswain::sim::{StepObserver, StepRecord};

/// The steps of one timed stretch.
pub const STRETCH: usize = 500;

/// Times every stretch of [`STRETCH`] steps after the window has filled; keeps the fastest.
pub struct Stretches {
    k: usize,
    last: Instant,
    /// The fastest stretch so far, in ns per step (infinite before the first).
    pub best: f64,
}

impl Stretches {
    /// A timer for a run about to start.
    pub fn new() -> Self {
        Self {
            k: 0,
            last: Instant::now(),
            best: f64::INFINITY,
        }
    }
}

impl StepObserver for Stretches {
    fn observe(&mut self, _: &StepRecord<'_>) -> ControlFlow<()> {
        self.k += 1;
        if self.k.is_multiple_of(STRETCH) {
            let now = Instant::now();
            if self.k > 2_000 {
                let per_step = (now - self.last).as_secs_f64() * 1e9 / STRETCH as f64;
                self.best = self.best.min(per_step);
            }
            self.last = now;
        }
        ControlFlow::Continue(())
    }
}

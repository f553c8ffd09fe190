//! Whole runs: [`Simulation::run`] (its loop, with a copy compiled for AVX2 chosen at run
//! time) and [`simulate`], a [`Simulation`] stepped to its horizon into an observer.

use crate::control::Controller;
use crate::environment::Environment;
use crate::reference::Reference;
use crate::vessel::VesselState;

use super::config::SimConfig;
use super::plant::Plant;
use super::record::{SimError, StepObserver, Termination};
use super::stepper::{Acting, Simulation};

impl<E: Environment, R: Reference, C: Controller> Simulation<E, R, C> {
    /// Steps from [`Simulation::k`] to the end of the configured horizon, streaming each
    /// step's record to `observer` (what [`simulate`] does from `k = 0`). Returns how the run
    /// ended, or the fault that stopped it; the observer has then seen every step before it.
    ///
    /// On an x86-64 CPU with AVX2 the loop runs as code compiled for AVX2 (chosen at run
    /// time), elsewhere as [`Simulation::run_portable`]. The two compile the same Rust
    /// operations in the same order, with no fused multiply-add and no reassociation (neither
    /// is permitted without an explicit request, and none is made), so IEEE 754 gives them the
    /// same result to the bit: the same scenario writes the same bytes on any x86-64 machine.
    /// The AVX2 code is faster (the step's node passes and the plant's stages are inlined
    /// into it, with AVX2's three-operand forms and wider vectors; docs/performance.md);
    /// `tests/dispatch.rs` checks the bit identity on every path of the step.
    #[allow(clippy::result_large_err)] // once per run
    pub fn run<O: StepObserver>(&mut self, observer: O) -> Result<Termination, SimError> {
        #[cfg(target_arch = "x86_64")]
        if crate::isa::has_avx2() {
            // SAFETY: the CPU has AVX2, the only feature `run_avx2` is compiled for.
            return unsafe { self.run_avx2(observer) };
        }
        self.run_steps(observer)
    }

    /// [`Simulation::run`] compiled for the baseline instruction set only (x86-64's SSE2), on
    /// any CPU: what `run` does on a CPU without AVX2, to the bit the same records and result.
    #[allow(clippy::result_large_err)] // once per run
    pub fn run_portable<O: StepObserver>(&mut self, observer: O) -> Result<Termination, SimError> {
        self.run_steps(observer)
    }

    /// [`Simulation::run`]'s loop compiled for AVX2 (and without FMA: see
    /// [`Simulation::run`]). The hot callees are `#[inline(always)]` so that they are compiled
    /// into it, not called in their baseline form.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    #[allow(clippy::result_large_err)]
    fn run_avx2<O: StepObserver>(&mut self, observer: O) -> Result<Termination, SimError> {
        self.run_steps(observer)
    }

    /// The steps of [`Simulation::run`].
    #[inline(always)]
    #[allow(clippy::result_large_err)]
    fn run_steps<O: StepObserver>(&mut self, mut observer: O) -> Result<Termination, SimError> {
        let thrust = self.thrusters.is_some();
        while !self.is_finished() {
            let k = self.k();
            let flow = if thrust {
                self.advance::<true, _>(Acting::Controller, |r| observer.observe(r))?
            } else {
                self.advance::<false, _>(Acting::Controller, |r| observer.observe(r))?
            };
            if flow.is_break() {
                return Ok(Termination::Stopped {
                    t: self.config().time(k),
                    observed: k + 1,
                });
            }
        }
        Ok(Termination::Completed {
            observed: self.config().steps + 1,
        })
    }
}

/// Runs the closed loop from `initial` for `config.steps` steps, streaming each step
/// (`k = 0..=N`) to `observer`: a [`Simulation`] stepped to its horizon. Returns how the run
/// ended, or the fault that stopped it; the observer has then seen every step before the
/// fault.
///
/// The controller's diagnostics are written into one buffer sized once, before the first step;
/// every value of them, the inputs and the estimate is checked to be finite before the step is
/// observed.
#[allow(clippy::result_large_err)] // a public signature: once per run, not per step
pub fn simulate<E, R, C, O>(
    plant: &Plant<E>,
    reference: &R,
    controller: &mut C,
    initial: VesselState,
    config: &SimConfig,
    observer: O,
) -> Result<Termination, SimError>
where
    E: Environment + Clone,
    R: Reference + ?Sized,
    C: Controller + ?Sized,
    O: StepObserver,
{
    Simulation::new(plant.clone(), reference, controller, initial, *config).run(observer)
}

//! The controller the registry builds for a scenario: FT-ORDCL and FT-NN by value, any other
//! behind `dyn Controller`.
//!
//! A simulation inlines the step of a controller it owns by value into its loop, and into the
//! loop's AVX2 copy (`coxswain`'s `isa.rs`); a step behind `dyn Controller` is called through
//! its vtable, out of line and as baseline code, which costs FT-ORDCL's step 12–17 % more (the
//! step floor of `cargo bench -p coxswain --bench step_floor`, docs/performance.md). The
//! registry knows every controller only by its parameter type, so it builds a
//! [`BuiltController`], which keeps the controllers whose step dominates a run's time by
//! value, and is what `run`, `sweep`, `tune`, `compare` and the Python package simulate.
//! The same operations run either way, so the outputs are the same to the bit.

use std::any::Any;

use coxswain::control::{Channel, ControlError, ControlInput, ControlOutput, Controller, FtOrdcl};

/// A built controller: FT-ORDCL (and FT-NN, the same type) by value, any other boxed.
pub enum BuiltController {
    /// FT-ORDCL or FT-NN, its step inlined into a simulation's loop.
    FtOrdcl(Box<FtOrdcl>),
    /// Any other controller.
    Other(Box<dyn Controller + Send>),
}

impl BuiltController {
    /// `controller`, kept by value when it is an [`FtOrdcl`].
    pub fn of<C: Controller + Send + 'static>(controller: C) -> Self {
        let mut slot = Some(controller);
        if let Some(ftordcl) = (&mut slot as &mut dyn Any).downcast_mut::<Option<FtOrdcl>>()
            && let Some(c) = ftordcl.take()
        {
            return Self::FtOrdcl(Box::new(c));
        }
        match slot {
            Some(c) => Self::Other(Box::new(c)),
            None => unreachable!("the slot is emptied only for an FtOrdcl, which has returned"),
        }
    }
}

/// Evaluates `$body` with `$c` bound to the controller that `$built` (a `&mut`
/// [`BuiltController`]) holds, as its own type: `&mut FtOrdcl` or `&mut dyn Controller`.
/// A simulation of the [`BuiltController`] itself inlines FT-ORDCL's step too, but its loop
/// then also holds the other variant's call, and its step measured some 10 % slower (425
/// against 382 ns per step on the fastest 500-step stretch of `coxswain run`'s Case 1) than
/// a loop made for FT-ORDCL alone, which this gives `run`, `sweep`, `tune` and `compare`.
macro_rules! with_controller {
    ($built:expr, |$c:ident| $body:expr) => {
        match $built {
            $crate::scenario::controllers::BuiltController::FtOrdcl($c) => {
                let $c = &mut **$c;
                $body
            }
            $crate::scenario::controllers::BuiltController::Other($c) => {
                let $c = &mut **$c;
                $body
            }
        }
    };
}
pub(crate) use with_controller;

impl From<Box<dyn Controller + Send>> for BuiltController {
    fn from(controller: Box<dyn Controller + Send>) -> Self {
        Self::Other(controller)
    }
}

impl Controller for BuiltController {
    fn channels(&self) -> &[Channel] {
        match self {
            Self::FtOrdcl(c) => c.channels(),
            Self::Other(c) => c.channels(),
        }
    }

    fn estimates_unknowns(&self) -> bool {
        match self {
            Self::FtOrdcl(c) => c.estimates_unknowns(),
            Self::Other(c) => c.estimates_unknowns(),
        }
    }

    // Inlined always, so that FT-ORDCL's step (itself inlined always) is compiled into the
    // simulation's loop.
    #[inline(always)]
    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        match self {
            Self::FtOrdcl(c) => c.step(input, diagnostics),
            Self::Other(c) => c.step(input, diagnostics),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::FtOrdcl(c) => c.reset(),
            Self::Other(c) => c.reset(),
        }
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        match self {
            Self::FtOrdcl(c) => c.applied(tau_c, tau_applied),
            Self::Other(c) => c.applied(tau_c, tau_applied),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::ops::ControlFlow;

    use coxswain::PAPER_INITIAL_STATE;
    use coxswain::control::pid::{Pid, PidParams};
    use coxswain::prelude::*;
    use coxswain::sim::{StepObserver, StepRecord, simulate};

    use super::*;

    /// Every step's state, inputs, estimate and diagnostics, as bits.
    #[derive(Default)]
    struct Bits(Vec<u64>);

    impl StepObserver for Bits {
        fn observe(&mut self, r: &StepRecord<'_>) -> ControlFlow<()> {
            let s = r.state;
            self.0
                .extend([s.x, s.y, s.phi, s.u, s.v, s.r].map(f64::to_bits));
            self.0
                .extend([r.output.tau_u, r.output.tau_r].map(f64::to_bits));
            self.0
                .extend(r.output.estimate.into_iter().flatten().map(f64::to_bits));
            self.0.extend(r.diagnostics.iter().map(|d| d.to_bits()));
            ControlFlow::Continue(())
        }
    }

    /// 20 s of Case 1 with `controller` (a simulation generic over its type, so that a
    /// [`BuiltController`]'s step is inlined into it): every step's bits.
    fn run<C: Controller + ?Sized>(controller: &mut C) -> Vec<u64> {
        let vessel = Vessel::supply();
        let plant = Plant::new(
            vessel,
            SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
        );
        let mut bits = Bits::default();
        let end = simulate(
            &plant,
            &Circle::PAPER,
            controller,
            PAPER_INITIAL_STATE,
            &SimConfig::new(20.0, 0.01),
            &mut bits,
        );
        assert!(end.unwrap().is_completed());
        bits.0
    }

    fn ftordcl(scheme: Scheme) -> FtOrdcl {
        FtOrdcl::from_params(FtOrdclParams::reference(scheme), 0.01).unwrap()
    }

    #[test]
    fn ftordcl_is_kept_by_value_and_others_boxed() {
        for scheme in [Scheme::FtOrdcl, Scheme::FtNn] {
            assert!(matches!(
                BuiltController::of(ftordcl(scheme)),
                BuiltController::FtOrdcl(_)
            ));
        }
        let pid = Pid::from_params(PidParams::default(), 0.01).unwrap();
        assert!(matches!(
            BuiltController::of(pid),
            BuiltController::Other(_)
        ));
    }

    #[test]
    fn a_built_controller_steps_as_the_controller_behind_dyn() {
        for scheme in [Scheme::FtOrdcl, Scheme::FtNn] {
            let mut boxed: Box<dyn Controller + Send> = Box::new(ftordcl(scheme));
            let mut built = BuiltController::of(ftordcl(scheme));
            let bits = run(&mut built);
            // 2001 steps, each with at least the state and the inputs.
            assert!(bits.len() > 2001 * 8);
            assert_eq!(bits, run(&mut *boxed), "{scheme:?}");
        }
        let pid = || Pid::from_params(PidParams::default(), 0.01).unwrap();
        let mut boxed: Box<dyn Controller + Send> = Box::new(pid());
        assert_eq!(run(&mut BuiltController::of(pid())), run(&mut *boxed));
    }
}

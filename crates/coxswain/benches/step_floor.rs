//! The simulation step's floor on a shared machine: the fastest 500-step stretch of 300-s
//! Case-1 FT-ORDCL runs (the reference configuration, no output), in ns per step.
//!
//! On a shared machine a whole run's wall time drifts by tens of per cent with the other
//! tenants' load (criterion's `case1_run_300s` measures the run, load included). Here every
//! 500 steps of each run are timed and the fastest stretch is kept: a stretch short enough to
//! run undisturbed at least once in many, so the figure is the step's own cost, the same to
//! about 1 % from sitting to sitting even under load. The stretches start after the recorded
//! window has filled (step 2,000), so every step is a steady one.
//!
//! Printed for `Simulation::run` (AVX2 where the CPU has it, `isa.rs`) and for
//! `Simulation::run_portable` (the baseline x86-64 code), alternating between them.
//!
//! `cargo bench -p coxswain --bench step_floor` (optional: the number of runs of each, default
//! 40).

#![allow(missing_docs)]

use std::ops::ControlFlow;
use std::time::Instant;

use coxswain::PAPER_INITIAL_STATE;
use coxswain::prelude::*;
use coxswain::sim::{Simulation, StepObserver, StepRecord};

const STRETCH: usize = 500;

/// Times every stretch of [`STRETCH`] steps after the window has filled; keeps the fastest.
struct Stretches {
    k: usize,
    last: Instant,
    best: f64,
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

/// The fastest stretch of one run, in ns per step.
fn one_run(portable: bool) -> f64 {
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let controller = FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), 0.01)
        .expect("valid parameters");
    let mut sim = Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        SimConfig::new(300.0, 0.01),
    );
    let mut timer = Stretches {
        k: 0,
        last: Instant::now(),
        best: f64::INFINITY,
    };
    let end = if portable {
        sim.run_portable(&mut timer)
    } else {
        sim.run(&mut timer)
    };
    assert!(end.expect("the run completes").is_completed());
    timer.best
}

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the run count.
    let runs = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(40)
        .max(1);
    let (mut run, mut portable) = (f64::INFINITY, f64::INFINITY);
    for i in 0..runs {
        // Alternating, so that a slow phase of the machine meets both alike.
        if i % 2 == 0 {
            run = run.min(one_run(false));
            portable = portable.min(one_run(true));
        } else {
            portable = portable.min(one_run(true));
            run = run.min(one_run(false));
        }
    }
    println!("{runs} runs of each, 300-s Case-1 FT-ORDCL, fastest {STRETCH}-step stretch:");
    println!("  Simulation::run           {run:.1} ns per step");
    println!("  Simulation::run_portable  {portable:.1} ns per step");
}

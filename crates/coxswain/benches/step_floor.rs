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
//! Printed for `Simulation::run` owning the controller (AVX2 where the CPU has it, `isa.rs`),
//! for `Simulation::run` with the controller as `Box<dyn Controller>` (the step called through
//! its vtable, not inlined into the loop, and so run as baseline code: what a controller costs
//! that the command line holds behind `dyn`) and for `Simulation::run_portable` (the baseline
//! x86-64 code), in rotation.
//!
//! `cargo bench -p coxswain --bench step_floor` (optional: the number of runs of each, default
//! 40).

#![allow(missing_docs)]

use coxswain::PAPER_INITIAL_STATE;
use coxswain::control::Controller;
use coxswain::prelude::*;
use coxswain::sim::Simulation;

#[path = "common/stretch.rs"]
mod stretch;
use stretch::{STRETCH, Stretches};

/// How a run is made.
#[derive(Clone, Copy)]
enum Mode {
    /// `run`, the simulation owning the controller.
    Owned,
    /// `run`, the controller as `Box<dyn Controller>`.
    Dyn,
    /// `run_portable`.
    Portable,
}

/// The fastest stretch of one run, in ns per step.
fn one_run(mode: Mode) -> f64 {
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let controller = FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), 0.01)
        .expect("valid parameters");
    let mut timer = Stretches::new();
    let config = SimConfig::new(300.0, 0.01);
    let end = match mode {
        Mode::Owned => Simulation::new(
            plant,
            Circle::PAPER,
            controller,
            PAPER_INITIAL_STATE,
            config,
        )
        .run(&mut timer),
        Mode::Dyn => {
            let controller: Box<dyn Controller> = Box::new(controller);
            Simulation::new(
                plant,
                Circle::PAPER,
                controller,
                PAPER_INITIAL_STATE,
                config,
            )
            .run(&mut timer)
        }
        Mode::Portable => Simulation::new(
            plant,
            Circle::PAPER,
            controller,
            PAPER_INITIAL_STATE,
            config,
        )
        .run_portable(&mut timer),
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
    let modes = [Mode::Owned, Mode::Dyn, Mode::Portable];
    let mut best = [f64::INFINITY; 3];
    for i in 0..runs {
        // In rotation, so that a slow phase of the machine meets every mode alike.
        for j in 0..modes.len() {
            let m = (i + j) % modes.len();
            best[m] = best[m].min(one_run(modes[m]));
        }
    }
    let [owned, dyn_controller, portable] = best;
    println!("{runs} runs of each, 300-s Case-1 FT-ORDCL, fastest {STRETCH}-step stretch:");
    println!("  Simulation::run, owned controller      {owned:.1} ns per step");
    println!("  Simulation::run, Box<dyn Controller>   {dyn_controller:.1} ns per step");
    println!("  Simulation::run_portable               {portable:.1} ns per step");
}

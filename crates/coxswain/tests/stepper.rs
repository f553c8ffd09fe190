//! The steppable [`Simulation`]: stepped by hand it is the whole-run [`simulate`] bit for bit,
//! the caller can be the controller, `reset` replays a run exactly, and a fault sticks.

mod common;

use common::{Rows, supply_plant};
use coxswain::prelude::*;
use coxswain::sim::StepObserver;

fn controller(scheme: Scheme, step: f64) -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(scheme), step).unwrap()
}

/// 20 s of Case 2 (2,001 steps): long enough for the window to fill and the learning to act.
fn config() -> SimConfig {
    SimConfig::new(20.0, 0.01)
}

fn whole_run(scheme: Scheme) -> Rows {
    let config = config();
    let mut c = controller(scheme, config.step);
    let mut rows = Rows::for_controller(&c);
    let end = simulate(
        &supply_plant(PaperCase::Case2),
        &Circle::PAPER,
        &mut c,
        PAPER_INITIAL_STATE,
        &config,
        &mut rows,
    )
    .unwrap();
    assert!(end.is_completed());
    rows
}

fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter()
        .map(|r| r.iter().map(|v| v.to_bits()).collect())
        .collect()
}

#[test]
fn stepping_by_hand_is_the_whole_run_bit_for_bit() {
    for scheme in [Scheme::FtOrdcl, Scheme::FtNn] {
        let expected = whole_run(scheme);
        let config = config();
        let mut sim = Simulation::new(
            supply_plant(PaperCase::Case2),
            Circle::PAPER,
            controller(scheme, config.step),
            PAPER_INITIAL_STATE,
            config,
        );
        let mut rows = Rows::for_controller(sim.controller());
        while !sim.is_finished() {
            let record = sim.step().unwrap();
            let _ = rows.observe(&record);
        }
        assert_eq!(sim.k(), config.steps + 1);
        assert_eq!(bits(&rows.rows), bits(&expected.rows), "{scheme:?}");
    }
}

#[test]
fn reset_replays_the_run_exactly() {
    let config = config();
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        controller(Scheme::FtOrdcl, config.step),
        PAPER_INITIAL_STATE,
        config,
    );
    let mut first = Rows::for_controller(sim.controller());
    for _ in 0..700 {
        let _ = first.observe(&sim.step().unwrap());
    }
    sim.reset(PAPER_INITIAL_STATE);
    assert_eq!((sim.k(), sim.t()), (0, 0.0));
    assert_eq!(*sim.state(), PAPER_INITIAL_STATE);
    let mut second = Rows::for_controller(sim.controller());
    for _ in 0..700 {
        let _ = second.observe(&sim.step().unwrap());
    }
    assert_eq!(bits(&first.rows), bits(&second.rows));
}

/// Feeding back the inputs a whole run's controller computed, with the controller not
/// running, reproduces the run's states: the plant, the hold and the disturbances are the
/// simulator's, whoever computes τ.
#[test]
fn the_caller_as_controller_drives_the_same_plant() {
    let expected = whole_run(Scheme::FtOrdcl);
    let (tau_u, tau_r) = (expected.col("tau_u"), expected.col("tau_r"));
    let state_columns: Vec<usize> = ["x", "y", "phi", "u", "v", "r"]
        .iter()
        .map(|c| expected.col(c))
        .collect();
    let config = config();
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case2),
        Circle::PAPER,
        controller(Scheme::FtOrdcl, config.step),
        PAPER_INITIAL_STATE,
        config,
    );
    for row in &expected.rows {
        let state = sim.state().to_array();
        for (i, &c) in state_columns.iter().enumerate() {
            assert_eq!(state[i].to_bits(), row[c].to_bits(), "t = {}", sim.t());
        }
        let record = sim.step_with_input([row[tau_u], row[tau_r]]).unwrap();
        assert!(record.diagnostics.is_empty());
        assert_eq!(record.output.estimate, None);
    }
}

/// The state and errors the stepper reports between steps are those of the next record.
#[test]
fn accessors_describe_the_next_step() {
    let config = config();
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        controller(Scheme::FtNn, config.step),
        PAPER_INITIAL_STATE,
        config,
    );
    for _ in 0..50 {
        let (t, state) = (sim.t(), *sim.state());
        let (reference, tracking) = (sim.reference_sample(), sim.tracking_error());
        let record = sim.step().unwrap();
        assert_eq!((record.t, record.state), (t, state));
        assert_eq!(record.reference, reference);
        assert_eq!(record.tracking, tracking);
        let diagnostics = record.diagnostics.to_vec();
        assert_eq!(diagnostics, sim.diagnostics());
    }
}

/// A non-finite input is a typed fault naming the quantity; every later step returns it until
/// `reset`, and nothing is advanced.
#[test]
fn a_fault_sticks_until_reset() {
    let config = config();
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        controller(Scheme::FtOrdcl, config.step),
        PAPER_INITIAL_STATE,
        config,
    );
    sim.step().unwrap();
    let err = sim.step_with_input([f64::NAN, 0.0]).unwrap_err();
    assert!(err.to_string().contains("tau_u"), "{err}");
    assert_eq!(sim.k(), 1);
    // The fault carries the NaN, which equals nothing: compare its message.
    assert_eq!(sim.step().unwrap_err().to_string(), err.to_string());
    assert_eq!(sim.fault().map(ToString::to_string), Some(err.to_string()));
    sim.reset(PAPER_INITIAL_STATE);
    assert!(sim.fault().is_none());
    sim.step().unwrap();
    assert_eq!(sim.k(), 1);
}

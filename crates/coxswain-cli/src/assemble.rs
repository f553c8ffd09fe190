//! The closed loop of a [`CheckedScenario`], built one way for every front end: the runner
//! (`coxswain run`, `compare`, `reproduce`, `sweep`) and the Python package's step API build
//! their plant, reference and controller here, so a model the scenario gains reaches both.

use coxswain::control::{Controller, InvalidParams};
use coxswain::environment::SinusoidalEnvironment;
use coxswain::sim::{Plant, Simulation};
use coxswain::vessel::InvalidVessel;

use crate::scenario::CheckedScenario;
use crate::scenario::paths::PathConfig;

/// The environment a scenario's plant has.
pub type ScenarioEnvironment = SinusoidalEnvironment;

/// The steppable closed loop of a scenario with controller `C`.
pub type ScenarioSimulation<C> = Simulation<ScenarioEnvironment, PathConfig, C>;

/// The scenario's true plant: the `[vessel]` in Fossen's form, the `[disturbance]`'s
/// uncertainty and disturbances (SPEC §1–2) and the `[current]` (WORLD).
pub fn plant(scenario: &CheckedScenario) -> Result<Plant<ScenarioEnvironment>, InvalidVessel> {
    let vessel = scenario.vessel_spec().check()?;
    let mut plant = Plant::new(vessel, scenario.disturbance.environment(vessel.spec()));
    plant.current = scenario.current();
    Ok(plant)
}

/// The controller the scenario's `[controller]` table describes, for its period `step`.
pub fn controller(scenario: &CheckedScenario) -> Result<Box<dyn Controller + Send>, InvalidParams> {
    scenario
        .controller
        .params()
        .build(scenario.sim_config().step)
}

/// The scenario's closed loop with `controller`, at `k = 0` from the scenario's `[initial]`
/// state: its plant, its `[reference]`, its timing, bounds and tracking task.
pub fn simulation<C: Controller>(
    scenario: &CheckedScenario,
    controller: C,
) -> Result<ScenarioSimulation<C>, InvalidVessel> {
    Ok(Simulation::new(
        plant(scenario)?,
        scenario.reference.clone(),
        controller,
        scenario.initial,
        scenario.sim_config(),
    ))
}

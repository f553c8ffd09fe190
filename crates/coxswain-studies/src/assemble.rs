//! The closed loop of a [`CheckedScenario`], built one way for every front end: the runner
//! (`coxswain run`, `compare`, `reproduce`, `sweep`) and the Python package's step API build
//! their plant, actuator, sensor, reference and controller here, so a model the scenario gains
//! reaches both.

use coxswain::actuator::{InvalidActuator, InvalidThrusters};
use coxswain::control::{Controller, InvalidParams};
use coxswain::environment::SinusoidalEnvironment;
use coxswain::guidance::InvalidLos;
use coxswain::navigation::InvalidEkf;
use coxswain::reference::Reference;
use coxswain::sensor::InvalidSensor;
use coxswain::sim::{Plant, Simulation};
use coxswain::vessel::InvalidVessel;

use crate::scenario::CheckedScenario;
use crate::scenario::controllers::BuiltController;

/// The environment a scenario's plant has.
pub type ScenarioEnvironment = SinusoidalEnvironment;

/// Why a checked scenario could not be set up (never, for a scenario that passed its checks:
/// the rules of the parts are part of the scenario's).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The controller's parameters.
    #[error(transparent)]
    Controller(#[from] InvalidParams),
    /// The vessel's data.
    #[error(transparent)]
    Vessel(#[from] InvalidVessel),
    /// The actuator's data.
    #[error(transparent)]
    Actuator(#[from] InvalidActuator),
    /// The sensor's data.
    #[error(transparent)]
    Sensor(#[from] InvalidSensor),
    /// The thrusters' data.
    #[error(transparent)]
    Thrusters(#[from] InvalidThrusters),
    /// The navigation filter's data.
    #[error(transparent)]
    Navigation(#[from] InvalidEkf),
    /// The path-following guidance's data.
    #[error(transparent)]
    PathFollowing(#[from] InvalidLos),
}

/// The scenario's true plant: the `[vessel]` in Fossen's form, the `[disturbance]`'s
/// uncertainty and disturbances (SPEC §1–2) and the `[current]` (WORLD §2).
pub fn plant(scenario: &CheckedScenario) -> Result<Plant<ScenarioEnvironment>, InvalidVessel> {
    let vessel = scenario.vessel_spec().check()?;
    let mut plant = Plant::new(vessel, scenario.disturbance.environment(vessel.spec()));
    plant.current = scenario.current();
    Ok(plant)
}

/// The controller the scenario's `[controller]` table describes, for its period `step`.
pub fn controller(scenario: &CheckedScenario) -> Result<BuiltController, InvalidParams> {
    scenario
        .controller
        .params()
        .build(scenario.sim_config().step)
}

/// The scenario's closed loop with `reference` (the scenario's `[reference]`, owned or
/// borrowed) and `controller`, at `k = 0` from its `[initial]` state: its plant, its timing,
/// bounds and tracking task, and its `[actuator]` (WORLD §3), `[sensor]` (WORLD §4) and
/// `[observer]` (CONTROL §2) and path following (`[route]`, BOATS §4) when it has them.
pub fn simulation<R: Reference, C: Controller>(
    scenario: &CheckedScenario,
    reference: R,
    controller: C,
) -> Result<Simulation<ScenarioEnvironment, R, C>, SetupError> {
    let config = scenario.sim_config();
    let actuator = scenario
        .actuator
        .map(|a| a.check(scenario.integration_step()))
        .transpose()?;
    let sensor = scenario
        .sensor
        .map(|s| s.spec(config.step).check())
        .transpose()?;
    // The filter's nominal model is the scenario's vessel (the known part of the plant)
    // without its hull's cross-flow drag, which stays the plant's as f(ν) does; R from the
    // sensor's noise, the estimate starting at the initial state.
    let navigation = match (&scenario.observer, &scenario.sensor) {
        (Some(o), Some(s)) => Some(
            o.spec(
                scenario.nominal_vessel_spec(),
                s.spec(config.step).noise_std,
                scenario.initial,
            )
            .check()?,
        ),
        _ => None,
    };
    let mut sim = Simulation::new(
        plant(scenario)?,
        reference,
        controller,
        scenario.initial,
        config,
    );
    if let Some(a) = actuator {
        sim = sim.with_actuator(a);
    }
    if let Some(set) = scenario.thruster_set() {
        sim = sim.with_thrusters(set.check(config.step)?);
    }
    if let Some(s) = sensor {
        sim = sim.with_sensor(s);
    }
    if let Some(f) = navigation {
        sim = sim.with_navigation(f);
    }
    if scenario.wind.is_some() || scenario.waves.is_some() {
        sim = sim.with_sea(scenario.sea());
    }
    if let Some(p) = &scenario.path {
        sim = sim.with_path_following(p.spec().check()?);
    }
    Ok(sim)
}

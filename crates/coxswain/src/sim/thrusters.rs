//! A simulation's thrusters (BOATS §2, §3): how they are given and read.

use crate::actuator::thrusters::Thrusters;
use crate::control::Controller;
use crate::environment::Environment;
use crate::reference::Reference;

use super::stepper::Simulation;
use super::thrust_step::thrust_period;

impl<E: Environment, R: Reference, C: Controller> Simulation<E, R, C> {
    /// The simulation with the vessel's thrusters `thrusters` (BOATS §2, §3; from rest)
    /// between the controller and the plant: each period allocates the command, the plant
    /// receives what the held shaft speeds produce (a sway force among it, held over the
    /// period: with `plant_substeps = 1` or in a sea of one substep; the scenario reader
    /// requires it for a thruster that pushes sideways), and the controller is told what it
    /// received ([`Controller::applied`]). A run has thrusters or the actuator chain of WORLD
    /// §3, not both (with both, the chain acts on the thrusters' output).
    pub fn with_thrusters(mut self, mut thrusters: Thrusters) -> Self {
        thrusters.reset();
        self.thrusters = Some(Box::new(thrusters));
        self
    }

    /// The thrusters, if any.
    pub fn thrusters(&self) -> Option<&Thrusters> {
        self.thrusters.as_deref()
    }

    /// The thrusters' part of a period ([`thrust_period`]) for the command `tau`, the
    /// controller told what the plant received when it is the one acting. Cold and out of
    /// line: a step without thrusters carries none of it.
    #[cold]
    #[inline(never)]
    pub(super) fn thrust_period(
        &mut self,
        tau: [f64; 2],
        controlled: bool,
        disturbances: [[f64; 3]; 3],
    ) -> ([f64; 2], [[f64; 3]; 3]) {
        let Some(thrusters) = self.thrusters.as_deref_mut() else {
            return (tau, disturbances);
        };
        let controller = controlled.then_some(&mut self.controller);
        thrust_period(thrusters, controller, tau, disturbances)
    }
}

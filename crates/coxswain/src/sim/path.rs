//! A simulation's path following (BOATS §4): how it is given and read (the step's guidance
//! is `observe::guide`).

use crate::control::Controller;
use crate::environment::Environment;
use crate::guidance::los::LosGuidance;
use crate::reference::Reference;

use super::stepper::Simulation;

impl<E: Environment, R: Reference, C: Controller> Simulation<E, R, C> {
    /// The simulation following a route by `guidance` (BOATS §4), from its first waypoint:
    /// each step it is stepped once from the position the controller sees, before the
    /// controller, and its sample reaches the controller
    /// ([`ControlInput::path`](crate::control::ControlInput::path)) and the record.
    pub fn with_path_following(mut self, mut guidance: LosGuidance) -> Self {
        guidance.reset();
        self.path = Some(guidance);
        self
    }

    /// The path-following guidance, if any (its state: the active waypoint, β̂ or y_int).
    pub fn path_following(&self) -> Option<&LosGuidance> {
        self.path.as_ref()
    }
}

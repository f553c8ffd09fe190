//! A simulation's path following (BOATS §4): how it is given and read (the step's guidance
//! is `observe::guide`).

use crate::control::Controller;
use crate::environment::Environment;
use crate::guidance::los::{LosGuidance, PathSample};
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

    /// The guidance's sample of step `k` (ψ_ref, the leg's errors, ψ_d, r_d, the active
    /// waypoint), ahead of the step that uses it: stepped once from the position the
    /// controller will see (the sensor's sample, [`Simulation::measure`], or the true
    /// state), kept, and given to the step's controller in place of a second update. Asking
    /// again before the step gives the same sample, so asking changes no number of the run.
    /// `None` without a route, and with a navigation filter, whose estimate (what the
    /// guidance is stepped from) exists only once the step has corrected it.
    pub fn guide_ahead(&mut self) -> Option<PathSample> {
        if self.path.is_none() || self.navigation().is_some() {
            return None;
        }
        let k = self.k();
        if let Some((j, sample)) = self.guided
            && j == k
        {
            return Some(sample);
        }
        let seen = self.measure().unwrap_or(*self.state());
        let h = self.config().step;
        let sample = self.path.as_mut()?.step(seen.x, seen.y, h);
        self.guided = Some((k, sample));
        Some(sample)
    }

    /// The path-following guidance, if any (its state: the active waypoint, β̂ or y_int).
    pub fn path_following(&self) -> Option<&LosGuidance> {
        self.path.as_ref()
    }
}

//! A simulation's thrusters (BOATS §2, §3): how they are given and read, and the step with
//! commanded shaft speeds in the controller's and the allocation's place.

use crate::actuator::thrusters::Thrusters;
use crate::control::Controller;
use crate::environment::Environment;
use crate::reference::Reference;

use super::record::{SimError, StepRecord};
use super::stepper::{Acting, Simulation};
use super::thrust_step::thrust_period;

/// Why [`Simulation::step_with_shaft_speeds`] did not step (the simulation unchanged), or the
/// fault its step met.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShaftSpeedError {
    /// The simulation has no thrusters ([`Simulation::with_thrusters`]): there is no shaft to
    /// command.
    #[error(
        "n_c: the vessel has no thrusters (a step with shaft speeds needs a vessel with [[thruster]] tables)"
    )]
    NoThrusters,
    /// Not one speed per thruster.
    #[error(
        "n_c: {got} shaft speeds for {expected} thrusters (one per thruster, in the vessel file's order)"
    )]
    Length {
        /// The number of thrusters.
        expected: usize,
        /// The number of speeds given.
        got: usize,
    },
    /// A speed is NaN or infinite.
    #[error("n_c[{index}] = {value}: must be finite (rad/s)")]
    NonFinite {
        /// Which thruster.
        index: usize,
        /// Its speed.
        value: f64,
    },
    /// The step met a fault ([`SimError`]; sticky until [`Simulation::reset`], as any step's).
    #[error(transparent)]
    Fault(#[from] SimError),
}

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

    /// One step with the caller commanding the shafts: `n_c` (rad/s), one speed per thruster
    /// in the set's order (a vessel file's `[[thruster]]` order), takes the place of the
    /// controller and of the allocation. Each speed is clipped to its thruster's
    /// `[n_min, n_max]`, as an allocation's output is; the plant receives what the speeds held
    /// over `[t_k, t_{k+1})` produce (BOATS §2), and after the period each shaft moves by its
    /// lag, `n ← sat(n + (h/T_n)(n_c − n))`. So from a speed `n_0` a command held for `k`
    /// steps leaves `n_k = n_c + (n_0 − n_c)(1 − h/T_n)^k`.
    ///
    /// The record is a step with the caller's input's ([`Simulation::step_with_input`]): its
    /// `output` is the `τ_applied` (`τ_X`, `τ_N`) of the held speeds, checked against the
    /// input bounds; no estimate, no diagnostics; the thrusters' record with each `n_c`
    /// (clipped), `n`, `f`, and a command at or beyond a limit marked saturated. An azimuth
    /// keeps its angle. Allocates nothing.
    ///
    /// Without thrusters, with not one speed per thruster, or with a non-finite speed, it
    /// does not step ([`ShaftSpeedError`]); a fault of the step is
    /// [`ShaftSpeedError::Fault`].
    #[allow(clippy::result_large_err)] // the fault carries the state; a step returns `Ok`
    pub fn step_with_shaft_speeds(
        &mut self,
        n_c: &[f64],
    ) -> Result<StepRecord<'_>, ShaftSpeedError> {
        let Some(thrusters) = self.thrusters.as_deref() else {
            return Err(ShaftSpeedError::NoThrusters);
        };
        let expected = thrusters.specs().len();
        if n_c.len() != expected {
            return Err(ShaftSpeedError::Length {
                expected,
                got: n_c.len(),
            });
        }
        if let Some(index) = n_c.iter().position(|n| !n.is_finite()) {
            return Err(ShaftSpeedError::NonFinite {
                index,
                value: n_c[index],
            });
        }
        let visit = |r: &StepRecord<'_>| StepRecord {
            diagnostics: &[],
            thrusters: None,
            ..*r
        };
        let record = self.advance::<true, _>(Acting::ShaftSpeeds(n_c), visit)?;
        Ok(StepRecord {
            thrusters: self.thrusters.as_deref().map(Thrusters::record),
            ..record
        })
    }

    /// What the thrusters' speeds held now produce in surge and yaw, `(τ_X, τ_N)` (0 without
    /// thrusters).
    pub(super) fn held_thrust(&self) -> [f64; 2] {
        self.thrusters.as_deref().map_or([0.0; 2], |t| {
            let p = t.produced();
            [p[0], p[2]]
        })
    }

    /// The thrusters' part of a period ([`thrust_period`]) for the command `tau` (or, when
    /// the caller commands the shafts, its speeds), the controller told what the plant
    /// received when it is the one acting. Cold and out of line: a step without thrusters
    /// carries none of it.
    #[cold]
    #[inline(never)]
    pub(super) fn thrust_period(
        &mut self,
        tau: [f64; 2],
        acting: Acting<'_>,
        disturbances: [[f64; 3]; 3],
    ) -> ([f64; 2], [[f64; 3]; 3]) {
        let Some(thrusters) = self.thrusters.as_deref_mut() else {
            return (tau, disturbances);
        };
        let (controlled, speeds) = match acting {
            Acting::Controller => (true, None),
            Acting::Input(_) => (false, None),
            Acting::ShaftSpeeds(n_c) => (false, Some(n_c)),
        };
        let controller = controlled.then_some(&mut self.controller);
        thrust_period(thrusters, controller, tau, speeds, disturbances)
    }
}

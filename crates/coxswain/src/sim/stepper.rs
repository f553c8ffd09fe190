//! The steppable closed loop, [`Simulation`]: its construction, its world models, its state and
//! its one step (`advance`), which every step method and whole run ([`simulate`], in
//! `sim/run.rs`) goes through.
//!
//! [`simulate`]: super::simulate

use crate::actuator::chain::{Actuator, ActuatorSample};
use crate::actuator::thrusters::Thrusters;
use crate::control::{ControlInput, ControlOutput, Controller};
use crate::environment::{Environment, Sea, StageDisturbances};
use crate::guidance::los::{LosGuidance, PathSample};
use crate::guidance::tracking::TrackingError;
use crate::navigation::Ekf;
use crate::reference::{Reference, ReferenceSample};
use crate::sensor::Sensor;
use crate::vessel::{Measurement, VesselState};

use super::checks::{check_limits, check_output};
use super::config::SimConfig;
use super::observe::observe;
use super::plant::{Plant, held_step};
use super::record::{SimError, StepObserver, StepRecord, finite_lumped};
use super::sea_step::sea_period;

/// What acts in a step in the controller's place.
#[derive(Debug, Clone, Copy)]
pub(super) enum Acting<'a> {
    /// The scenario's controller.
    Controller,
    /// The caller's `τ = (τ_u, τ_r)` ([`Simulation::step_with_input`]).
    Input([f64; 2]),
    /// The caller's commanded shaft speeds, one per thruster, checked
    /// ([`Simulation::step_with_shaft_speeds`]).
    ShaftSpeeds(&'a [f64]),
}

/// The closed loop as a stepper (argmin's executor, rapier's explicit `step`): it owns the
/// plant, the reference, the controller and the state, and each [`Simulation::step`] takes one
/// controller period of SPEC §9.
///
/// A step at `t_k = k h` (never accumulated) checks the state against the divergence bounds,
/// measures (exactly: SPEC §9), computes the tracking task's errors once (the controller gets
/// them and the metrics score them), runs the controller (or takes the caller's input,
/// [`Simulation::step_with_input`]), checks that what it returned is finite and bounded,
/// evaluates the true lumped unknowns (42), and advances the plant by RK4 over
/// `[t_k, t_k + h]` with the input held (zero-order hold), `τ_e` at each stage's own time. It
/// returns the [`StepRecord`] of `t_k` and allocates nothing.
///
/// The world between the controller and the plant is ideal unless configured: with a
/// [`Sensor`] ([`Simulation::with_sensor`], WORLD §4) the controller gets the sensor's
/// measurement and its own tracking errors of it, while the record's errors (what the metrics
/// score) stay those of the true state; with an [`Actuator`] ([`Simulation::with_actuator`],
/// WORLD §3) the command passes saturation and rate limit, and a lag is integrated with the
/// plant ([`Actuator::lag_step`]), so each RK4 stage sees its own applied input. Without them a
/// step is SPEC §9's, bit for bit.
///
/// With a vessel's thrusters ([`Simulation::with_thrusters`], BOATS §2, §3) the command is
/// allocated to shaft speeds and the plant receives what the held speeds produce; a caller may
/// command the shafts itself ([`Simulation::step_with_shaft_speeds`]), in the place of both the
/// controller and the allocation.
///
/// After construction nothing of the run is kept but the state: a step's record is the
/// caller's to stream ([`simulate`] hands each to a [`StepObserver`]). The horizon
/// `config.steps` is where [`simulate`] stops ([`Simulation::is_finished`]); a stepper may go
/// on beyond it. After a fault every further step returns that fault until
/// [`Simulation::reset`].
///
/// ```
/// use coxswain::prelude::*;
///
/// let vessel = Vessel::supply();
/// let plant = Plant::new(vessel, SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()));
/// let config = SimConfig::new(1.0, 0.01);
/// let params = FtOrdclParams::reference(Scheme::FtOrdcl).check(config.step)?;
/// let mut sim = Simulation::new(plant, Circle::PAPER, FtOrdcl::new(params), PAPER_INITIAL_STATE, config);
/// while !sim.is_finished() {
///     let record = sim.step()?;
///     assert!(record.output.tau_u.is_finite());
/// }
/// assert_eq!(sim.k(), 101);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// [`simulate`]: super::simulate
#[derive(Debug, Clone)]
pub struct Simulation<E: Environment, R, C> {
    plant: Plant<E>,
    reference: R,
    pub(super) controller: C,
    config: SimConfig,
    stages: E::Stages,
    /// The controller's diagnostics of the last step, one per channel it declares.
    diagnostics: Vec<f64>,
    state: VesselState,
    k: usize,
    fault: Option<SimError>,
    actuator: Option<Actuator>,
    sensor: Option<Sensor>,
    navigation: Option<Ekf>,
    /// The state-aware loads (wind, waves, a user's terms), if any.
    sea: Option<Box<Sea>>,
    /// Path-following guidance (BOATS §4), if the run follows a route (`sim/path.rs`).
    pub(super) path: Option<LosGuidance>,
    /// The guidance's sample of step `k`, taken ahead of the step (`sim/path.rs`).
    pub(super) guided: Option<(usize, PathSample)>,
    /// The vessel's thrusters and their allocation (BOATS §2, §3), if any
    /// (`sim/thrusters.rs`).
    pub(super) thrusters: Option<Box<Thrusters>>,
}

impl<E: Environment, R: Reference, C: Controller> Simulation<E, R, C> {
    /// A simulation at `k = 0` from `initial`. Sizes the diagnostics buffer once, from the
    /// controller's declared channels.
    pub fn new(
        plant: Plant<E>,
        reference: R,
        controller: C,
        initial: VesselState,
        config: SimConfig,
    ) -> Self {
        let stages = plant.environment.stage_disturbances(config.step);
        let diagnostics = vec![0.0; controller.channels().len()];
        Self {
            plant,
            reference,
            controller,
            config,
            stages,
            diagnostics,
            state: initial,
            k: 0,
            fault: None,
            actuator: None,
            sensor: None,
            navigation: None,
            sea: None,
            path: None,
            guided: None,
            thrusters: None,
        }
    }

    /// The simulation with the plant in `sea` (wind, waves, a user's force terms; each RK4
    /// stage evaluates them at its own time and state). An empty sea is no sea.
    pub fn with_sea(mut self, mut sea: Sea) -> Self {
        if sea.is_empty() {
            self.sea = None;
            return self;
        }
        sea.start(self.integration_step());
        self.sea = Some(Box::new(sea));
        self
    }

    /// The sea, if any (its terms and their channels' last values).
    pub fn sea(&self) -> Option<&Sea> {
        self.sea.as_deref()
    }

    /// The plant's RK4 step: the period over its substeps.
    fn integration_step(&self) -> f64 {
        self.config.step / self.config.plant_substeps.max(1) as f64
    }

    /// The simulation with the actuator chain `actuator` (WORLD §3) between the controller's
    /// command and the plant, from its initial applied input.
    pub fn with_actuator(mut self, mut actuator: Actuator) -> Self {
        actuator.reset();
        self.actuator = Some(actuator);
        self
    }

    /// The simulation with the controller measuring through `sensor` (WORLD §4), from the
    /// start of its noise streams.
    pub fn with_sensor(mut self, mut sensor: Sensor) -> Self {
        sensor.reset();
        self.sensor = Some(sensor);
        self
    }

    /// The simulation with the navigation filter `filter` (CONTROL §2) between the sensor and
    /// the controller, from its initial estimate: the controller sees the filter's estimate
    /// `x̂` and the tracking errors of `x̂`, never the measurement; the record and the metrics
    /// keep the truth. The filter corrects at each new sample of the sensor (every
    /// `sample_every` periods; with no sensor, every period with the true state: an exact
    /// sensor) and predicts over each period with the input the plant received: the actuator's
    /// applied input when the run has an actuator (at each RK4 stage's time with a lag), the
    /// command otherwise.
    pub fn with_navigation(mut self, mut filter: Ekf) -> Self {
        filter.reset();
        self.navigation = Some(filter);
        self
    }

    /// The navigation filter, if any.
    pub fn navigation(&self) -> Option<&Ekf> {
        self.navigation.as_ref()
    }

    /// The actuator chain, if any (its state: the last command and the applied input).
    pub fn actuator(&self) -> Option<&Actuator> {
        self.actuator.as_ref()
    }

    /// The sensor, if any.
    pub fn sensor(&self) -> Option<&Sensor> {
        self.sensor.as_ref()
    }

    /// Back to `k = 0` from `initial`: the controller reset ([`Controller::reset`]), the
    /// disturbance evaluator fresh, a fault forgotten. Allocates nothing.
    pub fn reset(&mut self, initial: VesselState) {
        self.controller.reset();
        self.stages = self.plant.environment.stage_disturbances(self.config.step);
        self.diagnostics.fill(0.0);
        self.state = initial;
        self.k = 0;
        self.fault = None;
        if let Some(a) = &mut self.actuator {
            a.reset();
        }
        if let Some(a) = &mut self.thrusters {
            a.reset();
        }
        if let Some(s) = &mut self.sensor {
            s.reset();
        }
        if let Some(f) = &mut self.navigation {
            f.reset();
        }
        self.path.iter_mut().for_each(LosGuidance::reset);
        self.guided = None;
        let h = self.integration_step();
        if let Some(sea) = &mut self.sea {
            sea.start(h);
        }
    }

    /// [`Simulation::reset`] with the sensor's noise drawn from `seed` (its only random
    /// part; [`Sensor::reseed`]); without a sensor, exactly `reset`.
    pub fn reset_with_seed(&mut self, initial: VesselState, seed: u64) {
        if let Some(s) = &mut self.sensor {
            s.reseed(seed);
        }
        self.reset(initial);
    }

    /// The index `k` of the next step.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The time `t_k = k h` of the next step (s).
    pub fn t(&self) -> f64 {
        self.config.time(self.k)
    }

    /// The true state at [`Simulation::t`].
    pub fn state(&self) -> &VesselState {
        &self.state
    }

    /// The reference at [`Simulation::t`].
    pub fn reference_sample(&self) -> ReferenceSample {
        self.reference.sample(self.t())
    }

    /// The tracking task's errors of the true state at [`Simulation::t`].
    pub fn tracking_error(&self) -> TrackingError {
        let measurement = Measurement::new(self.state);
        self.config
            .task
            .errors(&measurement, &self.reference_sample())
    }

    /// The sensor's measurement `y_k` of the true state at [`Simulation::t`] (WORLD §4: its
    /// delay, sampling, bias and noise), ahead of the step that uses it; `None` without a
    /// sensor. The next step's controller sees this very sample: the sensor repeats a step's
    /// measurement when asked again for the same step, so asking changes no number of the run.
    /// What a plant that publishes its measurement before it is commanded needs.
    pub fn measure(&mut self) -> Option<VesselState> {
        let (k, truth) = (self.k, Measurement::new(self.state));
        self.sensor.as_mut().map(|s| s.measure(k, &truth).state)
    }

    /// Whether the steps `k = 0..=N` of the configured horizon have all been taken.
    pub fn is_finished(&self) -> bool {
        self.k > self.config.steps
    }

    /// The fault that stopped the simulation, if any.
    pub fn fault(&self) -> Option<&SimError> {
        self.fault.as_ref()
    }

    /// The plant.
    pub fn plant(&self) -> &Plant<E> {
        &self.plant
    }

    /// The reference.
    pub fn reference(&self) -> &R {
        &self.reference
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The controller, mutably (to tune or inspect it between steps).
    pub fn controller_mut(&mut self) -> &mut C {
        &mut self.controller
    }

    /// The timing, bounds and tracking task.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The controller's diagnostics of the last step, one per [`Controller::channels`] entry.
    pub fn diagnostics(&self) -> &[f64] {
        &self.diagnostics
    }

    /// One step with the controller acting: the record of `t_k`; the plant is advanced to
    /// `t_{k+1}`.
    #[allow(clippy::result_large_err)] // the error carries the state; a step returns `Ok`
    #[inline]
    pub fn step(&mut self) -> Result<StepRecord<'_>, SimError> {
        let visit = |r: &StepRecord<'_>| StepRecord {
            diagnostics: &[],
            thrusters: None,
            ..*r
        };
        let record = if self.thrusters.is_some() {
            self.advance::<true, _>(Acting::Controller, visit)?
        } else {
            self.advance::<false, _>(Acting::Controller, visit)?
        };
        Ok(StepRecord {
            diagnostics: &self.diagnostics,
            thrusters: self.thrusters.as_deref().map(Thrusters::record),
            ..record
        })
    }

    /// One step with the caller as the controller: `τ = (τ_u, τ_r)` held over
    /// `[t_k, t_{k+1})`, checked like a controller's output. The scenario's controller does
    /// not run: the record has no estimate and no diagnostics (an empty slice).
    #[allow(clippy::result_large_err)]
    #[inline]
    pub fn step_with_input(&mut self, tau: [f64; 2]) -> Result<StepRecord<'_>, SimError> {
        let visit = |r: &StepRecord<'_>| StepRecord {
            diagnostics: &[],
            thrusters: None,
            ..*r
        };
        let record = if self.thrusters.is_some() {
            self.advance::<true, _>(Acting::Input(tau), visit)?
        } else {
            self.advance::<false, _>(Acting::Input(tau), visit)?
        };
        Ok(StepRecord {
            thrusters: self.thrusters.as_deref().map(Thrusters::record),
            ..record
        })
    }

    /// [`Simulation::step`] with the record handed to `observer` where it is made (no copy of
    /// it is returned): what [`simulate`](super::simulate) steps by.
    #[allow(clippy::result_large_err)]
    #[inline]
    pub fn step_into<O: StepObserver + ?Sized>(
        &mut self,
        observer: &mut O,
    ) -> Result<std::ops::ControlFlow<()>, SimError> {
        if self.thrusters.is_some() {
            self.advance::<true, _>(Acting::Controller, |r| observer.observe(r))
        } else {
            self.advance::<false, _>(Acting::Controller, |r| observer.observe(r))
        }
    }

    /// The step every step method and whole run goes through, with `acting` in the
    /// controller's place; `THRUST`: whether the run has thrusters (the thrusters' part is
    /// compiled only into the steps of a run that has them).
    #[allow(clippy::result_large_err)]
    #[inline(always)]
    pub(super) fn advance<const THRUST: bool, T>(
        &mut self,
        acting: Acting<'_>,
        visit: impl FnOnce(&StepRecord<'_>) -> T,
    ) -> Result<T, SimError> {
        if let Some(fault) = &self.fault {
            return Err(fault.clone());
        }
        // A fault is kept (for the steps after it) where it is found.
        macro_rules! check {
            ($result:expr) => {
                match $result {
                    Ok(value) => value,
                    Err(e) => {
                        let e = SimError::from(e);
                        self.fault = Some(e.clone());
                        return Err(e);
                    }
                }
            };
        }
        let (k, h) = (self.k, self.config.step);
        let t = self.config.time(k);
        let state = self.state;
        let reference = self.reference.sample(t);
        check!(check_limits(t, &state, &reference, &self.config.limits));
        // The true state's heading trigonometry and the task's errors, computed once for the
        // metrics, RK4 stage 1 and (measuring exactly: SPEC §9) the controller.
        let truth = Measurement::new(state);
        let tracking = self.config.task.errors(&truth, &reference);
        // What the controller sees: the truth, or the sensor's measurement (and with a
        // navigation filter, CONTROL §2, its estimate instead) and the errors of what it sees.
        let mut control_input = ControlInput {
            t,
            measurement: truth,
            reference,
            tracking,
            path: None,
        };
        let (measured, navigation) = if self.sensor.is_none() && self.navigation.is_none() {
            (None, None)
        } else {
            let (m, errors, measured, navigation) = check!(observe(
                self.sensor.as_mut(),
                self.navigation.as_mut(),
                &self.config.task,
                k,
                t,
                truth,
                reference
            ));
            control_input.measurement = m;
            control_input.tracking = errors;
            (measured, navigation)
        };
        if self.path.is_some() {
            // The sample taken ahead of this step (`sim/path.rs`), else the step's own.
            match self.guided.take() {
                Some((j, sample)) if j == k => control_input.path = Some(sample),
                _ => super::observe::guide(&mut self.path, &mut control_input, h),
            }
        }
        let output = match acting {
            Acting::Controller => {
                let output = check!(self.controller.step(&control_input, &mut self.diagnostics));
                check!(check_output(
                    t,
                    &state,
                    &output,
                    &self.diagnostics,
                    &self.controller,
                    &self.config.limits,
                ));
                output
            }
            Acting::Input(_) | Acting::ShaftSpeeds(_) => {
                let [tau_u, tau_r] = match acting {
                    Acting::Input(tau) => tau,
                    // What the thrusters' held speeds produce (`τ_X`, `τ_N`): what the plant
                    // receives over the period.
                    _ => self.held_thrust(),
                };
                let output = ControlOutput {
                    tau_u,
                    tau_r,
                    estimate: None,
                };
                check!(check_output(
                    t,
                    &state,
                    &output,
                    &[],
                    &self.controller,
                    &self.config.limits
                ));
                output
            }
        };
        // τ_e at t_k (for the logged D_u, D_r and RK4 stage 1), t_k + h/2 and t_k + h.
        let disturbances = self.stages.at_step(&self.plant.environment, t);
        let tau = [output.tau_u, output.tau_r];
        // With thrusters (BOATS §3), what they produce and their sway force (out of line).
        // With thrusters (BOATS §3), what they produce and their sway force: compiled only
        // into the steps of a run that has them (`THRUST`), out of line.
        let (tau, disturbances) = if THRUST {
            self.thrust_period(tau, acting, disturbances)
        } else {
            (tau, disturbances)
        };
        let m = self.plant.vessel.mass();
        let nominal = self.config.nominal_inertia.unwrap_or([m[0][0], m[2][2]]);
        let (lumped, actuator, stage_inputs, sea) = if let Some(sea) = &mut self.sea {
            // The sea's loads at each stage (sim/sea_step.rs); the lumped unknowns with the
            // loads of stage 1, which the step records.
            let trig = (truth.sin_phi, truth.cos_phi);
            let n = self.config.plant_substeps;
            let (next, lumped, actuator) = check!(sea_period(
                &self.plant,
                sea,
                self.actuator.as_mut(),
                &state,
                trig,
                tau,
                nominal,
                t,
                h,
                n,
                &disturbances,
            ));
            self.state = next;
            // In a sea the filter predicts with the input applied at t_k held over the period
            // (the actuator's lag, if any, is not followed stage by stage here).
            let applied = actuator.map_or(tau, |a| a.applied);
            (lumped, actuator, [applied; 4], Some(sea.sample()))
        } else {
            let lumped = self
                .plant
                .lumped_unknowns_for(&state, tau, disturbances[0], nominal);
            check!(finite_lumped(t, &state, lumped));
            let plant = &self.plant;
            let n = self.config.plant_substeps;
            let trig = (truth.sin_phi, truth.cos_phi);
            // The input over the period at RK4's stage times, for the filter's prediction.
            let mut stage_inputs = [tau; 4];
            let actuator = match &mut self.actuator {
                None => {
                    self.state = held_step(plant, &state, trig, tau, t, h, n, &disturbances);
                    None
                }
                Some(a) => {
                    let command = a.command(tau, h);
                    let applied = if a.has_lag() {
                        // The lag integrated with the plant: each stage sees its own input.
                        let applied = a.applied();
                        self.state = if n <= 1 {
                            let inputs = a.lag_step(command.target, h);
                            stage_inputs = inputs;
                            plant.rk4_step_with_stage_inputs(
                                &state,
                                truth.sin_phi,
                                truth.cos_phi,
                                &inputs,
                                h,
                                &disturbances,
                            )
                        } else {
                            let dt = h / n as f64;
                            let mut s = state;
                            for j in 0..n {
                                let inputs = a.lag_step(command.target, dt);
                                s = plant.rk4_step_with_inputs(t + j as f64 * dt, &s, &inputs, dt);
                            }
                            // Over substeps: the applied input at both ends, their mean between.
                            let end = a.applied();
                            let mid = [0.5 * (applied[0] + end[0]), 0.5 * (applied[1] + end[1])];
                            stage_inputs = [applied, mid, mid, end];
                            s
                        };
                        applied
                    } else {
                        self.state =
                            held_step(plant, &state, trig, command.target, t, h, n, &disturbances);
                        stage_inputs = [command.target; 4];
                        command.target
                    };
                    Some(ActuatorSample {
                        applied,
                        saturated: command.saturated,
                    })
                }
            };
            (lumped, actuator, stage_inputs, None)
        };
        if let Some(filter) = &mut self.navigation {
            filter.set_input(stage_inputs, h);
        }
        self.k = k + 1;
        Ok(visit(&StepRecord {
            k,
            t,
            state,
            reference,
            tracking,
            output,
            lumped,
            diagnostics: match acting {
                Acting::Controller => &self.diagnostics,
                _ => &[],
            },
            actuator,
            measured,
            navigation,
            sea,
            path: control_input.path,
            thrusters: self.thrusters.as_deref().map(Thrusters::record),
        }))
    }
}

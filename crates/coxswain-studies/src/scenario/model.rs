//! The scenario's types: [`Scenario`] (well typed, defaults filled in) and
//! [`CheckedScenario`] (every rule holds; the only kind that runs).

use coxswain::actuator::ActuatorSpec;
use coxswain::current::Current;
use coxswain::environment::{PaperCase, SinusoidalEnvironment};
use coxswain::guidance::{TrackingError, TrackingTask};
use coxswain::metrics::MetricsConfig;
use coxswain::reference::Reference;
use coxswain::sim::{DivergenceLimits, SimConfig};
use coxswain::vessel::{VesselSpec, VesselState};

use super::controllers::{self, ControllerConfig, ControllerKind};
use super::erased;
use super::paths::{self, PathConfig};
use super::vessel::VesselConfig;
use super::world_settings::{ObserverConfig, SensorConfig};

/// The largest number of RK4 steps per controller period.
pub const MAX_PLANT_SUBSTEPS: i64 = 1000;

/// The plant's uncertainty and disturbance: a paper case and per-term modifications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceSpec {
    /// The paper's case (SPEC §2).
    pub case: PaperCase,
    /// Factor on `f_u`, `f_v`, `f_r` (`uncertainty_scale`).
    pub uncertainty_scale: f64,
    /// Per-axis factors on `f_u`, `f_v`, `f_r` (`f_*_scale`).
    pub f_scale: [f64; 3],
    /// Factor on every coefficient of `τ_e` (`disturbance_scale`).
    pub disturbance_scale: f64,
    /// Per-axis factors on `τ_eu`, `τ_ev`, `τ_er` (`tau_e*_scale`).
    pub tau_scale: [f64; 3],
    /// Added to the phase of every disturbance sinusoid (rad).
    pub phase_shift: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            case: PaperCase::Case1,
            uncertainty_scale: 1.0,
            f_scale: [1.0; 3],
            disturbance_scale: 1.0,
            tau_scale: [1.0; 3],
            phase_shift: 0.0,
        }
    }
}

impl DisturbanceSpec {
    /// The environment for a plant with vessel data `plant`.
    pub fn environment(&self, plant: &VesselSpec) -> SinusoidalEnvironment {
        SinusoidalEnvironment::paper(self.case, plant)
            .with_uncertainty_scale(self.f_scale.map(|p| p * self.uncertainty_scale))
            .with_disturbance_scale(self.tau_scale.map(|p| p * self.disturbance_scale))
            .with_phase_shift(self.phase_shift)
    }
}

/// A scenario with every default filled in, well typed but not yet checked: call
/// [`Scenario::check`] (or use [`load`](super::load), [`from_str`](super::from_str)) to run it.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario's name (`name`; the file stem by default).
    pub name: String,
    /// Horizon `T` (s).
    pub duration: f64,
    /// Step `h` (s): controller period and RK4 step.
    pub step: f64,
    /// RK4 steps per controller period (`plant_substeps`, ≥ 1; SPEC §9: 1).
    pub plant_substeps: i64,
    /// The initial state (`[initial]`).
    pub initial: VesselState,
    /// The plant's vessel (`[vessel]` or a vessel file).
    pub vessel: VesselConfig,
    /// The ocean current (`[current]`; speed 0: none).
    pub current: Current,
    /// Uncertainty and disturbance (`[disturbance]`).
    pub disturbance: DisturbanceSpec,
    /// The desired trajectory (`[reference]`).
    pub reference: PathConfig,
    /// The tracking task (`controller.z0`).
    pub task: TrackingTask,
    /// The controller (`[controller]`).
    pub controller: ControllerConfig,
    /// Metric choices (`[metrics]`).
    pub metrics: MetricsConfig,
    /// Divergence bounds (`[limits]`).
    pub limits: DivergenceLimits,
    /// The actuator chain (`[actuator]`, WORLD §3); `None`: the command is applied as it is.
    pub actuator: Option<ActuatorSpec>,
    /// The sensor model (`[sensor]`, WORLD §4); `None`: the controller measures the truth.
    pub sensor: Option<SensorConfig>,
    /// The navigation filter (`[observer]`, CONTROL §2); `None`: the controller sees the
    /// measurement.
    pub observer: Option<ObserverConfig>,
    /// The wind (`[wind]`, WORLD §7); `None`: no wind.
    pub wind: Option<super::sea_config::WindConfig>,
    /// The waves (`[waves]`, WORLD §8); `None`: no waves.
    pub waves: Option<super::sea_config::WaveConfig>,
    /// The presets of `[sea]` (applied to `wind` and `waves` as they are read).
    pub sea_preset: Option<super::sea_config::SeaPreset>,
    /// Path following (`[route]`, `[guidance]`, BOATS §4); `None`: trajectory tracking.
    pub path: Option<super::path_config::PathFollowingConfig>,
    /// The vessel's wind geometry and hull dimensions, as its file gives them.
    pub vessel_sea: super::sea_config::VesselSea,
    /// The vessel's thrusters (`[[thruster]]` of its file, BOATS §2); none: the vessel takes
    /// `τ_u`, `τ_r` as they are.
    pub thrusters: Vec<coxswain::actuator::ThrusterSpec>,
    /// The thrust allocation (`[allocation]`, BOATS §3); `None`: the pseudo-inverse.
    pub allocation: Option<coxswain::actuator::AllocationSpec>,
}

impl Default for Scenario {
    /// SPEC §9's reference configuration, Case 1, FT-ORDCL.
    fn default() -> Self {
        let vessel = VesselConfig::default();
        let inertia = vessel.inertia();
        Self {
            name: "scenario".into(),
            duration: 300.0,
            step: 0.01,
            plant_substeps: 1,
            initial: coxswain::PAPER_INITIAL_STATE,
            vessel,
            current: Current::new(0.0, 0.0),
            disturbance: DisturbanceSpec::default(),
            reference: PathConfig::new(&paths::PATHS[0]),
            task: TrackingTask::PAPER,
            controller: ControllerConfig::new(&controllers::CONTROLLERS[0], inertia),
            metrics: MetricsConfig::default(),
            limits: DivergenceLimits::default(),
            actuator: None,
            sensor: None,
            observer: None,
            wind: None,
            waves: None,
            sea_preset: None,
            path: None,
            vessel_sea: Default::default(),
            thrusters: Vec::new(),
            allocation: None,
        }
    }
}

/// A scenario that passed every rule: the only kind that runs.
#[derive(Debug, Clone)]
pub struct CheckedScenario(pub(super) Scenario);

impl std::ops::Deref for CheckedScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.0
    }
}

impl CheckedScenario {
    /// The scenario, to change and check again.
    pub fn into_inner(self) -> Scenario {
        self.0
    }
}

impl Scenario {
    /// The plant's inertia `(M11, M33)`, which the controller's nominal values follow.
    pub fn plant_inertia(&self) -> [f64; 2] {
        self.vessel.inertia()
    }

    /// The controller keys beyond `m11`, `m33` that follow the scenario's world when no file
    /// sets them (a controller without such a key ignores it): the rest of the nominal model's
    /// diagonal (`m22`, the linear `d11`, `d22`, `d33` of the plant's vessel) and, with an
    /// `[actuator]`, its finite limits and rates (`tau_u_min`, `tau_u_max`, `tau_r_max`,
    /// `rate_u`, `rate_r`). The MPC has them (docs/mpc.md); applied by [`Scenario::check`].
    pub fn world_defaults(&self) -> Vec<(&'static str, f64)> {
        let spec = self.vessel.spec;
        let mut out = vec![
            ("m22", spec.mass[1][1]),
            ("d11", spec.linear_damping[0][0]),
            ("d22", spec.linear_damping[1][1]),
            ("d33", spec.linear_damping[2][2]),
        ];
        if let Some(a) = self.actuator.or_else(|| self.thruster_limits()) {
            out.extend([
                ("tau_u_min", a.tau_u_min),
                ("tau_u_max", a.tau_u_max),
                ("tau_r_max", a.tau_r_max),
                ("rate_u", a.rate_u),
                ("rate_r", a.rate_r),
            ]);
        }
        out
    }

    /// The current, if any: `None` at speed 0 (the plain model of WORLD §1, bit for bit).
    pub fn current(&self) -> Option<Current> {
        (self.current.speed() != 0.0).then_some(self.current)
    }

    /// The controller's nominal inertia `(m̂11, m̂33)`, for the logged `D_u`, `D_r` (WORLD §1):
    /// the controller's `m11`, `m33` keys, or the plant's for a controller without them.
    pub fn nominal_inertia(&self) -> [f64; 2] {
        let p = self.controller.params();
        let plant = self.plant_inertia();
        [
            p.number("m11").unwrap_or(plant[0]),
            p.number("m33").unwrap_or(plant[1]),
        ]
    }

    /// Switches the controller to scheme `kind` (as `run --controller` does): within a family
    /// the file's keys are kept and the scheme's fixed keys take its values; another family
    /// starts from its defaults.
    pub fn set_scheme(&mut self, kind: &'static ControllerKind) {
        let inertia = self.plant_inertia();
        self.controller.switch(kind, inertia);
    }

    /// The simulator timing of this scenario.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            limits: self.limits,
            plant_substeps: self.plant_substeps.clamp(1, MAX_PLANT_SUBSTEPS) as usize,
            task: self.task,
            nominal_inertia: Some(self.nominal_inertia()),
            ..SimConfig::new(self.duration, self.step)
        }
    }

    /// The columns of this scenario's time series.
    pub fn log_schema(&self) -> coxswain::log::LogSchema {
        let p = self.controller.params();
        coxswain::log::LogSchema::with_world(p.channels(), p.estimates(), self.world_columns())
            .with_thrusters(&self.thrusters)
    }

    /// Which world models' columns the time series has (WORLD §3, §4).
    pub fn world_columns(&self) -> coxswain::log::WorldColumns {
        coxswain::log::WorldColumns {
            actuator: self.actuator.is_some(),
            sensor: self.sensor.is_some(),
            navigation: self.observer.is_some(),
            navigation_bias: self.observer.as_ref().is_some_and(|o| o.bias),
            wind: self.wind.is_some(),
            waves: self.waves.is_some(),
            path: self.path.as_ref().map(|p| match p.law() {
                Some(coxswain::guidance::LosLaw::Ilos { .. }) => coxswain::log::PathColumns::Ilos,
                Some(coxswain::guidance::LosLaw::Alos { .. }) => coxswain::log::PathColumns::Alos,
                _ => coxswain::log::PathColumns::Los,
            }),
        }
    }

    /// The plant's RK4 step: the step over the plant substeps (s).
    pub fn integration_step(&self) -> f64 {
        self.step / self.plant_substeps.clamp(1, MAX_PLANT_SUBSTEPS) as f64
    }

    /// The plant's vessel data in Fossen's form.
    pub fn vessel_spec(&self) -> VesselSpec {
        self.vessel.spec
    }

    /// The vessel data the navigation filter's nominal model takes: the plant's without its
    /// hull's cross-flow drag (BOATS §1.2), which stays the plant's, as `f(ν)` does (the MPC's
    /// nominal model, diagonal and linear, has no such term either).
    pub fn nominal_vessel_spec(&self) -> VesselSpec {
        VesselSpec {
            crossflow: None,
            ..self.vessel.spec
        }
    }

    /// The initial tracking error, for the start-up rules.
    pub fn initial_tracking(&self) -> TrackingError {
        TrackingError::new(&self.initial, &self.reference.sample(0.0), self.task.z0)
    }

    /// The value of the TOML `table` keys as a scenario would be written (for reports).
    pub fn controller_toml(&self) -> String {
        format!(
            "scheme = {:?}\nz0 = {}\n{}",
            self.controller.kind().scheme,
            erased::shown_number(self.task.z0),
            self.controller.params().to_toml()
        )
    }
}

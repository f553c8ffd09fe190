//! The controller seam: [`Controller`], what it receives and returns, its declared diagnostic
//! channels, its faults, and [`ControllerParams`] (a parameter set that builds a controller).

use crate::guidance::los::PathSample;
use crate::guidance::tracking::{GuidanceError, TrackingError};
use crate::params::Parameters;
use crate::params::Violation;
use crate::reference::ReferenceSample;
use crate::vessel::{Measurement, VesselState};

/// Everything a controller receives at `t_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlInput {
    /// The time `t_k = k h` (s).
    pub t: f64,
    /// The measured state, with its heading's trigonometry.
    pub measurement: Measurement,
    /// The desired point and its derivatives at `t_k`.
    pub reference: ReferenceSample,
    /// The tracking task's errors (2)–(5), (12) of the measurement.
    pub tracking: TrackingError,
    /// The path-following guidance's sample of the measured position (BOATS §4: the route's
    /// errors, `ψ_ref`, and the LOS observer's `ψ_d`, `r_d`), when the run follows a route;
    /// `None` for trajectory tracking.
    pub path: Option<PathSample>,
}

impl ControlInput {
    /// The measured state.
    pub fn state(&self) -> &VesselState {
        &self.measurement.state
    }
}

/// What a controller returns for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Surge force `τ_u` (N), held over the next period.
    pub tau_u: f64,
    /// Yaw moment `τ_r` (N·m), held over the next period.
    pub tau_r: f64,
    /// The controller's estimate `(D̂_u, D̂_r)` of the lumped unknowns (42) (N, N·m), for a
    /// controller that models them ([`Controller::estimates_unknowns`]); the simulator logs it
    /// beside the plant's true values and the metrics score it.
    pub estimate: Option<[f64; 2]>,
}

/// Where a diagnostic channel goes in a log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelGroup {
    /// A signal about what the controller tracks (velocity errors, virtual controls): logged
    /// right after the tracking errors.
    Tracking,
    /// Internal state (weights, prediction errors, integrators): logged after the plant's
    /// columns.
    Internal,
    /// Watched, not logged: a number the run's summary reports the largest value of, with a
    /// warning above a level (see [`Watch`]).
    Monitor,
}

/// A level above which a channel is worth a warning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watch {
    /// The warning is given once, the first time the value exceeds this.
    pub warn_above: f64,
    /// The quantity as the warning names it.
    pub label: &'static str,
    /// Why the level matters (in the warning's parentheses).
    pub note: &'static str,
    /// What to change.
    pub advice: &'static str,
}

/// One named diagnostic output of a controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// The name, also the log's column name (letters, digits, `_`).
    pub name: &'static str,
    /// The unit (`1` for a pure number).
    pub unit: &'static str,
    /// What it is, citing the equation.
    pub doc: &'static str,
    /// Where it is logged.
    pub group: ChannelGroup,
    /// A warning level, if any.
    pub watch: Option<Watch>,
}

/// A figure a controller asks for beyond those every run gets (paths, errors, estimates,
/// inputs, velocities): one panel per channel of its own, over the whole run, one above the
/// other. The CLI's figures draw it for every run that logs the channels, from this
/// declaration alone; a controller declares its figures beside its channels
/// ([`ControllerParams::FIGURES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelFigure {
    /// The end of the figure's file stem (`weights`: `weights.svg`, or
    /// `fig05-case1-weights.svg` among the paper's figures).
    pub slug: &'static str,
    /// The title, in lower case and without the subject the figures put before it.
    pub title: &'static str,
    /// The caption's opening: what the panels show. The figures add the largest |value| of
    /// each channel for each run.
    pub caption: &'static str,
    /// What to look for when the controller's schemes are compared (the paper's FT-ORDCL
    /// against FT-NN): added to the caption of the paper's figures only; may be empty.
    pub comparison_note: &'static str,
    /// The panels, top to bottom.
    pub panels: &'static [ChannelPanel],
}

/// One panel of a [`ChannelFigure`]: one of the controller's channels against time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelPanel {
    /// The channel drawn (one the controller declares; its name is the column, its unit the
    /// axis's).
    pub channel: &'static Channel,
    /// The quantity's symbol in the panel's title, its axis and the caption (`‖Ŵ_u‖`).
    pub symbol: &'static str,
    /// What it is, after the symbol in the panel's title (`surge network`).
    pub what: &'static str,
}

/// The four signals of a controller built on the shared virtual controls (13), (28) of
/// [`crate::guidance`], in the order FT-ORDCL and the PID log them: `u_e`, `r_e`, `alpha_u`,
/// `alpha_r`. Such a controller lists them first in its channels.
pub const VIRTUAL_CONTROL_CHANNELS: [Channel; 4] = [
    Channel {
        name: "u_e",
        unit: "m/s",
        doc: "Surge velocity error u_e = u − α_u.",
        group: ChannelGroup::Tracking,
        watch: None,
    },
    Channel {
        name: "r_e",
        unit: "rad/s",
        doc: "Yaw-rate error r_e = r − α_r.",
        group: ChannelGroup::Tracking,
        watch: None,
    },
    Channel {
        name: "alpha_u",
        unit: "m/s",
        doc: "Surge virtual control α_u (13).",
        group: ChannelGroup::Tracking,
        watch: None,
    },
    Channel {
        name: "alpha_r",
        unit: "rad/s",
        doc: "Yaw virtual control α_r (28).",
        group: ChannelGroup::Tracking,
        watch: None,
    },
];

/// The two channels of the auxiliary anti-windup system (CONTROL §1,
/// [`crate::control::anti_windup`]), which a controller logs last when it is on: `xi_u`,
/// `xi_r`.
pub const ANTI_WINDUP_CHANNELS: [Channel; 2] = [
    Channel {
        name: "xi_u",
        unit: "m/s",
        doc: "Anti-windup state ξ_u (CONTROL §1) used by this step: m̂11 ξ̇_u = −k_ξ,u m̂11 ξ_u + Δτ_u, Δτ_u = τ̄_u − τ_u; the law uses ũ_e = u_e − ξ_u.",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "xi_r",
        unit: "rad/s",
        doc: "Anti-windup state ξ_r (CONTROL §1) used by this step: m̂33 ξ̇_r = −k_ξ,r m̂33 ξ_r + Δτ_r; the law uses r̃_e = r_e − ξ_r.",
        group: ChannelGroup::Internal,
        watch: None,
    },
];

/// A numerical fault met by a controller step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The virtual controls (13), (28) are singular.
    #[error(transparent)]
    Guidance(#[from] GuidanceError),
    /// A quantity is NaN or infinite.
    #[error("t = {t} s: {quantity} is not finite ({value}); state {state}")]
    NonFinite {
        /// Time (s).
        t: f64,
        /// Which quantity.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The measured state.
        state: VesselState,
    },
    /// Forward Euler of a weight update (24)/(39) would diverge.
    #[error(
        "t = {t} s: the forward-Euler update of {network} is unstable: h*gamma*k_w*|p|^2 = {value} reached {limit} (h = {step} s, gamma = {gamma}, k_w = {k_w}, tau_d = {tau_d} s); use a smaller step or tau_d, or a smaller gamma or k_w; state {state}"
    )]
    UnstableUpdate {
        /// Time (s).
        t: f64,
        /// `W_u` or `W_r`.
        network: &'static str,
        /// The value of `h γ k_w ‖p‖²`.
        value: f64,
        /// The configured limit (2 by default).
        limit: f64,
        /// `h` (s).
        step: f64,
        /// `γ`.
        gamma: f64,
        /// `k_w`.
        k_w: f64,
        /// `τ_d` (s).
        tau_d: f64,
        /// The measured state.
        state: VesselState,
    },
}

impl ControlError {
    /// The time of the fault (s).
    pub fn time(&self) -> f64 {
        match self {
            Self::Guidance(e) => e.time(),
            Self::NonFinite { t, .. } | Self::UnstableUpdate { t, .. } => *t,
        }
    }

    /// `Err(NonFinite)` naming the first non-finite component of the measured state `state`
    /// at `t` (a controller checks its measurement before using it).
    pub fn check_measured_state(t: f64, state: &VesselState) -> Result<(), Self> {
        match state.to_array().into_iter().find(|v| !v.is_finite()) {
            Some(bad) => Err(Self::non_finite(t, "measured state", bad, state)),
            None => Ok(()),
        }
    }

    /// A non-finite `value` of `quantity` at `t` in state `state`.
    pub fn non_finite(t: f64, quantity: &'static str, value: f64, state: &VesselState) -> Self {
        Self::NonFinite {
            t,
            quantity,
            value,
            state: *state,
        }
    }
}

/// A trajectory-tracking controller: called once per period with measurements only.
///
/// A controller of your own needs only this trait. It sees the measurement, the reference
/// sample and the task's errors; it declares its diagnostics as [`Channel`]s, and the
/// simulator, the logs and the metrics treat it like any other:
///
/// ```
/// use coxswain::control::{Channel, ChannelGroup, ControlError, ControlInput, ControlOutput, Controller};
/// use coxswain::prelude::*;
///
/// /// Full ahead, rudder proportional to the bearing error.
/// struct Helmsman { gain: f64 }
///
/// const CHANNELS: &[Channel] = &[Channel {
///     name: "rudder_demand",
///     unit: "N·m",
///     doc: "The yaw moment before saturation.",
///     group: ChannelGroup::Internal,
///     watch: None,
/// }];
///
/// impl Controller for Helmsman {
///     fn channels(&self) -> &[Channel] { CHANNELS }
///     fn step(&mut self, input: &ControlInput, diagnostics: &mut [f64]) -> Result<ControlOutput, ControlError> {
///         let tau_r = (-self.gain * input.tracking.theta_e).clamp(-1e6, 1e6);
///         diagnostics[0] = -self.gain * input.tracking.theta_e;
///         Ok(ControlOutput { tau_u: 5e4, tau_r, estimate: None })
///     }
///     fn reset(&mut self) {}
/// }
///
/// let vessel = Vessel::supply();
/// let plant = Plant::new(vessel, SinusoidalEnvironment::NONE);
/// let config = SimConfig::new(20.0, 0.01);
/// let mut helmsman = Helmsman { gain: 1e6 };
/// let schema = LogSchema::for_controller(&helmsman);
/// assert_eq!(schema.names().last(), Some("rudder_demand"));
/// let mut metrics = MetricsAccumulator::new(&MetricsConfig::default(), config.step, config.steps);
/// let end = simulate(&plant, &Circle::PAPER, &mut helmsman, PAPER_INITIAL_STATE, &config, &mut metrics)?;
/// assert!(end.is_completed());
/// // Scored like every controller; no estimate of the unknowns, so no estimation error.
/// assert!(metrics.finish().rms_D_u_error.is_none());
/// # Ok::<(), coxswain::sim::SimError>(())
/// ```
pub trait Controller {
    /// The diagnostic channels [`Controller::step`] writes, in order.
    fn channels(&self) -> &[Channel];

    /// Whether [`ControlOutput::estimate`] is given (the controller models the lumped
    /// unknowns (42)). The default: no.
    fn estimates_unknowns(&self) -> bool {
        false
    }

    /// Computes the inputs of step `t_k` from `input`, writes one value per channel into
    /// `diagnostics` (which has exactly `channels().len()` entries), then advances the
    /// controller's own state to `t_k + h`.
    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError>;

    /// Forgets everything learned and recorded, as at construction.
    fn reset(&mut self);

    /// What the plant received for the command of the last [`Controller::step`]: `tau_c` the
    /// command, `tau_applied` what the thrusters produced after allocation (BOATS §3). The
    /// simulator calls it after each step of a vessel with thrusters, so that a controller's
    /// anti-windup (CONTROL §1) is fed `τ_applied − τ_c`, whatever the allocator did, in place
    /// of the difference its own model of the limits predicted. The default: nothing.
    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        let _ = (tau_c, tau_applied);
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn channels(&self) -> &[Channel] {
        (**self).channels()
    }

    fn estimates_unknowns(&self) -> bool {
        (**self).estimates_unknowns()
    }

    #[inline(always)]
    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        (**self).step(input, diagnostics)
    }

    fn reset(&mut self) {
        (**self).reset()
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        (**self).applied(tau_c, tau_applied)
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn channels(&self) -> &[Channel] {
        (**self).channels()
    }

    fn estimates_unknowns(&self) -> bool {
        (**self).estimates_unknowns()
    }

    #[inline(always)]
    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        (**self).step(input, diagnostics)
    }

    fn reset(&mut self) {
        (**self).reset()
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        (**self).applied(tau_c, tau_applied)
    }
}

/// A controller's parameter set: its keys ([`Parameters`]), its rules and how it becomes a
/// controller. A scenario reader needs nothing else to offer a controller by name.
pub trait ControllerParams: Parameters + Clone + Default + std::fmt::Debug + Send + Sync {
    /// The controller these parameters make.
    type Controller: Controller + Send + 'static;

    /// The diagnostic channels the controller these parameters make declares (which may
    /// depend on the parameters: anti-windup adds `xi_u`, `xi_r`).
    fn channels(&self) -> &'static [Channel];

    /// Whether the controller estimates the lumped unknowns ([`Controller::estimates_unknowns`]).
    const ESTIMATES_UNKNOWNS: bool;

    /// The figures of its own channels the controller asks for ([`ChannelFigure`]). The
    /// default: none.
    const FIGURES: &'static [ChannelFigure] = &[];

    /// Every rule the parameters break for controller period `step` (range rules of every key
    /// and cross-field rules).
    fn violations(&self, step: f64) -> Vec<Violation>;

    /// The controller for period `step`, or every broken rule.
    fn build(&self, step: f64) -> Result<Self::Controller, InvalidParams>;
}

/// The end of a controller's `check(step)`: `violations` plus the period's own rule (`step`
/// finite and > 0); `Ok(valid())` when there is none, else every broken rule.
pub fn checked_for_period<T>(
    mut violations: Vec<Violation>,
    step: f64,
    valid: impl FnOnce() -> T,
) -> Result<T, InvalidParams> {
    if !(step.is_finite() && step > 0.0) {
        violations.push(Violation::new("step", step, "must be finite and > 0"));
    }
    if violations.is_empty() {
        Ok(valid())
    } else {
        Err(InvalidParams(violations))
    }
}

/// The error of checking controller parameters that break rules: every broken rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid controller parameters: {}", crate::params::join_violations(.0))]
pub struct InvalidParams(pub Vec<Violation>);

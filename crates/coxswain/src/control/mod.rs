//! Controllers: the [`Controller`] seam, the smooth function of SPEC §5, and FT-ORDCL / FT-NN
//! with their parts (recorded-data window, disturbance observers, α̇ filters).
//!
//! A controller sees only what a vessel computer sees: the measured state, the reference and the
//! time. It never sees the uncertain dynamics or the disturbance; those live in the plant.

pub mod filter;
pub mod ftordcl;
pub mod observer;
pub mod window;

use crate::guidance::TrackingError;
use crate::reference::ReferenceSample;
use crate::vessel::VesselState;

pub use ftordcl::{FtOrdcl, FtOrdclParams, InvalidParams, Scheme};

/// (SPEC §5) `S_ι(x) = x / √(x² + ι²)`, the smooth stand-in for `sign(x)`
/// (Lemma 3: `0 < |x| − x S_ι(x) < ι` for `x ≠ 0`).
#[inline]
pub fn smooth_sign(x: f64, iota: f64) -> f64 {
    x / (x * x + iota * iota).sqrt()
}

/// The internal signals of one FT-ORDCL step, for logs and figures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    /// The transformed tracking errors (2)–(5), (12).
    pub tracking: TrackingError,
    /// (13): surge virtual control `α_u` (m/s).
    pub alpha_u: f64,
    /// (28): yaw virtual control `α_r` (rad/s).
    pub alpha_r: f64,
    /// The filtered `α̇_u` (m/s²).
    pub alpha_u_dot: f64,
    /// The filtered `α̇_r` (rad/s²).
    pub alpha_r_dot: f64,
    /// `u_e = u − α_u` (m/s).
    pub u_e: f64,
    /// `r_e = r − α_r` (rad/s).
    pub r_e: f64,
    /// `Ŵ_uᵀ Φ` (N).
    pub network_u: f64,
    /// `Ŵ_rᵀ Φ` (N·m).
    pub network_r: f64,
    /// Observer estimate `d̂_u` (25a) (N).
    pub d_u_hat: f64,
    /// Observer estimate `d̂_r` (40a) (N·m).
    pub d_r_hat: f64,
    /// `‖Ŵ_u‖` before this step's update.
    pub w_u_norm: f64,
    /// `‖Ŵ_r‖` before this step's update.
    pub w_r_norm: f64,
    /// Prediction error `E_u` (20) (N·s).
    pub e_u: f64,
    /// Prediction error `E_r` (35) (N·m·s).
    pub e_r: f64,
    /// `h γ_u k_wu ‖p_u‖²`: forward Euler of (24) is stable below 2.
    pub stability_u: f64,
    /// `h γ_r k_wr ‖p_r‖²`: forward Euler of (39) is stable below 2.
    pub stability_r: f64,
}

impl Signals {
    /// (42a): the estimate `D̂_u = Ŵ_uᵀΦ + d̂_u` of the lumped surge unknown.
    pub fn d_u_estimate(&self) -> f64 {
        self.network_u + self.d_u_hat
    }

    /// (42b): the estimate `D̂_r = Ŵ_rᵀΦ + d̂_r` of the lumped yaw unknown.
    pub fn d_r_estimate(&self) -> f64 {
        self.network_r + self.d_r_hat
    }
}

/// What a controller returns for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Surge force `τ_u` (N), held over the next period.
    pub tau_u: f64,
    /// Yaw moment `τ_r` (N·m), held over the next period.
    pub tau_r: f64,
    /// The internal signals of the step.
    pub signals: Signals,
}

/// A numerical fault met by a controller step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// `cos θ_e ≈ 0`: α_u of (13) is singular.
    #[error(
        "t = {t} s: singularity of alpha_u (13): |cos(theta_e)| = {cos_theta_e:e} is below {limit:e} (theta_e = {theta_e} rad); state {state}"
    )]
    BearingSingularity {
        /// Time (s).
        t: f64,
        /// The value of `cos θ_e`.
        cos_theta_e: f64,
        /// The value of `θ_e` (rad).
        theta_e: f64,
        /// The configured bound.
        limit: f64,
        /// The measured state.
        state: VesselState,
    },
    /// `z_s ≈ 0`: α_r of (28) is singular.
    #[error(
        "t = {t} s: singularity of alpha_r (28): z_s = {z_s:e} m is below {limit:e} m; state {state}"
    )]
    RangeSingularity {
        /// Time (s).
        t: f64,
        /// The value of `z_s` (m).
        z_s: f64,
        /// The configured bound (m).
        limit: f64,
        /// The measured state.
        state: VesselState,
    },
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

/// A trajectory-tracking controller: called once per period with measurements only.
pub trait Controller {
    /// Computes the inputs of step `t_k` from the measured state and the reference, then
    /// advances the controller's own state to `t_k + h`.
    fn step(
        &mut self,
        t: f64,
        measured: &VesselState,
        reference: &ReferenceSample,
    ) -> Result<ControlOutput, ControlError>;

    /// [`Controller::step`] for a caller that has already computed `sin φ`, `cos φ` of the
    /// measured heading (the simulator computes them once per step for the controller and the
    /// plant). The result must be that of `step`; the default ignores the two values.
    fn step_with_heading_trig(
        &mut self,
        t: f64,
        measured: &VesselState,
        reference: &ReferenceSample,
        sin_phi: f64,
        cos_phi: f64,
    ) -> Result<ControlOutput, ControlError> {
        let _ = (sin_phi, cos_phi);
        self.step(t, measured, reference)
    }
}

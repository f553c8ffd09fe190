//! The controller front end (CONTROL §4): what every controller built on the shared virtual
//! controls does at the top of a step, once.
//!
//! FT-ORDCL, FT-NN and the PID open each step alike: check the measured state, evaluate the
//! virtual controls `(α_u, α_r)` of (13), (28) ([`VirtualControlGains::evaluate`] on the
//! task's errors), differentiate them with the first-order filters of SPEC §9
//! ([`DerivativeFilter`], `a(0) = α(0)` at the first step), and form the velocity errors
//! `u_e = u − α_u`, `r_e = r − α_r`. [`FrontEnd`] is that sequence, with the same
//! floating-point operations in the same order as the controllers had it, so their outputs are
//! unchanged to the last bit. [`front_end_violations`] holds the rules between its keys
//! (`min_cos_theta_e < 1`, `t_f > h / 2`) that every such controller's parameter check needs.
//!
//! A step is `evaluate` (at `t_k`), the controller's own law, then `advance(h)` (the filters
//! to `t_k + h`):
//!
//! ```
//! use coxswain::control::front_end::FrontEnd;
//! use coxswain::control::ControlInput;
//! use coxswain::guidance::{TrackingTask, VirtualControlGains};
//! use coxswain::reference::{Circle, Reference};
//! use coxswain::vessel::Measurement;
//! use coxswain::PAPER_INITIAL_STATE;
//!
//! let mut front = FrontEnd::new(VirtualControlGains::PAPER, 0.05);
//! let measurement = Measurement::new(PAPER_INITIAL_STATE);
//! let reference = Circle::PAPER.sample(0.0);
//! let tracking = TrackingTask::PAPER.errors(&measurement, &reference);
//! let input = ControlInput { t: 0.0, measurement, reference, tracking, path: None };
//! let s = front.evaluate(&input)?;
//! // The filters start at α(0): the first derivative estimate is zero.
//! assert_eq!((s.alpha_u_dot, s.alpha_r_dot), (0.0, 0.0));
//! assert_eq!(s.u_e, PAPER_INITIAL_STATE.u - s.alpha_u);
//! front.advance(0.01);
//! # Ok::<(), coxswain::control::ControlError>(())
//! ```

use crate::control::controller::{ControlError, ControlInput};
use crate::control::filter::DerivativeFilter;
use crate::guidance::tracking::VirtualControlGains;
use crate::params::Violation;

/// What the front end gives a controller at `t_k`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrontEndSample {
    /// The surge virtual control `α_u` of (13) (m/s).
    pub alpha_u: f64,
    /// The yaw virtual control `α_r` of (28) (rad/s).
    pub alpha_r: f64,
    /// `α̇_u` from the filter, `(α_u − a_u) / T_f` (m/s²).
    pub alpha_u_dot: f64,
    /// `α̇_r` from the filter (rad/s²).
    pub alpha_r_dot: f64,
    /// The surge velocity error `u_e = u − α_u` (m/s).
    pub u_e: f64,
    /// The yaw-rate error `r_e = r − α_r` (rad/s).
    pub r_e: f64,
}

/// The shared front end: guidance (13), (28), the α̇ filters (SPEC §9) and the velocity errors.
///
/// It holds the gains, `T_f`, the two filter states (set at the first [`FrontEnd::evaluate`])
/// and the last virtual controls, which [`FrontEnd::advance`] feeds to the filters. No buffers:
/// it allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontEnd {
    guidance: VirtualControlGains,
    t_f: f64,
    filters: Option<[DerivativeFilter; 2]>,
    alpha: [f64; 2],
}

impl FrontEnd {
    /// A front end with the virtual-control gains `guidance` and filter time constant `t_f`
    /// (s); the filters are set at the first step.
    pub fn new(guidance: VirtualControlGains, t_f: f64) -> Self {
        Self {
            guidance,
            t_f,
            filters: None,
            alpha: [0.0; 2],
        }
    }

    /// The virtual-control gains.
    pub fn guidance(&self) -> &VirtualControlGains {
        &self.guidance
    }

    /// The filters' time constant `T_f` (s).
    pub fn t_f(&self) -> f64 {
        self.t_f
    }

    /// The filter states `(a_u, a_r)`, once the first step has set them.
    pub fn filter_states(&self) -> Option<[f64; 2]> {
        self.filters.map(|f| [f[0].state(), f[1].state()])
    }

    /// Step `t_k`'s front end: the measured state checked finite
    /// ([`ControlError::check_measured_state`]), the virtual controls (13), (28) (or the
    /// singularity met), the filters set to `α(0)` at the first step, `α̇` and `u_e`, `r_e`.
    #[inline(always)]
    pub fn evaluate(&mut self, input: &ControlInput) -> Result<FrontEndSample, ControlError> {
        let (t, s) = (input.t, input.state());
        ControlError::check_measured_state(t, s)?;
        let (alpha_u, alpha_r) = self.guidance.evaluate(t, s, &input.tracking)?;
        let t_f = self.t_f;
        let [filter_u, filter_r] = self.filters.get_or_insert_with(|| {
            [
                DerivativeFilter::new(t_f, alpha_u),
                DerivativeFilter::new(t_f, alpha_r),
            ]
        });
        let alpha_u_dot = filter_u.rate(alpha_u);
        let alpha_r_dot = filter_r.rate(alpha_r);
        self.alpha = [alpha_u, alpha_r];
        Ok(FrontEndSample {
            alpha_u,
            alpha_r,
            alpha_u_dot,
            alpha_r_dot,
            u_e: s.u - alpha_u,
            r_e: s.r - alpha_r,
        })
    }

    /// Advances the filters by forward Euler over the period `h` with the virtual controls of
    /// the last [`FrontEnd::evaluate`] (`a_{k+1} = a_k + h (α_k − a_k) / T_f`). Does nothing
    /// before the first step.
    #[inline(always)]
    pub fn advance(&mut self, h: f64) {
        if let Some([filter_u, filter_r]) = &mut self.filters {
            filter_u.advance(self.alpha[0], h);
            filter_r.advance(self.alpha[1], h);
        }
    }

    /// Forgets the filters: the next step sets them again from its virtual controls.
    pub fn reset(&mut self) {
        self.filters = None;
        self.alpha = [0.0; 2];
    }
}

/// The front end's rules between keys for controller period `step`, appended to `out`:
/// `min_cos_theta_e` below 1 (a bound of `|cos θ_e|` at 1 or more fails every step) and `t_f`
/// above `step / 2` (forward Euler of the α̇ filter is unstable otherwise). The range rule of
/// each key is the key's own (its `Param`); a value that breaks it is not reported again here.
pub fn front_end_violations(
    guidance: &VirtualControlGains,
    t_f: f64,
    step: f64,
    out: &mut Vec<Violation>,
) {
    if guidance.min_cos_theta_e.is_finite() && guidance.min_cos_theta_e >= 1.0 {
        out.push(Violation::new(
            "min_cos_theta_e",
            guidance.min_cos_theta_e,
            "must be below 1",
        ));
    }
    if step > 0.0 && t_f.is_finite() && t_f > 0.0 && step >= 2.0 * t_f {
        out.push(Violation::new(
            "t_f",
            t_f,
            format!(
                "must exceed step / 2 = {} s (forward Euler of the α̇ filter is unstable otherwise)",
                crate::params::show(step / 2.0)
            ),
        ));
    }
}

/// The range rule of every key of a parameter set `P` (every group of
/// [`Parameters::GROUPS`](crate::params::Parameters::GROUPS), in order): the start of a
/// controller's `violations`.
pub fn key_violations<P: crate::params::Parameters>(p: &P) -> Vec<Violation> {
    let mut out = Vec::new();
    for group in P::GROUPS {
        crate::params::rule_violations(group, p, &mut out);
    }
    out
}

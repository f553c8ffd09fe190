//! PID: a baseline with FT-ORDCL's guidance and none of its learning, to measure what the
//! networks and the observers buy.
//!
//! The guidance is FT-ORDCL's: the virtual controls `(α_u, α_r)` of (13), (28)
//! ([`VirtualControlGains::evaluate`] on the task's errors), `α̇_u`, `α̇_r` from the same
//! first-order filter ([`DerivativeFilter`](crate::control::filter::DerivativeFilter), time constant `T_f`, `a(0) = α(0)` at the first
//! step), and the velocity errors `u_e = u − α_u`, `r_e = r − α_r`. In place of (18), (33), the
//! networks `Ŵᵀ Φ` and the observers `d̂` give way to an integrator of each velocity error:
//!
//! ```text
//! τ_u = m11 α̇_u − k_pu u_e − k_iu I_u        I_u ≈ ∫u_e dt  (m)
//! τ_r = m33 α̇_r − k_pr r_e − k_ir I_r        I_r ≈ ∫r_e dt  (rad)
//! ```
//!
//! Step `k` uses the integrators as they stand (zero at the first step), then advances them by
//! forward Euler with anti-windup by clamping, as FT-ORDCL advances its states after computing
//! its inputs: `I_u ← clamp(I_u + h u_e, −i_max_u, i_max_u)`, and the same for `I_r` with
//! `i_max_r`. `m11`, `m33` are the controller's nominal inertia, its only model data. A PID
//! models no unknowns: it gives no estimate `D̂` ([`Controller::estimates_unknowns`] is false).
//!
//! # Default gains
//!
//! The guidance and the filter are SPEC §9's ([`VirtualControlGains::PAPER`], `T_f = 0.05 s`),
//! so that only the inner loops differ from FT-ORDCL's; `m11`, `m33` are the supply vessel's.
//! Without the networks, each velocity loop is `m ė = D − k_p e − k_i ∫e dt` (the filtered α̇
//! taken for the true one), driven by the lumped unknowns `D` of (42), with characteristic
//! polynomial `m s² + k_p s + k_i`; the integrator takes up the slow part of `D`:
//!
//! | key | default | why |
//! |---|---|---|
//! | `k_pu` | 9.6·10⁴ N·s/m | `0.8 m11` per second: with `k_iu`, `m11 (s² + 0.8 s + 1)`, ζ = 0.4. It must beat the uncertain drag, which *removes* damping at speed: `∂D_u/∂u = 0.4 d11 \|u\| − d11 ≈ +1.3·10⁴ N·s/m` at 4 m/s in Case 1 (1.6·10⁴ in Case 2), so FT-ORDCL's `k_u2 = 6.5·10³` leaves the loop without damping (steady max \|z_e\| 1.8 m, no settling); net of the drag ζ ≈ 0.35. The initial kick `k_pu u_e(0) = 3.4·10⁵ N` is FT-ORDCL's largest `τ_u` (2.8·10⁵ N) to 20 %. |
//! | `k_iu` | 1.2·10⁵ N/m | `m11` per second squared: ω = 1 rad/s, above the surge disturbance's 0.2 and 0.3 rad/s, so that `k_iu / ω` (not the inertia) is what the disturbance meets; the integrator is in its steady range (0.1 to 0.5 m) by about 15 s, when z_e settles. |
//! | `k_pr` | 1.27·10⁷ N·m·s | `0.2 m33` per second, 4 × FT-ORDCL's `k_r2`: with the plant's own `d33`, `m33 s² + (k_pr + d33) s + k_ir` has ζ ≈ 0.16 (0.09 with `k_r2`, which settles θ_e in 28 s instead of 19 s and doubles its IAE). |
//! | `k_ir` | 6.36·10⁷ N·m | `m33` per second squared: ω = 1 rad/s, above the yaw disturbance's 0.2 and 0.5 rad/s (an ω near 0.5 rad/s resonates with it: `k_ir = 2·10⁷`, ω = 0.56 rad/s, ends with 6 × the steady max \|θ_e\|, 9.1·10⁻³ rad, and does not settle in Case 2). |
//! | `i_max_u` | 2 m | `k_iu i_max_u = 2.4·10⁵ N`: 12 × the surge bias 2·10⁴ N and 4 × the largest integral term of the steady state (5.9·10⁴ N, Case 2); it clips the integrator only in the first seconds. |
//! | `i_max_r` | 0.03 rad | `k_ir i_max_r = 1.9·10⁶ N·m`: 6 × the yaw bias 3·10⁵ N·m and 4 × the largest integral term of the steady state (5.0·10⁵ N·m, Case 2); without it the integrator winds up to 0.36 rad in the turn-about and `τ_r` peaks at 1.9·10⁷ N·m. |
//! | `t_f` | 0.05 s | SPEC §9, as FT-ORDCL. |
//!
//! # Measured
//!
//! The closed loop's metrics against FT-ORDCL's and FT-NN's on both cases, and what they
//! mean, are in docs/controllers.md, where they are kept with the other measured
//! results.

use crate::control::anti_windup::{AntiWindup, AntiWindupParams, anti_windup_params};
use crate::control::controller::{
    ANTI_WINDUP_CHANNELS, Channel, ChannelGroup, ControlError, ControlInput, ControlOutput,
    Controller, ControllerParams, InvalidParams, VIRTUAL_CONTROL_CHANNELS, checked_for_period,
};
use crate::control::front_end::{FrontEnd, front_end_violations, key_violations};
use crate::guidance::tracking::{VirtualControlGains, virtual_control_params};
use crate::params::Violation;
use crate::params::{Param, Parameters, Rule};
use crate::vessel::VesselParams;

/// Every number of the PID baseline; the defaults are documented in the [module docs](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidParams {
    /// The virtual controls (13), (28), shared with FT-ORDCL.
    pub guidance: VirtualControlGains,
    /// Proportional surge gain `k_pu` (N·s/m).
    pub k_pu: f64,
    /// Integral surge gain `k_iu` (N/m).
    pub k_iu: f64,
    /// Proportional yaw gain `k_pr` (N·m·s).
    pub k_pr: f64,
    /// Integral yaw gain `k_ir` (N·m).
    pub k_ir: f64,
    /// Clamp of the surge integrator: `|∫u_e dt| ≤ i_max_u` (m).
    pub i_max_u: f64,
    /// Clamp of the yaw integrator: `|∫r_e dt| ≤ i_max_r` (rad).
    pub i_max_r: f64,
    /// Time constant `T_f` of the α̇ filters (s).
    pub t_f: f64,
    /// The controller's nominal surge inertia `m11` (kg).
    pub m11: f64,
    /// The controller's nominal yaw inertia `m33` (kg·m²).
    pub m33: f64,
    /// The auxiliary anti-windup system (CONTROL §1; off by default).
    pub anti_windup: AntiWindupParams,
}

impl Default for PidParams {
    /// The gains of the [module docs](self): SPEC §9's guidance and filter, the supply vessel's
    /// inertia.
    fn default() -> Self {
        let nominal = VesselParams::SUPPLY_VESSEL;
        Self {
            guidance: VirtualControlGains::PAPER,
            k_pu: 9.6e4,
            k_iu: 1.2e5,
            k_pr: 1.27e7,
            k_ir: 6.36e7,
            i_max_u: 2.0,
            i_max_r: 0.03,
            t_f: 0.05,
            m11: nominal.m11,
            m33: nominal.m33,
            anti_windup: AntiWindupParams::OFF,
        }
    }
}

/// A number parameter of [`PidParams`]: `number!(field, unit, rule, doc)`.
macro_rules! number {
    ($($arg:tt)*) => {
        crate::params::number_param!(PidParams, $($arg)*)
    };
}

/// The PID's own keys (after the shared virtual-control keys), in documentation order.
const OWN_PARAMS: &[Param<PidParams>] = &[
    number!(
        k_pu,
        "N·s/m",
        Rule::NonNegative,
        "Proportional gain k_pu of the surge law τ_u = m11 α̇_u − k_pu u_e − k_iu ∫u_e dt (u_e = u − α_u, α_u of (13))."
    ),
    number!(
        k_iu,
        "N/m",
        Rule::NonNegative,
        "Integral gain k_iu of the surge law."
    ),
    number!(
        k_pr,
        "N·m·s",
        Rule::NonNegative,
        "Proportional gain k_pr of the yaw law τ_r = m33 α̇_r − k_pr r_e − k_ir ∫r_e dt (r_e = r − α_r, α_r of (28))."
    ),
    number!(
        k_ir,
        "N·m",
        Rule::NonNegative,
        "Integral gain k_ir of the yaw law."
    ),
    number!(
        i_max_u,
        "m",
        Rule::PositiveOrInf,
        "Anti-windup clamp of the surge integrator: ∫u_e dt is kept in [−i_max_u, i_max_u] (inf for no clamp)."
    ),
    number!(
        i_max_r,
        "rad",
        Rule::PositiveOrInf,
        "Anti-windup clamp of the yaw integrator: ∫r_e dt is kept in [−i_max_r, i_max_r] (inf for no clamp)."
    ),
    number!(
        t_f,
        "s",
        Rule::Positive,
        "Time constant T_f of the α̇ differentiating filters (SPEC §9, as for FT-ORDCL); must exceed step / 2."
    ),
    number!(
        m11,
        "kg",
        Rule::Positive,
        "The controller's nominal m11, the feed-forward m11 α̇_u of the surge law."
    ),
    number!(
        m33,
        "kg·m²",
        Rule::Positive,
        "The controller's nominal m33, the feed-forward m33 α̇_r of the yaw law."
    ),
];

impl Parameters for PidParams {
    const GROUPS: &'static [&'static [Param<Self>]] = &[
        virtual_control_params!(PidParams, guidance),
        OWN_PARAMS,
        anti_windup_params!(PidParams, anti_windup),
    ];
}

impl PidParams {
    /// Every rule these parameters break for controller period `step`: the range rule of
    /// every key, then the cross-field rules.
    pub fn violations(&self, step: f64) -> Vec<Violation> {
        let mut out = key_violations(self);
        front_end_violations(&self.guidance, self.t_f, step, &mut out);
        self.anti_windup.violations(step, &mut out);
        out
    }

    /// Checks the parameters for controller period `step`: the only way to make a
    /// [`ValidPidParams`], and so a [`Pid`]. The error lists every rule broken.
    pub fn check(self, step: f64) -> Result<ValidPidParams, InvalidParams> {
        checked_for_period(self.violations(step), step, || ValidPidParams {
            params: self,
            step,
        })
    }
}

/// [`PidParams`] that passed [`PidParams::check`] for a controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidPidParams {
    params: PidParams,
    step: f64,
}

impl ValidPidParams {
    /// The parameters.
    pub fn params(&self) -> &PidParams {
        &self.params
    }

    /// The controller period `h` (s) they were checked for.
    pub fn step(&self) -> f64 {
        self.step
    }
}

/// The PID's diagnostic channels, in the order [`Controller::step`] writes them.
pub const CHANNELS: &[Channel] = &[
    VIRTUAL_CONTROL_CHANNELS[0],
    VIRTUAL_CONTROL_CHANNELS[1],
    VIRTUAL_CONTROL_CHANNELS[2],
    VIRTUAL_CONTROL_CHANNELS[3],
    Channel {
        name: "int_u_e",
        unit: "m",
        doc: "The surge integrator ∫u_e dt used by this step's τ_u (before the step's update), within ±i_max_u.",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "int_r_e",
        unit: "rad",
        doc: "The yaw integrator ∫r_e dt used by this step's τ_r (before the step's update), within ±i_max_r.",
        group: ChannelGroup::Internal,
        watch: None,
    },
];

/// The PID's channels with anti-windup on: [`CHANNELS`], then `xi_u`, `xi_r`.
pub const CHANNELS_ANTI_WINDUP: &[Channel] = &[
    CHANNELS[0],
    CHANNELS[1],
    CHANNELS[2],
    CHANNELS[3],
    CHANNELS[4],
    CHANNELS[5],
    ANTI_WINDUP_CHANNELS[0],
    ANTI_WINDUP_CHANNELS[1],
];

/// The PID baseline controller.
///
/// Call [`Controller::step`] once per period `h` at `t_k = k h`; the first call initialises the
/// α̇ filters (`a(0) = α(0)`), the integrators start at zero. It holds a few numbers and no
/// buffers: a step allocates nothing.
///
/// With anti-windup on (CONTROL §1, [`crate::control::anti_windup`]) the laws and the
/// integrators use `ũ_e = u_e − ξ_u`, `r̃_e = r_e − ξ_r` in place of `u_e`, `r_e` (the modified
/// error: while the actuator saturates the integrators integrate the part of the error the
/// command could have removed, not what the actuator could not deliver); the clamps
/// `i_max_u`, `i_max_r` stay.
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    params: PidParams,
    step: f64,
    front: FrontEnd,
    anti_windup: Option<AntiWindup>,
    int_u_e: f64,
    int_r_e: f64,
}

impl Pid {
    /// A controller from checked parameters.
    pub fn new(valid: ValidPidParams) -> Self {
        let p = valid.params;
        Self {
            params: p,
            step: valid.step,
            front: FrontEnd::new(p.guidance, p.t_f),
            anti_windup: AntiWindup::new(&p.anti_windup, p.m11, p.m33, valid.step),
            int_u_e: 0.0,
            int_r_e: 0.0,
        }
    }

    /// Checks `params` for period `step` and builds the controller.
    pub fn from_params(params: PidParams, step: f64) -> Result<Self, InvalidParams> {
        Ok(Self::new(params.check(step)?))
    }

    /// The parameters.
    pub fn params(&self) -> &PidParams {
        &self.params
    }

    /// The controller period `h` (s).
    pub fn period(&self) -> f64 {
        self.step
    }

    /// The integrators `(∫u_e dt, ∫r_e dt)` (m, rad) that the next step will use.
    pub fn integrators(&self) -> [f64; 2] {
        [self.int_u_e, self.int_r_e]
    }

    /// The anti-windup states `(ξ_u, ξ_r)` the next step will use (`None` when off).
    pub fn anti_windup_states(&self) -> Option<[f64; 2]> {
        self.anti_windup.as_ref().map(AntiWindup::xi)
    }
}

impl ControllerParams for PidParams {
    type Controller = Pid;
    const ESTIMATES_UNKNOWNS: bool = false;

    fn channels(&self) -> &'static [Channel] {
        if self.anti_windup.enabled {
            CHANNELS_ANTI_WINDUP
        } else {
            CHANNELS
        }
    }

    fn violations(&self, step: f64) -> Vec<Violation> {
        PidParams::violations(self, step)
    }

    fn build(&self, step: f64) -> Result<Pid, InvalidParams> {
        Pid::from_params(*self, step)
    }
}

impl Controller for Pid {
    fn channels(&self) -> &[Channel] {
        self.params.channels()
    }

    /// No: a PID models no unknowns (its integrators stand in for their mean, unnamed).
    fn estimates_unknowns(&self) -> bool {
        false
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        if let Some(aw) = &mut self.anti_windup {
            aw.feed_applied(tau_c, tau_applied);
        }
    }

    fn reset(&mut self) {
        self.front.reset();
        if let Some(aw) = &mut self.anti_windup {
            aw.reset();
        }
        self.int_u_e = 0.0;
        self.int_r_e = 0.0;
    }

    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        let prm = &self.params;
        let h = self.step;
        let (t, s) = (input.t, input.state());
        // The shared front end (CONTROL §4): virtual controls (13), (28), α̇, u_e, r_e.
        let fe = self.front.evaluate(input)?;
        let (u_e, r_e) = (fe.u_e, fe.r_e);
        // CONTROL §1: the modified errors ẽ = e − ξ (ξ = 0 without anti-windup).
        let [xi_u, xi_r] = self.anti_windup.as_ref().map_or([0.0; 2], AntiWindup::xi);
        let (eu, er) = match self.anti_windup {
            Some(_) => (u_e - xi_u, r_e - xi_r),
            None => (u_e, r_e),
        };
        // The laws, with the integrators of before this step's update.
        let (int_u_e, int_r_e) = (self.int_u_e, self.int_r_e);
        let tau_u = prm.m11 * fe.alpha_u_dot - prm.k_pu * eu - prm.k_iu * int_u_e;
        let tau_r = prm.m33 * fe.alpha_r_dot - prm.k_pr * er - prm.k_ir * int_r_e;
        for (quantity, value) in [
            ("alpha_u", fe.alpha_u),
            ("alpha_r", fe.alpha_r),
            ("alpha_u_dot", fe.alpha_u_dot),
            ("alpha_r_dot", fe.alpha_r_dot),
            ("tau_u", tau_u),
            ("tau_r", tau_r),
        ] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value, s));
            }
        }
        let base = [u_e, r_e, fe.alpha_u, fe.alpha_r, int_u_e, int_r_e];
        if let Some(aw) = &mut self.anti_windup {
            diagnostics[..6].copy_from_slice(&base);
            diagnostics[6..].copy_from_slice(&[xi_u, xi_r]);
            let bar = aw.delivered([tau_u, tau_r], h);
            aw.advance([bar[0] - tau_u, bar[1] - tau_r]);
        } else {
            diagnostics.copy_from_slice(&base);
        }

        // Forward Euler of the integrators (clamped: anti-windup) and of the filters.
        self.int_u_e = (int_u_e + h * eu).clamp(-prm.i_max_u, prm.i_max_u);
        self.int_r_e = (int_r_e + h * er).clamp(-prm.i_max_r, prm.i_max_r);
        self.front.advance(h);

        Ok(ControlOutput {
            tau_u,
            tau_r,
            estimate: None,
        })
    }
}

//! The auxiliary anti-windup system of CONTROL §1 (Chen, Ge and Ren, Automatica 2011; for
//! marine surface vessels e.g. Qin, Du and Li, IEEE T-ITS 2023), shared by FT-ORDCL, FT-NN and
//! the PID.
//!
//! For each actuated channel `j ∈ {u, r}`, with the controller's command `τ_c,j` and the input
//! `τ̄_j` it believes its actuator delivers (its own known limits applied to `τ_c,j`: the
//! saturation, then the rate limit, as the actuator of WORLD §3 stages 1 and 2 does):
//!
//! ```text
//! Δτ_j = τ̄_j − τ_c,j
//! m̂_jj ξ̇_j = −k_ξ,j m̂_jj ξ_j + Δτ_j        ξ_j(0) = 0
//! ẽ_j = e_j − ξ_j                           (e_u = u_e, e_r = r_e)
//! ```
//!
//! `ẽ_j` replaces `e_j` in the control law and in the tracking-error terms of the adaptation
//! (see each controller). `Δτ_j` is held over the controller period, so ξ is advanced by the
//! exact solution of the linear system under a zero-order hold (not forward Euler, which is
//! unstable for `k_ξ h ≥ 2`):
//!
//! ```text
//! ξ_{k+1} = e^{−k_ξ h} ξ_k + (1 − e^{−k_ξ h}) / (k_ξ m̂) · Δτ_k
//! ```
//!
//! **The limits are the controller's own keys** (`tau_u_min`, `tau_u_max`, `tau_r_max`,
//! `rate_u`, `rate_r` in `[controller]`), so the controller seam stays "measurement,
//! reference, time": the controller models what it knows of its actuator, as a vessel computer
//! knows its thrusters' ratings. The scenario reader fills the keys a file leaves unset from
//! the scenario's `[actuator]` table when anti-windup is on (docs/control.md). The actuator's
//! first-order lag is not modelled: `τ̄` is the lag's target.
//!
//! **Property:** while no limit is reached, `τ̄ = τ_c` bit for bit (the saturation and the rate
//! limit pass a command within them unchanged), so `Δτ = 0`, ξ stays exactly `0` and
//! `e − 0 = e`: the run is bit-identical to the controller without the auxiliary system.

use crate::actuator::chain::{Actuator, ActuatorSpec};
use crate::params::Violation;

/// The anti-windup keys of a controller (CONTROL §1); the defaults are documented in
/// docs/control.md.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiWindupParams {
    /// Whether the auxiliary system runs (`anti_windup`; off by default).
    pub enabled: bool,
    /// `k_ξ,u` (1/s): the decay rate of `ξ_u` once the surge command is delivered again.
    pub k_xi_u: f64,
    /// `k_ξ,r` (1/s): the decay rate of `ξ_r`.
    pub k_xi_r: f64,
    /// The surge limit the controller believes in, below (N; `-inf` for none).
    pub tau_u_min: f64,
    /// The surge limit above (N; `inf` for none).
    pub tau_u_max: f64,
    /// The yaw limit: `τ_r ∈ [−tau_r_max, tau_r_max]` (N·m; `inf` for none).
    pub tau_r_max: f64,
    /// The surge rate limit (N/s; `inf` for none).
    pub rate_u: f64,
    /// The yaw rate limit (N·m/s; `inf` for none).
    pub rate_r: f64,
}

impl AntiWindupParams {
    /// Off, `k_ξ,u = k_ξ,r = 1 /s`, no limits known.
    pub const OFF: Self = Self {
        enabled: false,
        k_xi_u: 1.0,
        k_xi_r: 1.0,
        tau_u_min: f64::NEG_INFINITY,
        tau_u_max: f64::INFINITY,
        tau_r_max: f64::INFINITY,
        rate_u: f64::INFINITY,
        rate_r: f64::INFINITY,
    };

    /// The limit keys, in the order the actuator (`[actuator]`, WORLD §3) names them.
    pub const LIMIT_KEYS: [&'static str; 5] =
        ["tau_u_min", "tau_u_max", "tau_r_max", "rate_u", "rate_r"];

    /// Whether any limit is known (finite).
    pub fn has_limits(&self) -> bool {
        [
            self.tau_u_min,
            self.tau_u_max,
            self.tau_r_max,
            self.rate_u,
            self.rate_r,
        ]
        .iter()
        .any(|v| v.is_finite())
    }

    /// The limits as actuator data (saturation and rate limit, no lag, from rest).
    pub fn actuator_spec(&self) -> ActuatorSpec {
        ActuatorSpec {
            tau_u_min: self.tau_u_min,
            tau_u_max: self.tau_u_max,
            tau_r_max: self.tau_r_max,
            rate_u: self.rate_u,
            rate_r: self.rate_r,
            ..ActuatorSpec::default()
        }
    }

    /// The rules between the keys, appended to `out` (the range rules of `k_xi_u`, `k_xi_r`
    /// are their keys' own): the limits obey the actuator's rules (`tau_u_min <= 0 <
    /// tau_u_max`, so min < max; `tau_r_max > 0`; rates > 0), and `anti_windup = true` needs at
    /// least one finite limit.
    pub fn violations(&self, step: f64, out: &mut Vec<Violation>) {
        for v in self.actuator_spec().violations(step.max(f64::MIN_POSITIVE)) {
            if Self::LIMIT_KEYS.contains(&v.field.as_str()) {
                out.push(v);
            }
        }
        if self.enabled && !self.has_limits() {
            out.push(Violation::new(
                "anti_windup",
                1.0,
                "true needs the limits the controller believes in: set tau_u_min, tau_u_max, \
                 tau_r_max (or rate_u, rate_r) in [controller], or give the scenario an \
                 [actuator] table to take them from",
            ));
        }
    }
}

impl Default for AntiWindupParams {
    fn default() -> Self {
        Self::OFF
    }
}

/// The key definitions of the [`AntiWindupParams`] held in field `$field` of the parameter
/// struct `$P`: `anti_windup_params!(PidParams, anti_windup)`.
macro_rules! anti_windup_params {
    ($P:ty, $field:ident) => {{
        use $crate::params::{Field, Param, Rule};
        const GROUP: &[Param<$P>] = &[
            Param {
                key: "anti_windup",
                unit: "",
                doc: "Whether the auxiliary anti-windup system of CONTROL §1 runs: m̂ ξ̇ = −k_ξ m̂ ξ + Δτ with Δτ = τ̄ − τ_c (τ̄: the limits below applied to the command), and ẽ = e − ξ in place of the velocity error e (docs/control.md). Adds the columns xi_u, xi_r.",
                rule: Rule::Any,
                field: Field::Flag {
                    get: |p: &$P| p.$field.enabled,
                    set: |p: &mut $P, v| p.$field.enabled = v,
                },
            },
            anti_windup_params!(@n $P, $field, k_xi_u, "1/s", Rule::Positive, "Decay rate k_ξ,u of the surge auxiliary state ξ_u (CONTROL §1)."),
            anti_windup_params!(@n $P, $field, k_xi_r, "1/s", Rule::Positive, "Decay rate k_ξ,r of the yaw auxiliary state ξ_r (CONTROL §1)."),
            anti_windup_params!(@n $P, $field, tau_u_min, "N", Rule::Any, "The lower surge limit the controller believes in, for anti-windup (<= 0; -inf for none; from actuator.tau_u_min when unset and the scenario has an [actuator])."),
            anti_windup_params!(@n $P, $field, tau_u_max, "N", Rule::PositiveOrInf, "The upper surge limit the controller believes in, for anti-windup (inf for none; from actuator.tau_u_max when unset)."),
            anti_windup_params!(@n $P, $field, tau_r_max, "N·m", Rule::PositiveOrInf, "The yaw limit |τ_r| <= tau_r_max the controller believes in, for anti-windup (inf for none; from actuator.tau_r_max when unset)."),
            anti_windup_params!(@n $P, $field, rate_u, "N/s", Rule::PositiveOrInf, "The surge rate limit the controller believes in, for anti-windup (inf for none; from actuator.rate_u when unset)."),
            anti_windup_params!(@n $P, $field, rate_r, "N·m/s", Rule::PositiveOrInf, "The yaw rate limit the controller believes in, for anti-windup (inf for none; from actuator.rate_r when unset)."),
        ];
        GROUP
    }};
    (@n $P:ty, $field:ident, $key:ident, $unit:expr, $rule:expr, $doc:expr) => {
        $crate::params::number_param!($P, $field.$key, $unit, $rule, $doc)
    };
}
pub(crate) use anti_windup_params;

/// The running auxiliary system: the controller's model of its actuator (saturation and rate
/// limit) and the states `ξ_u`, `ξ_r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiWindup {
    actuator: Actuator,
    /// `e^{−k_ξ h}` per channel.
    decay: [f64; 2],
    /// `(1 − e^{−k_ξ h}) / (k_ξ m̂)` per channel.
    gain: [f64; 2],
    xi: [f64; 2],
    /// The `Δτ` of the last [`AntiWindup::advance`].
    last: [f64; 2],
}

impl AntiWindup {
    /// The auxiliary system of checked parameters `params` (`None` when off) for nominal
    /// inertia `m̂11`, `m̂33` and controller period `h`; `None` too if the limits break the
    /// actuator's rules (which the parameter check reports).
    pub fn new(params: &AntiWindupParams, m11: f64, m33: f64, h: f64) -> Option<Self> {
        if !params.enabled {
            return None;
        }
        let actuator = params.actuator_spec().check(h).ok()?;
        let coefficients = |k: f64, m: f64| {
            let decay = (-k * h).exp();
            (decay, -(-k * h).exp_m1() / (k * m))
        };
        let (du, gu) = coefficients(params.k_xi_u, m11);
        let (dr, gr) = coefficients(params.k_xi_r, m33);
        Some(Self {
            actuator,
            decay: [du, dr],
            gain: [gu, gr],
            xi: [0.0; 2],
            last: [0.0; 2],
        })
    }

    /// `(ξ_u, ξ_r)` (m/s, rad/s) for the current step.
    #[inline]
    pub fn xi(&self) -> [f64; 2] {
        self.xi
    }

    /// `τ̄` of the command `τ_c`: the known saturation, then the rate limit from the last
    /// period's `τ̄` (WORLD §3 stages 1, 2); remembers it for the next period.
    #[inline]
    pub fn delivered(&mut self, tau_c: [f64; 2], h: f64) -> [f64; 2] {
        self.actuator.command(tau_c, h).target
    }

    /// `ξ` to the next period for the held `Δτ = τ̄ − τ_c` (exact under the hold).
    #[inline]
    pub fn advance(&mut self, delta_tau: [f64; 2]) {
        self.xi = [0, 1].map(|j| self.decay[j] * self.xi[j] + self.gain[j] * delta_tau[j]);
        self.last = delta_tau;
    }

    /// The last advance redone with the `Δτ = τ_applied − τ_c` the plant actually received
    /// (BOATS §3: what allocation achieved) in place of the one the model predicted:
    /// `ξ += (1 − e^{−k_ξ h}) / (k_ξ m̂) · (Δτ_actual − Δτ_model)`, the same `ξ` as an advance
    /// with `Δτ_actual` (to rounding).
    #[inline]
    pub fn feed_applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        let actual = [tau_applied[0] - tau_c[0], tau_applied[1] - tau_c[1]];
        self.xi = [0, 1].map(|j| self.xi[j] + self.gain[j] * (actual[j] - self.last[j]));
        self.last = actual;
    }

    /// Back to `ξ = 0` and the actuator model at rest.
    pub fn reset(&mut self) {
        self.actuator.reset();
        self.xi = [0.0; 2];
        self.last = [0.0; 2];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on(limits: AntiWindupParams) -> AntiWindup {
        AntiWindup::new(
            &AntiWindupParams {
                enabled: true,
                ..limits
            },
            2.0,
            4.0,
            0.1,
        )
        .expect("valid")
    }

    /// Within the limits `τ̄ = τ_c` bit for bit, so ξ stays exactly 0.
    #[test]
    fn within_the_limits_xi_stays_exactly_zero() {
        let mut aw = on(AntiWindupParams {
            tau_u_max: 10.0,
            tau_u_min: -5.0,
            tau_r_max: 3.0,
            ..AntiWindupParams::OFF
        });
        for k in 0..100 {
            let tau = [9.99 * (k as f64 * 0.3).sin(), -2.9 * (k as f64 * 0.7).cos()];
            let tau = [tau[0].max(-4.99), tau[1]];
            let bar = aw.delivered(tau, 0.1);
            assert_eq!(bar.map(f64::to_bits), tau.map(f64::to_bits));
            aw.advance([bar[0] - tau[0], bar[1] - tau[1]]);
            assert_eq!(aw.xi(), [0.0, 0.0]);
        }
    }

    /// Under a held Δτ the update is the exact solution: ξ → Δτ / (k_ξ m̂), and after n
    /// periods ξ = Δτ/(k m) (1 − e^{−k n h}).
    #[test]
    fn the_update_is_the_exact_zero_order_hold_solution() {
        let mut aw = on(AntiWindupParams {
            tau_u_max: 1.0,
            k_xi_u: 0.5,
            k_xi_r: 2.0,
            ..AntiWindupParams::OFF
        });
        // τ_c = 3 against τ_u,max = 1: Δτ_u = −2 each period.
        for _ in 0..40 {
            let bar = aw.delivered([3.0, 0.0], 0.1);
            aw.advance([bar[0] - 3.0, bar[1]]);
        }
        let expected = -2.0 / (0.5 * 2.0) * (1.0 - (-0.5 * 0.1 * 40.0_f64).exp());
        assert!((aw.xi()[0] - expected).abs() < 1e-12, "{:?}", aw.xi());
        assert_eq!(aw.xi()[1], 0.0);
    }

    /// Fed what the plant received, ξ is the advance with `Δτ = τ_applied − τ_c`, whatever
    /// the model predicted: here the model sees no limit crossed (Δτ = 0) while the thrusters
    /// delivered 1.5 N less surge, so ξ_u = gain · (−1.5) after one period.
    #[test]
    fn fed_the_applied_input_xi_follows_what_the_plant_received() {
        let mut aw = on(AntiWindupParams {
            tau_u_max: 10.0,
            ..AntiWindupParams::OFF
        });
        let tau_c = [4.0, 1.0];
        let bar = aw.delivered(tau_c, 0.1);
        aw.advance([bar[0] - tau_c[0], bar[1] - tau_c[1]]);
        assert_eq!(aw.xi(), [0.0, 0.0]);
        aw.feed_applied(tau_c, [2.5, 1.0]);
        // gain = (1 − e^{−k h}) / (k m̂) with k = 1, h = 0.1, m̂11 = 2.
        let gain = (1.0 - (-0.1_f64).exp()) / 2.0;
        assert!((aw.xi()[0] - gain * -1.5).abs() < 1e-15, "{:?}", aw.xi());
        assert_eq!(aw.xi()[1], 0.0);
        // A second period: the decay of the corrected ξ plus the new Δτ.
        let bar = aw.delivered(tau_c, 0.1);
        aw.advance([bar[0] - tau_c[0], bar[1] - tau_c[1]]);
        aw.feed_applied(tau_c, [2.5, 1.0]);
        let expected = (-0.1_f64).exp() * gain * -1.5 + gain * -1.5;
        assert!((aw.xi()[0] - expected).abs() < 1e-15, "{:?}", aw.xi());
    }

    #[test]
    fn on_without_limits_and_crossed_limits_are_errors_naming_the_key() {
        let mut out = Vec::new();
        AntiWindupParams {
            enabled: true,
            ..AntiWindupParams::OFF
        }
        .violations(0.01, &mut out);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].field, "anti_windup");
        let mut out = Vec::new();
        AntiWindupParams {
            tau_u_min: 5.0,
            tau_u_max: 3.0,
            ..AntiWindupParams::OFF
        }
        .violations(0.01, &mut out);
        assert!(out.iter().any(|v| v.field == "tau_u_min"), "{out:?}");
        let mut out = Vec::new();
        AntiWindupParams::OFF.violations(0.01, &mut out);
        assert!(out.is_empty());
    }
}

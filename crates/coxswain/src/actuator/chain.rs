//! The actuator chain of WORLD §3: between the controller's command `τ_cmd` and the input
//! `τ` the plant receives, in this order,
//!
//! 1. **saturation**: `τ_u ∈ [τ_u,min, τ_u,max]` (asymmetric: astern thrust may be weaker),
//!    `τ_r ∈ [−τ_r,max, τ_r,max]`;
//! 2. **rate limit**, per controller period `h`:
//!    `τ_k = τ_{k−1} + clamp(τ_sat,k − τ_{k−1}, −ρ h, ρ h)`;
//! 3. **first-order lag** with time constant `T_a`:
//!    `τ̇_applied = (τ_k − τ_applied) / T_a`, integrated with the plant as two more plant
//!    states, so the applied input varies within `[t_k, t_k + h)` and every RK4 stage sees its
//!    own value.
//!
//! `τ_{−1}` and the lag's initial state are the initial applied input (0 unless given). Each
//! stage is off unless configured (an infinite limit or rate, a zero time constant); with
//! every stage off the applied input is the command, bit for bit.

use crate::params::Violation;

/// The actuator data of WORLD §3, unchecked: [`ActuatorSpec::check`] makes the
/// [`Actuator`] that runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSpec {
    /// Lower surge limit `τ_u,min` (N, ≤ 0; `-inf` for none).
    pub tau_u_min: f64,
    /// Upper surge limit `τ_u,max` (N, > 0; `inf` for none).
    pub tau_u_max: f64,
    /// Yaw limit `τ_r,max`: `τ_r ∈ [−τ_r,max, τ_r,max]` (N·m, > 0; `inf` for none).
    pub tau_r_max: f64,
    /// Surge rate limit `ρ_u` (N/s, > 0; `inf` for none).
    pub rate_u: f64,
    /// Yaw rate limit `ρ_r` (N·m/s, > 0; `inf` for none).
    pub rate_r: f64,
    /// Lag time constant `T_a` (s, ≥ 0; 0 for no lag).
    pub time_constant: f64,
    /// The applied input `(τ_u, τ_r)` at `t = 0` (and `τ_{−1}` of the rate limit).
    pub initial: [f64; 2],
}

impl Default for ActuatorSpec {
    /// Every stage off, initial applied input 0.
    fn default() -> Self {
        Self {
            tau_u_min: f64::NEG_INFINITY,
            tau_u_max: f64::INFINITY,
            tau_r_max: f64::INFINITY,
            rate_u: f64::INFINITY,
            rate_r: f64::INFINITY,
            time_constant: 0.0,
            initial: [0.0; 2],
        }
    }
}

impl ActuatorSpec {
    /// Every rule the data breaks, for a plant integrated in RK4 steps of `integration_step`
    /// seconds (the controller period over the plant substeps): the surge limits with
    /// `τ_u,min ≤ 0 < τ_u,max`, `τ_r,max > 0`, the rates `> 0` (`inf` for none), `T_a` finite
    /// and `≥ 0`, and — for a lag — `T_a` at least the integration step (RK4 resolves the
    /// lag's decay `e^{−h/T_a}` only for `h ≲ T_a`; its stability ends at `h = 2.78 T_a`), the
    /// initial applied input finite and within the limits.
    // `!(a > b)`: a NaN must break the rules.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self, integration_step: f64) -> Vec<Violation> {
        let mut out = Vec::new();
        if !(self.tau_u_max > 0.0) {
            out.push(Violation::new(
                "tau_u_max",
                self.tau_u_max,
                "must be > 0 (inf for no limit)",
            ));
        }
        if !(self.tau_u_min <= 0.0) {
            out.push(Violation::new(
                "tau_u_min",
                self.tau_u_min,
                "must be <= 0 (-inf for no limit)",
            ));
        }
        if self.tau_u_min > self.tau_u_max {
            out.push(Violation::new(
                "tau_u_min",
                self.tau_u_min,
                format!("must not exceed tau_u_max = {}", self.tau_u_max),
            ));
        }
        for (field, value, unit) in [
            ("tau_r_max", self.tau_r_max, "limit"),
            ("rate_u", self.rate_u, "rate limit"),
            ("rate_r", self.rate_r, "rate limit"),
        ] {
            if !(value > 0.0) {
                out.push(Violation::new(
                    field,
                    value,
                    format!("must be > 0 (inf for no {unit})"),
                ));
            }
        }
        let lag = self.time_constant;
        if !(lag.is_finite() && lag >= 0.0) {
            out.push(Violation::new(
                "time_constant",
                lag,
                "must be finite and >= 0 (0 for no lag)",
            ));
        } else if lag > 0.0 && !(lag >= integration_step) {
            out.push(Violation::new(
                "time_constant",
                lag,
                format!(
                    "must be 0 (no lag) or at least the plant's RK4 step {integration_step} s \
                     (step / plant_substeps): RK4 does not resolve a faster lag"
                ),
            ));
        }
        // The initial input against the limits, once the limits themselves are valid.
        let limits_ok = out.iter().all(|v| !v.field.starts_with("tau_"));
        let limits = [
            ("initial_tau_u", self.tau_u_min, self.tau_u_max),
            ("initial_tau_r", -self.tau_r_max, self.tau_r_max),
        ];
        for ((field, lo, hi), value) in limits.into_iter().zip(self.initial) {
            if !value.is_finite() {
                out.push(Violation::new(field, value, "must be finite"));
            } else if limits_ok && !(value >= lo && value <= hi) {
                out.push(Violation::new(
                    field,
                    value,
                    format!("must lie within the saturation limits [{lo}, {hi}]"),
                ));
            }
        }
        out
    }

    /// Checks the data for a plant integrated in RK4 steps of `integration_step` seconds; the
    /// only way to make an [`Actuator`].
    pub fn check(self, integration_step: f64) -> Result<Actuator, InvalidActuator> {
        let violations = self.violations(integration_step);
        if !violations.is_empty() {
            return Err(InvalidActuator(violations));
        }
        Ok(Actuator {
            spec: self,
            previous: self.initial,
            applied: self.initial,
            rate_of_lag: if self.time_constant > 0.0 {
                1.0 / self.time_constant
            } else {
                0.0
            },
        })
    }
}

/// The error of checking actuator data that breaks rules: every broken rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid actuator: {}", crate::params::join_violations(.0))]
pub struct InvalidActuator(pub Vec<Violation>);

/// What the saturation and rate-limit stages make of one command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorCommand {
    /// `τ_k`: the rate-limited saturated command, the lag's target over `[t_k, t_k + h)`.
    pub target: [f64; 2],
    /// Whether the saturation clipped `τ_u`, `τ_r` (the command lay outside its limits).
    pub saturated: [bool; 2],
}

/// A checked actuator chain and its state: `τ_{k−1}` of the rate limit and the lag's applied
/// input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    spec: ActuatorSpec,
    previous: [f64; 2],
    applied: [f64; 2],
    /// `1 / T_a` (0 without a lag), so the lag's eight stage rates of a step multiply.
    rate_of_lag: f64,
}

impl Actuator {
    /// The checked data.
    pub fn spec(&self) -> &ActuatorSpec {
        &self.spec
    }

    /// Back to the initial applied input (a new run).
    pub fn reset(&mut self) {
        self.previous = self.spec.initial;
        self.applied = self.spec.initial;
    }

    /// Whether the lag stage is on (`T_a > 0`): the applied input is then two more plant
    /// states ([`Actuator::applied`], [`Actuator::lag_rate`], [`Actuator::set_applied`]).
    pub fn has_lag(&self) -> bool {
        self.spec.time_constant > 0.0
    }

    /// The saturation limits `[(τ_u,min, τ_u,max), (−τ_r,max, τ_r,max)]`.
    pub fn limits(&self) -> [(f64, f64); 2] {
        let s = &self.spec;
        [(s.tau_u_min, s.tau_u_max), (-s.tau_r_max, s.tau_r_max)]
    }

    /// Stages 1 and 2 for the command `τ_cmd` of period `k` (controller period `h`):
    /// saturation, then the rate limit from `τ_{k−1}`; remembers `τ_k` for the next period.
    /// An off stage leaves its input unchanged, bit for bit.
    #[inline]
    pub fn command(&mut self, tau_cmd: [f64; 2], h: f64) -> ActuatorCommand {
        let rates = [self.spec.rate_u, self.spec.rate_r];
        let mut target = [0.0; 2];
        let mut saturated = [false; 2];
        for (i, (lo, hi)) in self.limits().into_iter().enumerate() {
            let cmd = tau_cmd[i];
            saturated[i] = cmd < lo || cmd > hi;
            let sat = if saturated[i] { cmd.clamp(lo, hi) } else { cmd };
            target[i] = if rates[i].is_finite() {
                // τ_{k−1} + clamp(τ_sat − τ_{k−1}, ±ρ h), reaching τ_sat exactly when it is
                // within ρ h (so a target never passes the limits by a rounding).
                let step = rates[i] * h;
                let previous = self.previous[i];
                let change = sat - previous;
                if change.abs() <= step {
                    sat
                } else {
                    previous + step.copysign(change)
                }
            } else {
                sat
            };
        }
        self.previous = target;
        ActuatorCommand { target, saturated }
    }

    /// The lag's applied input at the start of the current period (the initial applied input
    /// before the first step).
    pub fn applied(&self) -> [f64; 2] {
        self.applied
    }

    /// The lag's state derivative `(τ_k − τ_applied) / T_a` at applied input `applied`
    /// (WORLD §3, stage 3), as `(τ_k − τ_applied) · (1 / T_a)` (to rounding).
    #[inline(always)]
    pub fn lag_rate(&self, target: [f64; 2], applied: [f64; 2]) -> [f64; 2] {
        let rate = self.rate_of_lag;
        [
            (target[0] - applied[0]) * rate,
            (target[1] - applied[1]) * rate,
        ]
    }

    /// Sets the lag's applied input (the end of a period's integration).
    pub fn set_applied(&mut self, applied: [f64; 2]) {
        self.applied = applied;
    }

    /// One classical RK4 step of length `h` of the lag from its applied input towards
    /// `target` (the step the plant takes with it: the lag does not depend on the vessel's
    /// state, so RK4 of the vessel and the lag together is RK4 of the lag alone, whose stage
    /// values the vessel's stages then see). Returns the applied input at each of the four
    /// stages and at the end of the step, and advances the lag's state to the latter.
    ///
    /// For `h ≤ T_a` (the checked rule) every stage value and the end value lie between the
    /// start value and `target`, so the applied input never leaves the saturation limits: with
    /// `z = h / T_a ≤ 1` the stage fractions of `target − τ_applied` are `0`, `z/2`,
    /// `z/2 (1 − z/2)`, `z (1 − z/2 + z²/4)`, and the step's is `z − z²/2 + z³/6 − z⁴/24`,
    /// all in `[0, 1]`.
    #[inline(always)]
    pub fn lag_step(&mut self, target: [f64; 2], h: f64) -> [[f64; 2]; 4] {
        let mut stages = [[0.0; 2]; 4];
        self.applied = crate::integrate::rk4_staged(
            #[inline(always)]
            |stage, applied| {
                stages[stage] = *applied;
                self.lag_rate(target, *applied)
            },
            self.applied,
            h,
        );
        stages
    }
}

/// What the actuator did at one step, for the logs and metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSample {
    /// The input applied to the plant at `t_k` (N, N·m): with a lag its state at the start of
    /// the period, else the saturated, rate-limited command held over the period.
    pub applied: [f64; 2],
    /// Whether the saturation clipped the command `τ_u`, `τ_r` at `t_k`.
    pub saturated: [bool; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> ActuatorSpec {
        ActuatorSpec {
            tau_u_min: -1.0e5,
            tau_u_max: 1.5e5,
            tau_r_max: 3.0e6,
            ..ActuatorSpec::default()
        }
    }

    #[test]
    fn all_stages_off_pass_the_command_through_bit_for_bit() {
        let mut a = ActuatorSpec::default().check(0.01).unwrap();
        for cmd in [[2.8e5, -4.7e6], [-1e300, 1e-300], [0.1, -0.0]] {
            let c = a.command(cmd, 0.01);
            assert_eq!(c.target.map(f64::to_bits), cmd.map(f64::to_bits));
            assert_eq!(c.saturated, [false; 2]);
        }
        assert!(!a.has_lag());
    }

    #[test]
    fn saturation_clips_asymmetrically_and_flags_it() {
        let mut a = spec().check(0.01).unwrap();
        let c = a.command([2.0e5, -5.0e6], 0.01);
        assert_eq!(c.target, [1.5e5, -3.0e6]);
        assert_eq!(c.saturated, [true, true]);
        let c = a.command([-2.0e5, 1.0e6], 0.01);
        assert_eq!(c.target, [-1.0e5, 1.0e6]);
        assert_eq!(c.saturated, [true, false]);
        // On the limit is not beyond it.
        assert_eq!(a.command([1.5e5, 3.0e6], 0.01).saturated, [false, false]);
    }

    #[test]
    fn the_rate_limit_moves_at_most_rho_h_per_period_from_the_initial_input() {
        let mut a = ActuatorSpec {
            rate_u: 1.0e4,
            rate_r: 2.0e5,
            initial: [500.0, 0.0],
            ..spec()
        }
        .check(0.01)
        .unwrap();
        // ρ h = 100 N and 2000 N·m per period of 0.01 s.
        let c = a.command([1.0e9, -1.0e9], 0.01);
        assert_eq!(c.target, [600.0, -2000.0]);
        let c = a.command([1.0e9, -1.0e9], 0.01);
        assert_eq!(c.target, [700.0, -4000.0]);
        // A small change passes unchanged.
        let c = a.command([650.0, -3990.0], 0.01);
        assert_eq!(c.target, [650.0, -3990.0]);
        a.reset();
        assert_eq!(a.command([0.0, 0.0], 0.01).target, [400.0, 0.0]);
    }

    #[test]
    fn bad_data_names_every_broken_rule() {
        let bad = ActuatorSpec {
            tau_u_min: 2.0,
            tau_u_max: -1.0,
            tau_r_max: -3.0,
            rate_u: 0.0,
            rate_r: f64::NAN,
            time_constant: 0.001,
            initial: [0.0, f64::NAN],
        };
        let v = bad.violations(0.01);
        let fields: Vec<&str> = v.iter().map(|v| v.field.as_str()).collect();
        for f in [
            "tau_u_max",
            "tau_u_min",
            "tau_r_max",
            "rate_u",
            "rate_r",
            "time_constant",
            "initial_tau_r",
        ] {
            assert!(fields.contains(&f), "{f} missing from {fields:?}");
        }
        // τ_u,min > τ_u,max is named as such.
        assert!(
            v.iter()
                .any(|v| v.field == "tau_u_min" && v.rule.contains("tau_u_max"))
        );
        assert!(bad.check(0.01).is_err());
        // With valid limits, an initial input beyond them is named.
        let beyond = ActuatorSpec {
            initial: [2.0e5, 0.0],
            ..spec()
        };
        assert_eq!(beyond.violations(0.01)[0].field, "initial_tau_u");
        // A lag as long as the RK4 step is fine.
        assert!(
            ActuatorSpec {
                time_constant: 0.01,
                ..spec()
            }
            .check(0.01)
            .is_ok()
        );
    }

    #[test]
    fn the_lag_rate_is_the_first_order_law() {
        let a = ActuatorSpec {
            time_constant: 2.0,
            ..spec()
        }
        .check(0.01)
        .unwrap();
        assert!(a.has_lag());
        assert_eq!(a.lag_rate([10.0, -4.0], [2.0, 0.0]), [4.0, -2.0]);
    }
}

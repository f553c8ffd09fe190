//! `[actuator]`: the actuator chain between the controller's command and the plant (WORLD §3):
//! saturation, rate limit, first-order lag. The table's presence configures it (every stage off
//! by default); without it the command is applied as it is, bit for bit.

use coxswain::actuator::ActuatorSpec;
use coxswain::params::Rule;

use super::key_kind::{Key, table_key};
use super::model::Scenario;
use super::problem::Problem;

/// The cross-field rules of `[actuator]` (the sign and order of the limits, the lag against
/// the RK4 step `integration_step`, the initial input within the limits); a key with a range
/// problem already is left out.
pub fn violations(s: &Scenario, integration_step: f64, out: &mut Vec<Problem>) {
    let Some(actuator) = &s.actuator else { return };
    let reported: Vec<String> = out.iter().map(|p| p.key.clone()).collect();
    for v in actuator.violations(integration_step) {
        let key = format!("actuator.{}", v.field);
        if !reported.contains(&key) {
            out.push(Problem {
                key,
                value: v.value.to_string(),
                rule: v.rule,
            });
        }
    }
}

/// A number key of `[actuator]` ([`table_key`]).
macro_rules! actuator {
    ($($args:tt)+) => {
        table_key!(actuator: ActuatorSpec, $($args)+)
    };
}

/// The `[actuator]` keys.
pub static KEYS: &[Key] = &[
    actuator!(
        "tau_u_min",
        "N",
        Rule::Any,
        "Lower surge limit τ_u,min (WORLD §3, stage 1): must be <= 0 and <= tau_u_max; -inf for none. May differ from -tau_u_max (weaker astern thrust).",
        tau_u_min
    ),
    actuator!(
        "tau_u_max",
        "N",
        Rule::PositiveOrInf,
        "Upper surge limit τ_u,max; inf for none.",
        tau_u_max
    ),
    actuator!(
        "tau_r_max",
        "N·m",
        Rule::PositiveOrInf,
        "Yaw limit: τ_r ∈ [−tau_r_max, tau_r_max]; inf for none.",
        tau_r_max
    ),
    actuator!(
        "rate_u",
        "N/s",
        Rule::PositiveOrInf,
        "Surge rate limit ρ_u (stage 2): τ_u changes by at most ρ_u h per controller period; inf for none.",
        rate_u
    ),
    actuator!(
        "rate_r",
        "N·m/s",
        Rule::PositiveOrInf,
        "Yaw rate limit ρ_r; inf for none.",
        rate_r
    ),
    actuator!(
        "time_constant",
        "s",
        Rule::NonNegative,
        "Lag time constant T_a (stage 3): τ̇_applied = (τ_k − τ_applied) / T_a, integrated with the plant; 0 for no lag, else at least step / plant_substeps (the RK4 step).",
        time_constant
    ),
    actuator!(
        "initial_tau_u",
        "N",
        Rule::Finite,
        "Applied surge force at t = 0 (and τ_{−1} of the rate limit); within the limits.",
        initial[0]
    ),
    actuator!(
        "initial_tau_r",
        "N·m",
        Rule::Finite,
        "Applied yaw moment at t = 0; within the limits.",
        initial[1]
    ),
];

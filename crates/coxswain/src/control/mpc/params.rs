//! The MPC's parameters (CONTROL §3): its period, horizon, weights, limits, rates and nominal
//! model, their keys and rules, and [`MpcParams::check`], the only way to a [`ValidMpcParams`].

use crate::control::controller::{InvalidParams, checked_for_period};
use crate::params::{Field, Param, Parameters, Rule, Violation, rule_violations, show};
use crate::vessel::VesselParams;

/// The largest horizon `N` a file may ask for: 200 periods (the condensed QP has `2 N_c`
/// variables and a dense `2 N_c × 2 N_c` Hessian; at `N = N_c = 200` one solve takes about a
/// second).
pub const MAX_HORIZON: i64 = 200;

/// Every number of the MPC baseline; the defaults are documented in `docs/mpc.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcParams {
    /// The MPC period `T_s` (s): a whole number of controller steps `h`.
    pub period: f64,
    /// The horizon `N` (periods).
    pub horizon: i64,
    /// The control horizon `N_c` (moves): the inputs after the `N_c`-th are held at it to the
    /// end of the horizon; `N_c ≥ N` means every period's input is free.
    pub control_horizon: i64,
    /// Position weight `Q = q_p I₂` (1/m²).
    pub q_p: f64,
    /// Course weight `q_ψ` of `½ q_ψ ρ²`, `ρ = (V / V_d) wrap(χ − ψ_d)` (1).
    pub q_psi: f64,
    /// Surge input weight `R₁₁` (1/N²).
    pub r_u: f64,
    /// Yaw input weight `R₂₂` (1/(N·m)²).
    pub r_r: f64,
    /// Surge input-rate weight `S₁₁` on `Δτ_u` (1/N²).
    pub s_u: f64,
    /// Yaw input-rate weight `S₂₂` on `Δτ_r` (1/(N·m)²).
    pub s_r: f64,
    /// Lower surge limit `τ_u,min` (N).
    pub tau_u_min: f64,
    /// Upper surge limit `τ_u,max` (N).
    pub tau_u_max: f64,
    /// Yaw limit: `τ_r ∈ [−τ_r,max, τ_r,max]` (N·m).
    pub tau_r_max: f64,
    /// Surge rate limit `ρ_u`: `|Δτ_u| ≤ ρ_u T_s` (N/s; `inf` for none).
    pub rate_u: f64,
    /// Yaw rate limit `ρ_r`: `|Δτ_r| ≤ ρ_r T_s` (N·m/s; `inf` for none).
    pub rate_r: f64,
    /// The nominal model's inertia and linear damping (WORLD §1, diagonal).
    pub model: VesselParams,
    /// Gain `λ ∈ [0, 1]` of the input-disturbance estimate (offset-free MPC); 0 switches it off.
    pub disturbance_gain: f64,
    /// The solver's iteration limit per solve.
    pub max_iterations: i64,
    /// Whether the `mpc_solve_time` channel carries the wall-clock solve time (not
    /// deterministic); off, it is 0.
    pub log_solve_time: bool,
}

impl Default for MpcParams {
    /// The defaults of `docs/mpc.md`: `T_s = 0.1 s`, `N = 30`, `N_c = 10`, the supply vessel's
    /// model, limits about FT-ORDCL's unsaturated peaks in Case 1 (a scenario on another
    /// vessel must set the limits and weights: docs/mpc.md).
    fn default() -> Self {
        Self {
            period: 0.1,
            horizon: 30,
            control_horizon: 10,
            q_p: 1.0,
            q_psi: 10.0,
            r_u: 1e-13,
            r_r: 1e-15,
            s_u: 1e-11,
            s_r: 1e-13,
            tau_u_min: -3e5,
            tau_u_max: 3e5,
            tau_r_max: 5e6,
            rate_u: 2e5,
            rate_r: 5e6,
            model: VesselParams::SUPPLY_VESSEL,
            disturbance_gain: 0.2,
            max_iterations: 50,
            log_solve_time: false,
        }
    }
}

/// A number parameter of [`MpcParams`]: `number!(field, unit, rule, doc)`.
macro_rules! number {
    ($($arg:tt)*) => {
        crate::params::number_param!(MpcParams, $($arg)*)
    };
}

/// A number parameter of the nominal model [`MpcParams::model`].
macro_rules! model {
    ($field:ident, $unit:expr, $rule:expr, $doc:expr) => {
        Param {
            key: stringify!($field),
            unit: $unit,
            doc: $doc,
            rule: $rule,
            field: Field::Number {
                get: |p: &MpcParams| p.model.$field,
                set: |p: &mut MpcParams, v| p.model.$field = v,
            },
        }
    };
}

/// The MPC's keys, in documentation order.
const PARAMS: &[Param<MpcParams>] = &[
    number!(
        period,
        "s",
        Rule::Positive,
        "The MPC period T_s (CONTROL §3): the controller re-solves every T_s and holds its input in between; a whole number of steps, and at most the nominal model's shortest time constant min m_ii / d_ii (1.21 s for the supply vessel: the prediction takes one RK4 step per period)."
    ),
    Param {
        key: "horizon",
        unit: "1",
        doc: "The horizon N (periods) of the cost Σ_{i=1..N} (CONTROL §3).",
        rule: Rule::IntegerRange {
            min: 1,
            max: MAX_HORIZON,
        },
        field: Field::Integer {
            get: |p| p.horizon,
            set: |p, v| p.horizon = v,
        },
    },
    Param {
        key: "control_horizon",
        unit: "1",
        doc: "The control horizon N_c (moves): the first N_c periods' inputs are free and the last of them is held to the end of the horizon (move blocking); the QP has 2 min(N_c, N) variables. N_c ≥ N frees every period's input.",
        rule: Rule::IntegerRange {
            min: 1,
            max: MAX_HORIZON,
        },
        field: Field::Integer {
            get: |p| p.control_horizon,
            set: |p, v| p.control_horizon = v,
        },
    },
    number!(
        q_p,
        "1/m²",
        Rule::Positive,
        "Position weight Q = q_p I of ‖p_i − p_d,i‖²_Q, p_i the point z0 behind the vessel on its centre line (the task's target)."
    ),
    number!(
        q_psi,
        "1",
        Rule::NonNegative,
        "Course weight q_ψ of ½ q_ψ ρ_i², ρ = (V / V_d) wrap(χ_i − ψ_d,i): the vessel's course over ground χ = ψ + atan2(v, u) against the reference's ψ_d, the error wrapped into [−π, π), at the reference's speed V_d CONTROL §3's heading term q_ψ (1 − cos e) to fourth order."
    ),
    number!(
        r_u,
        "1/N²",
        Rule::NonNegative,
        "Surge input weight of ‖τ_i‖²_R."
    ),
    number!(
        r_r,
        "1/(N·m)²",
        Rule::NonNegative,
        "Yaw input weight of ‖τ_i‖²_R."
    ),
    number!(
        s_u,
        "1/N²",
        Rule::NonNegative,
        "Surge input-rate weight of ‖Δτ_i‖²_S."
    ),
    number!(
        s_r,
        "1/(N·m)²",
        Rule::NonNegative,
        "Yaw input-rate weight of ‖Δτ_i‖²_S."
    ),
    number!(
        tau_u_min,
        "N",
        Rule::Finite,
        "Lower surge limit τ_u,min (≤ 0, below tau_u_max); the actuator's when a scenario has an [actuator] with a finite one and does not set this."
    ),
    number!(
        tau_u_max,
        "N",
        Rule::Positive,
        "Upper surge limit τ_u,max; the actuator's when a scenario has an [actuator] with a finite one and does not set this."
    ),
    number!(
        tau_r_max,
        "N·m",
        Rule::Positive,
        "Yaw limit: τ_r ∈ [−tau_r_max, tau_r_max]; the actuator's when a scenario has an [actuator] with a finite one and does not set this."
    ),
    number!(
        rate_u,
        "N/s",
        Rule::PositiveOrInf,
        "Surge rate limit ρ_u: |Δτ_u| ≤ ρ_u T_s per period (inf for none); the actuator's when the scenario's [actuator] has one and this is not set."
    ),
    number!(
        rate_r,
        "N·m/s",
        Rule::PositiveOrInf,
        "Yaw rate limit ρ_r: |Δτ_r| ≤ ρ_r T_s per period (inf for none); the actuator's when the scenario's [actuator] has one and this is not set."
    ),
    model!(
        m11,
        "kg",
        Rule::Positive,
        "The nominal model's m11 (the plant's vessel.m11 unless set)."
    ),
    model!(
        m22,
        "kg",
        Rule::Positive,
        "The nominal model's m22 (the plant's M22 unless set)."
    ),
    model!(
        m33,
        "kg·m²",
        Rule::Positive,
        "The nominal model's m33 (the plant's vessel.m33 unless set)."
    ),
    model!(
        d11,
        "kg/s",
        Rule::NonNegative,
        "The nominal model's linear surge damping d11 (the plant's linear D11 unless set)."
    ),
    model!(
        d22,
        "kg/s",
        Rule::NonNegative,
        "The nominal model's linear sway damping d22 (the plant's linear D22 unless set)."
    ),
    model!(
        d33,
        "kg·m²/s",
        Rule::NonNegative,
        "The nominal model's linear yaw damping d33 (the plant's linear D33 unless set)."
    ),
    number!(
        disturbance_gain,
        "1",
        Rule::NonNegative,
        "Gain λ ≤ 1 of the input-disturbance estimate d̂ ← d̂ + λ M (ν − ν̂)/T_s (offset-free MPC); 0 for none."
    ),
    Param {
        key: "max_iterations",
        unit: "1",
        doc: "The solver's iteration limit per solve; a solve that reaches it is a failed solve (the last input is held).",
        rule: Rule::IntegerRange { min: 1, max: 1000 },
        field: Field::Integer {
            get: |p| p.max_iterations,
            set: |p, v| p.max_iterations = v,
        },
    },
    Param {
        key: "log_solve_time",
        unit: "",
        doc: "Whether the mpc_solve_time column carries each solve's wall-clock time (not reproducible); false logs 0.",
        rule: Rule::Any,
        field: Field::Flag {
            get: |p| p.log_solve_time,
            set: |p, v| p.log_solve_time = v,
        },
    },
];

impl Parameters for MpcParams {
    const GROUPS: &'static [&'static [Param<Self>]] = &[PARAMS];
}

/// How far a period may be from a whole number of steps, relative: `T_s / h` is rounded when
/// within `1e-9` of an integer (a file's `0.1` over `0.01` is `10.000000000000002`).
const WHOLE_TOLERANCE: f64 = 1e-9;

impl MpcParams {
    /// The number of controller steps per MPC period, `T_s / h`, when it is a whole number.
    pub fn steps_per_period(&self, step: f64) -> Option<usize> {
        let ratio = self.period / step;
        let n = ratio.round();
        (ratio.is_finite() && n >= 1.0 && (ratio - n).abs() <= WHOLE_TOLERANCE * n)
            .then_some(n as usize)
    }

    /// Every rule these parameters break for controller period `step`: the range rule of every
    /// key, then the cross-field rules.
    pub fn violations(&self, step: f64) -> Vec<Violation> {
        let mut out = Vec::new();
        rule_violations(PARAMS, self, &mut out);
        let has = |out: &[Violation], key: &str| out.iter().any(|v| v.field == key);
        // The rule between the two limits names tau_u_min even when tau_u_max breaks its own
        // range rule (`tau_u_min = 3e5, tau_u_max = -3e5` names both keys).
        if self.tau_u_min.is_finite() && !self.tau_u_max.is_nan() {
            if self.tau_u_min >= self.tau_u_max {
                out.push(Violation::new(
                    "tau_u_min",
                    self.tau_u_min,
                    format!("must be below tau_u_max = {}", show(self.tau_u_max)),
                ));
            } else if self.tau_u_min > 0.0 {
                out.push(Violation::new(
                    "tau_u_min",
                    self.tau_u_min,
                    "must be <= 0 (the MPC starts from tau = 0, which must be within its limits)",
                ));
            }
        }
        if self.disturbance_gain.is_finite() && self.disturbance_gain > 1.0 {
            out.push(Violation::new(
                "disturbance_gain",
                self.disturbance_gain,
                "must be at most 1",
            ));
        }
        if step.is_finite()
            && step > 0.0
            && !has(&out, "period")
            && self.steps_per_period(step).is_none()
        {
            out.push(Violation::new(
                "period",
                self.period,
                format!(
                    "must be a whole number (at least 1) of steps of {} s",
                    show(step)
                ),
            ));
        }
        if let Some(limit) = self.longest_period()
            && self.period.is_finite()
            && self.period > limit
            && !has(&out, "period")
        {
            out.push(Violation::new(
                "period",
                self.period,
                format!(
                    "must be at most {limit:.3} s, the nominal model's shortest time constant \
                     min m_ii / d_ii (the prediction takes one RK4 step per period: a longer \
                     step leaves RK4's accurate range, and past 2.8 time constants its stable one)"
                ),
            ));
        }
        out
    }

    /// The longest period the prediction model allows: its shortest time constant
    /// `min m_ii / d_ii` over the axes with damping (`None` when no axis has any, or the model
    /// breaks its own rules). One RK4 step of `T_s` on `ν̇ = −(d/m) ν` is stable up to
    /// `T_s d / m ≈ 2.785` and accurate well below; the supply vessel's sway, 1.21 s, is its
    /// bound.
    pub fn longest_period(&self) -> Option<f64> {
        let m = &self.model;
        [(m.m11, m.d11), (m.m22, m.d22), (m.m33, m.d33)]
            .into_iter()
            .filter(|&(mass, damping)| {
                mass.is_finite() && mass > 0.0 && damping.is_finite() && damping > 0.0
            })
            .map(|(mass, damping)| mass / damping)
            .reduce(f64::min)
    }

    /// Checks the parameters for controller period `step`: the only way to make a
    /// [`ValidMpcParams`], and so an MPC. The error lists every rule broken.
    pub fn check(self, step: f64) -> Result<ValidMpcParams, InvalidParams> {
        let violations = self.violations(step);
        let steps = self.steps_per_period(step).unwrap_or(1);
        checked_for_period(violations, step, || ValidMpcParams {
            params: self,
            step,
            steps_per_period: steps,
        })
    }
}

/// [`MpcParams`] that passed [`MpcParams::check`] for a controller period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidMpcParams {
    params: MpcParams,
    step: f64,
    steps_per_period: usize,
}

impl ValidMpcParams {
    /// The parameters.
    pub fn params(&self) -> &MpcParams {
        &self.params
    }

    /// The controller period `h` (s) they were checked for.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// `T_s / h`, a whole number ≥ 1.
    pub fn steps_per_period(&self) -> usize {
        self.steps_per_period
    }

    /// The horizon `N` (≥ 1).
    pub fn horizon(&self) -> usize {
        self.params.horizon as usize
    }

    /// The control horizon `N_c = min(control_horizon, N)` (≥ 1): the number of free moves.
    pub fn moves(&self) -> usize {
        (self.params.control_horizon as usize).min(self.horizon())
    }
}

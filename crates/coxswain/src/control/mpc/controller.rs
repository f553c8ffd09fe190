//! The MPC controller: when it solves, what it holds, its disturbance estimate and its
//! diagnostics.

use std::time::Instant;

use crate::control::controller::{
    Channel, ChannelGroup, ControlError, ControlInput, ControlOutput, Controller, ControllerParams,
    InvalidParams, Watch,
};
use crate::params::Violation;

use super::model::{NominalModel, ReferencePrediction, State};
use super::params::{MpcParams, ValidMpcParams};
use super::qp::{Limits, Qp, Weights};

/// `mpc_status` between solves: the input of the last solve is held.
pub const STATUS_HELD: f64 = 0.0;
/// `mpc_status` of a solve that converged.
pub const STATUS_SOLVED: f64 = 1.0;
/// `mpc_status` of a solve that converged to the solver's reduced accuracy.
pub const STATUS_REDUCED: f64 = 2.0;
/// `mpc_status` of a failed solve: the last input is held.
pub const STATUS_FAILED: f64 = 3.0;

/// The MPC's diagnostic channels, in the order [`Controller::step`] writes them.
pub const CHANNELS: &[Channel] = &[
    Channel {
        name: "mpc_status",
        unit: "1",
        doc: "The MPC's solve at this step: 0 none (the input is held between solves), 1 solved, 2 solved to reduced accuracy, 3 failed (the last input is held).",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "mpc_iterations",
        unit: "1",
        doc: "The solver's interior-point iterations at this step's solve (0 between solves).",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "mpc_cost",
        unit: "1",
        doc: "The cost of CONTROL §3 of the last solve's inputs, predicted on the nominal model (held between solves).",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "mpc_solve_time",
        unit: "s",
        doc: "The wall-clock time of this step's solve with log_solve_time = true (not reproducible); 0 otherwise.",
        group: ChannelGroup::Internal,
        watch: None,
    },
    Channel {
        name: "mpc_failures",
        unit: "1",
        doc: "The number of failed solves so far (each held the last input).",
        group: ChannelGroup::Monitor,
        watch: Some(Watch {
            warn_above: 0.5,
            label: "MPC failed solves",
            note: "a failed solve holds the last input for a period",
            advice: "raise controller.max_iterations, or lower the weights' spread",
        }),
    },
];

/// Wall-clock solve times (s), gathered with `log_solve_time = true`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveTimes {
    /// Solves timed.
    pub count: usize,
    /// The median (s).
    pub median: f64,
    /// The maximum (s).
    pub max: f64,
}

/// The MPC baseline (CONTROL §3): see the [module docs](super).
///
/// Call [`Controller::step`] once per controller step `h` at `t_k = k h`; it solves at
/// `k = 0, n, 2n, …` (`n = T_s / h`) and holds that solve's first input for the `n` steps.
#[derive(Debug)]
pub struct Mpc {
    valid: ValidMpcParams,
    model: NominalModel,
    qp: Qp,
    /// Steps since the last solve (0 at a solve step).
    phase: usize,
    /// The input held now (within the limits).
    command: [f64; 2],
    /// The linearisation trajectory's inputs: the previous solution shifted by one period.
    guess: Vec<f64>,
    /// The model's prediction of the state at the next solve, for the disturbance estimate.
    predicted: Option<State>,
    cost: f64,
    failures: u64,
    times: Vec<f64>,
}

impl Mpc {
    /// A controller from checked parameters.
    pub fn new(valid: ValidMpcParams) -> Self {
        let p = valid.params();
        let n = valid.horizon();
        let nc = valid.moves();
        let period = p.period;
        let limits = Limits {
            min: [p.tau_u_min, -p.tau_r_max],
            max: [p.tau_u_max, p.tau_r_max],
            step: [p.rate_u * period, p.rate_r * period],
        };
        let weights = Weights {
            q_p: p.q_p,
            q_psi: p.q_psi,
            r: [p.r_u, p.r_r],
            s: [p.s_u, p.s_r],
        };
        Self {
            model: NominalModel {
                vessel: p.model,
                disturbance: [0.0; 3],
            },
            qp: Qp::new(n, nc, limits, weights, p.max_iterations as u32),
            phase: 0,
            command: [0.0; 2],
            guess: vec![0.0; 2 * nc],
            predicted: None,
            cost: 0.0,
            failures: 0,
            times: Vec::new(),
            valid,
        }
    }

    /// Checks `params` for controller period `step` and builds the controller.
    pub fn from_params(params: MpcParams, step: f64) -> Result<Self, InvalidParams> {
        Ok(Self::new(params.check(step)?))
    }

    /// The parameters.
    pub fn params(&self) -> &MpcParams {
        self.valid.params()
    }

    /// The input `(τ_u, τ_r)` held now.
    pub fn command(&self) -> [f64; 2] {
        self.command
    }

    /// The input-disturbance estimate `d̂ = (d̂_u, d̂_v, d̂_r)` (N, N, N·m).
    pub fn disturbance(&self) -> [f64; 3] {
        self.model.disturbance
    }

    /// The number of failed solves so far.
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// The limits the commands keep: box and the largest change per period.
    pub fn limits(&self) -> &Limits {
        self.qp.limits()
    }

    /// The median and maximum wall-clock solve time so far (only with `log_solve_time`).
    pub fn solve_times(&self) -> Option<SolveTimes> {
        if self.times.is_empty() {
            return None;
        }
        let mut sorted = self.times.clone();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        Some(SolveTimes {
            count: n,
            median,
            max: sorted[n - 1],
        })
    }

    /// One solve from the measured state `x0`: returns `(status, iterations, seconds)`.
    fn solve(&mut self, x0: &State, input: &ControlInput) -> (f64, u32, f64) {
        let p = *self.valid.params();
        let period = p.period;
        // Offset-free MPC: the velocity the model predicted for now, against the measured one,
        // is the force M (ν − ν̂) / T_s the model missed over the last period.
        if let Some(predicted) = self.predicted
            && p.disturbance_gain > 0.0
        {
            let m = [p.model.m11, p.model.m22, p.model.m33];
            for (c, d) in self.model.disturbance.iter_mut().enumerate() {
                *d += p.disturbance_gain * m[c] * (x0[3 + c] - predicted[3 + c]) / period;
            }
        }
        let reference = ReferencePrediction::new(&input.reference);
        let z0 = input.tracking.z_s - input.tracking.z_e;
        let start = p.log_solve_time.then(Instant::now);
        let report = self.qp.solve(
            &self.model,
            x0,
            self.command,
            &self.guess,
            &reference,
            z0,
            period,
        );
        let seconds = start.map_or(0.0, |s| s.elapsed().as_secs_f64());
        if p.log_solve_time {
            self.times.push(seconds);
        }
        let nv = self.guess.len();
        let status = if report.solved {
            let sol = &self.qp.solution;
            self.command = self.qp.limits().admissible([sol[0], sol[1]], self.command);
            self.cost = self
                .qp
                .cost(&self.model, x0, self.command, sol, &reference, z0, period);
            self.guess[..nv - 2].copy_from_slice(&sol[2..]);
            self.guess[nv - 2..].copy_from_slice(&sol[nv - 2..]);
            if report.reduced {
                STATUS_REDUCED
            } else {
                STATUS_SOLVED
            }
        } else {
            self.failures += 1;
            self.guess.copy_within(2.., 0);
            STATUS_FAILED
        };
        self.predicted = Some(self.model.step(x0, self.command, period));
        (status, report.iterations, seconds)
    }
}

impl ControllerParams for MpcParams {
    type Controller = Mpc;
    const ESTIMATES_UNKNOWNS: bool = true;

    fn channels(&self) -> &'static [Channel] {
        CHANNELS
    }

    fn violations(&self, step: f64) -> Vec<Violation> {
        MpcParams::violations(self, step)
    }

    fn build(&self, step: f64) -> Result<Mpc, InvalidParams> {
        Mpc::from_params(*self, step)
    }
}

impl Controller for Mpc {
    fn channels(&self) -> &[Channel] {
        CHANNELS
    }

    /// Yes: the nominal model's forces plus the input-disturbance estimate,
    /// `D̂_u = m22 v r − d11 u + d̂_u`, `D̂_r = (m11 − m22) u v − d33 r + d̂_r` (WORLD §1's lumped
    /// unknowns as the model sees them).
    fn estimates_unknowns(&self) -> bool {
        true
    }

    fn reset(&mut self) {
        self.model.disturbance = [0.0; 3];
        self.qp.reset();
        self.phase = 0;
        self.command = [0.0; 2];
        self.guess.fill(0.0);
        self.predicted = None;
        self.cost = 0.0;
        self.failures = 0;
        self.times.clear();
    }

    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        let (t, s) = (input.t, input.state());
        ControlError::check_measured_state(t, s)?;
        let x0 = s.to_array();
        let (status, iterations, seconds) = if self.phase == 0 {
            self.solve(&x0, input)
        } else {
            (STATUS_HELD, 0, 0.0)
        };
        self.phase = (self.phase + 1) % self.valid.steps_per_period();
        let m = &self.valid.params().model;
        let d = self.model.disturbance;
        let estimate = [
            m.m22 * s.v * s.r - m.d11 * s.u + d[0],
            (m.m11 - m.m22) * s.u * s.v - m.d33 * s.r + d[2],
        ];
        for (quantity, value) in [
            ("mpc_cost", self.cost),
            ("D_hat_u", estimate[0]),
            ("D_hat_r", estimate[1]),
        ] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value, s));
            }
        }
        diagnostics.copy_from_slice(&[
            status,
            iterations as f64,
            self.cost,
            seconds,
            self.failures as f64,
        ]);
        Ok(ControlOutput {
            tau_u: self.command[0],
            tau_r: self.command[1],
            estimate: Some(estimate),
        })
    }
}

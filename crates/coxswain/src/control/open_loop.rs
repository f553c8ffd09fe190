//! The open-loop controller (WORLD §6): piecewise-constant inputs from a schedule, for
//! manoeuvring tests (steps, zig-zags) and for checking a vessel model against published or
//! measured responses.
//!
//! The schedule is a list of rows `(t_i, τ_u,i, τ_r,i)`, times strictly increasing, the first
//! at 0: at `t_k` the controller returns the row with the largest `t_i ≤ t_k` (held after the
//! last row). It ignores the measurement, the reference and the tracking errors, estimates
//! nothing, and declares no diagnostic channel.
//!
//! ```
//! use coxswain::control::open_loop::OpenLoopParams;
//! use coxswain::prelude::*;
//!
//! // A 20° zig-zag-like yaw schedule on CyberShip II: 2 N ahead, yaw moment ±0.1 N·m.
//! let params = OpenLoopParams::new(vec![[0.0, 2.0, 0.1], [10.0, 2.0, -0.1], [20.0, 2.0, 0.1]]);
//! let mut controller = params.check()?.controller();
//! let plant = Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE);
//! let config = SimConfig::new(30.0, 0.01);
//! simulate(&plant, &Circle::PAPER, &mut controller, VesselState::default(), &config, coxswain::sim::Discard)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::control::controller::{
    Channel, ControlError, ControlInput, ControlOutput, Controller, ControllerParams,
    InvalidParams, checked_for_period,
};
use crate::params::{Field, Param, Parameters, Rule, Violation};

/// The schedule of an open-loop run: rows `[t, τ_u, τ_r]` (s, N, N·m).
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopParams {
    /// The rows `[t, τ_u, τ_r]`, times strictly increasing from 0.
    pub schedule: Vec<[f64; 3]>,
}

impl Default for OpenLoopParams {
    /// No input: one row `[0, 0, 0]`.
    fn default() -> Self {
        Self {
            schedule: vec![[0.0, 0.0, 0.0]],
        }
    }
}

impl OpenLoopParams {
    /// The schedule `rows` (check it with [`OpenLoopParams::check`]).
    pub fn new(rows: Vec<[f64; 3]>) -> Self {
        Self { schedule: rows }
    }

    /// Every rule broken: at least one row, all finite, the first time 0, the times strictly
    /// increasing.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        let rows = &self.schedule;
        if rows.is_empty() {
            out.push(Violation::new(
                "schedule",
                0.0,
                "must hold at least one row [t, tau_u, tau_r]",
            ));
            return out;
        }
        for (i, row) in rows.iter().enumerate() {
            if let Some(&bad) = row.iter().find(|v| !v.is_finite()) {
                out.push(Violation::new(
                    "schedule",
                    bad,
                    format!("row {} must be finite", i + 1),
                ));
            }
        }
        if rows[0][0] != 0.0 && rows[0][0].is_finite() {
            out.push(Violation::new(
                "schedule",
                rows[0][0],
                "the first row's time must be 0",
            ));
        }
        for (i, pair) in rows.windows(2).enumerate() {
            // `!(a < b)`: a NaN breaks the rule too (and was named above).
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if pair[0][0].is_finite() && pair[1][0].is_finite() && !(pair[0][0] < pair[1][0]) {
                out.push(Violation::new(
                    "schedule",
                    pair[1][0],
                    format!(
                        "the time of row {} must exceed row {}'s, {} s (times strictly increasing)",
                        i + 2,
                        i + 1,
                        pair[0][0]
                    ),
                ));
            }
        }
        out
    }

    /// Checks the schedule: the only way to make a [`ValidOpenLoopParams`].
    pub fn check(self) -> Result<ValidOpenLoopParams, InvalidParams> {
        let violations = self.violations();
        if violations.is_empty() {
            Ok(ValidOpenLoopParams(self))
        } else {
            Err(InvalidParams(violations))
        }
    }
}

/// [`OpenLoopParams`] that passed [`OpenLoopParams::check`].
#[derive(Debug, Clone, PartialEq)]
pub struct ValidOpenLoopParams(OpenLoopParams);

impl ValidOpenLoopParams {
    /// The schedule.
    pub fn params(&self) -> &OpenLoopParams {
        &self.0
    }

    /// The controller.
    pub fn controller(self) -> OpenLoop {
        OpenLoop {
            schedule: self.0.schedule,
            row: 0,
        }
    }
}

impl Parameters for OpenLoopParams {
    const GROUPS: &'static [&'static [Param<Self>]] = &[&[Param {
        key: "schedule",
        unit: "s, N, N·m",
        doc: "The rows [t, τ_u, τ_r] of the piecewise-constant inputs (WORLD §6): from t on, until the next row's time, τ = (τ_u, τ_r); the first row at t = 0, the times strictly increasing; the last row holds to the end.",
        rule: Rule::Finite,
        field: Field::Rows {
            width: 3,
            get: |p| p.schedule.iter().map(|r| r.to_vec()).collect(),
            set: |p, rows| p.schedule = rows.iter().map(|r| [r[0], r[1], r[2]]).collect(),
        },
    }]];
}

impl ControllerParams for OpenLoopParams {
    type Controller = OpenLoop;
    fn channels(&self) -> &'static [Channel] {
        &[]
    }
    const ESTIMATES_UNKNOWNS: bool = false;

    fn violations(&self, _step: f64) -> Vec<Violation> {
        OpenLoopParams::violations(self)
    }

    fn build(&self, step: f64) -> Result<OpenLoop, InvalidParams> {
        checked_for_period(self.violations(), step, || {
            ValidOpenLoopParams(self.clone()).controller()
        })
    }
}

/// The open-loop controller: the schedule's row in force at each step.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    schedule: Vec<[f64; 3]>,
    /// The row in force at the last step (steps move forward; an earlier time searches back).
    row: usize,
}

impl OpenLoop {
    /// The inputs `(τ_u, τ_r)` in force at `t`: the last row with `t_i ≤ t` (the first row
    /// before 0).
    pub fn input_at(&mut self, t: f64) -> [f64; 2] {
        let rows = &self.schedule;
        if self.row >= rows.len() || rows[self.row][0] > t {
            self.row = 0;
        }
        while self.row + 1 < rows.len() && rows[self.row + 1][0] <= t {
            self.row += 1;
        }
        let [_, tau_u, tau_r] = rows[self.row];
        [tau_u, tau_r]
    }
}

impl Controller for OpenLoop {
    fn channels(&self) -> &[Channel] {
        &[]
    }

    fn step(&mut self, input: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
        let [tau_u, tau_r] = self.input_at(input.t);
        Ok(ControlOutput {
            tau_u,
            tau_r,
            estimate: None,
        })
    }

    fn reset(&mut self) {
        self.row = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_row_in_force_is_the_last_one_started() {
        let mut c = OpenLoopParams::new(vec![[0.0, 1.0, 0.0], [2.0, 2.0, -1.0], [5.0, 0.0, 3.0]])
            .check()
            .unwrap()
            .controller();
        assert_eq!(c.input_at(0.0), [1.0, 0.0]);
        assert_eq!(c.input_at(1.99), [1.0, 0.0]);
        assert_eq!(c.input_at(2.0), [2.0, -1.0]);
        assert_eq!(c.input_at(100.0), [0.0, 3.0]);
        // Back in time: searched again from the start.
        assert_eq!(c.input_at(3.0), [2.0, -1.0]);
    }

    #[test]
    fn a_bad_schedule_names_every_problem() {
        let err = OpenLoopParams::new(vec![[1.0, 0.0, 0.0], [1.0, 0.0, f64::NAN], [0.5, 1.0, 1.0]])
            .check()
            .unwrap_err()
            .to_string();
        for want in [
            "schedule = NaN: row 2 must be finite",
            "schedule = 1: the first row's time must be 0",
            "schedule = 1: the time of row 2 must exceed row 1's",
            "schedule = 0.5: the time of row 3 must exceed row 2's",
        ] {
            assert!(err.contains(want), "{want} not in {err}");
        }
        assert!(OpenLoopParams::new(vec![]).check().is_err());
    }
}

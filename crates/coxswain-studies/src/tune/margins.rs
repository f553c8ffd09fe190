//! Margins (docs/tune.md, "Margins"): how close a completed training run came to failing, so
//! that a near-failure counts before it fails. Each is a quantity of the run measured as it
//! streams ([`MarginObserver`]) against a limit:
//!
//! - `max_abs_theta_e`: max over the run of |θ_e|, against π/2 by default (where the
//!   line-of-sight guidance turns away from the target);
//! - `time_saturated_u`, `time_saturated_r`: the time the input spends saturated (the
//!   actuator's metric of the same name; only for a scenario with an `[actuator]`);
//! - `peak_abs_alpha_u`: max over the run of |α_u|, the surge virtual control (only for a
//!   controller with that channel).
//!
//! A margin without `weight` is a **constraint**: a run past its limit counts as a failed
//! training run (for the penalty, the chance constraint and the certification). With `weight`
//! it is a **penalty**: `weight` times the mean over the completed runs of the excess over the
//! limit is added to the objective.

use std::ops::ControlFlow;

use coxswain::control::Controller;
use coxswain::sim::{StepObserver, StepRecord};
use toml::{Table, Value};

use crate::assemble;
use crate::runner;
use crate::scenario::problem::number as shown;
use crate::scenario::{Problem, Scenario};
use crate::sweep::file::{Sweep, checked_draw};
use crate::sweep::table::Row;

/// The margins a tune file may declare, with what each measures.
pub const MARGIN_KEYS: [(&str, &str); 4] = [
    (
        "max_abs_theta_e",
        "max |θ_e| over the run [rad] (default limit π/2)",
    ),
    (
        "time_saturated_u",
        "the time τ_u spends saturated [s] (with an [actuator])",
    ),
    (
        "time_saturated_r",
        "the time τ_r spends saturated [s] (with an [actuator])",
    ),
    (
        "peak_abs_alpha_u",
        "max |α_u| over the run [m/s] (a controller with the alpha_u channel)",
    ),
];

/// One declared margin.
#[derive(Debug, Clone, PartialEq)]
pub struct Margin {
    /// Its key (one of [`MARGIN_KEYS`]).
    pub key: &'static str,
    /// The limit.
    pub limit: f64,
    /// `None`: a constraint; else the penalty's weight per unit of excess.
    pub weight: Option<f64>,
}

/// The margins of a tune file and where their quantities come from.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Margins {
    /// The margins, in [`MARGIN_KEYS`] order.
    pub list: Vec<Margin>,
    /// The index of the controller's `alpha_u` channel (with `peak_abs_alpha_u`).
    alpha_u: Option<usize>,
}

/// Streams the quantities of one run: max |θ_e| and max |α_u|.
#[derive(Debug, Clone, Copy)]
pub struct MarginObserver {
    alpha_u: Option<usize>,
    /// max |θ_e| so far.
    pub theta_e: f64,
    /// max |α_u| so far.
    pub alpha: f64,
}

impl StepObserver for MarginObserver {
    #[inline]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.theta_e = self.theta_e.max(record.tracking.theta_e.abs());
        if let Some(i) = self.alpha_u
            && let Some(a) = record.diagnostics.get(i)
        {
            self.alpha = self.alpha.max(a.abs());
        }
        ControlFlow::Continue(())
    }
}

impl Margins {
    /// Reads the `[margins]` table against the base scenario `base` (checked: its
    /// controller's channels and its actuator), recording problems under `margins.KEY`.
    pub fn read(table: Table, base: &Scenario, problems: &mut Vec<Problem>) -> Self {
        let mut out = Self::default();
        if table.is_empty() {
            return out;
        }
        let mut entries: Vec<(String, Value)> = table.into_iter().collect();
        entries.sort_by_key(|(k, _)| MARGIN_KEYS.iter().position(|(m, _)| m == k));
        let channels: Vec<&'static str> = base
            .clone()
            .check()
            .ok()
            .and_then(|c| assemble::controller(&c).ok())
            .map(|c| c.channels().iter().map(|ch| ch.name).collect())
            .unwrap_or_default();
        for (key, value) in entries {
            let name = format!("margins.{key}");
            let Some(&(k, _)) = MARGIN_KEYS.iter().find(|(m, _)| *m == key) else {
                let known: Vec<&str> = MARGIN_KEYS.iter().map(|(m, _)| *m).collect();
                problems.push(Problem::new(
                    &name,
                    String::new(),
                    format!("unknown margin (expected one of: {})", known.join(", ")),
                ));
                continue;
            };
            let Value::Table(mut t) = value else {
                problems.push(Problem::new(
                    &name,
                    value.to_string(),
                    "must be a table { limit = x, weight = w } (no weight: a constraint)",
                ));
                continue;
            };
            let number =
                |t: &mut Table, which: &str, problems: &mut Vec<Problem>| match t.remove(which) {
                    None => None,
                    Some(Value::Float(x)) if x.is_finite() && x > 0.0 => Some(x),
                    Some(Value::Integer(i)) if i > 0 => Some(i as f64),
                    Some(other) => {
                        problems.push(Problem::new(
                            &format!("{name}.{which}"),
                            other.to_string(),
                            "must be a finite number > 0",
                        ));
                        Some(f64::NAN)
                    }
                };
            let limit = number(&mut t, "limit", problems);
            let weight = number(&mut t, "weight", problems);
            for (extra, v) in t {
                problems.push(Problem::new(
                    &format!("{name}.{extra}"),
                    v.to_string(),
                    "unknown key (expected one of: limit, weight)",
                ));
            }
            let limit = match (k, limit) {
                ("max_abs_theta_e", None) => std::f64::consts::FRAC_PI_2,
                (_, Some(l)) => l,
                (_, None) => {
                    problems.push(Problem::new(
                        &format!("{name}.limit"),
                        String::new(),
                        "is required",
                    ));
                    f64::NAN
                }
            };
            match k {
                "time_saturated_u" | "time_saturated_r" if base.actuator.is_none() => {
                    problems.push(Problem::new(
                        &name,
                        String::new(),
                        format!(
                            "the base scenario has no [actuator], so no run has the column {k}"
                        ),
                    ));
                }
                "peak_abs_alpha_u" => match channels.iter().position(|c| *c == "alpha_u") {
                    Some(i) => out.alpha_u = Some(i),
                    None => problems.push(Problem::new(
                        &name,
                        String::new(),
                        format!(
                            "the controller ({}) has no column alpha_u (its columns: {})",
                            base.controller.kind().scheme,
                            channels.join(", ")
                        ),
                    )),
                },
                _ => {}
            }
            if limit.is_nan() || weight.is_some_and(f64::is_nan) {
                continue;
            }
            out.list.push(Margin {
                key: k,
                limit,
                weight,
            });
        }
        out
    }

    /// Whether there is none (the training runs are then the sweep's own, bit for bit).
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Runs draw `run` of `sweep` (one variant) as [`Sweep::run`] does, with the margins'
    /// observer: the row and each margin's value (empty for a failed run).
    pub fn run(&self, sweep: &Sweep, run: usize) -> (Row, Vec<f64>) {
        let draws = sweep.draw(run);
        let s = sweep.scenario(0, run, &draws);
        let name = sweep.variants[0].name.clone();
        let checked = match checked_draw(s) {
            Err(e) => {
                let row = Row::invalid_draw(run, name, draws, e.to_string(), &e.problems);
                return (row, Vec::new());
            }
            Ok(s) => s,
        };
        let mut obs = MarginObserver {
            alpha_u: self.alpha_u,
            theta_e: 0.0,
            alpha: 0.0,
        };
        match runner::execute(&checked, &mut obs) {
            Err(e) => (Row::failed(run, name, draws, e.to_string()), Vec::new()),
            Ok(o) => {
                let row = Row::from_outcome(run, name, draws, &o);
                if !row.completed() {
                    return (row, Vec::new());
                }
                let values = self
                    .list
                    .iter()
                    .map(|m| match m.key {
                        "max_abs_theta_e" => obs.theta_e,
                        "time_saturated_u" => o.metrics.time_saturated_u.unwrap_or(0.0),
                        "time_saturated_r" => o.metrics.time_saturated_r.unwrap_or(0.0),
                        _ => obs.alpha,
                    })
                    .collect();
                (row, values)
            }
        }
    }

    /// Whether a completed run with margin `values` breaks a constraint margin.
    pub fn violated(&self, values: &[f64]) -> bool {
        self.list
            .iter()
            .zip(values)
            .any(|(m, &v)| m.weight.is_none() && v > m.limit)
    }

    /// The penalty margins' contribution over the completed runs' `values`: per margin,
    /// `weight` times the mean excess over its limit.
    pub fn penalty(&self, values: &[&[f64]]) -> f64 {
        if values.is_empty() {
            return 0.0;
        }
        self.list
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.weight.map(|w| (i, m.limit, w)))
            .map(|(i, limit, w)| {
                let excess: f64 = values.iter().map(|v| (v[i] - limit).max(0.0)).sum();
                w * excess / values.len() as f64
            })
            .sum()
    }

    /// [`Margins::penalty`] over weighted runs (stratified training draws): per margin,
    /// `weight` times the weighted mean excess over its limit.
    pub fn weighted_penalty(&self, values: &[(&[f64], f64)]) -> f64 {
        let total: f64 = values.iter().map(|v| v.1).sum();
        if values.is_empty() || total <= 0.0 {
            return 0.0;
        }
        self.list
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.weight.map(|w| (i, m.limit, w)))
            .map(|(i, limit, w)| {
                let excess: f64 = values
                    .iter()
                    .map(|(v, k)| k * (v[i] - limit).max(0.0))
                    .sum();
                w * excess / total
            })
            .sum()
    }

    /// The value shown for a margin's limit.
    pub fn limit_text(m: &Margin) -> String {
        shown(m.limit)
    }
}

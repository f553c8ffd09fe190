//! Running one scenario: plant, reference and controller built from a [`CheckedScenario`],
//! every step streamed to the caller's observer, and the outcome summarised.

use std::ops::ControlFlow;

use coxswain::control::{ChannelGroup, Controller, Watch};
use coxswain::log::LogSchema;
use coxswain::metrics::{Metrics, MetricsAccumulator};
use coxswain::sim::{SimError, StepObserver, StepRecord, Termination};
use coxswain::vessel::VesselState;

use crate::assemble::{self, SetupError};
use crate::scenario::CheckedScenario;
use crate::scenario::controllers::with_controller;

/// The largest value a watched controller channel took, and its first warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Monitor {
    /// The channel's name.
    pub name: &'static str,
    /// Its warning level and texts.
    pub watch: Watch,
    /// The largest value over the run (0 before any step).
    pub max: f64,
    /// The first time the value exceeded the warning level, with the value.
    pub warning: Option<(f64, f64)>,
}

impl Monitor {
    /// The warning's text, if the level was exceeded.
    pub fn warning_text(&self) -> Option<String> {
        let (t, value) = self.warning?;
        let w = &self.watch;
        Some(format!(
            "at t = {t} s the {} reached {value:.3} (> {}; {}): {}",
            w.label, w.warn_above, w.note, w.advice
        ))
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The scenario's name.
    pub scenario: String,
    /// The scheme run (`ft-ordcl`, `pid`, …), or the name of a controller given by the caller
    /// (`summary.json`'s `controller`).
    pub scheme: String,
    /// Its display label.
    pub label: String,
    /// The fault that stopped the run, if any.
    pub error: Option<SimError>,
    /// Whether the run was stopped by a signal or a stop request ([`crate::stop`]).
    pub interrupted: bool,
    /// Steps simulated: the last good step's index `k` (the planned `N` for a completed run).
    pub steps: usize,
    /// Data rows of the run's `timeseries.csv`: with `--log-every K`, the steps `k` that are
    /// multiples of `K`, for `k = 0..=steps` (`steps + 1` without decimation, and for a run
    /// that writes no CSV).
    pub rows: usize,
    /// Metrics over the observed steps.
    pub metrics: Metrics,
    /// Each leg's time (s) of a run that follows a route, in order
    /// ([`MetricsAccumulator::leg_times`]); empty otherwise.
    pub leg_times: Vec<f64>,
    /// The last good (observed) step's time and state.
    pub last: Option<(f64, VesselState)>,
    /// The controller's watched channels.
    pub monitors: Vec<Monitor>,
    /// The columns of the run's time series.
    pub schema: LogSchema,
}

impl RunOutcome {
    /// `completed` or `failed`.
    pub fn status(&self) -> &'static str {
        if self.error.is_none() {
            "completed"
        } else {
            "failed"
        }
    }

    /// The warnings of the run, one line each.
    pub fn warnings(&self) -> Vec<String> {
        self.monitors
            .iter()
            .filter_map(Monitor::warning_text)
            .collect()
    }
}

struct Watching<'a, O> {
    inner: O,
    metrics: &'a mut MetricsAccumulator,
    rows: usize,
    last: Option<(f64, VesselState)>,
    /// `(diagnostic index, monitor)` for each watched channel.
    monitors: Vec<(usize, Monitor)>,
}

impl<O: StepObserver> StepObserver for Watching<'_, O> {
    #[inline(always)]
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        if crate::stop::stop_requested() {
            return ControlFlow::Break(());
        }
        self.metrics.add(record);
        self.rows += 1;
        self.last = Some((record.t, record.state));
        for (i, m) in &mut self.monitors {
            let value = record.diagnostics[*i];
            m.max = m.max.max(value);
            if value > m.watch.warn_above && m.warning.is_none() {
                m.warning = Some((record.t, value));
            }
        }
        self.inner.observe(record)
    }
}

/// The columns of `controller`'s run of `scenario`: the controller's
/// ([`LogSchema::for_controller`]) with those of the scenario's actuator and sensor models.
pub fn log_schema<C: Controller + ?Sized>(scenario: &CheckedScenario, controller: &C) -> LogSchema {
    LogSchema::with_world(
        controller.channels(),
        controller.estimates_unknowns(),
        scenario.world_columns(),
    )
    .with_thrusters(&scenario.thrusters)
}

/// Runs `scenario` with the controller its `[controller]` table describes, streaming every
/// step to `observer`.
pub fn execute<O: StepObserver>(
    scenario: &CheckedScenario,
    observer: O,
) -> Result<RunOutcome, SetupError> {
    let mut controller = assemble::controller(scenario)?;
    with_controller!(&mut controller, |c| execute_with(scenario, c, observer))
}

/// Runs `scenario` (plant, reference, task, timing, metrics) with `controller` instead of the
/// scenario's own, streaming every step to `observer`. The outcome's schema is the
/// controller's ([`LogSchema::for_controller`]); its `scheme` and `label` are the scenario's
/// scheme's, for the caller to rename when the controller is another.
pub fn execute_with<C: Controller + ?Sized, O: StepObserver>(
    scenario: &CheckedScenario,
    controller: &mut C,
    observer: O,
) -> Result<RunOutcome, SetupError> {
    let config = scenario.sim_config();
    let schema = log_schema(scenario, controller);
    let monitors = controller
        .channels()
        .iter()
        .enumerate()
        .filter(|(_, c)| c.group == ChannelGroup::Monitor)
        .filter_map(|(i, c)| {
            c.watch.map(|watch| {
                (
                    i,
                    Monitor {
                        name: c.name,
                        watch,
                        max: 0.0,
                        warning: None,
                    },
                )
            })
        })
        .collect();
    let mut metrics = MetricsAccumulator::new(&scenario.metrics, config.step, config.steps);
    if let Some(p) = &scenario.path {
        metrics = metrics.with_route(p.spec().route().len());
    }
    let mut watch = Watching {
        inner: observer,
        metrics: &mut metrics,
        rows: 0,
        last: None,
        monitors,
    };
    let mut sim = assemble::simulation(scenario, &scenario.reference, controller)?;
    let result = sim.run(&mut watch);
    let (rows, last) = (watch.rows, watch.last);
    let monitors = watch.monitors.into_iter().map(|(_, m)| m).collect();
    let interrupted =
        matches!(result, Ok(Termination::Stopped { .. })) && crate::stop::stop_requested();
    let kind = scenario.controller.kind();
    Ok(RunOutcome {
        scenario: scenario.name.clone(),
        scheme: kind.scheme.to_owned(),
        label: kind.label.to_owned(),
        error: result.err(),
        interrupted,
        steps: rows.saturating_sub(1),
        rows,
        metrics: metrics.finish(),
        leg_times: metrics.leg_times().collect(),
        last,
        monitors,
        schema,
    })
}

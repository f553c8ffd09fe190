//! Running one scenario: plant, reference and controller built from a checked [`Scenario`],
//! every step streamed to the caller's observer, and the outcome summarised.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};

use coxswain::control::{FtOrdcl, InvalidParams, Scheme};
use coxswain::metrics::{Metrics, MetricsAccumulator};
use coxswain::sim::{Plant, SimError, StepObserver, StepRecord, simulate};
use coxswain::vessel::{DiagonalVessel, VesselState};

use crate::scenario::Scenario;

/// Set by the Ctrl-C handler: running simulations stop at their next step.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The weight-update stability number above which a run warns (it fails at 2).
pub const STABILITY_WARNING: f64 = 1.0;

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The scenario's name.
    pub scenario: String,
    /// The scheme run.
    pub scheme: Scheme,
    /// The fault that stopped the run, if any.
    pub error: Option<SimError>,
    /// Whether the run was stopped by an interrupt (Ctrl-C).
    pub interrupted: bool,
    /// Number of steps `k` observed (rows of the full time series).
    pub rows: usize,
    /// Metrics over the observed steps.
    pub metrics: Metrics,
    /// The last good (observed) step's time and state.
    pub last: Option<(f64, VesselState)>,
    /// The largest `h γ k_w ‖p‖²` of either network over the run.
    pub max_stability: f64,
    /// The first time the stability number exceeded [`STABILITY_WARNING`], with its value.
    pub stability_warning: Option<(f64, f64)>,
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

    /// Steps completed: rows − 1 (the planned `N` for a completed run).
    pub fn steps(&self) -> usize {
        self.rows.saturating_sub(1)
    }
}

struct Watch<'a, O> {
    inner: O,
    metrics: &'a mut MetricsAccumulator,
    rows: usize,
    last: Option<(f64, VesselState)>,
    max_stability: f64,
    warning: Option<(f64, f64)>,
}

impl<O: StepObserver> StepObserver for Watch<'_, O> {
    fn observe(&mut self, record: &StepRecord) -> ControlFlow<()> {
        if INTERRUPTED.load(Ordering::Relaxed) {
            return ControlFlow::Break(());
        }
        self.metrics.add(record);
        self.rows += 1;
        self.last = Some((record.t, record.state));
        let sig = &record.output.signals;
        let stability = sig.stability_u.max(sig.stability_r);
        self.max_stability = self.max_stability.max(stability);
        if stability > STABILITY_WARNING && self.warning.is_none() {
            self.warning = Some((record.t, stability));
        }
        self.inner.observe(record)
    }
}

/// Runs `scenario` with its scheme (or `scheme` when given), streaming every step to
/// `observer`. Fails only when the controller parameters are invalid (a checked scenario's
/// never are).
pub fn execute<O: StepObserver>(
    scenario: &Scenario,
    observer: O,
) -> Result<RunOutcome, InvalidParams> {
    let config = scenario.sim_config();
    let mut controller = FtOrdcl::new(scenario.controller_params(), config.step)?;
    let plant = Plant {
        vessel: DiagonalVessel::new(scenario.vessel),
        environment: scenario.disturbance.environment(&scenario.vessel),
    };
    let mut metrics = MetricsAccumulator::new(&scenario.metrics, config.step, config.steps);
    let mut watch = Watch {
        inner: observer,
        metrics: &mut metrics,
        rows: 0,
        last: None,
        max_stability: 0.0,
        warning: None,
    };
    let result = simulate(
        &plant,
        &scenario.reference,
        &mut controller,
        scenario.initial,
        &config,
        &mut watch,
    );
    let (rows, last, max_stability, stability_warning) =
        (watch.rows, watch.last, watch.max_stability, watch.warning);
    let interrupted =
        matches!(result, Err(SimError::Stopped { .. })) && INTERRUPTED.load(Ordering::Relaxed);
    Ok(RunOutcome {
        scenario: scenario.name.clone(),
        scheme: scenario.scheme,
        error: result.err(),
        interrupted,
        rows,
        metrics: metrics.finish(),
        last,
        max_stability,
        stability_warning,
    })
}

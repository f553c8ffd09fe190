//! An in-memory time series of one run, column by column, as `timeseries.csv` holds it.

use std::ops::ControlFlow;

use coxswain::environment::WaveSpec;
use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};

/// One run's logged signals, stored column-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Scenario name.
    pub scenario: String,
    /// Controller name (the scheme, or a label for a comparison).
    pub controller: String,
    names: Vec<&'static str>,
    columns: Vec<Vec<f64>>,
    /// The actuator's limits `[(τ_u min, τ_u max), (τ_r min, τ_r max)]`, when the run had one.
    input_limits: Option<[(f64, f64); 2]>,
    /// The time of the last good step of a run that failed.
    failed_at: Option<f64>,
    /// The sea the run's waves realise, when it had waves.
    wave_spec: Option<WaveSpec>,
    /// The route the run followed (its waypoints as given, BOATS §4), when it had one.
    route: Vec<[f64; 2]>,
    /// Each thruster's name and shaft-speed limits `n_min`, `n_max` (BOATS §2), in the
    /// vessel's order.
    thruster_limits: Vec<(&'static str, f64, f64)>,
}

impl Trace {
    /// An empty trace for the named run with the columns `names`.
    pub fn new(
        scenario: impl Into<String>,
        controller: impl Into<String>,
        names: impl IntoIterator<Item = &'static str>,
    ) -> Self {
        let names: Vec<&'static str> = names.into_iter().collect();
        Self {
            scenario: scenario.into(),
            controller: controller.into(),
            columns: vec![Vec::new(); names.len()],
            names,
            input_limits: None,
            failed_at: None,
            wave_spec: None,
            route: Vec::new(),
            thruster_limits: Vec::new(),
        }
    }

    /// Records the actuator's limits `[(τ_u min, τ_u max), (τ_r min, τ_r max)]` (WORLD §3),
    /// which the figures draw beside the applied input.
    pub fn set_input_limits(&mut self, limits: [(f64, f64); 2]) {
        self.input_limits = Some(limits);
    }

    /// The actuator's limits, if recorded.
    pub fn input_limits(&self) -> Option<[(f64, f64); 2]> {
        self.input_limits
    }

    /// Records that the run failed after its step at time `t` (its last good one), which the
    /// figures mark.
    pub fn set_failed_at(&mut self, t: f64) {
        self.failed_at = Some(t);
    }

    /// The time of a failed run's last good step.
    pub fn failed_at(&self) -> Option<f64> {
        self.failed_at
    }

    /// Records the waves the run met (WORLD §8), whose target spectrum the sea figure draws
    /// beside the realised elevation's.
    pub fn set_wave_spec(&mut self, spec: WaveSpec) {
        self.wave_spec = Some(spec);
    }

    /// The waves' spec, if recorded.
    pub fn wave_spec(&self) -> Option<&WaveSpec> {
        self.wave_spec.as_ref()
    }

    /// Records the route's waypoints (BOATS §4), which the route figure draws under the track.
    pub fn set_route(&mut self, waypoints: Vec<[f64; 2]>) {
        self.route = waypoints;
    }

    /// The route's waypoints; empty for a run that followed none.
    pub fn route(&self) -> &[[f64; 2]] {
        &self.route
    }

    /// Records each thruster's name and shaft-speed limits `(name, n_min, n_max)` (BOATS §2),
    /// which the thrusters' figure draws beside the shaft speeds.
    pub fn set_thruster_limits(&mut self, limits: Vec<(&'static str, f64, f64)>) {
        self.thruster_limits = limits;
    }

    /// Each thruster's `(name, n_min, n_max)`; empty for a vessel without thrusters.
    pub fn thruster_limits(&self) -> &[(&'static str, f64, f64)] {
        &self.thruster_limits
    }

    /// An empty trace with the columns of `schema`.
    pub fn for_schema(
        scenario: impl Into<String>,
        controller: impl Into<String>,
        schema: &LogSchema,
    ) -> Self {
        Self::new(scenario, controller, schema.names())
    }

    /// Appends one row, one value per column in order.
    pub fn push_row(&mut self, row: impl IntoIterator<Item = f64>) {
        for (column, value) in self.columns.iter_mut().zip(row) {
            column.push(value);
        }
    }

    /// The column names, in order.
    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether the trace has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`, or `None` when this run does not log it.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| *n == name)?;
        Some(&self.columns[i])
    }

    /// The column called `name`, to change (tests, synthetic data).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut Vec<f64>> {
        let i = self.names.iter().position(|n| *n == name)?;
        Some(&mut self.columns[i])
    }

    /// The column called `name`, which every run logs (the simulator's own columns).
    ///
    /// # Panics
    /// If this run has no such column: a programming error, never user input.
    pub fn col(&self, name: &str) -> &[f64] {
        self.get(name)
            .unwrap_or_else(|| panic!("unknown trace column {name:?}"))
    }
}

/// Collects the steps of a run into an in-memory [`Trace`] (for figures).
pub struct TraceCollector<'a> {
    trace: &'a mut Trace,
    schema: LogSchema,
}

impl<'a> TraceCollector<'a> {
    /// A collector of the columns of `schema` (the trace's own) into `trace`.
    pub fn new(trace: &'a mut Trace, schema: LogSchema) -> Self {
        Self { trace, schema }
    }
}

impl StepObserver for TraceCollector<'_> {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.trace.push_row(self.schema.values(record));
        ControlFlow::Continue(())
    }
}

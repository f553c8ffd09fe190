//! An in-memory time series of one run, column by column, as `timeseries.csv` holds it.

use std::ops::ControlFlow;

use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};

/// One run's logged signals, stored column-major, in the run's [`LogSchema`] order.
#[derive(Debug, Clone)]
pub struct Trace {
    /// Scenario name.
    pub scenario: String,
    /// Controller name (the scheme, or a label for a comparison).
    pub controller: String,
    schema: LogSchema,
    columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace for the named run with the columns of `schema`.
    pub fn new(
        scenario: impl Into<String>,
        controller: impl Into<String>,
        schema: LogSchema,
    ) -> Self {
        let columns = vec![Vec::new(); schema.len()];
        Self {
            scenario: scenario.into(),
            controller: controller.into(),
            schema,
            columns,
        }
    }

    /// Appends one step.
    pub fn push(&mut self, record: &StepRecord<'_>) {
        for (column, value) in self.columns.iter_mut().zip(self.schema.values(record)) {
            column.push(value);
        }
    }

    /// The column names, in order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.schema.names()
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
        self.schema.index(name).map(|i| self.columns[i].as_slice())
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

/// Collects the steps into an in-memory [`Trace`] (for figures).
pub struct TraceCollector<'a>(pub &'a mut Trace);

impl StepObserver for TraceCollector<'_> {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.0.push(record);
        ControlFlow::Continue(())
    }
}

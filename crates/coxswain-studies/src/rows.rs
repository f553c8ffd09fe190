//! Logged rows computed once per kept step: the CSV writer computes each row's values (its
//! `LogSchema`'s columns) and hands the same row to the run's [`RowObserver`]s — a
//! recording — so that none of them computes it again (`output::CsvRows`).

use std::ops::ControlFlow;

use coxswain::sim::StepRecord;

/// Takes each kept step with its row: the values of the run's columns, in their order.
pub trait RowObserver {
    /// Observes the step `record`, whose columns' values are `row`; `Break` stops the run.
    fn observe_row(&mut self, record: &StepRecord<'_>, row: &[f64]) -> ControlFlow<()>;
}

/// No row observer.
impl RowObserver for () {
    #[inline(always)]
    fn observe_row(&mut self, _: &StepRecord<'_>, _: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl<R: RowObserver + ?Sized> RowObserver for &mut R {
    #[inline(always)]
    fn observe_row(&mut self, record: &StepRecord<'_>, row: &[f64]) -> ControlFlow<()> {
        (**self).observe_row(record, row)
    }
}

/// Both, in order (the second does not see a step the first stopped at).
impl<A: RowObserver, B: RowObserver> RowObserver for (A, B) {
    #[inline(always)]
    fn observe_row(&mut self, record: &StepRecord<'_>, row: &[f64]) -> ControlFlow<()> {
        self.0.observe_row(record, row)?;
        self.1.observe_row(record, row)
    }
}

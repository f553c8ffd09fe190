//! Fuzz target: scenario text → `coxswain_studies::scenario::from_str` (parser and validator);
//! when the text is a valid scenario, a short run of it (at most 1 s and 200 steps) through
//! `coxswain_studies::runner::execute`, so the simulator is fuzzed on valid configurations too.
//! Nothing reachable from a scenario file may panic, and no logged value may be non-finite.

#![no_main]

use std::ops::ControlFlow;

use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};
use libfuzzer_sys::fuzz_target;

/// Panics on a non-finite logged value (the simulator must stop with an error first).
struct AssertFinite(LogSchema);

impl StepObserver for AssertFinite {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        let row: Vec<f64> = self.0.values(record).collect();
        assert!(
            row.iter().all(|v| v.is_finite()),
            "non-finite logged value at t = {}: {row:?}",
            record.t
        );
        ControlFlow::Continue(())
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = coxswain_studies::scenario::from_str(text, "fuzz.toml", "fuzz") else {
        return;
    };
    let mut scenario = scenario.into_inner();
    scenario.duration = scenario.duration.min(1.0).min(200.0 * scenario.step);
    // A shortened run is checked again (a step longer than 1 s no longer fits).
    let Ok(scenario) = scenario.check() else {
        return;
    };
    let outcome = coxswain_studies::runner::execute(&scenario, AssertFinite(scenario.log_schema()))
        .expect("a checked scenario's parts are valid");
    assert!(outcome.rows <= scenario.sim_config().steps + 1);
});

//! Inputs the fuzzer (`.ci/fuzz.sh`, target `fuzz/fuzz_targets/scenario.rs`) once crashed on,
//! kept under `tests/fuzz_regressions/`: each goes through `scenario::from_str` and, when it is
//! valid, through the same short run as the fuzz target, without panicking and without a
//! non-finite logged value.

use std::ops::ControlFlow;
use std::path::Path;

use coxswain::log::LogSchema;
use coxswain::sim::{StepObserver, StepRecord};

/// Panics on a non-finite logged value.
struct AssertFinite(LogSchema);

impl StepObserver for AssertFinite {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        assert!(
            self.0.values(record).all(|v| v.is_finite()),
            "t = {}",
            record.t
        );
        ControlFlow::Continue(())
    }
}

/// What the fuzz target does with one input.
fn exercise(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = coxswain_studies::scenario::from_str(text, "regression.toml", "regression") {
        let mut s = s.into_inner();
        s.duration = s.duration.min(1.0).min(200.0 * s.step);
        // A shortened run is checked again (a step longer than 1 s no longer fits).
        if let Ok(s) = s.check() {
            let outcome =
                coxswain_studies::runner::execute(&s, AssertFinite(s.log_schema())).unwrap();
            assert!(outcome.rows <= s.sim_config().steps + 1);
        }
    }
}

#[test]
fn fuzz_regressions_do_not_panic() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let data = std::fs::read(&path).unwrap();
        let result = std::panic::catch_unwind(|| exercise(&data));
        assert!(result.is_ok(), "{} panicked", path.display());
        n += 1;
    }
    assert!(n > 0, "no regression inputs in {}", dir.display());
}

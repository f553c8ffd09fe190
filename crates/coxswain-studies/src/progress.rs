//! Progress of the long work (a run's steps, a sweep's runs, a tune's draws), reported to
//! whatever meter the front end installed ([`install`]; the command line's draws a bar or
//! plain lines on stderr), as a logger is installed for the `log` facade. Without one, progress
//! is counted nowhere and costs one branch per report.

use std::ops::ControlFlow;
use std::sync::{Arc, OnceLock};

use coxswain::sim::{StepObserver, StepRecord};

/// A front end's display of one piece of work's progress.
pub trait Meter: Send + Sync {
    /// `n` more units done.
    fn inc(&self, n: u64);
    /// The work is over.
    fn finish(&self);
    /// Runs `f` (which writes to stderr) with the display out of its way.
    fn suspend(&self, f: &mut dyn FnMut()) {
        f();
    }
}

/// Makes the meter of `total` units of `unit` (`steps`, `runs`; empty: percent only) of the
/// work named `what`.
pub type MeterFactory = fn(what: &str, total: u64, unit: &str) -> Arc<dyn Meter>;

static FACTORY: OnceLock<MeterFactory> = OnceLock::new();

/// Installs the front end's meters (once per process; a second call is ignored).
pub fn install(factory: MeterFactory) {
    let _ = FACTORY.set(factory);
}

/// The progress of one piece of work, shared between threads (cheap to clone).
#[derive(Clone, Default)]
pub struct Progress(Option<Arc<dyn Meter>>);

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Progress(shown)"
        } else {
            "Progress(hidden)"
        })
    }
}

impl Progress {
    /// `total` units of `unit` of `what`, on the installed meter (hidden without one).
    pub fn new(what: &str, total: u64, unit: &str) -> Self {
        Self(FACTORY.get().map(|make| make(what, total, unit)))
    }

    /// Progress on a given meter.
    pub fn on(meter: Arc<dyn Meter>) -> Self {
        Self(Some(meter))
    }

    /// No progress shown.
    pub fn hidden() -> Self {
        Self(None)
    }

    /// `n` more units done.
    pub fn inc(&self, n: u64) {
        if let Some(m) = &self.0 {
            m.inc(n);
        }
    }

    /// Runs `f` (which writes to stderr) with the meter out of its way.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.0 {
            None => f(),
            Some(m) => {
                let mut f = Some(f);
                let mut out = None;
                m.suspend(&mut || out = f.take().map(|f| f()));
                match (out, f) {
                    (Some(r), _) => r,
                    // A meter that did not call back: run it here.
                    (None, Some(f)) => f(),
                    (None, None) => unreachable!("the closure ran and returned"),
                }
            }
        }
    }

    /// The work is over.
    pub fn finish(&self) {
        if let Some(m) = &self.0 {
            m.finish();
        }
    }

    /// A step observer that advances this progress by one unit per step (in batches of
    /// 1000; the rest when it is dropped).
    pub fn steps(&self) -> Tick<'_> {
        Tick {
            progress: self,
            pending: 0,
        }
    }
}

/// Advances a [`Progress`] by one unit per step observed, in batches of 1000, and by the rest
/// when dropped ([`Progress::steps`]).
pub struct Tick<'a> {
    progress: &'a Progress,
    pending: u64,
}

impl StepObserver for Tick<'_> {
    fn observe(&mut self, _: &StepRecord<'_>) -> ControlFlow<()> {
        self.pending += 1;
        if self.pending == 1000 {
            self.progress.inc(1000);
            self.pending = 0;
        }
        ControlFlow::Continue(())
    }
}

impl Drop for Tick<'_> {
    fn drop(&mut self) {
        self.progress.inc(self.pending);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    #[derive(Default)]
    struct Count(AtomicU64);

    impl Meter for Count {
        fn inc(&self, n: u64) {
            self.0.fetch_add(n, Ordering::SeqCst);
        }
        fn finish(&self) {}
    }

    #[test]
    fn progress_reaches_its_meter_and_a_tick_flushes_its_rest_on_drop() {
        let count = Arc::new(Count::default());
        let p = Progress::on(count.clone());
        p.inc(3);
        assert_eq!(count.0.load(Ordering::SeqCst), 3);
        {
            let mut tick = p.steps();
            // Fewer than a batch: nothing reaches the meter until the tick is dropped.
            tick.pending = 999;
            assert_eq!(count.0.load(Ordering::SeqCst), 3);
        }
        assert_eq!(count.0.load(Ordering::SeqCst), 3 + 999);
        assert_eq!(p.suspend(|| 7), 7);
        // A hidden progress counts nowhere and still runs what it suspends for.
        assert_eq!(Progress::hidden().suspend(|| 8), 8);
    }
}

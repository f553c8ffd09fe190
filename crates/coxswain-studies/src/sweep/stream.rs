//! Running a sweep's (or shard's) runs in bounded memory: worker threads take the next run
//! position from a counter (run indices are computed, never listed), and the results go, in
//! run order, to the progress log ([`ProgressLog`]) through a reorder window of
//! [`WINDOW_PER_THREAD`] runs per thread: a worker waits before starting a run that far
//! ahead of the last one written. So at most `threads × WINDOW_PER_THREAD` results are in
//! memory, whatever the number of runs.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, mpsc};

use super::file::Sweep;
use super::resume::ProgressLog;
use super::table::{Manifest, Row};
use crate::progress::Progress;
use crate::stop;

/// How many runs per worker thread may be finished ahead of the first unwritten one.
pub const WINDOW_PER_THREAD: usize = 64;

/// The runs of the shard `index`/`count` of a sweep of `runs` runs: `index, index + count, …`.
pub fn shard_len(runs: usize, index: usize, count: usize) -> usize {
    if index >= runs {
        0
    } else {
        (runs - index).div_ceil(count)
    }
}

/// How the runs ended.
#[derive(Debug)]
pub enum Ended {
    /// Every run of the shard is in the log.
    Complete,
    /// A stop signal arrived; the log holds the runs finished in order before it.
    Interrupted,
}

/// Runs positions `log.done..total` of the shard `index`/`count` (position `p` is run
/// `index + p · count`) on `threads` threads, appending each run's line to `log` in order.
/// `progress` is told each position written.
pub fn run_positions(
    sweep: &Sweep,
    m: &Manifest,
    (index, count): (usize, usize),
    total: usize,
    log: &mut ProgressLog,
    threads: usize,
) -> anyhow::Result<Ended> {
    let job = |p: usize| sweep.run(index + p * count);
    run_jobs(&job, m, total, log, threads, "sweep")
}

/// Runs positions `log.done..total` of any job on `threads` threads: `job(p)` gives position
/// `p`'s rows (one per variant of `m`), appended to `log` in position order through the
/// reorder window. The progress on stderr is labelled `what`. [`run_positions`] is this with
/// a sweep's runs; `coxswain envelope` gives its (level, draw) positions.
pub fn run_jobs(
    job: &(dyn Fn(usize) -> Vec<Row> + Sync),
    m: &Manifest,
    total: usize,
    log: &mut ProgressLog,
    threads: usize,
    what: &'static str,
) -> anyhow::Result<Ended> {
    let threads = threads.max(1);
    let window = threads * WINDOW_PER_THREAD;
    let start = log.done;
    let next = AtomicUsize::new(start);
    // The first position not yet written, and the workers' wake-up.
    let written = Mutex::new(start);
    let advanced = Condvar::new();
    let abort = AtomicBool::new(false);
    let bar = Progress::new(what, (total - start) as u64, "runs");
    let (tx, rx) = mpsc::channel::<(usize, Vec<Row>)>();
    let result = std::thread::scope(|scope| {
        for _ in 0..threads {
            let tx = tx.clone();
            let (next, written, advanced, abort) = (&next, &written, &advanced, &abort);
            scope.spawn(move || {
                loop {
                    let p = next.fetch_add(1, Ordering::SeqCst);
                    if p >= total {
                        return;
                    }
                    {
                        let mut w = written.lock().unwrap_or_else(|e| e.into_inner());
                        while p >= *w + window
                            && !stop::stop_requested()
                            && !abort.load(Ordering::SeqCst)
                        {
                            // Woken by the writer, or every 50 ms to see a stop signal.
                            w = advanced
                                .wait_timeout(w, std::time::Duration::from_millis(50))
                                .map(|(g, _)| g)
                                .unwrap_or_else(|e| e.into_inner().0);
                        }
                    }
                    if stop::stop_requested() || abort.load(Ordering::SeqCst) {
                        return;
                    }
                    let rows = job(p);
                    // A run that saw the stop may be cut short: never record it.
                    if stop::stop_requested() || tx.send((p, rows)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        let mut ready: BTreeMap<usize, Vec<Row>> = BTreeMap::new();
        let mut first = start;
        let mut batch = String::new();
        // Each blocking receive is followed by whatever else has arrived, then one write
        // and one fsync for all the runs now in order.
        while let Ok((p, rows)) = rx.recv() {
            ready.insert(p, rows);
            while let Ok((p, rows)) = rx.try_recv() {
                ready.insert(p, rows);
            }
            let before = first;
            while let Some(rows) = ready.remove(&first) {
                batch.push_str(&ProgressLog::line(m, &rows));
                first += 1;
            }
            if first > before {
                if let Err(e) = log.append(&batch, first - before) {
                    abort.store(true, Ordering::SeqCst);
                    advanced.notify_all();
                    return Err(anyhow::Error::new(e)
                        .context(format!("cannot write {}", log.path().display())));
                }
                batch.clear();
                bar.inc((first - before) as u64);
                *written.lock().unwrap_or_else(|e| e.into_inner()) = first;
                advanced.notify_all();
            }
            if stop::stop_requested() {
                advanced.notify_all();
            }
        }
        Ok(())
    });
    bar.finish();
    result?;
    if log.done < total {
        // Only a stop leaves runs undone (the workers take every position otherwise).
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Complete)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_lengths_cover_the_runs() {
        for runs in [1, 7, 8, 100] {
            for count in 1..6 {
                let total: usize = (0..count).map(|i| shard_len(runs, i, count)).sum();
                assert_eq!(total, runs, "runs {runs} count {count}");
                for i in 0..count {
                    let n = shard_len(runs, i, count);
                    assert_eq!(n, (i..runs).step_by(count).count());
                }
            }
        }
    }
}

//! End-to-end benchmarks of the command's work: a 300-s Case-1 run writing its CSV (on a writer
//! thread, as `coxswain run` writes it, and on the simulation's thread), and the whole of
//! `coxswain reproduce` (4 runs, 14 figures × 3 formats, metrics, report).
//!
//! `cargo bench -p coxswain-cli --bench cli`

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::fs::File;
use std::time::Duration;

use coxswain_cli::reproduce;
use coxswain_studies::output::{CsvWriter, ThreadedCsvWriter};
use coxswain_studies::{runner, scenario};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};

fn case1() -> scenario::CheckedScenario {
    let (_, file, text) = reproduce::CASE_FILES[0];
    scenario::from_str(text, file, "case1").expect("the shipped scenario is valid")
}

fn bench_csv(c: &mut Criterion) {
    let scenario = case1();
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join("timeseries.csv");
    let mut group = c.benchmark_group("cli");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(5));
    // A fresh file each time, as `coxswain run` writes one (removing the previous output is
    // set-up, not timed), formatted and written on the writer thread.
    group.bench_function("case1_run_300s_csv", |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_file(&path);
            },
            |()| {
                let file = File::create(&path).unwrap();
                let mut csv = ThreadedCsvWriter::new(file, scenario.log_schema()).unwrap();
                let outcome = runner::execute(&scenario, &mut csv).unwrap();
                csv.finish().unwrap();
                outcome.rows
            },
            BatchSize::PerIteration,
        )
    });
    // The same without the file system.
    group.bench_function("case1_run_300s_csv_threaded_to_sink", |b| {
        b.iter(|| {
            let mut csv = ThreadedCsvWriter::new(std::io::sink(), scenario.log_schema()).unwrap();
            let outcome = runner::execute(&scenario, &mut csv).unwrap();
            csv.finish().unwrap();
            outcome.rows
        })
    });
    // Formatted on the simulation's thread, without the file system: the run plus the whole
    // formatting cost.
    group.bench_function("case1_run_300s_csv_to_sink", |b| {
        b.iter(|| {
            let mut csv = CsvWriter::new(std::io::sink(), scenario.log_schema()).unwrap();
            let outcome = runner::execute(&scenario, &mut csv).unwrap();
            csv.finish().unwrap();
            outcome.rows
        })
    });
    group.finish();
}

fn bench_reproduce(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut group = c.benchmark_group("cli");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("reproduce", |b| {
        b.iter(|| reproduce::reproduce_quiet(dir.path()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench_csv, bench_reproduce);
criterion_main!(benches);

//! One run into a directory: `coxswain run`, and what `reproduce` and `sweep --rerun` share
//! with it (the output directory, the scheme override, `timeseries.csv` + `summary.json`, the
//! console summary).

use std::ops::ControlFlow;
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use coxswain::control::Controller;

use crate::failure::Failure;
use crate::lock::OutLock;
use crate::output::{CsvRows, open_csv, summary_json, to_pretty, write_atomic_unsynced};
use crate::record::file::{RecordNames, Recording, RunTopics, check_target};
use crate::rows::RowObserver;
use crate::runner::{self, RunOutcome};
use crate::scenario::controllers::with_controller;
use crate::scenario::{self, CheckedScenario, controllers};
use crate::{say, warn_line};

/// Creates the output directory (an input error when impossible).
pub fn create_out_dir(out: &Path) -> Result<(), Failure> {
    create_out_dir_named(out, "--out")
}

/// [`create_out_dir`] with the directory named `flag` in errors (`--out` on the command
/// line, `out` from Python).
pub fn create_out_dir_named(out: &Path, flag: &str) -> Result<(), Failure> {
    if out.exists() && !out.is_dir() {
        return Err(Failure::input(format!(
            "{flag} {}: exists and is not a directory",
            out.display()
        )));
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("{flag} {}: cannot create the directory", out.display()))
        .map_err(Failure::input_chain)
}

/// Creates the output directory `out` (named `flag` in errors) and takes its lock
/// ([`OutLock`]): a second process aiming at it fails at once (exit code 2). The directories
/// this call creates are removed again when the lock is released if nothing was written into
/// them (a run refused after this point leaves no empty `--out`).
pub fn claim_out_dir(out: &Path, flag: &str) -> Result<OutLock, Failure> {
    let missing: Vec<std::path::PathBuf> = out
        .ancestors()
        .filter(|dir| !dir.as_os_str().is_empty())
        .take_while(|dir| !dir.exists())
        .map(Path::to_path_buf)
        .collect();
    create_out_dir_named(out, flag)?;
    Ok(OutLock::acquire(out, flag)?.created(missing))
}

/// An upper bound of the bytes of one `timeseries.csv` row of `columns` columns: a shortest
/// round-trip `f64` has at most 17 significant digits, a sign, a point and an exponent such
/// as `e-308` (24 characters), and each field is followed by a comma or the newline.
pub fn csv_row_bytes_bound(columns: usize) -> u64 {
    columns as u64 * 25
}

/// The data rows of a run of `steps` steps logged every `log_every`-th step: `k = 0, K, 2K, …
/// <= steps`.
pub fn csv_rows(steps: usize, log_every: usize) -> u64 {
    (steps / log_every.max(1)) as u64 + 1
}

/// Refuses (exit code 2) a time series whose estimated size (rows × the bound of a row's
/// bytes) exceeds the free space of the file system holding `csv`, suggesting `--log-every`.
fn check_free_space(
    csv: &Path,
    steps: usize,
    log_every: usize,
    columns: usize,
) -> Result<(), Failure> {
    let dir = csv.parent().unwrap_or(Path::new("."));
    check_free_space_for(
        &csv.display().to_string(),
        "",
        dir,
        steps,
        log_every,
        columns,
    )
}

/// The free-space check of `run`, for time series of `steps` steps and `columns` columns in
/// all (the sum over the runs, for several runs), written under `dir` (which need not exist
/// yet: the free space is that of its nearest existing ancestor), named `what` in the message
/// and described by `runs` (e.g. " of 2 runs", or empty).
pub fn check_free_space_for(
    what: &str,
    runs: &str,
    dir: &Path,
    steps: usize,
    log_every: usize,
    columns: usize,
) -> Result<(), Failure> {
    let Some(existing) = dir
        .ancestors()
        .map(|d| {
            if d.as_os_str().is_empty() {
                Path::new(".")
            } else {
                d
            }
        })
        .find(|d| d.exists())
    else {
        return Ok(());
    };
    let Ok(st) = rustix::fs::statvfs(existing) else {
        return Ok(());
    };
    let free = st.f_bavail.saturating_mul(st.f_frsize);
    let rows = csv_rows(steps, log_every);
    let per_row = csv_row_bytes_bound(columns);
    let estimate = rows.saturating_mul(per_row);
    if estimate <= free {
        return Ok(());
    }
    // The smallest K whose estimate fits.
    let fit_rows = (free / per_row.max(1)).max(2);
    let k = (steps as u64)
        .div_ceil(fit_rows - 1)
        .max(log_every as u64 + 1);
    Err(Failure::input(format!(
        "{what}: the time series{runs} would take up to {estimate} bytes ({rows} rows × {per_row} \
         bytes), more than the {free} bytes free on its file system; keep fewer rows with \
         --log-every {k} (or more), or write elsewhere with --out"
    )))
}

/// Counts the rows that reach the CSV writer.
struct Counted<O> {
    inner: O,
    rows: usize,
}

impl<O: coxswain::sim::StepObserver> coxswain::sim::StepObserver for Counted<O> {
    fn observe(&mut self, record: &coxswain::sim::StepRecord<'_>) -> ControlFlow<()> {
        self.rows += 1;
        self.inner.observe(record)
    }
}

/// `scenario` run with the registered scheme `name` instead of its own.
pub fn with_scheme(
    scenario: CheckedScenario,
    name: &str,
    file: &str,
) -> Result<CheckedScenario, Failure> {
    let kind = controllers::kind(name).ok_or_else(|| {
        Failure::input(format!(
            "--controller {name:?}: {}",
            controllers::scheme_rule()
        ))
    })?;
    let mut s = scenario.into_inner();
    s.set_scheme(kind);
    s.check().map_err(|problems| {
        Failure::input(scenario::ScenarioError {
            file: file.into(),
            problems,
        })
    })
}

/// What `coxswain run` is asked to do besides its directory: the row decimation and the
/// recording.
#[derive(Debug, Clone, Default)]
pub struct RunRequest<'a> {
    /// Keep every `log_every`-th row (≥ 1).
    pub log_every: usize,
    /// Record the run into this MCAP file (`--record`).
    pub record: Option<&'a Path>,
    /// Replace an existing recording (`--force`).
    pub force: bool,
}

/// `coxswain run`: runs the scenario file at `path` (with `scheme` instead of its own when
/// given) into `out`, keeping every `log_every`-th row (and recording it with `--record`),
/// and prints its summary.
pub fn run_command(
    path: &Path,
    scheme: Option<&str>,
    out: &Path,
    request: &RunRequest<'_>,
) -> Result<ExitCode, Failure> {
    let log_every = request.log_every;
    let mut scenario = scenario::load(path).map_err(Failure::input)?;
    if let Some(name) = scheme {
        scenario = with_scheme(scenario, name, &path.display().to_string())?;
    }
    if let Some(record) = request.record {
        check_target(record, request.force, RecordNames::CLI)?;
    }
    let _lock = claim_out_dir(out, "--out")?;
    let steps = scenario.sim_config().steps as u64 + 1;
    let progress = crate::progress::Progress::new("run", steps, "steps");
    let outcome = match request.record {
        None => run_to_dir(&scenario, out, log_every, progress.steps()),
        Some(record) => run_to_dir_recorded(&scenario, out, log_every, record, progress.steps()),
    };
    progress.finish();
    let outcome = outcome?;
    print_summary(&outcome)?;
    if let Some(e) = &outcome.error {
        warn_line!("error: run failed: {e}");
        warn_line!(
            "error: {}; summary.json says \"status\": \"failed\"",
            kept_rows(&out.join("timeseries.csv"), &outcome, log_every)
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// What a failed run's CSV keeps: its rows and the steps simulated.
pub fn kept_rows(csv: &Path, o: &RunOutcome, log_every: usize) -> String {
    let every = if log_every > 1 {
        format!(", logged every {log_every}")
    } else {
        String::new()
    };
    format!(
        "{} keeps the {} before the fault ({} simulated{every})",
        csv.display(),
        crate::scenario::problem::plural(o.rows, "finite row"),
        crate::scenario::problem::plural(o.steps, "step")
    )
}

/// Runs `scenario` writing `DIR/timeseries.csv` (every `log_every`-th row) and
/// `DIR/summary.json`, both atomically; `extra` sees every step too (a trace collector, a
/// progress bar, or [`coxswain::sim::Discard`]).
pub fn run_to_dir<O: coxswain::sim::StepObserver>(
    scenario: &CheckedScenario,
    out: &Path,
    log_every: usize,
    extra: O,
) -> Result<RunOutcome, Failure> {
    let mut controller = crate::assemble::controller(scenario).map_err(Failure::input)?;
    with_controller!(&mut controller, |c| run_to_dir_with(
        scenario, c, None, out, log_every, extra
    ))
}

/// [`run_to_dir`], recording the logged rows into the MCAP file `record` (checked by
/// [`check_target`]) too, placed when the run's other files are.
pub fn run_to_dir_recorded<O: coxswain::sim::StepObserver>(
    scenario: &CheckedScenario,
    out: &Path,
    log_every: usize,
    record: &Path,
    extra: O,
) -> Result<RunOutcome, Failure> {
    let mut controller = crate::assemble::controller(scenario).map_err(Failure::input)?;
    let schema = runner::log_schema(scenario, &controller);
    let topics = RunTopics {
        label: None,
        scenario,
        schema,
        log_every,
    };
    let (recording, recorders) =
        Recording::create(record, vec![topics]).map_err(Failure::runtime)?;
    let mut recorder = recorders.into_iter().next().expect("one run, one recorder");
    let outcome = with_controller!(&mut controller, |c| run_to_dir_rows(
        scenario,
        c,
        None,
        out,
        log_every,
        extra,
        &mut recorder
    ))?;
    recorder.finish();
    recording.finish().map_err(Failure::runtime)?;
    Ok(outcome)
}

/// [`run_to_dir`] with `controller` instead of the scenario's own: the CSV's columns are the
/// controller's ([`coxswain::log::LogSchema::for_controller`]), and `name`, when given, is the
/// `controller` of `summary.json` and the run's label (otherwise the scenario's scheme's).
pub fn run_to_dir_with<C: Controller + ?Sized, O: coxswain::sim::StepObserver>(
    scenario: &CheckedScenario,
    controller: &mut C,
    name: Option<&str>,
    out: &Path,
    log_every: usize,
    extra: O,
) -> Result<RunOutcome, Failure> {
    run_to_dir_rows(scenario, controller, name, out, log_every, extra, ())
}

/// [`run_to_dir_with`], handing each logged row to `rows` too: the row the CSV writes,
/// computed once for both ([`CsvRows`]).
pub fn run_to_dir_rows<C: Controller + ?Sized, O: coxswain::sim::StepObserver, R: RowObserver>(
    scenario: &CheckedScenario,
    controller: &mut C,
    name: Option<&str>,
    out: &Path,
    log_every: usize,
    extra: O,
    rows: R,
) -> Result<RunOutcome, Failure> {
    let csv_path = out.join("timeseries.csv");
    let schema = runner::log_schema(scenario, controller);
    check_free_space(
        &csv_path,
        scenario.sim_config().steps,
        log_every,
        schema.len(),
    )?;
    let (pending_csv, csv) = open_csv(&csv_path, schema).map_err(Failure::input_chain)?;
    let mut csv = coxswain::sim::Decimate {
        every: log_every,
        inner: Counted {
            inner: CsvRows { csv, rows },
            rows: 0,
        },
    };
    let mut outcome =
        runner::execute_with(scenario, controller, (&mut csv, extra)).map_err(Failure::input)?;
    outcome.rows = csv.inner.rows;
    if let Some(name) = name {
        outcome.scheme = name.to_owned();
        outcome.label = name.to_owned();
    }
    if outcome.interrupted {
        return Err(Failure::interrupted());
    }
    csv.inner
        .inner
        .csv
        .finish()
        .with_context(|| format!("cannot write {}", csv_path.display()))
        .map_err(Failure::runtime)?;
    for warning in outcome.warnings() {
        warn_line!("warning: {}: {warning}", scenario.name);
    }
    let summary = summary_json(&outcome, scenario.duration, scenario.step);
    write_atomic_unsynced(&out.join("summary.json"), &to_pretty(&summary))
        .map_err(Failure::runtime)?;
    pending_csv.commit().map_err(Failure::runtime)?;
    Ok(outcome)
}

/// A metric with its unit (four significant digits), or `none` when it is undefined.
fn fmt_opt(v: Option<f64>, unit: &str, none: &str) -> String {
    match v {
        Some(_) => format!("{} {unit}", crate::output::format_significant(v)),
        None => none.into(),
    }
}

/// Prints the one-screen summary of a run (a closed pipe stops it: [`Failure::closed_pipe`]).
pub fn print_summary(o: &RunOutcome) -> Result<(), Failure> {
    let m = &o.metrics;
    say!(
        "{} with {}: {} ({} steps)",
        o.scenario,
        o.label,
        o.status(),
        o.steps
    );
    let row = |label: &str, a: String, b: String| {
        crate::failure::write_stdout(format_args!("  {label:<24}{a:<20}{b}\n"))
    };
    if let (Some(rms), Some(max)) = (m.rms_y_e, m.max_abs_y_e) {
        // Path following (BOATS §4) is scored on the route's errors, not on the tracking
        // task's z_e, θ_e (whose point at rest means nothing here).
        let one = |label: &str, a: String| {
            crate::failure::write_stdout(format_args!("  {label:<24}{a}\n"))
        };
        one("", "route".into())?;
        one("RMS of y_e", fmt_opt(Some(rms), "m", "—"))?;
        one("max |y_e|", fmt_opt(Some(max), "m", "—"))?;
        one(
            "waypoints reached",
            m.waypoints_reached
                .map_or_else(|| "—".to_owned(), |w| format!("{w:.0}")),
        )?;
        one("last waypoint at", fmt_opt(m.time_last_waypoint, "s", "—"))?;
        one(
            "time per leg",
            format!(
                "mean {}, max {}",
                fmt_opt(m.mean_time_per_leg, "s", "—"),
                fmt_opt(m.max_time_per_leg, "s", "—")
            ),
        )?;
        return print_inputs(m);
    }
    row("", "z_e".into(), "theta_e".into())?;
    row(
        "IAE",
        fmt_opt(Some(m.iae_z_e), "m·s", "—"),
        fmt_opt(Some(m.iae_theta_e), "rad·s", "—"),
    )?;
    row(
        "steady-state max |e|",
        fmt_opt(m.ss_max_abs_z_e, "m", "—"),
        fmt_opt(m.ss_max_abs_theta_e, "rad", "—"),
    )?;
    row(
        "settling time",
        fmt_opt(m.settling_time_z_e, "s", "never"),
        fmt_opt(m.settling_time_theta_e, "s", "never"),
    )?;
    print_inputs(m)
}

/// The summary's rows of the inputs: the estimation error and the inputs' size.
fn print_inputs(m: &coxswain::metrics::Metrics) -> Result<(), Failure> {
    let row = |label: &str, a: String, b: String| {
        crate::failure::write_stdout(format_args!("  {label:<24}{a:<20}{b}\n"))
    };
    row("", "surge".into(), "yaw".into())?;
    row(
        "RMS of D - D_hat",
        fmt_opt(m.rms_D_u_error, "N", "—"),
        fmt_opt(m.rms_D_r_error, "N·m", "—"),
    )?;
    row(
        "max |tau|",
        fmt_opt(Some(m.max_abs_tau_u), "N", "—"),
        fmt_opt(Some(m.max_abs_tau_r), "N·m", "—"),
    )?;
    row(
        "integral of |tau| dt",
        fmt_opt(Some(m.int_abs_tau_u), "N·s", "—"),
        fmt_opt(Some(m.int_abs_tau_r), "N·m·s", "—"),
    )?;
    Ok(())
}

//! One run into a directory: `coxswain run`, and what `reproduce` and `sweep --rerun` share
//! with it (the output directory, the scheme override, `timeseries.csv` + `summary.json`, the
//! console summary).

use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;
use coxswain::control::Controller;

use crate::failure::Failure;
use crate::output::{open_csv, summary_json, to_pretty, write_atomic};
use crate::runner::{self, RunOutcome};
use crate::scenario::{self, CheckedScenario, controllers};

/// Creates the output directory (an input error when impossible).
pub fn create_out_dir(out: &Path) -> Result<(), Failure> {
    if out.exists() && !out.is_dir() {
        return Err(Failure::input(format!(
            "--out {}: exists and is not a directory",
            out.display()
        )));
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("--out {}: cannot create the directory", out.display()))
        .map_err(Failure::input_chain)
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

/// `coxswain run`: runs the scenario file at `path` (with `scheme` instead of its own when
/// given) into `out`, keeping every `log_every`-th row, and prints its summary.
pub fn run_command(
    path: &Path,
    scheme: Option<&str>,
    out: &Path,
    log_every: usize,
) -> Result<ExitCode, Failure> {
    let mut scenario = scenario::load(path).map_err(Failure::input)?;
    if let Some(name) = scheme {
        scenario = with_scheme(scenario, name, &path.display().to_string())?;
    }
    create_out_dir(out)?;
    let outcome = run_to_dir(&scenario, out, log_every, coxswain::sim::Discard)?;
    print_summary(&outcome);
    if let Some(e) = &outcome.error {
        eprintln!("error: run failed: {e}");
        eprintln!(
            "error: {} keeps the {} before the fault; summary.json says \"status\": \"failed\"",
            out.join("timeseries.csv").display(),
            crate::scenario::problem::plural(outcome.rows, "finite row")
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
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
    let mut controller = scenario
        .controller
        .params()
        .build(scenario.sim_config().step)
        .map_err(Failure::input)?;
    run_to_dir_with(scenario, &mut controller, None, out, log_every, extra)
}

/// [`run_to_dir`] with `controller` instead of the scenario's own: the CSV's columns are the
/// controller's ([`coxswain::log::LogSchema::for_controller`]), and `name`, when given, is the
/// `controller` of `summary.json` and the run's label (otherwise the scenario's scheme's).
pub fn run_to_dir_with<O: coxswain::sim::StepObserver>(
    scenario: &CheckedScenario,
    controller: &mut dyn Controller,
    name: Option<&str>,
    out: &Path,
    log_every: usize,
    extra: O,
) -> Result<RunOutcome, Failure> {
    let csv_path = out.join("timeseries.csv");
    let schema = coxswain::log::LogSchema::for_controller(controller);
    let (pending_csv, csv) = open_csv(&csv_path, schema).map_err(Failure::input_chain)?;
    let mut csv = coxswain::sim::Decimate {
        every: log_every,
        inner: csv,
    };
    let mut outcome =
        runner::execute_with(scenario, controller, (&mut csv, extra)).map_err(Failure::input)?;
    if let Some(name) = name {
        outcome.scheme = name.to_owned();
        outcome.label = name.to_owned();
    }
    if outcome.interrupted {
        return Err(Failure::interrupted());
    }
    csv.inner
        .finish()
        .with_context(|| format!("cannot write {}", csv_path.display()))
        .map_err(Failure::runtime)?;
    for warning in outcome.warnings() {
        eprintln!("warning: {}: {warning}", scenario.name);
    }
    let summary = summary_json(&outcome, scenario.duration, scenario.step);
    write_atomic(&out.join("summary.json"), &to_pretty(&summary)).map_err(Failure::runtime)?;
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

/// Prints the one-screen summary of a run.
pub fn print_summary(o: &RunOutcome) {
    let m = &o.metrics;
    println!(
        "{} with {}: {} ({} steps)",
        o.scenario,
        o.label,
        o.status(),
        o.steps()
    );
    let row = |label: &str, a: String, b: String| println!("  {label:<24}{a:<20}{b}");
    row("", "z_e".into(), "theta_e".into());
    row(
        "IAE",
        fmt_opt(Some(m.iae_z_e), "m·s", "—"),
        fmt_opt(Some(m.iae_theta_e), "rad·s", "—"),
    );
    row(
        "steady-state max |e|",
        fmt_opt(m.ss_max_abs_z_e, "m", "—"),
        fmt_opt(m.ss_max_abs_theta_e, "rad", "—"),
    );
    row(
        "settling time",
        fmt_opt(m.settling_time_z_e, "s", "never"),
        fmt_opt(m.settling_time_theta_e, "s", "never"),
    );
    row("", "surge".into(), "yaw".into());
    row(
        "RMS of D - D_hat",
        fmt_opt(m.rms_D_u_error, "N", "—"),
        fmt_opt(m.rms_D_r_error, "N·m", "—"),
    );
    row(
        "max |tau|",
        fmt_opt(Some(m.max_abs_tau_u), "N", "—"),
        fmt_opt(Some(m.max_abs_tau_r), "N·m", "—"),
    );
    row(
        "integral of |tau| dt",
        fmt_opt(Some(m.int_abs_tau_u), "N·s", "—"),
        fmt_opt(Some(m.int_abs_tau_r), "N·m·s", "—"),
    );
}

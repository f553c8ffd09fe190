//! `coxswain compare`: one scenario under N ≥ 1 controllers, run in parallel, each writing
//! what `coxswain run` writes into its own folder; then the figures of all runs together, one
//! metrics table (`metrics.md`, `metrics.json`, the terminal) and `report.html`.
//!
//! [`compare`] is the library entry point: an [`Entry`] is a registered scheme, a controller
//! file layered on the scenario's `[controller]`, or any
//! [`Controller`](coxswain::control::Controller) a caller builds.
//! `coxswain reproduce` is two comparisons (Case 1 and Case 2, FT-ORDCL against FT-NN) plus the
//! paper's claims.

mod entry;
#[cfg(test)]
mod layout_tests;
pub mod report;
pub mod table;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use rayon::prelude::*;

use crate::failure::Failure;
use crate::figures::FigureInfo;
use crate::output::{to_pretty, write_atomic};
use crate::progress::Progress;
use crate::rundir::{
    check_free_space_for, claim_out_dir, create_out_dir_named, kept_rows, run_to_dir_with,
};
use crate::runner::{self, RunOutcome};
use crate::scenario::controllers::{BuiltController, with_controller};
use crate::scenario::{self, CheckedScenario};
use crate::trace::{Trace, TraceCollector};
use crate::{say, signals, warn_line};

use crate::figures::{
    FigureArgs, FigureRun, FigureWidth, Naming, render_runs_steady, steady_window_stems,
};
use entry::Source;
pub use entry::{ControllerFactory, Entry, label_problems, label_problems_named};
use table::MetricsTable;

/// How a comparison names its figures.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FigureNames {
    /// Stems `paths`, `errors`, `D_u`, `D_r`, `weights`, `inputs`, `velocities`.
    Plain,
    /// The paper's: `fig{NN}-case{case}-…`, the first six numbered from `first_number`, the
    /// body velocities `velocity_number` (as `coxswain reproduce` writes them).
    Paper {
        /// The case (1 or 2).
        case: u32,
        /// The number of the paths figure; the next five follow it.
        first_number: u32,
        /// The number of the body-velocity figure.
        velocity_number: u32,
    },
}

impl FigureNames {
    fn naming(&self, scenario: &str) -> Naming {
        match *self {
            FigureNames::Plain => Naming::Plain {
                subject: Some(scenario.to_string()),
            },
            FigureNames::Paper {
                case,
                first_number,
                velocity_number,
            } => Naming::Paper {
                case,
                first_number,
                velocity_number,
            },
        }
    }
}

/// The scenario file of a comparison, for its report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioSource {
    /// The file, as named on the command line.
    pub file: String,
    /// Its text.
    pub text: String,
}

/// What a comparison writes besides the runs, and how.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// Keep every `log_every`-th row of each `timeseries.csv` (≥ 1; the metrics and figures
    /// still use every step).
    pub log_every: usize,
    /// Each run's folder is `OUT/<dir_prefix><label>` (`reproduce`: `case1-`).
    pub dir_prefix: String,
    /// How the figures in `OUT/figures/` are named.
    pub figures: FigureNames,
    /// Whether to write `metrics.md`, `metrics.tex`, `metrics.json` and `report.html`
    /// (`reproduce` writes its own).
    pub summary_files: bool,
    /// The scenario file, shown in the report.
    pub source: Option<ScenarioSource>,
    /// The progress to advance by the runs' steps, the figures and the report ([`work`];
    /// hidden when `None`).
    pub progress: Option<Progress>,
    /// The figures' width (`None`: each its default, 3.5 or 7 in).
    pub figure_width: Option<FigureWidth>,
    /// How errors name the arguments: `--controllers`, `--log-every` and `--out` by
    /// default; another front end passes its own (Python: `controllers`, `log_every`, `out`).
    pub names: ArgNames,
}

/// The names bad-input messages give a comparison's arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArgNames {
    /// The list of controllers.
    pub controllers: &'static str,
    /// The row decimation.
    pub log_every: &'static str,
    /// The output directory.
    pub out: &'static str,
}

impl ArgNames {
    /// The command line's flags.
    pub const CLI: Self = Self {
        controllers: entry::CLI_CONTROLLERS,
        log_every: "--log-every",
        out: "--out",
    };
}

impl Default for CompareOptions {
    /// Every row, plain figure names, every file, no progress bar.
    fn default() -> Self {
        Self {
            log_every: 1,
            dir_prefix: String::new(),
            figures: FigureNames::Plain,
            summary_files: true,
            source: None,
            progress: None,
            figure_width: None,
            names: ArgNames::CLI,
        }
    }
}

/// One run of a comparison.
pub struct ComparedRun {
    /// The entry's label.
    pub label: String,
    /// The scenario as run (with the entry's controller for a scheme or a controller file).
    pub scenario: CheckedScenario,
    /// The controller's resolved parameters as TOML (`None` for a custom controller without a
    /// description).
    pub parameters: Option<String>,
    /// What the run did.
    pub outcome: RunOutcome,
    /// Every step's logged signals.
    pub trace: Trace,
    /// The folder holding its `timeseries.csv` and `summary.json`.
    pub dir: PathBuf,
    /// FT-ORDCL's and FT-NN's weights `[Ŵ_u, Ŵ_r]` at the run's end (`None` for any other
    /// controller): what Theorem 1's certificate takes for the ideal weights.
    pub final_weights: Option<[Vec<f64>; 2]>,
}

/// A finished comparison.
pub struct Comparison {
    /// The scenario's name.
    pub scenario: String,
    /// The runs, in the entries' order.
    pub runs: Vec<ComparedRun>,
    /// The figures written, in display order.
    pub figures: Vec<FigureInfo>,
    /// What the figures leave out and why (e.g. the steady-state figures of runs that all
    /// failed before the steady-state window), one sentence each, for the report.
    pub figure_notes: Vec<String>,
    /// Wall time of the runs (s).
    pub simulation_seconds: f64,
}

impl Comparison {
    /// The metrics table: every metric, a column per run in order.
    pub fn table(&self) -> MetricsTable {
        let metrics: Vec<_> = self.runs.iter().map(|r| &r.outcome.metrics).collect();
        let labels = self.runs.iter().map(|r| r.label.clone()).collect();
        MetricsTable::new(&self.scenario, labels, &metrics)
    }

    /// The runs that failed.
    pub fn failed(&self) -> impl Iterator<Item = &ComparedRun> {
        self.runs.iter().filter(|r| r.outcome.error.is_some())
    }
}

/// A run ready to go: every controller is built before anything is written.
struct Prepared {
    label: String,
    scenario: CheckedScenario,
    controller: BuiltController,
    parameters: Option<String>,
    custom: bool,
}

/// The work units of a comparison of `runs` runs of `steps` steps, its figures and, with
/// `report`, its report ([`Progress`]).
pub fn work(runs: usize, steps: usize, report: bool) -> u64 {
    runs as u64 * (steps as u64 + 1)
        + crate::figures::figure_kinds() as u64 * crate::progress::FIGURE_WORK
        + if report {
            crate::progress::REPORT_WORK
        } else {
            0
        }
}

/// Runs `scenario` under every entry, in parallel, into `out`: `OUT/<prefix><label>/` with
/// `timeseries.csv` and `summary.json` (what `coxswain run` writes), `OUT/figures/`, and,
/// with [`CompareOptions::summary_files`], `metrics.md`, `metrics.json` and `report.html`.
///
/// Bad input (no entries, a bad or repeated label, a controller that cannot be built) is an
/// error before anything is written. A failed run is not an error: its files are written
/// and its outcome says so ([`Comparison::failed`]).
pub fn compare(
    scenario: &CheckedScenario,
    entries: Vec<Entry>,
    out: &Path,
    options: &CompareOptions,
) -> Result<Comparison, Failure> {
    let names = options.names;
    let mut problems = label_problems_named(entries.iter().map(Entry::label), names.controllers);
    if entries.is_empty() {
        problems.push(format!("{}: no controllers to compare", names.controllers));
    }
    if options.log_every == 0 {
        problems.push(format!("{}: must be at least 1", names.log_every));
    }
    let mut prepared = Vec::with_capacity(entries.len());
    for entry in entries {
        match prepare(scenario, entry) {
            Ok(p) => prepared.push(p),
            Err(e) => problems.push(format!("{e:#}")),
        }
    }
    if !problems.is_empty() {
        return Err(Failure::input(problems.join("\n")));
    }
    // Every run's time series on the one file system, checked before any directory is made.
    let columns: usize = prepared
        .iter()
        .map(|p| runner::log_schema(&p.scenario, &p.controller).len())
        .sum();
    let steps = prepared
        .iter()
        .map(|p| p.scenario.sim_config().steps)
        .max()
        .unwrap_or(0);
    check_free_space_for(
        &format!("{} {}", names.out, out.display()),
        &format!(" of {} runs", prepared.len()),
        out,
        steps,
        options.log_every,
        columns,
    )?;
    // The directories this comparison makes, removed again if a failure leaves them empty.
    let mut made = MadeDirs::default();
    made.note(out);
    for p in &prepared {
        made.note(&out.join(format!("{}{}", options.dir_prefix, p.label)));
    }
    made.note(&out.join("figures"));
    create_out_dir_named(out, names.out)?;
    let started = Instant::now();
    let progress = options.progress.clone().unwrap_or_else(Progress::hidden);
    let runs: Vec<Result<ComparedRun, Failure>> = prepared
        .into_par_iter()
        .map(|p| run_one(p, out, options, &progress))
        .collect();
    if signals::stop_requested() {
        // Every run has stopped: say what the finished ones kept.
        return Err(Failure::interrupted());
    }
    let runs = runs.into_iter().collect::<Result<Vec<_>, _>>()?;
    let simulation_seconds = started.elapsed().as_secs_f64();

    let figures_dir = out.join("figures");
    create_out_dir_named(&figures_dir, names.out)?;
    let figure_runs: Vec<FigureRun<'_>> = runs
        .iter()
        .map(|r| FigureRun {
            label: &r.label,
            trace: &r.trace,
        })
        .collect();
    let naming = options.figures.naming(&scenario.name);
    // A run reached the steady-state window when it scored a step of it.
    let reached = runs
        .iter()
        .any(|r| r.outcome.metrics.ss_max_abs_z_e.is_some());
    let mut figure_notes = Vec::new();
    if !reached {
        let window = &scenario.metrics;
        figure_notes.push(format!(
            "{}: the whole run only, without the panels of the steady-state window (the last \
             {} s): every run failed before it began at t = {} s.",
            steady_window_stems(&naming).join(", "),
            window.steady_window,
            (scenario.duration - window.steady_window).max(0.0)
        ));
    }
    let figures = render_runs_steady(
        &figure_runs,
        &figures_dir,
        &naming,
        options.figure_width,
        reached,
        &|| progress.inc(crate::progress::FIGURE_WORK),
    )
    .context("cannot render the figures")
    .map_err(Failure::runtime)?;
    let comparison = Comparison {
        scenario: scenario.name.clone(),
        runs,
        figures,
        figure_notes,
        simulation_seconds,
    };
    if options.summary_files {
        let table = comparison.table();
        write_atomic(&out.join("metrics.md"), table.markdown().as_bytes())
            .map_err(Failure::runtime)?;
        write_atomic(&out.join("metrics.tex"), table.latex().as_bytes())
            .map_err(Failure::runtime)?;
        write_atomic(&out.join("metrics.json"), &to_pretty(&table.json()))
            .map_err(Failure::runtime)?;
        report::write_compare_report(
            &comparison,
            options.source.as_ref(),
            &out.join("report.html"),
        )
        .context("cannot write report.html")
        .map_err(Failure::runtime)?;
        progress.inc(crate::progress::REPORT_WORK);
    }
    Ok(comparison)
}

/// Directories a comparison creates: those that did not exist before it, removed (in the
/// reverse order) when they are empty at the end, so that a comparison refused or failed
/// part-way leaves no empty `OUT/<label>/` behind. A directory with any file in it stays.
#[derive(Default)]
struct MadeDirs(Vec<PathBuf>);

impl MadeDirs {
    fn note(&mut self, dir: &Path) {
        if !dir.exists() {
            self.0.push(dir.to_path_buf());
        }
    }
}

impl Drop for MadeDirs {
    fn drop(&mut self) {
        for dir in self.0.iter().rev() {
            // `remove_dir` removes only an empty directory.
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// Builds the entry's controller (a problem line when it cannot be built).
fn prepare(scenario: &CheckedScenario, entry: Entry) -> anyhow::Result<Prepared> {
    let label = entry.label;
    match entry.source {
        Source::Scenario(s) => {
            let step = s.sim_config().step;
            match s.controller.params().build(step) {
                Ok(controller) => Ok(Prepared {
                    parameters: Some(s.controller_toml()),
                    label,
                    scenario: *s,
                    controller,
                    custom: false,
                }),
                Err(e) => Err(anyhow::anyhow!("{label}: {e}")),
            }
        }
        Source::Custom { build, parameters } => match build(scenario) {
            Ok(controller) => Ok(Prepared {
                label,
                scenario: scenario.clone(),
                controller: controller.into(),
                parameters,
                custom: true,
            }),
            Err(e) => Err(anyhow::anyhow!(
                "{label}: cannot build the controller: {e:#}"
            )),
        },
    }
}

fn run_one(
    mut p: Prepared,
    out: &Path,
    options: &CompareOptions,
    progress: &Progress,
) -> Result<ComparedRun, Failure> {
    let dir = out.join(format!("{}{}", options.dir_prefix, p.label));
    create_out_dir_named(&dir, options.names.out)?;
    let schema = runner::log_schema(&p.scenario, &p.controller);
    let mut trace = Trace::for_schema(p.scenario.name.clone(), p.label.clone(), &schema);
    let collector = TraceCollector::new(&mut trace, schema);
    let name = p.custom.then_some(p.label.as_str());
    let outcome = with_controller!(&mut p.controller, |c| run_to_dir_with(
        &p.scenario,
        c,
        name,
        &dir,
        options.log_every,
        (collector, progress.steps()),
    ))?;
    if let Some(a) = &p.scenario.actuator {
        trace.set_input_limits([(a.tau_u_min, a.tau_u_max), (-a.tau_r_max, a.tau_r_max)]);
    }
    if let Some(w) = &p.scenario.waves {
        trace.set_wave_spec(w.spec());
    }
    if let (Some(_), Some((t, _))) = (&outcome.error, outcome.last) {
        trace.set_failed_at(t);
    }
    let final_weights = match &p.controller {
        BuiltController::FtOrdcl(c) => Some([c.weights_u().collect(), c.weights_r().collect()]),
        BuiltController::Other(_) => None,
    };
    Ok(ComparedRun {
        label: p.label,
        scenario: p.scenario,
        parameters: p.parameters,
        outcome,
        trace,
        dir,
        final_weights,
    })
}

/// `--controllers`' help, with the registry's schemes (so that it cannot drift from them).
fn controllers_help() -> String {
    let schemes: Vec<&str> = crate::scenario::controllers::CONTROLLERS
        .iter()
        .map(|k| k.scheme)
        .collect();
    format!(
        "The controllers, comma-separated, in column order: registered schemes ({}) or \
         LABEL=FILE.toml (a controller file: the keys of a controller table at its top level, \
         applied on top of the scenario's)",
        schemes.join(", ")
    )
}

/// The arguments of `coxswain compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// The controllers, comma-separated, in column order: registered schemes or LABEL=FILE.toml
    /// (a controller file: the keys of a controller table at its top level, applied on top of
    /// the scenario's). The help lists the schemes from the registry.
    #[arg(long, required = true, value_delimiter = ',', help = controllers_help())]
    pub controllers: Vec<String>,
    /// Output directory (created if missing).
    #[arg(long, default_value = "compare")]
    pub out: PathBuf,
    /// Keep every K-th row of each time series (metrics and figures still use every step).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub log_every: u64,
    /// The figures' width (`--figure-width`).
    #[command(flatten)]
    pub figures: FigureArgs,
    /// Also compute Theorem 1's certificate of every entry (FT-ORDCL and FT-NN only): printed
    /// after the table and written to certificate.json.
    #[arg(long)]
    pub certificate: bool,
}

/// `coxswain compare`: checks the scenario and every entry (all problems at once, nothing
/// written on bad input), runs the comparison, prints the metrics table and a summary line.
/// Exit code 1 when a run failed.
pub fn compare_command(args: &CompareArgs) -> Result<ExitCode, Failure> {
    let started = Instant::now();
    let file = args.scenario.display().to_string();
    let text =
        crate::bounded::read_text(&args.scenario, crate::bounded::TOML_LIMIT, "scenario file").ok();
    let scenario = scenario::load(&args.scenario).map_err(Failure::input)?;
    let mut problems = Vec::new();
    let mut entries = Vec::new();
    for spec in &args.controllers {
        match Entry::parse(spec, &scenario, &file) {
            Ok(e) => entries.push(e),
            Err(f) => problems.push(f.message),
        }
    }
    if args.controllers.is_empty() {
        problems.push("--controllers: no controllers to compare".into());
    }
    // The labels of every item, parsed or not, so that all problems are reported at once.
    let labels = args
        .controllers
        .iter()
        .map(|spec| {
            spec.split_once('=')
                .map_or(spec.as_str(), |(l, _)| l)
                .trim()
        })
        .filter(|l| !l.is_empty());
    problems.extend(label_problems(labels));
    if args.certificate {
        problems.extend(entries.iter().filter(|e| !e.has_certificate()).map(|e| {
            format!(
                "--certificate: the controller {:?} has no certificate: Theorem 1 covers \
                 FT-ORDCL and FT-NN only (leave the flag out, or compare those schemes)",
                e.label()
            )
        }));
    }
    if !problems.is_empty() {
        return Err(Failure::input(problems.join("\n")));
    }
    let _lock = claim_out_dir(&args.out, "--out")?;
    let total = work(entries.len(), scenario.sim_config().steps, true);
    let bar = Progress::new("compare", total, "");
    let options = CompareOptions {
        log_every: args.log_every as usize,
        source: text.map(|text| ScenarioSource {
            file: file.clone(),
            text,
        }),
        progress: Some(bar.clone()),
        figure_width: args.figures.figure_width,
        ..CompareOptions::default()
    };
    let result = compare(&scenario, entries, &args.out, &options);
    bar.finish();
    let c = result?;
    say!("{}", c.table().markdown());
    let failed: Vec<&ComparedRun> = c.failed().collect();
    for r in &failed {
        if let Some(e) = &r.outcome.error {
            warn_line!("error: {} with {}: run failed: {e}", c.scenario, r.label);
            warn_line!(
                "error: {}",
                kept_rows(&r.dir.join("timeseries.csv"), &r.outcome, options.log_every)
            );
        }
    }
    for note in &c.figure_notes {
        warn_line!("note: {note}");
    }
    if args.certificate {
        certificate_section(&c, &args.out)?;
    }
    say!(
        "compared {} controllers on {}: {} completed, {} failed; wrote {} ({} runs in {:.0} ms, \
         everything in {:.0} ms)",
        c.runs.len(),
        c.scenario,
        c.runs.len() - failed.len(),
        failed.len(),
        args.out.display(),
        c.runs.len(),
        c.simulation_seconds * 1e3,
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `compare --certificate`: every run's certificate (Theorem 1, SPEC §13), printed and
/// written to `OUT/certificate.json` (`{label: certificate}`, the form of `reproduce`'s
/// `metrics.json` `theory.case{N}.<scheme>.certificate`).
fn certificate_section(c: &Comparison, out: &std::path::Path) -> Result<(), Failure> {
    use crate::output::format_significant as fmt;
    let mut json = serde_json::Map::new();
    say!("## Certificate (Theorem 1)\n");
    for r in &c.runs {
        let Some(run) = crate::theory::certificate::certify(&r.scenario, r.final_weights.as_ref())
            .map_err(Failure::runtime)?
        else {
            continue;
        };
        let cert = &run.certificate;
        let failures: Vec<&str> = cert.failures().map(|t| t.symbol).collect();
        say!(
            "- {}: a = {}, h = {}, b = {}; ϖ = {} (limit {}); {}",
            r.label,
            fmt(Some(cert.a)),
            fmt(Some(cert.h)),
            fmt(Some(cert.b)),
            fmt(Some(cert.bounds.phi_max[0])),
            fmt(Some(cert.phi_limit[0])),
            match &cert.bound {
                Some(b) if failures.is_empty() => format!(
                    "the premises hold: V ≤ {} within T = {} s",
                    fmt(Some(b.residual)),
                    fmt(b.settling_time)
                ),
                _ => format!("premise fails: {} ≤ 0", failures.join(", ")),
            }
        );
        json.insert(
            r.label.clone(),
            crate::theory::section::certificate_json(&run),
        );
    }
    crate::output::write_atomic(
        &out.join("certificate.json"),
        &crate::output::to_pretty(&serde_json::Value::Object(json)),
    )
    .map_err(Failure::runtime)
}

//! One scenario under N ≥ 1 controllers, run in parallel, each writing what a single run
//! writes into its own folder, and one metrics table (`metrics.md`, `metrics.tex`,
//! `metrics.json`).
//!
//! [`compare`] is the library entry point: an [`Entry`] is a registered scheme, a controller
//! file layered on the scenario's `[controller]`, or any
//! [`Controller`](coxswain::control::Controller) a caller builds.

mod entry;
pub mod table;

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::failure::Failure;
use crate::output::{to_pretty, write_atomic};
use crate::progress::Progress;
use crate::record::file::{RecordNames, Recording, RunTopics, check_target};
use crate::record::observer::RunRecorder;
use crate::rundir::{check_free_space_for, create_out_dir_named, run_to_dir_rows, run_to_dir_with};
use crate::runner::{self, RunOutcome};
use crate::scenario::CheckedScenario;
use crate::scenario::controllers::{BuiltController, with_controller};
use crate::stop;
use crate::trace::{Trace, TraceCollector};
use entry::Source;
pub use entry::{CLI_CONTROLLERS, ControllerFactory, Entry, label_problems, label_problems_named};
use table::MetricsTable;

/// What a comparison writes besides the runs, and how.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// Keep every `log_every`-th row of each `timeseries.csv` (≥ 1; the metrics and figures
    /// still use every step).
    pub log_every: usize,
    /// Each run's folder is `OUT/<dir_prefix><label>` (`reproduce`: `case1-`).
    pub dir_prefix: String,
    /// Whether to write `metrics.md`, `metrics.tex` and `metrics.json` (`reproduce` writes
    /// its own).
    pub summary_files: bool,
    /// The progress to advance by the runs' steps (hidden when `None`).
    pub progress: Option<Progress>,
    /// How errors name the arguments: `--controllers`, `--log-every` and `--out` by
    /// default; another front end passes its own (Python: `controllers`, `log_every`, `out`).
    pub names: ArgNames,
    /// Record every run into this one MCAP file, each run's topics under `/<label>/`
    /// (docs/foxglove.md).
    pub record: Option<PathBuf>,
    /// Replace an existing recording.
    pub force: bool,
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
    /// The recording and what replaces an existing one.
    pub record: RecordNames,
}

impl ArgNames {
    /// The command line's flags.
    pub const CLI: Self = Self {
        controllers: entry::CLI_CONTROLLERS,
        log_every: "--log-every",
        out: "--out",
        record: RecordNames::CLI,
    };
}

impl Default for CompareOptions {
    /// Every row, every file, no progress.
    fn default() -> Self {
        Self {
            log_every: 1,
            dir_prefix: String::new(),
            summary_files: true,
            progress: None,
            names: ArgNames::CLI,
            record: None,
            force: false,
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

/// Runs `scenario` under every entry, in parallel, into `out`: `OUT/<prefix><label>/` with
/// `timeseries.csv` and `summary.json` (what a single run writes) and, with
/// [`CompareOptions::summary_files`], `metrics.md`, `metrics.tex` and `metrics.json`. The
/// figures and the report are a front end's, drawn from the returned [`Comparison`]'s traces.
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
    if let Some(record) = &options.record
        && let Err(f) = check_target(record, options.force, names.record)
    {
        problems.push(f.message);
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
    create_out_dir_named(out, names.out)?;
    let started = Instant::now();
    let progress = options.progress.clone().unwrap_or_else(Progress::hidden);
    let (recording, recorders) = match &options.record {
        Some(path) => {
            let topics = prepared
                .iter()
                .map(|p| RunTopics {
                    label: Some(&p.label),
                    scenario: &p.scenario,
                    schema: runner::log_schema(&p.scenario, &p.controller),
                    log_every: options.log_every,
                })
                .collect();
            let (recording, recorders) =
                Recording::create(path, topics).map_err(Failure::runtime)?;
            (Some(recording), recorders.into_iter().map(Some).collect())
        }
        None => (None, prepared.iter().map(|_| None).collect::<Vec<_>>()),
    };
    let runs: Vec<Result<ComparedRun, Failure>> = prepared
        .into_par_iter()
        .zip(recorders)
        .map(|(p, recorder)| run_one(p, recorder, out, options, &progress))
        .collect();
    if stop::stop_requested() {
        // Every run has stopped: say what the finished ones kept.
        return Err(Failure::interrupted());
    }
    let runs = runs.into_iter().collect::<Result<Vec<_>, _>>()?;
    if let Some(recording) = recording {
        recording.finish().map_err(Failure::runtime)?;
    }
    let simulation_seconds = started.elapsed().as_secs_f64();

    let comparison = Comparison {
        scenario: scenario.name.clone(),
        runs,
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
    recorder: Option<RunRecorder>,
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
    // Without a recording, the recorder is not in the loop at all.
    let outcome = match recorder {
        None => with_controller!(&mut p.controller, |c| run_to_dir_with(
            &p.scenario,
            c,
            name,
            &dir,
            options.log_every,
            (collector, progress.steps()),
        ))?,
        Some(mut recorder) => {
            let outcome = with_controller!(&mut p.controller, |c| run_to_dir_rows(
                &p.scenario,
                c,
                name,
                &dir,
                options.log_every,
                (collector, progress.steps()),
                &mut recorder,
            ))?;
            recorder.finish();
            outcome
        }
    };
    if let Some(a) = &p.scenario.actuator {
        trace.set_input_limits([(a.tau_u_min, a.tau_u_max), (-a.tau_r_max, a.tau_r_max)]);
    }
    if let Some(w) = &p.scenario.waves {
        trace.set_wave_spec(w.spec());
    }
    if let Some(route) = &p.scenario.path {
        trace.set_route(route.waypoints.clone());
    }
    let thrusters = p.scenario.thrusters.iter();
    trace.set_thruster_limits(thrusters.map(|t| (t.name, t.n_min, t.n_max)).collect());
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

//! `coxswain compare`: one scenario under N ≥ 1 controllers ([`coxswain_studies::compare`]:
//! the runs in parallel, each writing what `coxswain run` writes into its own folder, and the
//! metrics tables); then the figures of all runs together, the table on the terminal and
//! `report.html`. `coxswain reproduce` is two comparisons (Case 1 and Case 2, FT-ORDCL against
//! FT-NN) plus the paper's claims.

#[cfg(test)]
mod layout_tests;
pub mod report;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use coxswain_studies::compare::{
    CompareOptions, ComparedRun, Comparison, Entry, compare, label_problems,
};
use coxswain_studies::failure::Failure;
use coxswain_studies::output::{to_pretty, write_atomic};
use coxswain_studies::progress::Progress;
use coxswain_studies::record::file::{RecordNames, check_target};
use coxswain_studies::rundir::{claim_out_dir, create_out_dir_named, kept_rows};
use coxswain_studies::scenario::{self, CheckedScenario};
use coxswain_studies::theory::certificate::{CertificateRun, certify};
use coxswain_studies::{say, warn_line};

use crate::figures::{
    FigureArgs, FigureInfo, FigureRun, FigureWidth, Naming, render_runs_steady, steady_window_stems,
};
use crate::theory::section::certificate_json;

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

/// How the command line draws a comparison: its figures' names and width, and its report.
#[derive(Debug, Clone)]
pub struct DrawOptions {
    /// How the figures in `OUT/figures/` are named.
    pub figures: FigureNames,
    /// The figures' width (`None`: each its default, 3.5 or 7 in).
    pub figure_width: Option<FigureWidth>,
    /// Whether to write `report.html` (`reproduce` writes its own).
    pub report: bool,
    /// The scenario file, shown in the report.
    pub source: Option<ScenarioSource>,
    /// Whether to compute Theorem 1's certificate of every run (FT-ORDCL and FT-NN; any other
    /// controller has none), write `certificate.json` and give the report its section.
    pub certificate: bool,
}

impl Default for DrawOptions {
    /// Plain figure names at their default widths, and the report.
    fn default() -> Self {
        Self {
            figures: FigureNames::Plain,
            figure_width: None,
            report: true,
            source: None,
            certificate: false,
        }
    }
}

/// A comparison's figures.
#[derive(Debug, Clone, Default)]
pub struct CompareFigures {
    /// The figures written, in display order.
    pub figures: Vec<FigureInfo>,
    /// What the figures leave out and why (e.g. the steady-state figures of runs that all
    /// failed before the steady-state window), one sentence each, for the report.
    pub notes: Vec<String>,
    /// With [`DrawOptions::certificate`]: each certified run's label and certificate, in the
    /// runs' order.
    pub certificates: Vec<(String, CertificateRun)>,
}

/// The work units of a comparison of `runs` runs of `steps` steps, its figures and, with
/// `report`, its report (a [`Progress`]'s total).
pub fn work(runs: usize, steps: usize, report: bool) -> u64 {
    runs as u64 * (steps as u64 + 1)
        + crate::figures::figure_kinds() as u64 * crate::progress::FIGURE_WORK
        + if report {
            crate::progress::REPORT_WORK
        } else {
            0
        }
}

/// [`compare`], then its figures into `OUT/figures/`, with [`DrawOptions::certificate`] every
/// run's certificate (`certificate.json`), and with [`DrawOptions::report`] `report.html`;
/// `options.progress` is advanced by the figures and the report too ([`work`]).
pub fn compare_drawn(
    scenario: &CheckedScenario,
    entries: Vec<Entry>,
    out: &Path,
    options: &CompareOptions,
    draw: &DrawOptions,
) -> Result<(Comparison, CompareFigures), Failure> {
    let comparison = compare(scenario, entries, out, options)?;
    let progress = options.progress.clone().unwrap_or_else(Progress::hidden);
    let mut figures = draw_figures(
        scenario,
        &comparison,
        out,
        options.names.out,
        draw,
        &progress,
    )?;
    if draw.certificate {
        figures.certificates = certificates(&comparison, out)?;
    }
    if draw.report {
        report::write_compare_report(
            &comparison,
            &figures,
            draw.source.as_ref(),
            &out.join("report.html"),
        )
        .context("cannot write report.html")
        .map_err(Failure::runtime)?;
        progress.inc(crate::progress::REPORT_WORK);
    }
    Ok((comparison, figures))
}

/// The figures of a comparison's runs together, into `OUT/figures/`.
fn draw_figures(
    scenario: &CheckedScenario,
    comparison: &Comparison,
    out: &Path,
    out_flag: &str,
    options: &DrawOptions,
    progress: &Progress,
) -> Result<CompareFigures, Failure> {
    let runs = &comparison.runs;
    let figures_dir = out.join("figures");
    create_out_dir_named(&figures_dir, out_flag)?;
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
    Ok(CompareFigures {
        figures,
        notes: figure_notes,
        certificates: Vec::new(),
    })
}

/// `--controllers`' help, with the registry's schemes (so that it cannot drift from them).
fn controllers_help() -> String {
    let schemes: Vec<&str> = coxswain_studies::scenario::controllers::CONTROLLERS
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
    /// The recording of every run into one MCAP file (`--record`, `--force`).
    #[command(flatten)]
    pub record: crate::record::RecordArgs,
}

/// `coxswain compare`: checks the scenario and every entry (all problems at once, nothing
/// written on bad input), runs the comparison, prints the metrics table and a summary line.
/// Exit code 1 when a run failed.
pub fn compare_command(args: &CompareArgs) -> Result<ExitCode, Failure> {
    let started = Instant::now();
    let file = args.scenario.display().to_string();
    let text = coxswain_studies::bounded::read_text(
        &args.scenario,
        coxswain_studies::bounded::TOML_LIMIT,
        "scenario file",
    )
    .ok();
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
    if let Some(record) = &args.record.record
        && let Err(f) = check_target(record, args.record.force, RecordNames::CLI)
    {
        problems.push(f.message);
    }
    if !problems.is_empty() {
        return Err(Failure::input(problems.join("\n")));
    }
    let _lock = claim_out_dir(&args.out, "--out")?;
    let total = work(entries.len(), scenario.sim_config().steps, true);
    let bar = Progress::new("compare", total, "");
    let options = CompareOptions {
        log_every: args.log_every as usize,
        progress: Some(bar.clone()),
        record: args.record.record.clone(),
        force: args.record.force,
        ..CompareOptions::default()
    };
    let draw = DrawOptions {
        figure_width: args.figures.figure_width,
        source: text.map(|text| ScenarioSource {
            file: file.clone(),
            text,
        }),
        certificate: args.certificate,
        ..DrawOptions::default()
    };
    let result = compare_drawn(&scenario, entries, &args.out, &options, &draw);
    bar.finish();
    let (c, figures) = result?;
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
    for note in &figures.notes {
        warn_line!("note: {note}");
    }
    if args.certificate {
        print_certificates(&figures.certificates)?;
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

/// Every run's certificate (Theorem 1, SPEC §13), each made from its scenario with the run's
/// final weights standing for W*, written to `OUT/certificate.json` (`{label: certificate}`,
/// the form of `reproduce`'s `metrics.json` `theory.case{N}.<scheme>.certificate`).
fn certificates(c: &Comparison, out: &Path) -> Result<Vec<(String, CertificateRun)>, Failure> {
    let mut json = serde_json::Map::new();
    let mut runs = Vec::new();
    for r in &c.runs {
        let Some(run) = certify(&r.scenario, r.final_weights.as_ref()).map_err(Failure::runtime)?
        else {
            continue;
        };
        json.insert(r.label.clone(), certificate_json(&run));
        runs.push((r.label.clone(), run));
    }
    write_atomic(
        &out.join("certificate.json"),
        &to_pretty(&serde_json::Value::Object(json)),
    )
    .map_err(Failure::runtime)?;
    Ok(runs)
}

/// `compare --certificate`'s lines: each certified run's constants and verdict.
fn print_certificates(certificates: &[(String, CertificateRun)]) -> Result<(), Failure> {
    use coxswain_studies::output::format_significant as fmt;
    say!("## Certificate (Theorem 1)\n");
    for (label, run) in certificates {
        let cert = &run.certificate;
        let failures: Vec<&str> = cert.failures().map(|t| t.symbol).collect();
        say!(
            "- {}: a = {}, h = {}, b = {}; ϖ = {} (limit {}); {}",
            label,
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
    }
    Ok(())
}

//! `coxswain reproduce`: the paper's two cases with both schemes, Figures 1–16 (the paper's
//! twelve, the velocities, V(t) of Theorem 1), the metrics table (`metrics.md`,
//! `metrics.json`, the terminal), the theory's measures ([`crate::theory`]), the claims
//! ([`super::claims`]) and `report.html`.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use coxswain::metrics::METRICS;
use rayon::prelude::*;
use serde_json::{Value, json};

use super::report::{CaseSection, Claim, MetricRow, ReportInput, write_report};
use crate::compare::{CompareFigures, DrawOptions, FigureNames, compare_drawn};
use crate::figures::FigureWidth;
use crate::theory::figure::lyapunov_figure;
use crate::theory::section::{CaseTheory, ErrorMeasures};
use coxswain_studies::compare::table::{TexRow, latex_table, md_cell};
use coxswain_studies::compare::{CompareOptions, Comparison, Entry};
use coxswain_studies::failure::Failure;
use coxswain_studies::output::{format_significant as fmt, json_number, to_pretty, write_atomic};
use coxswain_studies::rundir::claim_out_dir;
use coxswain_studies::runner::RunOutcome;
use coxswain_studies::scenario;
use coxswain_studies::theory::bands::{DEFAULT_BANDS, settling};
use coxswain_studies::theory::certificate::{CertificateRun, ablation, certify};
use coxswain_studies::theory::convergence::classify;
use coxswain_studies::{say, stop, warn_line};

/// The shipped reference scenarios, embedded so that `reproduce` works from any directory.
pub const CASE_FILES: [(u32, &str, &str); 2] = [
    (
        1,
        "scenarios/case1.toml",
        include_str!("../../../../scenarios/case1.toml"),
    ),
    (
        2,
        "scenarios/case2.toml",
        include_str!("../../../../scenarios/case2.toml"),
    ),
];

/// The reproduction's schemes, in column order: FT-ORDCL against its baseline FT-NN.
pub const SCHEMES: [&str; 2] = ["ft-ordcl", "ft-nn"];

fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if b != 0.0 && (a / b).is_finite() => Some(a / b),
        _ => None,
    }
}

/// The metrics table of one case: every metric of SPEC §12, both schemes and their ratio.
pub fn metric_rows(ordcl: &RunOutcome, nn: &RunOutcome) -> Vec<MetricRow> {
    METRICS
        .iter()
        .map(|d| (d.key, d.unit, d.label))
        .map(|(key, unit, label)| MetricRow {
            key: key.to_string(),
            label: label.to_string(),
            unit: unit.to_string(),
            ordcl: ordcl.metrics.get(key),
            nn: nn.metrics.get(key),
        })
        .collect()
}

/// `metrics.md`: one table per case.
pub fn metrics_markdown(cases: &[(u32, Vec<MetricRow>)]) -> String {
    let mut s = String::from("# Metrics: FT-ORDCL vs FT-NN (SPEC §12)\n\n");
    s.push_str("Ratio = FT-ORDCL / FT-NN (below 1: FT-ORDCL is smaller).\n");
    for (case, rows) in cases {
        s.push_str(&format!(
            "\n## Case {case}\n\n| metric | unit | FT-ORDCL | FT-NN | ratio |\n|---|---|---:|---:|---:|\n"
        ));
        for r in rows {
            s.push_str(&format!(
                "| {} (`{}`) | {} | {} | {} | {} |\n",
                md_cell(&r.label),
                md_cell(&r.key),
                md_cell(&r.unit),
                fmt(r.ordcl),
                fmt(r.nn),
                fmt(ratio(r.ordcl, r.nn))
            ));
        }
    }
    s
}

/// `metrics.tex`: one booktabs table of both cases (a group of FT-ORDCL, FT-NN and ratio
/// columns per case), with siunitx numbers ([`latex_table`]).
pub fn metrics_latex(cases: &[(u32, Vec<MetricRow>)]) -> String {
    let titles: Vec<String> = cases.iter().map(|(c, _)| format!("Case {c}")).collect();
    let groups: Vec<(&str, usize)> = titles.iter().map(|t| (t.as_str(), 3)).collect();
    let mut header = vec!["metric".to_owned(), "unit".to_owned()];
    for _ in cases {
        header.extend(["FT-ORDCL", "FT-NN", "ratio"].map(String::from));
    }
    let rows: Vec<TexRow<'_>> = cases
        .first()
        .map(|(_, rows)| rows.as_slice())
        .unwrap_or_default()
        .iter()
        .enumerate()
        .map(|(i, r)| TexRow {
            label: &r.label,
            unit: &r.unit,
            values: cases
                .iter()
                .filter_map(|(_, rows)| rows.get(i))
                .flat_map(|r| [r.ordcl, r.nn, ratio(r.ordcl, r.nn)])
                .collect(),
        })
        .collect();
    latex_table(
        "Metrics: FT-ORDCL vs FT-NN (SPEC §12); ratio = FT-ORDCL / FT-NN",
        &groups,
        &header,
        &rows,
    )
}

/// `metrics.json`: `{"case1": {"iae_z_e": {"unit", "ft-ordcl", "ft-nn", "ratio"}, …}, …}`.
pub fn metrics_json(cases: &[(u32, Vec<MetricRow>)]) -> Value {
    let mut top = serde_json::Map::new();
    for (case, rows) in cases {
        let mut m = serde_json::Map::new();
        for r in rows {
            m.insert(
                r.key.clone(),
                json!({
                    "unit": r.unit,
                    "ft-ordcl": json_number(r.ordcl),
                    "ft-nn": json_number(r.nn),
                    "ratio": json_number(ratio(r.ordcl, r.nn)),
                }),
            );
        }
        top.insert(format!("case{case}"), Value::Object(m));
    }
    Value::Object(top)
}

/// `metrics.json`'s `claims`: each claim's id, text, verdict, evidence and the numbers that
/// decide it.
pub fn claims_json(claims: &[Claim]) -> Value {
    claims
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "text": c.text,
                "verdict": c.verdict.name(),
                "evidence": c.evidence,
                "inputs": c.inputs,
            })
        })
        .collect()
}

/// What the theory measures of one case's comparison: each scheme's certificate, convergence
/// type and settling at `bands`, and FT-ORDCL's run without the finite-time terms.
fn case_theory(case: u32, c: &Comparison, bands: &[f64]) -> Result<CaseTheory, Failure> {
    let measures =
        |label: &str, key: &str, iae: f64, t: &[f64], z: &[f64], theta: &[f64]| ErrorMeasures {
            label: label.to_owned(),
            key: key.to_owned(),
            iae_z_e: iae,
            z_e: classify(t, z),
            theta_e: classify(t, theta),
            settling: settling(t, z, bands),
            certificate: None,
        };
    // The certificates' runs and the ablation are independent runs: in parallel.
    let ordcl = &c.runs[0].scenario;
    let (runs, ablated) = rayon::join(
        || {
            c.runs
                .par_iter()
                .map(|r| {
                    let tr = &r.trace;
                    let mut m = measures(
                        r.scenario.controller.kind().label,
                        r.scenario.controller.kind().scheme,
                        r.outcome.metrics.iae_z_e,
                        tr.col("t"),
                        tr.col("z_e"),
                        tr.col("theta_e"),
                    );
                    m.certificate =
                        certify(&r.scenario, r.final_weights.as_ref()).map_err(Failure::runtime)?;
                    Ok(m)
                })
                .collect::<Result<Vec<_>, Failure>>()
        },
        || ablation(ordcl),
    );
    let mut runs = runs?;
    let (outcome, errors) = ablated
        .map_err(Failure::runtime)?
        .context("FT-ORDCL's parameters")
        .map_err(Failure::runtime)?;
    runs.push(measures(
        "FT-ORDCL without the finite-time terms",
        "ft-ordcl-no-finite-time",
        outcome.metrics.iae_z_e,
        &errors.t,
        &errors.z_e,
        &errors.theta_e,
    ));
    Ok(CaseTheory { case, runs })
}

/// What a reproduction wrote, for the terminal.
pub struct Reproduction {
    /// `metrics.md`'s text.
    pub markdown: String,
    /// The paper's claims, checked.
    pub claims: Vec<Claim>,
    /// Whether any of the four runs failed.
    pub any_failed: bool,
    /// Wall time of the four runs (s).
    pub simulation_seconds: f64,
    /// Wall time of everything (s).
    pub total_seconds: f64,
}

/// Runs the reproduction into `out` (the figures `width` wide, `None`: each its default; the
/// settling measured at `bands`, m), then prints the metrics table and the claims.
pub fn reproduce(
    out: &Path,
    width: Option<FigureWidth>,
    bands: &[f64],
) -> Result<ExitCode, Failure> {
    let r = reproduce_quiet_with(out, width, bands)?;
    say!("{}", r.markdown);
    say!("## The paper's claims\n");
    for c in &r.claims {
        say!("- [{}] {} ({})", c.verdict.name(), c.text, c.evidence);
    }
    say!(
        "\nwrote {} (4 runs in {:.0} ms, everything in {:.0} ms)",
        out.display(),
        r.simulation_seconds * 1e3,
        r.total_seconds * 1e3
    );
    Ok(if r.any_failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Runs the reproduction into `out` and writes every file, printing nothing on stdout: Case 1
/// and Case 2 each a [`compare_drawn`] of FT-ORDCL with FT-NN (run folders `case{N}-{scheme}`, the
/// paper's figure numbers), the two comparisons in parallel; then the per-case metrics tables,
/// the claims and the report.
pub fn reproduce_quiet(out: &Path) -> Result<Reproduction, Failure> {
    reproduce_quiet_at(out, None)
}

/// [`reproduce_quiet`] with the figures `width` wide (`None`: each its default, 3.5 or 7 in).
pub fn reproduce_quiet_at(out: &Path, width: Option<FigureWidth>) -> Result<Reproduction, Failure> {
    reproduce_quiet_with(out, width, &DEFAULT_BANDS)
}

/// [`reproduce_quiet_at`] with the settling of `z_e` measured at `bands` (m, each positive).
pub fn reproduce_quiet_with(
    out: &Path,
    width: Option<FigureWidth>,
    bands: &[f64],
) -> Result<Reproduction, Failure> {
    if bands.is_empty() {
        return Err(Failure::input(
            coxswain_studies::theory::bands::BandsError::Empty(String::new()),
        ));
    }
    if let Some(b) = bands.iter().find(|b| !(**b > 0.0 && b.is_finite())) {
        return Err(Failure::input(
            coxswain_studies::theory::bands::BandsError::NotPositive(*b),
        ));
    }
    let started = Instant::now();
    let mut cases = Vec::new();
    for (case, file, text) in CASE_FILES {
        let stem = Path::new(file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned());
        let s = scenario::from_str(text, file, stem.as_deref().unwrap_or("case"))
            .map_err(Failure::input)?;
        let entries = SCHEMES
            .iter()
            .map(|scheme| Entry::scheme(&s, scheme, file))
            .collect::<Result<Vec<_>, _>>()?;
        cases.push((case, s, entries));
    }
    let _lock = claim_out_dir(out, "--out")?;
    // The runs, the figures of each case, then the report.
    let total: u64 = cases
        .iter()
        .map(|(_, s, e)| crate::compare::work(e.len(), s.sim_config().steps, false))
        .sum::<u64>()
        + crate::progress::REPORT_WORK;
    let bar = coxswain_studies::progress::Progress::new("reproduce", total, "");
    let comparisons: Vec<Result<(u32, Comparison, CompareFigures, CaseTheory), Failure>> = cases
        .into_par_iter()
        .map(|(case, s, entries)| {
            let options = CompareOptions {
                dir_prefix: format!("{}-", s.name),
                summary_files: false,
                progress: Some(bar.clone()),
                ..CompareOptions::default()
            };
            let draw = DrawOptions {
                figures: FigureNames::Paper {
                    case,
                    first_number: if case == 1 { 1 } else { 7 },
                    velocity_number: 12 + case,
                },
                figure_width: width,
                report: false,
                source: None,
                certificate: false,
            };
            let (c, figures) = compare_drawn(&s, entries, out, &options, &draw)?;
            let theory = case_theory(case, &c, bands)?;
            Ok((case, c, figures, theory))
        })
        .collect();
    if stop::stop_requested() {
        bar.finish();
        return Err(Failure::interrupted());
    }
    let comparisons = comparisons.into_iter().collect::<Result<Vec<_>, _>>()?;
    let simulated = comparisons
        .iter()
        .map(|(_, c, _, _)| c.simulation_seconds)
        .fold(0.0, f64::max);
    let mut any_failed = false;
    bar.suspend(|| {
        for (_, c, _, _) in &comparisons {
            for r in c.failed() {
                any_failed = true;
                if let Some(e) = &r.outcome.error {
                    warn_line!(
                        "error: {} with {}: run failed: {e}",
                        r.scenario.name,
                        r.scenario.controller.kind().label
                    );
                }
            }
        }
        for (_, _, f, _) in &comparisons {
            for note in &f.notes {
                warn_line!("note: {note}");
            }
        }
    });
    let mut sections = Vec::new();
    let mut tables = Vec::new();
    let mut all_claims = Vec::new();
    let mut theories = Vec::new();
    for (case, c, drawn, theory) in comparisons {
        let [a, b] = &c.runs[..] else {
            unreachable!("every case runs both schemes")
        };
        let rows = metric_rows(&a.outcome, &b.outcome);
        tables.push((case, rows.clone()));
        all_claims.extend(super::claims::claims(case, a, b, &theory));
        let mut figures = drawn.figures;
        let runs: Vec<(&str, &CertificateRun)> = theory
            .runs
            .iter()
            .filter_map(|r| r.certificate.as_ref().map(|c| (r.label.as_str(), c)))
            .collect();
        figures.push(
            lyapunov_figure(case, &runs, &out.join("figures"), width)
                .context("cannot write the Lyapunov figure")
                .map_err(Failure::runtime)?,
        );
        sections.push(CaseSection {
            case,
            scenario_name: CASE_FILES[(case - 1) as usize].1.to_string(),
            scenario_toml: CASE_FILES[(case - 1) as usize].2.to_string(),
            metrics: rows,
            figures,
        });
        theories.push(theory);
    }
    let markdown = metrics_markdown(&tables);
    write_atomic(&out.join("metrics.md"), markdown.as_bytes()).map_err(Failure::runtime)?;
    write_atomic(&out.join("metrics.tex"), metrics_latex(&tables).as_bytes())
        .map_err(Failure::runtime)?;
    let mut json = metrics_json(&tables);
    json["bands"] = json!(bands);
    json["theory"] = Value::Object(
        theories
            .iter()
            .map(|t| (format!("case{}", t.case), t.to_json()))
            .collect(),
    );
    json["claims"] = claims_json(&all_claims);
    write_atomic(&out.join("metrics.json"), &to_pretty(&json)).map_err(Failure::runtime)?;
    let report = ReportInput {
        version: env!("CARGO_PKG_VERSION").to_string(),
        cases: sections,
        claims: all_claims.clone(),
        theory_html: crate::theory::section::render(&theories),
    };
    write_report(&report, &out.join("report.html"))
        .context("cannot write report.html")
        .map_err(Failure::runtime)?;
    bar.inc(crate::progress::REPORT_WORK);
    bar.finish();

    Ok(Reproduction {
        markdown,
        claims: all_claims,
        any_failed,
        simulation_seconds: simulated,
        total_seconds: started.elapsed().as_secs_f64(),
    })
}

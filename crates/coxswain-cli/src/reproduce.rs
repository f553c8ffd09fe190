//! `coxswain reproduce`: the paper's two cases with both schemes, Figures 1–14, the metrics
//! table (`metrics.md`, `metrics.json`, the terminal) and `report.html`.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use coxswain::metrics::METRICS;
use coxswain::reference::Reference;
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::compare::table::{TexRow, latex_table, md_cell};
use crate::compare::{CompareOptions, ComparedRun, Comparison, Entry, FigureNames, compare};
use crate::failure::Failure;
use crate::figures::FigureWidth;
use crate::output::{format_significant as fmt, json_number, to_pretty, write_atomic};
use crate::report::{CaseSection, Claim, MetricRow, ReportInput, write_report};
use crate::rundir::claim_out_dir;
use crate::runner::RunOutcome;
use crate::scenario;
use crate::trace::Trace;
use crate::{say, signals, warn_line};

/// The shipped reference scenarios, embedded so that `reproduce` works from any directory.
pub const CASE_FILES: [(u32, &str, &str); 2] = [
    (
        1,
        "scenarios/case1.toml",
        include_str!("../../../scenarios/case1.toml"),
    ),
    (
        2,
        "scenarios/case2.toml",
        include_str!("../../../scenarios/case2.toml"),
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

fn window_max(trace: &Trace, column: &str, from: f64, to: f64) -> f64 {
    trace
        .col("t")
        .iter()
        .zip(trace.col(column))
        .filter(|(t, _)| **t >= from && **t <= to)
        .map(|(_, v)| v.abs())
        .fold(0.0, f64::max)
}

fn window_mean(trace: &Trace, column: &str, from: f64) -> f64 {
    let (sum, n) = trace
        .col("t")
        .iter()
        .zip(trace.col(column))
        .filter(|(t, _)| **t >= from)
        .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// The paper's claims (SPEC §10–11), each checked against the numbers of one case.
pub fn claims(case: u32, ordcl: &ComparedRun, nn: &ComparedRun) -> Vec<Claim> {
    let (a, b) = (&ordcl.outcome.metrics, &nn.outcome.metrics);
    let both_completed = ordcl.outcome.error.is_none() && nn.outcome.error.is_none();
    let mut out = Vec::new();
    let lt = |x: Option<f64>, y: Option<f64>| matches!((x, y), (Some(x), Some(y)) if x < y);
    let track = |m: &coxswain::metrics::Metrics| {
        m.ss_max_abs_z_e.is_some_and(|z| z < 1.0) && m.ss_max_abs_theta_e.is_some_and(|t| t < 0.05)
    };
    out.push(Claim {
        text: format!("Case {case}: both schemes track the circle (steady max |z_e| < 1 m and |θ_e| < 0.05 rad over the last 100 s)."),
        confirmed: both_completed && track(a) && track(b),
        evidence: format!(
            "FT-ORDCL {} m / {} rad, FT-NN {} m / {} rad",
            fmt(a.ss_max_abs_z_e), fmt(a.ss_max_abs_theta_e), fmt(b.ss_max_abs_z_e), fmt(b.ss_max_abs_theta_e)
        ),
    });
    let faster = lt(a.settling_time_z_e, b.settling_time_z_e)
        || (a.settling_time_z_e.is_some() && b.settling_time_z_e.is_none());
    out.push(Claim {
        text: format!("Case {case}: FT-ORDCL converges faster (z_e settles into ±0.1 m earlier, smaller IAE of z_e)."),
        confirmed: faster && a.iae_z_e < b.iae_z_e,
        evidence: format!(
            "settling time {} s vs {} s; IAE {} vs {} m·s",
            fmt(a.settling_time_z_e), fmt(b.settling_time_z_e), fmt(Some(a.iae_z_e)), fmt(Some(b.iae_z_e))
        ),
    });
    out.push(Claim {
        text: format!(
            "Case {case}: FT-ORDCL tracks more accurately (smaller steady-state |z_e| and |θ_e|)."
        ),
        confirmed: lt(a.ss_max_abs_z_e, b.ss_max_abs_z_e)
            && lt(a.ss_max_abs_theta_e, b.ss_max_abs_theta_e),
        evidence: format!(
            "steady max |z_e| ratio {}, |θ_e| ratio {} (FT-ORDCL / FT-NN)",
            fmt(ratio(a.ss_max_abs_z_e, b.ss_max_abs_z_e)),
            fmt(ratio(a.ss_max_abs_theta_e, b.ss_max_abs_theta_e))
        ),
    });
    out.push(Claim {
        text: format!("Case {case}: FT-ORDCL estimates D_u and D_r more precisely (smaller RMS estimation errors after 50 s)."),
        confirmed: lt(a.rms_D_u_error, b.rms_D_u_error) && lt(a.rms_D_r_error, b.rms_D_r_error),
        evidence: format!(
            "RMS D_u error {} vs {} N; RMS D_r error {} vs {} N·m",
            fmt(a.rms_D_u_error), fmt(b.rms_D_u_error), fmt(a.rms_D_r_error), fmt(b.rms_D_r_error)
        ),
    });
    let horizon = ordcl.scenario.duration;
    let bounded = |r: &ComparedRun| {
        ["W_u_norm", "W_r_norm", "tau_u", "tau_r"].iter().all(|c| {
            let late = window_max(&r.trace, c, horizon - horizon / 3.0, horizon);
            let middle = window_max(&r.trace, c, horizon / 3.0, horizon - horizon / 3.0);
            late.is_finite() && late <= 1.05 * middle.max(f64::MIN_POSITIVE)
        })
    };
    out.push(Claim {
        text: format!("Case {case}: weights and inputs stay bounded (no max of ‖Ŵ‖ or |τ| over the last third of the run exceeds the middle third's by more than 5 %)."),
        confirmed: both_completed && bounded(ordcl) && bounded(nn),
        evidence: format!(
            "FT-ORDCL max ‖Ŵ_u‖ {} N, max |τ_u| {} N; FT-NN max ‖Ŵ_u‖ {} N, max |τ_u| {} N",
            fmt(Some(window_max(&ordcl.trace, "W_u_norm", 0.0, horizon))), fmt(Some(a.max_abs_tau_u)),
            fmt(Some(window_max(&nn.trace, "W_u_norm", 0.0, horizon))), fmt(Some(b.max_abs_tau_u))
        ),
    });
    let z_ratio = ratio(b.ss_max_abs_z_e, a.ss_max_abs_z_e);
    let d_ratio = ratio(b.rms_D_u_error, a.rms_D_u_error);
    out.push(Claim {
        text: format!("Case {case} (SPEC §11): FT-ORDCL's steady z_e and D̂_u error are roughly two orders of magnitude smaller than FT-NN's (ratio ≥ 30)."),
        confirmed: z_ratio.is_some_and(|r| r >= 30.0) && d_ratio.is_some_and(|r| r >= 30.0),
        evidence: format!("FT-NN / FT-ORDCL: steady max |z_e| {}×, RMS D_u error {}×", fmt(z_ratio), fmt(d_ratio)),
    });
    let end = ordcl.scenario.reference.sample(horizon);
    let speed = end.x_d_dot.hypot(end.y_d_dot);
    let mean_u = window_mean(&ordcl.trace, "u", horizon - 100.0);
    out.push(Claim {
        text: format!("Case {case} (SPEC §11): the vessel settles sailing astern at the reference speed (mean u over the last 100 s within 0.1 m/s of −{speed} m/s)."),
        confirmed: (mean_u + speed).abs() < 0.1,
        evidence: format!("FT-ORDCL mean u = {mean_u:.4} m/s"),
    });
    out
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

/// Runs the reproduction into `out` (the figures `width` wide, `None`: each its default), then
/// prints the metrics table and the claims.
pub fn reproduce(out: &Path, width: Option<FigureWidth>) -> Result<ExitCode, Failure> {
    let r = reproduce_quiet_at(out, width)?;
    say!("{}", r.markdown);
    say!("## The paper's claims\n");
    for c in &r.claims {
        let verdict = if c.confirmed {
            "confirmed"
        } else {
            "NOT confirmed"
        };
        say!("- [{verdict}] {} ({})", c.text, c.evidence);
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
/// and Case 2 each a [`compare`] of FT-ORDCL with FT-NN (run folders `case{N}-{scheme}`, the
/// paper's figure numbers), the two comparisons in parallel; then the per-case metrics tables,
/// the claims and the report.
pub fn reproduce_quiet(out: &Path) -> Result<Reproduction, Failure> {
    reproduce_quiet_at(out, None)
}

/// [`reproduce_quiet`] with the figures `width` wide (`None`: each its default, 3.5 or 7 in).
pub fn reproduce_quiet_at(out: &Path, width: Option<FigureWidth>) -> Result<Reproduction, Failure> {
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
    let bar = crate::progress::Progress::new("reproduce", total, "");
    let comparisons: Vec<Result<(u32, Comparison), Failure>> = cases
        .into_par_iter()
        .map(|(case, s, entries)| {
            let options = CompareOptions {
                dir_prefix: format!("{}-", s.name),
                figures: FigureNames::Paper {
                    case,
                    first_number: if case == 1 { 1 } else { 7 },
                    velocity_number: 12 + case,
                },
                summary_files: false,
                progress: Some(bar.clone()),
                figure_width: width,
                ..CompareOptions::default()
            };
            compare(&s, entries, out, &options).map(|c| (case, c))
        })
        .collect();
    if signals::stop_requested() {
        bar.finish();
        return Err(Failure::interrupted());
    }
    let comparisons = comparisons.into_iter().collect::<Result<Vec<_>, _>>()?;
    let simulated = comparisons
        .iter()
        .map(|(_, c)| c.simulation_seconds)
        .fold(0.0, f64::max);
    let mut any_failed = false;
    bar.suspend(|| {
        for (_, c) in &comparisons {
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
        for (_, c) in &comparisons {
            for note in &c.figure_notes {
                warn_line!("note: {note}");
            }
        }
    });
    let mut sections = Vec::new();
    let mut tables = Vec::new();
    let mut all_claims = Vec::new();
    for (case, c) in comparisons {
        let [a, b] = &c.runs[..] else {
            unreachable!("every case runs both schemes")
        };
        let rows = metric_rows(&a.outcome, &b.outcome);
        tables.push((case, rows.clone()));
        all_claims.extend(claims(case, a, b));
        sections.push(CaseSection {
            case,
            scenario_name: CASE_FILES[(case - 1) as usize].1.to_string(),
            scenario_toml: CASE_FILES[(case - 1) as usize].2.to_string(),
            metrics: rows,
            figures: c.figures,
        });
    }
    let markdown = metrics_markdown(&tables);
    write_atomic(&out.join("metrics.md"), markdown.as_bytes()).map_err(Failure::runtime)?;
    write_atomic(&out.join("metrics.tex"), metrics_latex(&tables).as_bytes())
        .map_err(Failure::runtime)?;
    write_atomic(
        &out.join("metrics.json"),
        &to_pretty(&metrics_json(&tables)),
    )
    .map_err(Failure::runtime)?;
    let report = ReportInput {
        version: env!("CARGO_PKG_VERSION").to_string(),
        cases: sections,
        claims: all_claims.clone(),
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

//! The sweep's self-contained `report.html`: the study, per variant its failures with their
//! Clopper–Pearson interval and the main metrics (completed runs, and every run with the
//! failures ranked worst), the failures by kind and where each variant fails (with its
//! figures), the paired comparisons against the baseline (or every pair), the box plots
//! inlined as SVG, and every metric's statistics.

use std::fmt::Write as _;

use super::failures_report::{factors_html, kind_table_html};
use super::plot::PlotInfo;
use crate::html::{STUDY_CSS, escape, page_end, page_start};
use coxswain_studies::sweep::stats::{
    MAIN_METRICS, Summary, metric_index, metric_info, metric_info_at,
};
use coxswain_studies::sweep::summary::{
    comparisons_intro, factor_rows, main_row_cells, mcnemar_text, paired_text, stats_cells,
    win_ratio_text,
};
use coxswain_studies::sweep::table::Manifest;

/// The self-contained report: the summary tables and the plots inlined as SVG (the box
/// `plots`, and each failing variant's `failure_plots` after its table of where it fails).
pub fn report_html(
    m: &Manifest,
    s: &Summary,
    plots: &[PlotInfo],
    failure_plots: &[(usize, PlotInfo)],
) -> String {
    let mut o = String::new();
    page_start(
        &mut o,
        env!("CARGO_PKG_VERSION"),
        &format!("Sweep {}", m.sweep),
        &[
            STUDY_CSS,
            "figure svg{display:block;width:100%;height:auto}",
        ],
    );
    let seeds = if m.replicated() {
        format!(
            "{} runs on each of the seeds {}",
            m.runs_per_seed,
            m.seeds
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )
    } else {
        format!("seed {}", m.seed)
    };
    let _ = write!(
        o,
        "<h1>Sweep <code>{name}</code></h1>\n<p>{runs} runs × {nv} variants, {seeds}, varied: {vary}. Sweep hash <code>{hash}</code>; coxswain {ver}.</p>\n",
        name = escape(&m.sweep),
        runs = m.runs,
        nv = m.variants.len(),
        vary = escape(&if m.vary.is_empty() {
            "nothing".into()
        } else {
            m.vary.join(", ")
        }),
        hash = m.hash,
        ver = env!("CARGO_PKG_VERSION"),
    );
    o.push_str(
        "<h2>Failures and main metrics</h2>\n<p>Failures: count / runs (rate, exact Clopper–Pearson 95 % interval). Per metric: median [p5, p95] over the completed runs, then the median over every run with the failed runs ranked worst (<em>failed</em> when it falls among them).</p>\n<table class=\"metrics\"><thead><tr><th>variant</th><th>failed</th>",
    );
    if m.replicated() {
        o.push_str("<th>per seed (min–max)</th>");
    }
    for key in MAIN_METRICS {
        let (_, unit, label) = metric_info_at(metric_index(key));
        let _ = write!(
            o,
            "<th>{} ({})<br><code>{key}</code></th><th>all runs</th>",
            escape(label),
            escape(unit)
        );
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for v in &s.variants {
        o.push_str("<tr>");
        for cell in main_row_cells(m, v) {
            let _ = write!(o, "<td>{}</td>", escape(&cell));
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody></table>\n");
    o.push_str(&kind_table_html(
        s.variants.iter().map(|v| (v.name.as_str(), &v.by_kind)),
    ));
    o.push_str(&factors_html(&m.vary, m.bins, factor_rows(s), |i| {
        failure_plots
            .iter()
            .filter(|(v, _)| *v == i)
            .map(|(_, p)| p.html())
            .collect()
    }));
    if !s.pairs.is_empty() {
        let _ = write!(
            o,
            "<h2>Paired comparisons</h2>\n<p>{}</p>\n<table><tr><th>A vs B</th><th>failures b / c, p</th>",
            escape(&comparisons_intro(m, s))
        );
        for key in MAIN_METRICS {
            let _ = write!(o, "<th><code>{key}</code><br>A − B [95 %], p (n)</th>");
        }
        o.push_str("</tr>\n");
        for ((a, b, stats), f) in s.pairs.iter().zip(&s.failure_tests) {
            let _ = write!(
                o,
                "<tr><td>{} vs {}</td><td>{}</td>",
                escape(&m.variants[*a]),
                escape(&m.variants[*b]),
                escape(&mcnemar_text(f))
            );
            for key in MAIN_METRICS {
                let p = &stats[metric_index(key)];
                let _ = write!(
                    o,
                    "<td>{} (n = {})</td>",
                    escape(&paired_text(p.test.as_ref())),
                    p.n
                );
            }
            o.push_str("</tr>\n");
        }
        o.push_str("</table>\n<p>The fraction of runs (both completed) where A's metric is lower than B's, and the median ratio A/B:</p>\n<table><tr><th>A vs B</th>");
        for key in MAIN_METRICS {
            let _ = write!(o, "<th><code>{key}</code><br>A wins / ratio</th>");
        }
        o.push_str("</tr>\n");
        for (a, b, stats) in &s.pairs {
            let _ = write!(
                o,
                "<tr><td>{} vs {}</td>",
                escape(&m.variants[*a]),
                escape(&m.variants[*b])
            );
            for key in MAIN_METRICS {
                let _ = write!(
                    o,
                    "<td>{}</td>",
                    escape(&win_ratio_text(&stats[metric_index(key)]))
                );
            }
            o.push_str("</tr>\n");
        }
        o.push_str("</table>\n");
    }
    o.push_str("<h2>Distributions</h2>\n<p>Boxes: 25th–75th percentiles, thick line: median, whiskers: 5th and 95th percentiles, dots: runs outside them. Completed runs only; under each box its variant's failures with their 95 % interval.</p>\n");
    for p in plots {
        o.push_str(&p.html());
    }
    o.push_str("<h2>Every metric</h2>\n<table><tr><th>variant</th><th>metric</th><th>n</th><th>mean</th><th>std</th><th>median</th><th>p5</th><th>p95</th></tr>\n");
    for v in &s.variants {
        for ((key, unit, _), st) in metric_info().zip(&v.stats) {
            let cells: String = stats_cells(st.as_ref())
                .iter()
                .map(|c| format!("<td>{c}</td>"))
                .collect();
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td><code>{key}</code> ({})</td>{cells}</tr>",
                escape(&v.name),
                escape(unit)
            );
        }
    }
    let _ = write!(
        o,
        "</table>\n<footer><p>Written by coxswain <span id=\"version\">{}</span>.</p></footer>\n",
        env!("CARGO_PKG_VERSION")
    );
    page_end(&mut o);
    o
}

//! The HTML report of `coxswain reproduce`: one self-contained page (no network, no external CSS
//! or script; the figures inlined as base64 PNG data URIs) with the coxswain version, per case the
//! scenario, the metrics table and the figures with their captions, and the paper's claims each
//! marked confirmed or not with its evidence.

use crate::figures::embed::render_figure;
use crate::html::{RUNS_CSS, escape, format_value, page_end, page_start};
use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

use crate::figures::FigureInfo;

/// One row of a case's metrics table: one metric for both controllers.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricRow {
    /// A stable identifier, e.g. `iae_z_e` (used as the row's `data-key`).
    pub key: String,
    /// What the metric is, e.g. `IAE of z_e`.
    pub label: String,
    /// Its unit, e.g. `m·s` (empty for a dimensionless metric).
    pub unit: String,
    /// The FT-ORDCL value, if defined.
    pub ordcl: Option<f64>,
    /// The FT-NN value, if defined. The table's ratio column is `ordcl / nn`, shown "—" when
    /// either value is missing or not finite, or the ratio is not finite.
    pub nn: Option<f64>,
}

/// How far the runs support a claim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every measure of the claim agrees with it.
    Confirmed,
    /// Some of its measures agree (e.g. at some settling bands only).
    InPart,
    /// None does.
    NotConfirmed,
}

impl Verdict {
    /// The verdict in words: `confirmed`, `confirmed in part`, `NOT confirmed`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Confirmed => "confirmed",
            Self::InPart => "confirmed in part",
            Self::NotConfirmed => "NOT confirmed",
        }
    }

    /// `Confirmed` when `holds`, else `NotConfirmed`.
    pub fn of(holds: bool) -> Self {
        if holds {
            Self::Confirmed
        } else {
            Self::NotConfirmed
        }
    }

    /// The verdict of `won` measures out of `of`: all, some or none.
    pub fn of_count(won: usize, of: usize) -> Self {
        if of > 0 && won == of {
            Self::Confirmed
        } else if won > 0 {
            Self::InPart
        } else {
            Self::NotConfirmed
        }
    }
}

/// One of the paper's claims, checked against the runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// A stable identifier, e.g. `case1-faster` (`metrics.json`'s `claims[].id`).
    pub id: String,
    /// The claim, e.g. "FT-ORDCL converges faster than FT-NN".
    pub text: String,
    /// How far the runs support it.
    pub verdict: Verdict,
    /// The numbers behind the verdict, in words.
    pub evidence: String,
    /// The numbers behind the verdict, as `metrics.json` holds them: the verdict follows from
    /// these alone.
    pub inputs: serde_json::Value,
}

impl Claim {
    /// Whether the runs confirm the claim whole.
    pub fn confirmed(&self) -> bool {
        self.verdict == Verdict::Confirmed
    }
}

/// One case (Case 1 or Case 2) of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSection {
    /// The case number, 1 or 2.
    pub case: u32,
    /// The scenario's name.
    pub scenario_name: String,
    /// The scenario file's text, shown verbatim in a `<pre>`.
    pub scenario_toml: String,
    /// The metrics table.
    pub metrics: Vec<MetricRow>,
    /// The figures of the case, in display order (their PNG files are read and inlined).
    pub figures: Vec<FigureInfo>,
}

/// Everything the report shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportInput {
    /// The coxswain version, e.g. `0.1.0`.
    pub version: String,
    /// The cases, in order.
    pub cases: Vec<CaseSection>,
    /// The paper's claims with their verdicts.
    pub claims: Vec<Claim>,
    /// The section on Theorem 1 and the convergence type (HTML; empty: none).
    pub theory_html: String,
}

/// Writes the report to `path` (its folder is created if missing). Fails if a figure's PNG cannot
/// be read or is not a PNG.
pub fn write_report(input: &ReportInput, path: &Path) -> Result<()> {
    let base = path.parent().unwrap_or(Path::new(""));
    let html = render_html(input, base)?;
    if !base.as_os_str().is_empty() {
        std::fs::create_dir_all(base)
            .with_context(|| format!("creating the report folder {}", base.display()))?;
    }
    coxswain_studies::output::write_atomic(path, html.as_bytes())
}

fn render_html(input: &ReportInput, base: &Path) -> Result<String> {
    let mut h = String::with_capacity(4 * 1024 * 1024);
    let version = escape(&input.version);
    page_start(
        &mut h,
        &input.version,
        &format!(
            "FT-ORDCL vs FT-NN — coxswain {} reproduction report",
            input.version
        ),
        &[RUNS_CSS],
    );

    // Header.
    h.push_str(
        "<header>\n<h1>FT-ORDCL vs FT-NN: reproduction of Zhao, Yan &amp; Gao (2022)</h1>\n",
    );
    let _ = writeln!(
        h,
        "<p class=\"meta\">Generated by <code>coxswain reproduce</code>, coxswain version \
         <span id=\"version\">{version}</span>.</p>"
    );
    h.push_str(
        "<p>Trajectory tracking of an underactuated marine surface vessel: the finite-time \
         composite neural controller with online recorded data (<b>FT-ORDCL</b>) against its \
         baseline without the recorded-data term (<b>FT-NN</b>), in the paper's two cases of \
         model uncertainty and disturbances. Source: C. Zhao, H. Yan, D. Gao, “Online recorded \
         data-based finite-time composite neural trajectory tracking control for underactuated \
         MSVs”, <i>Frontiers in Neurorobotics</i> 16:1029914 (2022), \
         doi:10.3389/fnbot.2022.1029914.</p>\n",
    );
    h.push_str("<nav><ul>\n<li><a href=\"#claims\">The paper’s claims</a></li>\n");
    for case in &input.cases {
        let _ = writeln!(
            h,
            "<li><a href=\"#case{}\">Case {}: {}</a></li>",
            case.case,
            case.case,
            escape(&case.scenario_name)
        );
    }
    h.push_str("</ul></nav>\n</header>\n<main>\n");

    // Claims.
    h.push_str("<section id=\"claims\">\n<h2>The paper’s claims</h2>\n");
    let count = |v: Verdict| input.claims.iter().filter(|c| c.verdict == v).count();
    let confirmed = count(Verdict::Confirmed);
    let in_part = count(Verdict::InPart);
    let _ = writeln!(
        h,
        "<p>{confirmed} of {} claims confirmed by these runs{}.</p>",
        input.claims.len(),
        if in_part > 0 {
            format!(", {in_part} confirmed in part")
        } else {
            String::new()
        }
    );
    if input.claims.is_empty() {
        h.push_str("<p class=\"note\">No claims were checked.</p>\n");
    } else {
        h.push_str(
            "<table class=\"claims\">\n<thead><tr><th>Verdict</th><th>Claim</th><th>Evidence</th>\
             </tr></thead>\n<tbody>\n",
        );
        for claim in &input.claims {
            let badge = match claim.verdict {
                Verdict::Confirmed => "<span class=\"badge ok\">✓ confirmed</span>",
                Verdict::InPart => "<span class=\"badge part\">◐ confirmed in part</span>",
                Verdict::NotConfirmed => "<span class=\"badge no\">✗ not confirmed</span>",
            };
            let _ = writeln!(
                h,
                "<tr class=\"claim\" id=\"claim-{}\" data-confirmed=\"{}\" data-verdict=\"{}\">\
                 <td>{badge}</td><td>{}</td><td class=\"evidence\">{}</td></tr>",
                escape(&claim.id),
                claim.confirmed(),
                claim.verdict.name(),
                escape(&claim.text),
                escape(&claim.evidence)
            );
        }
        h.push_str("</tbody>\n</table>\n");
    }
    h.push_str("</section>\n");
    h.push_str(&input.theory_html);

    // Cases.
    for case in &input.cases {
        let n = case.case;
        let _ = writeln!(
            h,
            "<section id=\"case{n}\" class=\"case\">\n<h2>Case {n}: {}</h2>",
            escape(&case.scenario_name)
        );
        let _ = writeln!(
            h,
            "<h3 id=\"case{n}-scenario\">Scenario</h3>\n<pre class=\"scenario\">{}</pre>",
            escape(&case.scenario_toml)
        );
        let _ = writeln!(h, "<h3 id=\"case{n}-metrics\">Metrics</h3>");
        render_metrics(&mut h, &case.metrics);
        let _ = writeln!(h, "<h3 id=\"case{n}-figures\">Figures</h3>");
        for fig in &case.figures {
            render_figure(&mut h, fig, base)?;
        }
        h.push_str("</section>\n");
    }
    h.push_str("</main>\n<footer>\n");
    let _ = writeln!(
        h,
        "<p>coxswain {version}. The page is self-contained: the figures are embedded; their \
         SVG and PNG files were written next to it. Figure text is set in DejaVu Sans, which is \
         embedded in coxswain (Bitstream Vera / DejaVu license).</p>"
    );
    h.push_str("</footer>\n");
    page_end(&mut h);
    Ok(h)
}

fn render_metrics(h: &mut String, metrics: &[MetricRow]) {
    if metrics.is_empty() {
        h.push_str("<p class=\"note\">No metrics.</p>\n");
        return;
    }
    h.push_str(
        "<table class=\"metrics\">\n<thead><tr><th>Metric</th><th>Unit</th>\
         <th class=\"num ordcl\">FT-ORDCL</th><th class=\"num nn\">FT-NN</th>\
         <th class=\"num\" title=\"FT-ORDCL / FT-NN\">Ratio FT-ORDCL / FT-NN</th></tr></thead>\n<tbody>\n",
    );
    for m in metrics {
        let _ = writeln!(
            h,
            "<tr data-key=\"{}\"><td>{}</td><td class=\"unit\">{}</td><td class=\"num\">{}</td>\
             <td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
            escape(&m.key),
            escape(&m.label),
            escape(&m.unit),
            format_value(m.ordcl),
            format_value(m.nn),
            format_value(ratio(m.ordcl, m.nn)),
        );
    }
    h.push_str("</tbody>\n</table>\n");
    h.push_str(
        "<p class=\"note\">Values to 4 significant digits; “—” marks a value that is not \
         defined (e.g. a ratio with a zero denominator).</p>\n",
    );
}

/// `ordcl / nn` when both are finite and the quotient is finite.
fn ratio(ordcl: Option<f64>, nn: Option<f64>) -> Option<f64> {
    match (ordcl, nn) {
        (Some(a), Some(b)) if a.is_finite() && b.is_finite() && b != 0.0 => {
            Some(a / b).filter(|r| r.is_finite())
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::render_case;
    use crate::figures::synthetic::synthetic_trace;
    use base64::Engine as _;

    fn sample_metrics() -> Vec<MetricRow> {
        vec![
            MetricRow {
                key: "iae_z_e".into(),
                label: "IAE of z_e".into(),
                unit: "m·s".into(),
                ordcl: Some(12.3456),
                nn: Some(24.6912),
            },
            MetricRow {
                key: "ss_max_abs_z_e".into(),
                label: "max |z_e|, last 100 s".into(),
                unit: "m".into(),
                ordcl: Some(1.234e-5),
                nn: Some(0.0),
            },
            MetricRow {
                key: "settling_z_e".into(),
                label: "settling time of z_e (band 0.1 m)".into(),
                unit: "s".into(),
                ordcl: Some(23.5),
                nn: None,
            },
            MetricRow {
                key: "max_tau_r".into(),
                label: "max |τ_r| <all>".into(),
                unit: "N·m".into(),
                ordcl: Some(3.2e6),
                nn: Some(f64::INFINITY),
            },
        ]
    }

    fn sample_claims() -> Vec<Claim> {
        vec![
            Claim {
                id: "track".into(),
                text: "Both schemes track the desired path".into(),
                verdict: Verdict::Confirmed,
                inputs: serde_json::Value::Null,
                evidence: "max |z_e| over the last 100 s: 1.2e-3 m (FT-ORDCL), 0.11 m (FT-NN)"
                    .into(),
            },
            Claim {
                id: "estimate".into(),
                text: "FT-ORDCL estimates D_u more precisely & <faster>".into(),
                verdict: Verdict::NotConfirmed,
                inputs: serde_json::Value::Null,
                evidence: "RMS of D_u − D̂_u after 50 s: \"equal\"".into(),
            },
        ]
    }

    /// Builds a full sample report (both cases, 14 figures) from synthetic runs of `rows` rows
    /// in `dir`.
    fn sample_report(dir: &Path, rows: usize) -> (ReportInput, std::path::PathBuf) {
        let figures = dir.join("figures");
        let ordcl = synthetic_trace("ft-ordcl", 1e-3, rows);
        let nn = synthetic_trace("ft-nn", 1e-1, rows);
        let cases = [(1, 1, 13), (2, 7, 14)]
            .into_iter()
            .map(|(case, first, vel)| CaseSection {
                case,
                scenario_name: format!("paper-case{case}"),
                scenario_toml: format!(
                    "# Case {case} <&>\nname = \"paper-case{case}\"\n[gains]\nk_z1 = 0.02\n"
                ),
                metrics: sample_metrics(),
                figures: render_case(case, &ordcl, &nn, &figures, first, vel).unwrap(),
            })
            .collect();
        let input = ReportInput {
            version: env!("CARGO_PKG_VERSION").to_owned(),
            cases,
            claims: sample_claims(),
            theory_html: String::new(),
        };
        let path = dir.join("report.html");
        (input, path)
    }

    #[test]
    fn ratio_is_undefined_without_both_finite_values() {
        assert_eq!(ratio(Some(1.0), Some(4.0)), Some(0.25));
        assert_eq!(ratio(Some(1.0), Some(0.0)), None);
        assert_eq!(ratio(None, Some(1.0)), None);
        assert_eq!(ratio(Some(1.0), None), None);
        assert_eq!(ratio(Some(f64::NAN), Some(1.0)), None);
        assert_eq!(ratio(Some(1.0), Some(f64::INFINITY)), None);
        assert_eq!(ratio(Some(1e300), Some(1e-300)), None);
    }

    #[test]
    fn report_is_self_contained_and_complete() {
        let dir = tempfile::tempdir().unwrap();
        let (input, path) = sample_report(dir.path(), 3001);
        let started = std::time::Instant::now();
        write_report(&input, &path).unwrap();
        eprintln!("report written in {:?}", started.elapsed());
        let html = std::fs::read_to_string(&path).unwrap();
        assert!(html.starts_with("<!DOCTYPE html>"));
        // Nothing is loaded from elsewhere: no scripts, no external style sheets or images.
        assert!(!html.contains("<script"));
        assert!(!html.contains("http://") && !html.contains("https://"));
        assert!(!html.contains("src=\"http") && !html.contains("<link rel=\"stylesheet\""));
        let srcs: Vec<&str> = html
            .match_indices("src=\"")
            .map(|(i, _)| &html[i + 5..])
            .collect();
        assert_eq!(srcs.len(), 14);
        assert!(srcs.iter().all(|s| s.starts_with("data:image/png;base64,")));
        // Every figure is there, with its caption and its embedded PNG decodes.
        for case in &input.cases {
            for fig in &case.figures {
                let at = html.find(&format!("<figure id=\"{}\"", fig.stem)).unwrap();
                let rest = &html[at..];
                let data = rest
                    .split("base64,")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap();
                let png = base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .unwrap();
                assert_eq!(png, std::fs::read(&fig.png_path).unwrap());
                let end = rest.find("</figure>").unwrap();
                assert!(rest[..end].contains(&escape(&fig.caption)));
                for (ext, name) in [("svg", "SVG"), ("pdf", "PDF")] {
                    let link = format!("<a href=\"figures/{}.{ext}\">{name}</a>", fig.stem);
                    assert!(rest[..end].contains(&link), "{link}");
                }
            }
        }
        // Version, scenarios (escaped, verbatim), metrics, claims.
        assert!(html.contains(&format!(
            "<span id=\"version\">{}</span>",
            env!("CARGO_PKG_VERSION")
        )));
        assert!(html.contains(
            "<pre class=\"scenario\"># Case 1 &lt;&amp;&gt;\nname = &quot;paper-case1&quot;\n"
        ));
        assert!(html.contains(
            "<td class=\"num\">12.35</td><td class=\"num\">24.69</td><td class=\"num\">0.5000</td>"
        ));
        assert!(html.contains("<td class=\"num\">1.234×10<sup>−5</sup></td><td class=\"num\">0</td><td class=\"num\">—</td>"));
        assert!(html.contains(
            "<td class=\"num\">23.50</td><td class=\"num\">—</td><td class=\"num\">—</td>"
        ));
        assert!(html.contains("max |τ_r| &lt;all&gt;"));
        assert!(html.contains("✓ confirmed") && html.contains("✗ not confirmed"));
        assert!(html.contains("FT-ORDCL estimates D_u more precisely &amp; &lt;faster&gt;"));
        assert!(html.contains("&quot;equal&quot;"));
        assert!(html.contains("1 of 2 claims confirmed"));
        assert_eq!(html.matches("<tr data-key=").count(), 8);
    }

    #[test]
    fn a_missing_figure_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let input = ReportInput {
            version: "0".into(),
            cases: vec![CaseSection {
                case: 1,
                scenario_name: "x".into(),
                scenario_toml: String::new(),
                metrics: vec![],
                figures: vec![FigureInfo {
                    number: 1,
                    stem: "fig01-case1-paths".into(),
                    title: "t".into(),
                    caption: "c".into(),
                    svg_path: dir.path().join("nope.svg"),
                    png_path: dir.path().join("nope.png"),
                    pdf_path: dir.path().join("nope.pdf"),
                }],
            }],
            claims: vec![],
            theory_html: String::new(),
        };
        let err = write_report(&input, &dir.path().join("report.html")).unwrap_err();
        assert!(format!("{err:#}").contains("nope.png"), "{err:#}");
    }
}

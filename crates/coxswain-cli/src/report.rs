//! The HTML report of `coxswain reproduce`: one self-contained page (no network, no external CSS
//! or script; the figures inlined as base64 PNG data URIs) with the coxswain version, per case the
//! scenario, the metrics table and the figures with their captions, and the paper's claims each
//! marked confirmed or not with its evidence.

use crate::html::{escape, page_end, page_start};
use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};
use base64::Engine as _;

use crate::figures::{FigureInfo, PNG_SCALE};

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

/// The report pages' style sheet (inlined into each page).
pub(crate) const CSS: &str = r#"
:root { --ink: #1b1f24; --muted: #57606a; --line: #d0d7de; --soft: #f6f8fa;
        --ordcl: #0072b2; --nn: #d55e00; --ok: #1a7f37; --ok-bg: #dafbe1; --no: #cf222e; --no-bg: #ffebe9; }
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; }
body { margin: 0; color: var(--ink); background: #fff;
       font: 16px/1.55 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
header, main, footer { max-width: 1180px; margin: 0 auto; padding: 0 24px; }
header { padding-top: 32px; }
nav { border-bottom: 1px solid var(--line); padding-bottom: 6px; }
h1 { font-size: 1.9rem; line-height: 1.25; margin: 0 0 .4rem; }
h2 { font-size: 1.45rem; margin: 2.4rem 0 .8rem; padding-bottom: .3rem; border-bottom: 1px solid var(--line); }
h3 { font-size: 1.12rem; margin: 1.6rem 0 .6rem; }
p { margin: .5rem 0; }
.meta { color: var(--muted); margin: .2rem 0 .8rem; }
nav ul { list-style: none; padding: 0; margin: .6rem 0 1rem; display: flex; flex-wrap: wrap; gap: .4rem 1.4rem; }
a { color: #0969da; text-decoration: none; } a:hover { text-decoration: underline; }
code, pre { font-family: ui-monospace, "DejaVu Sans Mono", "Liberation Mono", Menlo, Consolas, monospace; font-size: .9em; }
pre { background: var(--soft); border: 1px solid var(--line); border-radius: 6px; padding: 12px 14px;
      overflow: auto; max-height: 28rem; line-height: 1.4; }
table { border-collapse: collapse; width: 100%; margin: .4rem 0 1rem; font-size: .95rem; }
th, td { border-bottom: 1px solid var(--line); padding: 6px 10px; text-align: left; vertical-align: top; }
thead th { background: var(--soft); border-bottom: 2px solid var(--line); white-space: nowrap; }
tbody tr:nth-child(even) { background: #fbfcfd; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
th.ordcl { color: var(--ordcl); } th.nn { color: var(--nn); }
td.unit { color: var(--muted); white-space: nowrap; }
.badge { display: inline-block; padding: 1px 9px; border-radius: 999px; font-size: .82rem; font-weight: 600; white-space: nowrap; }
.badge.ok { color: var(--ok); background: var(--ok-bg); border: 1px solid #aceebb; }
.badge.no { color: var(--no); background: var(--no-bg); border: 1px solid #ffcecb; }
.badge.part { color: #7d4e00; background: #fff8c5; border: 1px solid #eac54f; }
.claims td:first-child { width: 9.5rem; }
.evidence { color: var(--muted); }
figure { margin: 1.6rem 0 2.2rem; }
figure img { display: block; box-sizing: border-box; width: 100%; height: auto; border: 1px solid var(--line); border-radius: 4px; background: #fff; }
figcaption { margin-top: .55rem; color: var(--ink); font-size: .95rem; max-width: 62rem; }
figcaption .fignum { font-weight: 700; }
figcaption .files { color: var(--muted); white-space: nowrap; }
.note { color: var(--muted); font-size: .9rem; }
footer { margin-top: 3rem; padding-top: 12px; padding-bottom: 40px; border-top: 1px solid var(--line); color: var(--muted); font-size: .9rem; }
sup { font-size: .75em; line-height: 0; }
"#;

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
        &[CSS],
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

/// Appends `fig` as a `<figure>` with its PNG inlined and links to its files relative to
/// `base`, the page's folder.
pub(crate) fn render_figure(h: &mut String, fig: &FigureInfo, base: &Path) -> Result<()> {
    let png = std::fs::read(&fig.png_path)
        .with_context(|| format!("reading the figure {}", fig.png_path.display()))?;
    let Some((w, hgt)) = png_dimensions(&png) else {
        bail!("{} is not a PNG file", fig.png_path.display());
    };
    let data = base64::engine::general_purpose::STANDARD.encode(&png);
    let title = escape(&fig.title);
    // The figure fills the column, up to one image pixel per CSS pixel (its print size is
    // half that: the PNG has two pixels per CSS pixel); the width and height attributes, its
    // print size, give the page its shape before it loads.
    let (print_w, print_h) = (w / PNG_SCALE, hgt / PNG_SCALE);
    let _ = write!(
        h,
        "<figure id=\"{}\" class=\"figure\">\n<img src=\"data:image/png;base64,{data}\" \
         width=\"{print_w}\" height=\"{print_h}\" style=\"max-width:calc({w}px + 2px)\" \
         alt=\"Figure {}: {title}\">\n<figcaption>\
         <span class=\"fignum\">Figure {}.</span> <strong>{title}.</strong> {}",
        escape(&fig.stem),
        fig.number,
        fig.number,
        escape(&fig.caption)
    );
    let links: Vec<String> = [
        (&fig.svg_path, "SVG"),
        (&fig.png_path, "PNG"),
        (&fig.pdf_path, "PDF"),
    ]
    .into_iter()
    .filter_map(|(p, name)| {
        relative_link(p, base).map(|href| format!("<a href=\"{}\">{name}</a>", escape(&href)))
    })
    .collect();
    if !links.is_empty() {
        let _ = write!(h, " <span class=\"files\">[{}]</span>", links.join(" · "));
    }
    h.push_str("</figcaption>\n</figure>\n");
    Ok(())
}

/// A relative URL from the report's folder to `file`, if the file lies under it.
fn relative_link(file: &Path, base: &Path) -> Option<String> {
    let rel = if base.as_os_str().is_empty() {
        file
    } else {
        file.strip_prefix(base).ok()?
    };
    if rel.is_absolute() {
        return None;
    }
    let parts: Option<Vec<String>> = rel
        .components()
        .map(|c| match c {
            std::path::Component::Normal(s) => s.to_str().map(percent_encode),
            _ => None,
        })
        .collect();
    let parts = parts?;
    (!parts.is_empty()).then(|| parts.join("/"))
}

fn percent_encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

/// Width and height from a PNG's IHDR chunk.
fn png_dimensions(bytes: &[u8]) -> Option<(u32, u32)> {
    const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    if bytes.len() < 24 || bytes[..8] != SIGNATURE || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let w = u32::from_be_bytes(bytes[16..20].try_into().ok()?);
    let h = u32::from_be_bytes(bytes[20..24].try_into().ok()?);
    Some((w, h))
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

/// A value for the tables (HTML): "—" when missing, "∞"/"NaN" when not finite, otherwise
/// [`format_number`].
pub(crate) fn format_value(v: Option<f64>) -> String {
    match v {
        None => "—".to_owned(),
        Some(v) if v.is_nan() => "NaN".to_owned(),
        Some(v) if v.is_infinite() => if v > 0.0 { "∞" } else { "−∞" }.to_owned(),
        Some(v) => format_number(v),
    }
}

/// A finite number to 4 significant digits, as HTML: fixed notation for 10⁻³ ≤ |v| < 10⁵
/// (e.g. `0.01235`, `12.35`, `12346`), otherwise `1.235×10<sup>−5</sup>`; minus signs are U+2212.
fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    // Round to 4 significant digits first, so that the exponent is that of the rounded value.
    let sci = format!("{v:.3e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let text = if (-3..5).contains(&exp) {
        let decimals = (3 - exp).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{mantissa}×10<sup>{exp}</sup>")
    };
    text.replace('-', "−")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::render_case;
    use crate::figures::synthetic::synthetic_trace;

    /// One palette: the report's column colours for FT-ORDCL and FT-NN are the figures' first
    /// two run colours (`figures::data::PALETTE`), in which their curves are drawn.
    #[test]
    fn the_report_colours_are_the_figures_palette() {
        use crate::figures::data::PALETTE;
        for (var, colour) in [("--ordcl", PALETTE[0]), ("--nn", PALETTE[1])] {
            let defined = format!("{var}: {};", colour.css());
            assert!(CSS.contains(&defined), "the report's CSS lacks {defined}");
        }
    }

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
    fn numbers_are_formatted_readably() {
        assert_eq!(format_number(12.3456), "12.35");
        assert_eq!(format_number(0.012345), "0.01235");
        assert_eq!(format_number(1234.56), "1235");
        assert_eq!(format_number(12345.6), "12346");
        assert_eq!(format_number(9.99996), "10.00");
        assert_eq!(format_number(-0.5), "−0.5000");
        assert_eq!(format_number(1.0e-3), "0.001000");
        assert_eq!(format_number(1.234e-5), "1.234×10<sup>−5</sup>");
        assert_eq!(format_number(3.2e6), "3.200×10<sup>6</sup>");
        assert_eq!(format_number(99999.9), "1.000×10<sup>5</sup>");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_value(None), "—");
        assert_eq!(format_value(Some(f64::NAN)), "NaN");
        assert_eq!(format_value(Some(f64::NEG_INFINITY)), "−∞");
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
    fn text_is_escaped() {
        assert_eq!(escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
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

    #[test]
    fn links_are_relative_to_the_report() {
        let base = Path::new("/out");
        assert_eq!(
            relative_link(Path::new("/out/figures/fig01-case1-paths.svg"), base).as_deref(),
            Some("figures/fig01-case1-paths.svg")
        );
        assert_eq!(relative_link(Path::new("/elsewhere/a.svg"), base), None);
        assert_eq!(
            relative_link(Path::new("figures/a b.svg"), Path::new("")).as_deref(),
            Some("figures/a%20b.svg")
        );
    }
}

//! The HTML every page the CLI writes shares (the reproduce, compare, sweep, tune and envelope
//! reports): the page shell, the text escaper (also of the SVG figures inlined in them), the
//! style sheets and numbers as table text (a figure embedded in a page: `figures::embed`).

use std::fmt::Write as _;

/// Opens a self-contained page: the doctype, the head (charset, viewport, an empty icon so
/// that no browser fetches one, the generator with coxswain's `version`, the `title`, given as
/// plain text, and the style sheets `css`, in order) and `<body>`. The page's writer closes it
/// with [`page_end`].
pub(crate) fn page_start(out: &mut String, version: &str, title: &str, css: &[&str]) {
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str("<link rel=\"icon\" href=\"data:,\">\n");
    let _ = write!(
        out,
        "<meta name=\"generator\" content=\"coxswain {}\">\n<title>{}</title>\n<style>",
        escape(version),
        escape(title)
    );
    for sheet in css {
        out.push_str(sheet);
    }
    out.push_str("</style>\n</head>\n<body>\n");
}

/// The style of the study reports (sweep, tune): tables of numbers, figures with captions.
pub(crate) const STUDY_CSS: &str = "figure{margin:1.5em 0}figcaption{max-width:760px;margin-top:.4em}body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}";

/// Closes a page [`page_start`] opened.
pub(crate) fn page_end(out: &mut String) {
    out.push_str("</body>\n</html>\n");
}

/// `s` with the five XML special characters escaped (`&`, `<`, `>`, `"`, `'`): safe in HTML
/// and SVG element content and in quoted attribute values.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The style sheet of the pages of runs (`reproduce`'s and `compare`'s reports), inlined into
/// each page.
pub(crate) const RUNS_CSS: &str = r#"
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

    #[test]
    fn every_special_character_is_escaped_once() {
        assert_eq!(
            escape(r#"a<b & "c" 'd'>"#),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
        // An entity in the input is text, escaped again: no double-unescaping on display.
        assert_eq!(escape("&amp;"), "&amp;amp;");
        assert_eq!(escape("τ_u ≤ 3·10⁵ N"), "τ_u ≤ 3·10⁵ N");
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
}

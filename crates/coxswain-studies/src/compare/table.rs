//! The metrics table of a comparison: every metric of [`METRICS`] for each controller, in
//! order, and each later controller's ratio to the first; as GitHub-flavoured Markdown
//! (`metrics.md`, the terminal), JSON (`metrics.json`) and a LaTeX booktabs table
//! (`metrics.tex`, which `reproduce` writes too, with [`latex_table`]).

use coxswain::actuator::intern::intern;
use coxswain::metrics::{
    METRICS, MetricDef, Metrics, ROUTE_METRICS, THRUSTER_METRIC, WORLD_METRICS,
};
use serde_json::{Value, json};

use crate::output::{format_significant, json_number};

/// One metric for every controller of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricLine {
    /// The metric's key, e.g. `iae_z_e`.
    pub key: &'static str,
    /// What it is, e.g. `IAE of z_e`.
    pub label: &'static str,
    /// Its unit, e.g. `m·s`.
    pub unit: &'static str,
    /// One value per controller, in order; `None` where undefined.
    pub values: Vec<Option<f64>>,
}

impl MetricLine {
    /// One ratio per controller: `None` for the first, then each value over the first's
    /// ([`ratio`]).
    pub fn ratios(&self) -> Vec<Option<f64>> {
        let first = self.values.first().copied().flatten();
        self.values
            .iter()
            .enumerate()
            .map(|(i, v)| if i == 0 { None } else { ratio(*v, first) })
            .collect()
    }
}

/// The metrics of one scenario under several controllers.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsTable {
    /// The scenario's name.
    pub scenario: String,
    /// The controllers' labels, in order (at least one).
    pub labels: Vec<String>,
    /// One line per metric of [`METRICS`], in that order, then one per metric of
    /// [`WORLD_METRICS`] that a run has, then [`ROUTE_METRICS`] when a run follows a route
    /// (a metric no run is scored on is left out: [`Metrics::scored`]), then one per thruster
    /// of the runs' vessels (`time_saturated_NAME`).
    pub lines: Vec<MetricLine>,
}

/// One line per thruster metric `time_saturated_NAME` (BOATS §2, [`THRUSTER_METRIC`]) any of
/// `metrics` has, in the order the runs first name them: `None` for a run whose vessel has no
/// such thruster.
fn thruster_lines(metrics: &[&Metrics]) -> Vec<MetricLine> {
    let (pattern, unit, label, _) = THRUSTER_METRIC;
    let key_pattern = pattern.replace("NAME", "");
    let mut keys: Vec<&'static str> = Vec::new();
    for (key, _) in metrics.iter().flat_map(|m| m.thrusters()) {
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.into_iter()
        .map(|key| {
            let name = key.strip_prefix(key_pattern.as_str()).unwrap_or(key);
            MetricLine {
                key,
                label: intern(&label.replace("NAME", name)),
                unit,
                values: metrics.iter().map(|m| m.get(key)).collect(),
            }
        })
        .collect()
}

/// `a / b` when both are defined and finite, `b` is not zero and the quotient is finite.
pub fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) if a.is_finite() && b.is_finite() && b != 0.0 => {
            Some(a / b).filter(|r| r.is_finite())
        }
        _ => None,
    }
}

/// Text for a cell of a GitHub-flavoured Markdown table: `|` escaped as `\|`, so that it does
/// not end the cell (labels such as `steady-state max |z_e|`).
pub fn md_cell(text: &str) -> String {
    text.replace('|', "\\|")
}

impl MetricsTable {
    /// The table of `metrics`, one per label, in order.
    pub fn new(scenario: &str, labels: Vec<String>, metrics: &[&Metrics]) -> Self {
        // The world models' metrics (WORLD_METRICS) only where a run has the model; a line
        // is kept where some run is scored on it, and its value is shown only for those runs
        // (a run that follows a route is not scored on the tracking task's z_e, θ_e).
        let scored = |d: &MetricDef, m: &Metrics| m.scored().any(|s| s.key == d.key);
        let lines = METRICS
            .iter()
            .chain(WORLD_METRICS)
            .chain(ROUTE_METRICS)
            .filter(|d| metrics.iter().any(|m| scored(d, m)))
            .map(|d| MetricLine {
                key: d.key,
                label: d.label,
                unit: d.unit,
                values: metrics
                    .iter()
                    .map(|m| m.get(d.key).filter(|_| scored(d, m)))
                    .collect(),
            })
            .chain(thruster_lines(metrics))
            .collect();
        Self {
            scenario: scenario.to_owned(),
            labels,
            lines,
        }
    }

    /// The headers of the ratio columns: `label / first` for every controller after the first.
    pub fn ratio_headers(&self) -> Vec<String> {
        let first = self.labels.first().map_or("", String::as_str);
        self.labels
            .iter()
            .skip(1)
            .map(|l| format!("{l} / {first}"))
            .collect()
    }

    /// `metrics.md`: a heading, a note on the ratios, and one table with the columns metric,
    /// unit, one per controller, then one ratio per controller after the first.
    pub fn markdown(&self) -> String {
        let first = self.labels.first().map_or("", String::as_str);
        let mut s = format!("# Metrics: {}\n\n", md_cell(&self.scenario));
        s.push_str(&format!(
            "Controllers, in order: {}.",
            self.labels
                .iter()
                .map(|l| format!("`{l}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        if self.labels.len() > 1 {
            s.push_str(&format!(
                " A ratio column is that controller's value over `{first}`'s (below 1: smaller \
                 than `{first}`'s)."
            ));
        }
        s.push_str(" \"–\" marks an undefined value.\n\n");
        let mut header = vec!["metric".to_owned(), "unit".to_owned()];
        header.extend(self.labels.iter().cloned());
        header.extend(self.ratio_headers());
        push_row(&mut s, &header);
        let mut rule = vec!["---".to_owned(), "---".to_owned()];
        rule.extend(std::iter::repeat_n("---:".to_owned(), header.len() - 2));
        push_row(&mut s, &rule);
        for line in &self.lines {
            let mut cells = vec![
                format!("{} (`{}`)", line.label, line.key),
                line.unit.to_owned(),
            ];
            cells.extend(line.values.iter().map(|v| format_significant(*v)));
            cells.extend(line.ratios().into_iter().skip(1).map(format_significant));
            push_row(&mut s, &cells);
        }
        s
    }

    /// `metrics.tex`: the table for a paper, as [`latex_table`] writes it: metric, unit, one
    /// column per controller, then one ratio per controller after the first.
    pub fn latex(&self) -> String {
        let mut header = vec!["metric".to_owned(), "unit".to_owned()];
        header.extend(self.labels.iter().map(|l| tex_escape(l)));
        header.extend(self.ratio_headers().iter().map(|h| tex_escape(h)));
        let rows: Vec<TexRow<'_>> = self
            .lines
            .iter()
            .map(|line| {
                let mut values = line.values.clone();
                values.extend(line.ratios().into_iter().skip(1));
                TexRow {
                    label: line.label,
                    unit: line.unit,
                    values,
                }
            })
            .collect();
        latex_table(
            &format!("Metrics of {}", tex_escape(&self.scenario)),
            &[],
            &header,
            &rows,
        )
    }

    /// `metrics.json`: `{"scenario", "controllers": [labels], "metrics": {key: {"unit",
    /// "label", "values": [one per controller], "ratios": [null, then value / first]}}}`, null
    /// where undefined.
    pub fn json(&self) -> Value {
        let mut metrics = serde_json::Map::new();
        for line in &self.lines {
            metrics.insert(
                line.key.to_owned(),
                json!({
                    "unit": line.unit,
                    "label": line.label,
                    "values": line.values.iter().map(|v| json_number(*v)).collect::<Vec<_>>(),
                    "ratios": line.ratios().into_iter().map(json_number).collect::<Vec<_>>(),
                }),
            );
        }
        json!({
            "scenario": self.scenario,
            "controllers": self.labels,
            "metrics": Value::Object(metrics),
        })
    }
}

/// One row of [`latex_table`]: a metric's label and unit as [`coxswain::metrics::METRICS`]
/// writes them (Unicode math, `·` between units), and its numbers (`None`: undefined).
pub struct TexRow<'a> {
    /// E.g. `steady-state max |z_e|`.
    pub label: &'a str,
    /// E.g. `N·m·s`.
    pub unit: &'a str,
    /// The values of the number columns, in order.
    pub values: Vec<Option<f64>>,
}

/// A LaTeX table a paper can `\input` (packages `booktabs` and `siunitx`): a `tabular` with
/// `\toprule`, `\midrule` and `\bottomrule`, the metric in text with its math in `$…$`
/// (`$|\theta_e|$`, `$D_u - \hat{D}_u$`), the unit as `\si{N.m.s}`, each number as `\num{…}`
/// with four significant digits (`\num{2.799e5}`), and `--` where undefined. `comment` heads
/// the file as a LaTeX comment. The header cells are LaTeX already; the first two name the
/// metric and unit columns, the others are right-aligned.
///
/// `groups` (possibly empty) adds a row above the header that spans the number columns in
/// groups, e.g. `[("Case 1", 3), ("Case 2", 3)]`, each with a `\cmidrule` under it.
pub fn latex_table(
    comment: &str,
    groups: &[(&str, usize)],
    header: &[String],
    rows: &[TexRow<'_>],
) -> String {
    let numbers = header.len().saturating_sub(2);
    let mut s = format!(
        "% {comment}. Written by coxswain {}; needs \\usepackage{{booktabs}} and \\usepackage{{siunitx}}.\n",
        env!("CARGO_PKG_VERSION")
    );
    s.push_str(&format!(
        "\\begin{{tabular}}{{ll{}}}\n\\toprule\n",
        "r".repeat(numbers)
    ));
    if !groups.is_empty() {
        let mut cells = vec![String::new(), String::new()];
        let mut rules = String::new();
        let mut column = 3;
        for (title, span) in groups {
            cells.push(format!("\\multicolumn{{{span}}}{{c}}{{{title}}}"));
            rules.push_str(&format!("\\cmidrule(lr){{{column}-{}}}", column + span - 1));
            column += span;
        }
        s.push_str(&cells.join(" & "));
        s.push_str(&format!(" \\\\\n{rules}\n"));
    }
    s.push_str(&header.join(" & "));
    s.push_str(" \\\\\n\\midrule\n");
    for row in rows {
        let mut cells = vec![tex_label(row.label), tex_unit(row.unit)];
        cells.extend(row.values.iter().map(|v| tex_number(*v)));
        s.push_str(&cells.join(" & "));
        s.push_str(" \\\\\n");
    }
    s.push_str("\\bottomrule\n\\end{tabular}\n");
    s
}

/// `text` with LaTeX's special characters escaped, for running text.
pub fn tex_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '–' => out.push_str("--"),
            c => out.push(c),
        }
    }
    out
}

/// Whether a word of a metric's label is mathematics: it holds a subscript, a bar, a Greek
/// letter, an operator or a hat, or it is the `dt` of an integral.
fn is_math(word: &str) -> bool {
    word == "dt" || word.chars().any(|c| "_|θτ∫−\u{302}²".contains(c))
}

/// A word of mathematics in LaTeX.
fn tex_math(word: &str) -> String {
    let mut out = String::new();
    let mut chars = word.chars().peekable();
    while let Some(c) = chars.next() {
        if chars.peek() == Some(&'\u{302}') {
            chars.next();
            out.push_str(&format!("\\hat{{{c}}}"));
            continue;
        }
        match c {
            'θ' => out.push_str("\\theta "),
            'τ' => out.push_str("\\tau "),
            '∫' => out.push_str("\\int "),
            '−' => out.push('-'),
            '²' => out.push_str("^2"),
            '|' => out.push_str("\\lvert "),
            c => out.push(c),
        }
    }
    // An opening bar before a letter, a closing one after: `\lvert` then `\rvert`.
    let mut open = false;
    let mut fixed = String::new();
    for piece in out.split_inclusive("\\lvert ") {
        if let Some(head) = piece.strip_suffix("\\lvert ") {
            fixed.push_str(head);
            fixed.push_str(if open { "\\rvert " } else { "\\lvert " });
            open = !open;
        } else {
            fixed.push_str(piece);
        }
    }
    fixed.trim_end().to_owned()
}

/// A metric's label in LaTeX: runs of mathematical words in one `$…$`, the rest as text.
fn tex_label(label: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut math: Vec<String> = Vec::new();
    let flush = |math: &mut Vec<String>, out: &mut Vec<String>| {
        if !math.is_empty() {
            out.push(format!("${}$", math.join(" ")));
            math.clear();
        }
    };
    for word in label.split(' ') {
        if is_math(word) {
            math.push(tex_math(word));
        } else {
            flush(&mut math, &mut out);
            out.push(tex_escape(word));
        }
    }
    flush(&mut math, &mut out);
    out.join(" ")
}

/// A unit for siunitx: `N·m·s` → `\si{N.m.s}`, `m²·s` → `\si{m^2.s}`, `m/s` → `\si{m/s}`.
fn tex_unit(unit: &str) -> String {
    if unit.is_empty() {
        return String::new();
    }
    let literal: String = unit
        .chars()
        .map(|c| match c {
            '·' => ".".to_owned(),
            '²' => "^2".to_owned(),
            '³' => "^3".to_owned(),
            c => c.to_string(),
        })
        .collect();
    format!("\\si{{{literal}}}")
}

/// A number for siunitx: `\num{…}` with four significant digits (the Markdown table's),
/// `--` when undefined.
fn tex_number(v: Option<f64>) -> String {
    match v.filter(|x| x.is_finite()) {
        Some(x) => format!("\\num{{{}}}", format_significant(Some(x))),
        None => "--".to_owned(),
    }
}

/// Appends `| a | b | … |` with every cell escaped.
fn push_row(s: &mut String, cells: &[String]) {
    s.push('|');
    for c in cells {
        s.push(' ');
        s.push_str(&md_cell(c));
        s.push_str(" |");
    }
    s.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(values: [&[Option<f64>]; 2]) -> MetricsTable {
        MetricsTable {
            scenario: "s".into(),
            labels: vec!["a".into(), "b".into(), "c".into()],
            lines: vec![
                MetricLine {
                    key: "k",
                    label: "max |x|",
                    unit: "m",
                    values: values[0].to_vec(),
                },
                MetricLine {
                    key: "j",
                    label: "j",
                    unit: "s",
                    values: values[1].to_vec(),
                },
            ],
        }
    }

    #[test]
    fn ratios_are_against_the_first_controller() {
        let t = table([
            &[Some(2.0), Some(1.0), None],
            &[Some(0.0), Some(1.0), Some(0.0)],
        ]);
        assert_eq!(t.lines[0].ratios(), vec![None, Some(0.5), None]);
        assert_eq!(t.lines[1].ratios(), vec![None, None, None]);
        assert_eq!(t.ratio_headers(), vec!["b / a", "c / a"]);
    }

    #[test]
    fn pipes_are_escaped_in_markdown_cells() {
        let md = table([&[Some(2.0), Some(1.0), None], &[None, None, None]]).markdown();
        let row = md.lines().find(|l| l.contains("`k`")).unwrap();
        assert_eq!(
            row,
            "| max \\|x\\| (`k`) | m | 2.000 | 1.000 | – | 0.5000 | – |"
        );
        assert!(md.contains("| metric | unit | a | b | c | b / a | c / a |\n| --- | --- | ---: |"));
    }

    #[test]
    fn latex_is_a_booktabs_table_with_siunitx_numbers() {
        let tex = table([&[Some(2.799e5), Some(1.0), None], &[None, None, None]]).latex();
        let lines: Vec<&str> = tex.lines().collect();
        assert!(lines[0].starts_with("% Metrics of s."));
        assert_eq!(lines[1], "\\begin{tabular}{llrrrrr}");
        assert_eq!(lines[2], "\\toprule");
        assert_eq!(lines[3], "metric & unit & a & b & c & b / a & c / a \\\\");
        assert_eq!(lines[4], "\\midrule");
        // 1.0 / 2.799e5 = 3.573e-6 (four significant digits, as in metrics.md).
        assert_eq!(
            lines[5],
            "max $\\lvert x\\rvert$ & \\si{m} & \\num{2.799e5} & \\num{1.000} & -- & \\num{3.573e-6} & -- \\\\"
        );
        assert_eq!(lines[6], "j & \\si{s} & -- & -- & -- & -- & -- \\\\");
        assert_eq!(&lines[7..], ["\\bottomrule", "\\end{tabular}"]);
    }

    #[test]
    fn metric_labels_and_units_become_latex() {
        assert_eq!(
            tex_label("steady-state max |z_e|"),
            "steady-state max $\\lvert z_e\\rvert$"
        );
        assert_eq!(
            tex_label("RMS of D_u − D\u{302}_u"),
            "RMS of $D_u - \\hat{D}_u$"
        );
        assert_eq!(tex_label("∫|τ_r| dt"), "$\\int \\lvert \\tau _r\\rvert dt$");
        assert_eq!(tex_label("ISE of θ_e"), "ISE of $\\theta _e$");
        assert_eq!(tex_unit("N·m·s"), "\\si{N.m.s}");
        assert_eq!(tex_unit("rad²·s"), "\\si{rad^2.s}");
        assert_eq!(tex_escape("a_b & 50 %"), "a\\_b \\& 50 \\%");
        // Every metric's label and unit converts to balanced math.
        for d in METRICS {
            let l = tex_label(d.label);
            assert_eq!(l.matches('$').count() % 2, 0, "{l}");
            assert_eq!(
                l.matches("\\lvert").count(),
                l.matches("\\rvert").count(),
                "{l}"
            );
            assert!(!l.contains(['|', '·', '−', 'θ', 'τ']), "{l}");
            assert!(!tex_unit(d.unit).contains(['·', '²']), "{}", d.unit);
        }
    }

    #[test]
    fn json_has_values_and_ratios_per_controller() {
        let j = table([&[Some(2.0), Some(1.0), None], &[None, None, None]]).json();
        assert_eq!(j["controllers"], json!(["a", "b", "c"]));
        assert_eq!(j["metrics"]["k"]["values"], json!([2.0, 1.0, null]));
        assert_eq!(j["metrics"]["k"]["ratios"], json!([null, 0.5, null]));
        assert_eq!(j["metrics"]["k"]["unit"], "m");
    }
}

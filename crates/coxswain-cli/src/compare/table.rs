//! The metrics table of a comparison: every metric of [`METRICS`] for each controller, in
//! order, and each later controller's ratio to the first; as GitHub-flavoured Markdown
//! (`metrics.md`, the terminal) and JSON (`metrics.json`).

use coxswain::metrics::{METRICS, Metrics, WORLD_METRICS};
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
    /// [`WORLD_METRICS`] that a run has.
    pub lines: Vec<MetricLine>,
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
        // The world models' metrics (WORLD_METRICS) only where a run has the model.
        let world = WORLD_METRICS
            .iter()
            .filter(|d| metrics.iter().any(|m| (d.value)(m).is_some()));
        let lines = METRICS
            .iter()
            .chain(world)
            .map(|d| MetricLine {
                key: d.key,
                label: d.label,
                unit: d.unit,
                values: metrics.iter().map(|m| m.get(d.key)).collect(),
            })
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
    fn json_has_values_and_ratios_per_controller() {
        let j = table([&[Some(2.0), Some(1.0), None], &[None, None, None]]).json();
        assert_eq!(j["controllers"], json!(["a", "b", "c"]));
        assert_eq!(j["metrics"]["k"]["values"], json!([2.0, 1.0, null]));
        assert_eq!(j["metrics"]["k"]["ratios"], json!([null, 0.5, null]));
        assert_eq!(j["metrics"]["k"]["unit"], "m");
    }
}

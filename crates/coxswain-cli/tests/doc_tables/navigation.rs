//! The navigation filter's results on Case 1 with GNSS-grade noise (docs/navigation.md's
//! table), checked against the runs that make them: each row's end
//! (completed, or the time of its divergence and the bound it broke) and its metrics.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use super::{agrees, repo, tables_after};

/// `coxswain run SCENARIO`'s `summary.json`, of a run that completed or failed.
fn run_summary(scenario: &Path) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("run")
        .arg(scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}: {}",
        scenario.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// Checks an "end" cell against the run: `completed`, or `diverges at t = T s` and optionally
/// `(|q| > B unit)`, T at the digits shown, q and B the quantity and bound the run's error
/// names (`t = 256.3 s: divergence: |r| = 1.04e1 exceeds the bound 1e1; …`).
fn check_end(cell: &str, summary: &Value, what: &str) {
    let cell = cell.replace("**", "");
    if summary["status"] == "completed" {
        assert_eq!(cell, "completed", "{what}: the run completed");
        return;
    }
    let error = summary["error"].as_str().expect("a failed run's error");
    let t: f64 = error
        .strip_prefix("t = ")
        .and_then(|s| s.split(" s:").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{what}: the run's error {error:?}"));
    let rest = cell
        .strip_prefix("diverges at t = ")
        .unwrap_or_else(|| panic!("{what}: shown {cell:?}, the run: {error}"));
    let (shown, after) = rest.split_once(" s").unwrap();
    assert!(
        agrees(shown, t),
        "{what}: shown t = {shown} s, the run diverges at t = {t} s ({error})"
    );
    if let Some(q) = after.trim().strip_prefix('(') {
        let (name, bound) = q.split_once(" > ").unwrap();
        let bound: f64 = bound.split(' ').next().unwrap().parse().unwrap();
        let broke = error.split("divergence: ").nth(1).unwrap();
        let run_name = broke.split(" = ").next().unwrap();
        let run_bound: f64 = broke
            .split("the bound ")
            .nth(1)
            .and_then(|s| s.split(';').next())
            .and_then(|s| s.parse().ok())
            .unwrap();
        assert_eq!(
            (name, bound),
            (run_name, run_bound),
            "{what}: shown {cell:?}, the run: {error}"
        );
    }
}

/// Checks a metric cell (`145.0 m·s`, `**0.128 m**`, `—` for a failed run) against `key` of
/// the run's metrics.
fn check_metric(cell: &str, summary: &Value, key: &str, what: &str) {
    let shown = cell.replace("**", "");
    let shown = shown.split_whitespace().next().unwrap_or("");
    if summary["status"] != "completed" {
        assert_eq!(shown, "—", "{what}: {key} of a failed run");
        return;
    }
    let value = summary["metrics"][key].as_f64().unwrap();
    assert!(
        agrees(shown, value),
        "{what}: {key} is shown as {shown}, the run gives {value}"
    );
}

/// The scenario a row names: `` `case1-noisy` (100 Hz) `` or `` `case1-noisy-10hz.toml` … ``
/// is the shipped file; a row "the same …" without bias states is the row above's file with
/// `bias = false`, written into `dir`.
fn scenario_of(label: &str, previous: Option<&PathBuf>, dir: &Path) -> PathBuf {
    if let Some(name) = label.strip_prefix('`').and_then(|l| l.split('`').next()) {
        let name = name.strip_suffix(".toml").unwrap_or(name);
        return repo().join("scenarios").join(format!("{name}.toml"));
    }
    assert!(label.starts_with("the same"), "{label}");
    assert!(label.contains("bias"), "{label}");
    let text = std::fs::read_to_string(previous.expect("a row above")).unwrap();
    assert_eq!(text.lines().filter(|l| *l == "bias = true").count(), 1);
    let copy: String = text
        .lines()
        .map(|l| {
            if l == "bias = true" {
                "bias = false"
            } else {
                l
            }
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let file = dir.join("without-bias.toml");
    std::fs::write(&file, copy).unwrap();
    file
}

/// Checks the rows of `table` (scenario label, then `skip − 1` more labels, then the end and
/// `metrics`' columns) against their runs.
fn check_table(table: &[Vec<String>], skip: usize, metrics: &[&str], doc: &str) {
    let dir = tempfile::tempdir().unwrap();
    let mut previous: Option<PathBuf> = None;
    for row in &table[1..] {
        assert_eq!(row.len(), skip + 1 + metrics.len(), "{doc}: {row:?}");
        let scenario = scenario_of(&row[0], previous.as_ref(), dir.path());
        let summary = run_summary(&scenario);
        let what = format!("{doc}: {}", row[0]);
        check_end(&row[skip], &summary, &what);
        for (cell, key) in row[skip + 1..].iter().zip(metrics) {
            check_metric(cell, &summary, key, &what);
        }
        previous = Some(scenario);
    }
}

#[test]
fn the_noisy_case_tables_are_what_the_runs_print() {
    let doc = "docs/navigation.md";
    let tables = tables_after(doc, "## Results: FT-ORDCL on Case 1 with GNSS-grade noise");
    let table = &tables[0];
    assert_eq!(
        table[0],
        [
            "scenario",
            "filter",
            "end",
            "IAE z_e",
            "steady max |z_e|",
            "steady max |θ_e|"
        ]
    );
    assert_eq!(table.len(), 1 + 4, "{doc}: {table:?}");
    check_table(
        table,
        2,
        &["iae_z_e", "ss_max_abs_z_e", "ss_max_abs_theta_e"],
        doc,
    );
}

//! The results tables of the shipped sweeps in the docs, checked against the command that
//! makes them: `coxswain sweep sweeps/case1-robustness.toml` and `sweeps/ablation.toml` at
//! their own parameters (200 runs each, the seeds in the files), every number of each table
//! compared with the sweep's `summary.json` at the digits the table shows (within half a unit
//! of its last digit).
//!
//! README's table of the reproduction (Case 1) is checked against `coxswain reproduce`'s
//! `metrics.json` the same way.
//!
//! Not checked here: README's `sweeps/realistic.toml` table (100 draws × 11 variants, MPC and
//! the navigation filter among them, at two seeds: far longer than the rest of the suite).

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the shipped sweep `name` and returns its `summary.json`.
fn sweep(name: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("sweep")
        .arg(repo().join("sweeps").join(format!("{name}.toml")))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The Markdown tables after the first line of `doc` containing `anchor`, up to the next
/// heading: each as rows of cells, the header first, the `|---|` line left out.
fn tables_after(doc: &str, anchor: &str) -> Vec<Vec<Vec<String>>> {
    let text = std::fs::read_to_string(repo().join(doc)).unwrap();
    let start = text
        .lines()
        .position(|l| l.contains(anchor))
        .unwrap_or_else(|| panic!("{doc}: no line with {anchor:?}"));
    let mut tables: Vec<Vec<Vec<String>>> = Vec::new();
    let mut current: Vec<Vec<String>> = Vec::new();
    for line in text.lines().skip(start + 1) {
        if line.starts_with('|') {
            if !line.starts_with("|---") {
                let cells = line.trim_matches('|').split(" | ");
                current.push(cells.map(|c| c.trim().replace("\\|", "|")).collect());
            }
        } else if !current.is_empty() {
            tables.push(std::mem::take(&mut current));
        }
        if line.starts_with('#') {
            break;
        }
    }
    if !current.is_empty() {
        tables.push(current);
    }
    tables
}

/// Whether `shown` (a number as a table prints it: `132.3`, `0.002102`, `3.239e4`, `2382`) is
/// `value` at the digits shown: within half a unit of its last digit.
fn agrees(shown: &str, value: f64) -> bool {
    let shown = shown.trim().trim_matches('*');
    let Ok(v) = shown.parse::<f64>() else {
        panic!("not a number: {shown:?}")
    };
    let (mantissa, exponent) = match shown.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap()),
        None => (shown, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let unit = 10f64.powi(exponent - decimals);
    (value - v).abs() <= 0.5 * unit * (1.0 + 1e-9)
}

fn variant<'a>(summary: &'a Value, name: &str) -> &'a Value {
    summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["name"] == name)
        .unwrap_or_else(|| panic!("no variant {name}"))
}

/// The variant's name in a table's first cell (`**ft-ordcl**`, `ft-nn (no recorded-data term)`).
fn name_of(cell: &str) -> String {
    let cell = cell.replace("**", "");
    cell.split(" (").next().unwrap().trim().to_owned()
}

/// Checks a table of variants: `failed` as `F / N` (or `F/N`), then per metric column the
/// statistics its header names (`median / p95`, or `median`). Returns the cells checked.
fn check_variants(table: &[Vec<String>], summary: &Value, what: &str) -> usize {
    let header = &table[0];
    assert_eq!(header[0], "variant", "{what}");
    let mut checked = 0;
    for row in &table[1..] {
        let v = variant(summary, &name_of(&row[0]));
        for (head, cell) in header.iter().zip(row).skip(1) {
            let values: Vec<&str> = cell.split('/').map(str::trim).collect();
            if head == "failed" {
                assert_eq!(
                    values[0].parse::<u64>().ok(),
                    v["failed"].as_u64(),
                    "{what}: {row:?}"
                );
                assert_eq!(
                    values[1].parse::<u64>().ok(),
                    v["runs"].as_u64(),
                    "{what}: {row:?}"
                );
                checked += 1;
                continue;
            }
            let metric = head.split_whitespace().next().unwrap();
            let stats: &[&str] = if head.contains("median / p95") {
                &["median", "p95"]
            } else {
                &["median"]
            };
            assert_eq!(values.len(), stats.len(), "{what}: {head} {cell}");
            for (stat, shown) in stats.iter().zip(&values) {
                let value = v["metrics"][metric][stat].as_f64().unwrap();
                assert!(
                    agrees(shown, value),
                    "{what}: {} {metric} {stat}: the table shows {shown}, the sweep gives {value}",
                    row[0]
                );
                checked += 1;
            }
        }
    }
    checked
}

/// Checks a table of pairs: `A vs B`, then per metric `W % / R` (win rate of A in percent,
/// median ratio A/B), optionally with `(n = N)`.
fn check_pairs(table: &[Vec<String>], summary: &Value, what: &str) -> usize {
    let header = &table[0];
    assert_eq!(header[0], "A vs B", "{what}");
    let mut checked = 0;
    for row in &table[1..] {
        let (a, b) = row[0].split_once(" vs ").unwrap();
        let pair = summary["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["a"] == a && p["b"] == b)
            .unwrap_or_else(|| panic!("{what}: no pair {a} vs {b}"));
        for (head, cell) in header.iter().zip(row).skip(1) {
            let metric = head.split([':', ' ']).next().unwrap();
            let m = &pair["metrics"][metric];
            let (cell, n) = match cell.split_once(" (n = ") {
                Some((c, n)) => (c, Some(n.trim_end_matches(')').parse::<u64>().unwrap())),
                None => (cell.as_str(), None),
            };
            if let Some(n) = n {
                assert_eq!(m["n"].as_u64(), Some(n), "{what}: {row:?}");
            }
            let (win, ratio) = cell.split_once(" / ").unwrap();
            let win_rate = 100.0 * m["win_rate_a"].as_f64().unwrap();
            let shown = win.trim_end_matches('%').trim();
            assert!(
                agrees(shown, win_rate),
                "{what}: {a} vs {b} {metric} win rate: the table shows {win}, the sweep {win_rate} %"
            );
            let r = m["median_ratio_a_over_b"].as_f64().unwrap();
            assert!(
                agrees(ratio, r),
                "{what}: {a} vs {b} {metric} ratio: the table shows {ratio}, the sweep {r}"
            );
            checked += 2;
        }
    }
    checked
}

#[test]
fn the_case1_robustness_tables_are_what_the_sweep_prints() {
    let summary = sweep("case1-robustness");
    let tables = tables_after("docs/sweeps.md", "### `sweeps/case1-robustness.toml`");
    assert!(check_variants(&tables[0], &summary, "docs/sweeps.md") >= 2 * 9);
    assert!(check_pairs(&tables[1], &summary, "docs/sweeps.md") >= 8);
    let tables = tables_after(
        "docs/manual.md",
        "`sweeps/case1-robustness.toml` has 200 draws",
    );
    assert!(check_variants(&tables[0], &summary, "docs/manual.md") >= 2 * 7);
}

#[test]
fn the_ablation_tables_are_what_the_sweep_prints() {
    let summary = sweep("ablation");
    let tables = tables_after("docs/sweeps.md", "### `sweeps/ablation.toml`");
    assert!(check_variants(&tables[0], &summary, "docs/sweeps.md") >= 4 * 9);
    assert!(check_pairs(&tables[1], &summary, "docs/sweeps.md") >= 6 * 8);
    let tables = tables_after("docs/manual.md", "`sweeps/ablation.toml` (200 draws");
    assert!(check_variants(&tables[0], &summary, "docs/manual.md") >= 4 * 4);
}

#[test]
fn numbers_agree_at_the_digits_shown() {
    assert!(agrees("132.3", 132.34) && !agrees("132.3", 132.36));
    assert!(agrees("3.239e4", 32394.0) && !agrees("3.239e4", 32396.0));
    assert!(agrees("2382", 2382.4) && !agrees("2382", 2382.6));
    assert!(agrees("0.002102", 0.00210249) && !agrees("0.002102", 0.0021026));
    assert!(agrees("100", 100.0) && agrees("54.5", 54.54));
}

#[test]
fn the_readme_reproduction_table_is_what_reproduce_prints() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(["reproduce", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let metrics: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let tables = tables_after("README.md", "## What the reproduction shows");
    let table = &tables[0];
    assert_eq!(table[0], ["Case 1", "FT-ORDCL", "FT-NN", "ratio"]);
    // The rows' metrics, in the README's order.
    let keys = [
        ("IAE of z_e", "iae_z_e"),
        ("steady-state max |z_e|", "ss_max_abs_z_e"),
        ("steady-state max |θ_e|", "ss_max_abs_theta_e"),
        ("settling time of z_e", "settling_time_z_e"),
        ("RMS of D_u − D̂_u", "rms_D_u_error"),
        ("RMS of D_r − D̂_r", "rms_D_r_error"),
        ("max |τ_u|", "max_abs_tau_u"),
    ];
    assert_eq!(table.len(), 1 + keys.len());
    for (row, (label, key)) in table[1..].iter().zip(keys) {
        assert!(row[0].starts_with(label), "{row:?}");
        let m = &metrics["case1"][key];
        for (shown, column) in row[1..].iter().zip(["ft-ordcl", "ft-nn", "ratio"]) {
            let value = m[column].as_f64().unwrap();
            assert!(
                agrees(shown, value),
                "README {label} {column}: the table shows {shown}, reproduce gives {value}"
            );
        }
    }
}

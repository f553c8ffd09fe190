//! The results tables of the shipped sweeps in the docs, checked against the command that
//! makes them: `coxswain sweep sweeps/case1-robustness.toml` and `sweeps/ablation.toml` at
//! their own parameters (200 runs each, the seeds in the files), every number of each table
//! compared with the sweep's `summary.json` at the digits the table shows (within half a unit
//! of its last digit).
//!
//! docs/reproduction.md's table of the reproduction (Case 1), its sentence on Case 2 and its
//! list of the claims are checked against `coxswain reproduce`'s `metrics.json` the same way.
//!
//! The single-run tables are checked against the runs that make them: docs/mpc.md's Case-1
//! table (the MPC with and without move blocking, the PID, FT-ORDCL) and docs/controllers.md's
//! measured table (PID, FT-ORDCL, FT-NN on both cases), against each run's `summary.json`.
//!
//! The navigation filter's table on the noisy Case 1 (docs/navigation.md's: each run's end, the time of a divergence among it, and its metrics) are checked in
//! `doc_tables/navigation.rs`.
//!
//! The long studies' tables (`sweeps/realistic.toml` and `sweeps/sea.toml` at both their
//! seeds, the chance-constrained tunes of PID-AW + EKF and FT-ORDCL-AW + EKF on the physical
//! plant) are checked in `doc_tables/studies.rs`, with what they cost.

#[path = "doc_tables/navigation.rs"]
mod navigation;
#[path = "doc_tables/sentences.rs"]
mod sentences;
#[path = "doc_tables/studies.rs"]
mod studies;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the shipped sweep `name` and returns its `summary.json`.
fn sweep(name: &str) -> Value {
    sweep_file(&repo().join("sweeps").join(format!("{name}.toml"))).0
}

/// Runs `coxswain sweep FILE` and returns its `summary.json` and its `runs.csv`.
fn sweep_file(file: &Path) -> (Value, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (
        summary,
        std::fs::read_to_string(out.join("runs.csv")).unwrap(),
    )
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
            // The line under the header: `|---|---:|` or `| --- | --- |`.
            if !line.chars().all(|c| matches!(c, '|' | '-' | ':' | ' ')) {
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

/// The numbers a sentence of `doc` shows where `template` has `{}`: the template's literal
/// pieces are found in the text in order (runs of white space, line breaks among them, count as
/// one space), and each number is what lies between two pieces.
fn shown_in(doc: &str, template: &str) -> Vec<String> {
    let squeeze = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let text = squeeze(&std::fs::read_to_string(repo().join(doc)).unwrap());
    let template = squeeze(template);
    let pieces: Vec<&str> = template.split("{}").collect();
    assert!(pieces.len() >= 2 && !pieces[pieces.len() - 1].is_empty());
    let mut at = text
        .find(pieces[0])
        .unwrap_or_else(|| panic!("{doc}: no text {:?}", pieces[0]))
        + pieces[0].len();
    let mut shown = Vec::new();
    for piece in &pieces[1..] {
        let end = at
            + text[at..]
                .find(piece)
                .unwrap_or_else(|| panic!("{doc}: no text {piece:?} after {:?}", pieces[0]));
        let number = text[at..end].trim();
        assert!(
            !number.is_empty() && !number.contains(' '),
            "{doc}: {number:?} where {template:?} has a number"
        );
        shown.push(number.to_owned());
        at = end + piece.len();
    }
    shown
}

/// The numbers the pages show that differ from what the commands give, collected, so that one
/// run names every one that drifted; `finish` fails the test if there is any.
#[derive(Default)]
struct Drift(Vec<String>);

impl Drift {
    /// `shown` (a number of `doc`, in `unit`s of the value's own unit: 0.01 for cm of a value
    /// in m) must be `value` at the digits shown.
    fn number(&mut self, doc: &str, what: &str, shown: &str, value: f64, unit: f64) {
        if !agrees(shown, value / unit) {
            let unit = if unit == 1.0 {
                String::new()
            } else {
                format!(" (in units of {unit})")
            };
            self.0.push(format!(
                "{doc}: {what} is shown as {shown}{unit}, the command gives {value}"
            ));
        }
    }

    /// `shown` must be the count `value`.
    fn count(&mut self, doc: &str, what: &str, shown: &str, value: Option<u64>) {
        if shown.trim_matches('*').parse::<u64>().ok() != value {
            self.0.push(format!(
                "{doc}: {what} is shown as {shown}, the command gives {value:?}"
            ));
        }
    }

    /// `shown` must be the failure count of `variant` (a variant of a `summary.json`), optionally
    /// followed by its exact 95 % interval as the docs print it, `3 (0.6–8.5 %)`, which must be
    /// the summary's `failure_ci95` at the digits shown.
    fn failures(&mut self, doc: &str, what: &str, shown: &str, variant: &Value) {
        let shown = shown.trim();
        let (count, interval) = match shown.split_once(" (") {
            Some((c, rest)) => (c, Some(rest.trim_end_matches(')').trim_end_matches(" %"))),
            None => (shown, None),
        };
        self.count(doc, what, count, variant["failed"].as_u64());
        if let Some(interval) = interval {
            let (lo, hi) = interval
                .split_once('–')
                .unwrap_or_else(|| panic!("{doc}: {what}: an interval lo–hi %, not {interval:?}"));
            let ci = &variant["failure_ci95"];
            for (shown, bound, end) in [(lo, &ci[0], "lower"), (hi, &ci[1], "upper")] {
                let value = bound.as_f64().unwrap_or(f64::NAN);
                self.number(
                    doc,
                    &format!("{what}, {end} 95 % bound (%)"),
                    shown,
                    value,
                    0.01,
                );
            }
        }
    }

    fn finish(self) {
        assert!(
            self.0.is_empty(),
            "{} numbers differ:\n{}",
            self.0.len(),
            self.0.join("\n")
        );
    }
}

/// A `runs.csv`: its header and its rows.
fn csv_rows(csv: &str) -> (Vec<&str>, Vec<Vec<&str>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').collect();
    (header, lines.map(|l| l.split(',').collect()).collect())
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

/// The variant's name in a table's first cell (`**ft-ordcl**`, `ft-nn (no recorded-data term)`,
/// `` `pid` ``).
fn name_of(cell: &str) -> String {
    let cell = cell.replace("**", "").replace('`', "");
    cell.split(" (").next().unwrap().trim().to_owned()
}

/// Checks a table of variants: `failed` as `F / N` (or `F/N`), then per metric column the
/// statistics its header names (`median / p95`, or `median`), or a cell's `median [p5, p95]`.
/// Returns the numbers checked.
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
            let (values, stats): (Vec<&str>, &[&str]) =
                if let Some((median, range)) = cell.split_once(" [") {
                    let (p5, p95) = range.trim_end_matches(']').split_once(", ").unwrap();
                    (vec![median, p5, p95], &["median", "p5", "p95"])
                } else if head.contains("median / p95") {
                    (values, &["median", "p95"])
                } else {
                    (values, &["median"])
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
}

#[test]
fn the_ablation_tables_are_what_the_sweep_prints() {
    let summary = sweep("ablation");
    let tables = tables_after("docs/sweeps.md", "### `sweeps/ablation.toml`");
    assert!(check_variants(&tables[0], &summary, "docs/sweeps.md") >= 4 * 9);
    assert!(check_pairs(&tables[1], &summary, "docs/sweeps.md") >= 6 * 8);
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
fn the_reproduction_table_is_what_reproduce_prints() {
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
    // The sentence on Case 2 below the table.
    let shown = shown_in(
        REPRODUCTION,
        "steady max |z_e| is {} m against {} m, and the RMS D_u error is {} N against {} N",
    );
    let case2 = [
        ("ss_max_abs_z_e", "ft-ordcl"),
        ("ss_max_abs_z_e", "ft-nn"),
        ("rms_D_u_error", "ft-ordcl"),
        ("rms_D_u_error", "ft-nn"),
    ];
    assert_eq!(shown.len(), case2.len());
    for (s, (key, column)) in shown.iter().zip(case2) {
        let value = metrics["case2"][key][column].as_f64().unwrap();
        assert!(
            agrees(s, value),
            "{REPRODUCTION} Case 2 {key} {column}: the text shows {s}, reproduce gives {value}"
        );
    }
    claims(&metrics);
    let tables = tables_after(REPRODUCTION, "## The metrics and the claims");
    let table = &tables[0];
    assert_eq!(table[0], ["Case 1", "FT-ORDCL", "FT-NN", "ratio"]);
    // The rows' metrics, in the table's order.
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
                "{REPRODUCTION} {label} {column}: the table shows {shown}, reproduce gives {value}"
            );
        }
    }
}

/// The page of the reproduction's results.
const REPRODUCTION: &str = "docs/reproduction.md";

/// docs/reproduction.md's list of the claims: its verdicts are `metrics.json`'s, and each
/// number is what `reproduce` measured (Case 1).
fn claims(metrics: &Value) {
    let theory = &metrics["theory"]["case1"];
    let (ordcl, nn, ablated) = (
        &theory["ft-ordcl"],
        &theory["ft-nn"],
        &theory["ft-ordcl-no-finite-time"],
    );
    let at = |v: &Value, x: f64| -> f64 {
        v.as_array()
            .unwrap()
            .iter()
            .find(|p| p[0].as_f64() == Some(x))
            .and_then(|p| p[1].as_f64())
            .unwrap_or_else(|| panic!("no time at {x} in {v}"))
    };
    let f = |v: &Value| v.as_f64().unwrap();
    let checks: [(&str, Vec<f64>); 5] = [
        (
            "z_e settles into ±0.1 m at {} s instead of {} s, and the IAE of z_e is {} m·s instead of {} m·s.",
            vec![
                at(&ablated["settling_z_e"], 0.1),
                at(&ordcl["settling_z_e"], 0.1),
                f(&ablated["iae_z_e"]),
                f(&ordcl["iae_z_e"]),
            ],
        ),
        (
            "±0.5 m ({} s against {} s), reaches 10 % of the initial error first ({} s against {} s)",
            vec![
                at(&ordcl["settling_z_e"], 0.5),
                at(&nn["settling_z_e"], 0.5),
                at(&ordcl["fraction_times_z_e"], 0.1),
                at(&nn["fraction_times_z_e"], 0.1),
            ],
        ),
        (
            "FT-NN's steady ripple ({} m)",
            vec![f(&metrics["case1"]["ss_max_abs_z_e"]["ft-nn"])],
        ),
        (
            "the 45-Gaussian basis reaches ‖Φ‖ = {}, so a = {} (SPEC",
            vec![
                f(&ordcl["certificate"]["bounds"]["phi_max"][0]),
                f(&ordcl["certificate"]["a"]),
            ],
        ),
        (
            "z_e at a rate of {} /s that does not grow as the error shrinks (the fitted slope of the rate against |z_e| is {}), as without the finite-time terms ({} /s)",
            vec![
                f(&ordcl["convergence_z_e"]["rate"]),
                f(&ordcl["convergence_z_e"]["slope"]),
                f(&ablated["convergence_z_e"]["rate"]),
            ],
        ),
    ];
    for (template, values) in checks {
        let shown = shown_in(REPRODUCTION, template);
        assert_eq!(shown.len(), values.len(), "{template}");
        for (s, v) in shown.iter().zip(values) {
            let s = s.replace('−', "-");
            assert!(
                agrees(&s, v),
                "{REPRODUCTION} {template:?}: the text shows {s}, reproduce gives {v}"
            );
        }
    }
    // The verdicts the list states, Case 1's and Case 2's alike.
    let verdict = |id: &str| {
        metrics["claims"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["id"] == id)
            .unwrap_or_else(|| panic!("no claim {id}"))["verdict"]
            .clone()
    };
    for case in ["case1", "case2"] {
        for id in [
            "track",
            "accurate",
            "estimate",
            "two-orders",
            "bounded",
            "astern",
            "finite-time-terms",
        ] {
            assert_eq!(verdict(&format!("{case}-{id}")), "confirmed", "{case}-{id}");
        }
        assert_eq!(verdict(&format!("{case}-faster")), "confirmed in part");
        assert_eq!(verdict(&format!("{case}-finite-time")), "NOT confirmed");
    }
}

/// A number as the docs print it, `6.72·10⁻³` or `3.38·10⁵` or `31.9`, as `agrees` reads it
/// (`6.72e-3`).
fn plain(shown: &str) -> String {
    let shown = shown.trim();
    let Some((mantissa, power)) = shown.split_once("·10") else {
        return shown.to_owned();
    };
    let exponent: String = power
        .chars()
        .map(|c| match c {
            '⁻' => '-',
            '⁰' => '0',
            '¹' => '1',
            '²' => '2',
            '³' => '3',
            '⁴' => '4',
            '⁵' => '5',
            '⁶' => '6',
            '⁷' => '7',
            '⁸' => '8',
            '⁹' => '9',
            other => panic!("not a superscript digit in {shown:?}: {other:?}"),
        })
        .collect();
    format!("{mantissa}e{exponent}")
}

/// `coxswain run SCENARIO [--controller SCHEME]`'s metrics (`summary.json`'s `metrics`).
fn run_metrics(scenario: &Path, controller: Option<&str>) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut command = Command::new(env!("CARGO_BIN_EXE_coxswain"));
    command.arg("run").arg(scenario).arg("--out").arg(&out);
    if let Some(c) = controller {
        command.args(["--controller", c]);
    }
    let o = command.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    summary["metrics"].clone()
}

/// Checks the cells of `row` after its labels (`skip` of them) against `metrics`: each
/// column's metric keys in order (a cell `10.7, 12.5` holds two).
fn check_row(row: &[String], skip: usize, columns: &[&[&str]], metrics: &Value, what: &str) {
    assert_eq!(row.len(), skip + columns.len(), "{what}: {row:?}");
    for (cell, keys) in row[skip..].iter().zip(columns) {
        let shown: Vec<&str> = cell.split(", ").collect();
        assert_eq!(shown.len(), keys.len(), "{what}: {cell}");
        for (s, key) in shown.iter().zip(keys.iter()) {
            let value = metrics[*key].as_f64().unwrap();
            assert!(
                agrees(&plain(s), value),
                "{what}: {row:?}: {key} is shown as {s}, the run gives {value}"
            );
        }
    }
}

#[test]
fn the_mpc_table_is_what_the_runs_print() {
    let scenarios = repo().join("scenarios");
    let mpc = scenarios.join("case1-mpc.toml");
    // Every input free: the shipped scenario with the control horizon at the horizon.
    let text = std::fs::read_to_string(&mpc).unwrap();
    assert!(text.contains("control_horizon = 10 "));
    let dir = tempfile::tempdir().unwrap();
    let free = dir.path().join("case1-mpc-free.toml");
    std::fs::write(
        &free,
        text.replace("control_horizon = 10 ", "control_horizon = 30 "),
    )
    .unwrap();
    let case1 = scenarios.join("case1.toml");
    let rows = [
        ("MPC (`scenarios/case1-mpc.toml`", run_metrics(&mpc, None)),
        ("MPC, every input free", run_metrics(&free, None)),
        ("PID", run_metrics(&case1, Some("pid"))),
        ("FT-ORDCL", run_metrics(&case1, None)),
    ];
    let tables = tables_after("docs/mpc.md", "## Results");
    let table = &tables[0];
    assert_eq!(table.len(), 1 + rows.len(), "{table:?}");
    let columns: [&[&str]; 5] = [
        &["iae_z_e"],
        &["ss_max_abs_z_e"],
        &["iae_theta_e"],
        &["ss_max_abs_theta_e"],
        &["settling_time_z_e", "settling_time_theta_e"],
    ];
    for (row, (label, metrics)) in table[1..].iter().zip(&rows) {
        assert!(row[0].starts_with(label), "{row:?}");
        check_row(row, 1, &columns, metrics, "docs/mpc.md");
    }
}

#[test]
fn the_controller_table_is_what_the_runs_print() {
    let scenarios = repo().join("scenarios");
    let tables = tables_after(
        "docs/controllers.md",
        "## The PID baseline against FT-ORDCL and FT-NN",
    );
    let table = tables
        .iter()
        .find(|t| t[0][0] == "case")
        .expect("docs/controllers.md's measured table");
    assert_eq!(table.len(), 1 + 6, "{table:?}");
    let columns: [&[&str]; 5] = [
        &["ss_max_abs_z_e"],
        &["ss_max_abs_theta_e"],
        &["settling_time_z_e", "settling_time_theta_e"],
        &["iae_z_e", "iae_theta_e"],
        &["max_abs_tau_u", "max_abs_tau_r"],
    ];
    for row in &table[1..] {
        let scheme = match row[1].as_str() {
            "PID" => "pid",
            "FT-ORDCL" => "ft-ordcl",
            "FT-NN" => "ft-nn",
            other => panic!("unknown controller {other:?}"),
        };
        let scenario = scenarios.join(format!("case{}.toml", row[0]));
        let metrics = run_metrics(&scenario, Some(scheme));
        check_row(row, 2, &columns, &metrics, "docs/controllers.md");
    }
}

/// docs/cli.md's command synopsis (the page's first `text` block) is the command line: a
/// line `coxswain NAME …` for every subcommand, naming each of its long flags, and the `run`
/// line's `--controller` list is the scheme registry; `--help` opens with the
/// tagline that names every registered tracking controller.
#[test]
fn the_synopsis_and_the_tagline_are_the_command_line() {
    use clap::CommandFactory;
    let page = std::fs::read_to_string(repo().join("docs/cli.md")).unwrap();
    let block = page
        .split("```text\n")
        .nth(1)
        .and_then(|b| b.split("\n```").next())
        .expect("the synopsis block");
    let cli = coxswain_cli::cli::Cli::command();
    let mut missing = Vec::new();
    for sub in cli.get_subcommands() {
        let name = sub.get_name();
        let lines: Vec<&str> = block
            .lines()
            .filter(|l| l.starts_with(&format!("coxswain {name} ")))
            .collect();
        if lines.is_empty() {
            missing.push(format!("no line for `coxswain {name}`"));
            continue;
        }
        for arg in sub.get_arguments() {
            let Some(long) = arg.get_long().filter(|_| !arg.is_hide_set()) else {
                continue;
            };
            if !lines.iter().any(|l| l.contains(&format!("--{long}"))) {
                missing.push(format!("`coxswain {name}` lacks --{long}"));
            }
        }
    }
    let schemes: Vec<&str> = coxswain_studies::scenario::controllers::CONTROLLERS
        .iter()
        .map(|k| k.scheme)
        .collect();
    let listed = format!("[--controller {}]", schemes.join("|"));
    if !block.contains(&listed) {
        missing.push(format!("the run line does not list {listed}"));
    }
    assert!(missing.is_empty(), "docs/cli.md's synopsis: {missing:#?}");
    // `--help`'s first line is the tagline, with every tracking controller's label.
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&o.stdout);
    let first = help.lines().next().unwrap_or("");
    assert_eq!(first, coxswain_cli::cli::tagline());
    for kind in coxswain_studies::scenario::controllers::CONTROLLERS {
        if kind.scheme != "open-loop" {
            assert!(first.contains(kind.label), "{first:?} lacks {}", kind.label);
        }
    }
}

//! `coxswain compare` end to end: the files of three controllers on Case 1, a controller file
//! that changes the run, and bad input (a fixed key, an unknown scheme, a repeated label, a
//! broken file) refused with exit code 2 before anything is written.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use coxswain_studies::output::format_significant;
use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn case1() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml")
}

fn compare(controllers: &str, out: &Path) -> Output {
    Command::new(BIN)
        .arg("compare")
        .arg(case1())
        .args(["--controllers", controllers, "--out"])
        .arg(out)
        .output()
        .unwrap()
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn three_controllers_write_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let o = compare("ft-ordcl,ft-nn,pid", &out);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains(
            "| metric | unit | ft-ordcl | ft-nn | pid | ft-nn / ft-ordcl | pid / ft-ordcl |"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains("compared 3 controllers on case1: 3 completed, 0 failed"),
        "{stdout}"
    );
    for file in ["metrics.md", "metrics.json", "report.html"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    // Every figure of the paper's set, for three runs: SVG, the PNG rendered from it, PDF.
    let stems = common::check_figures(&out.join("figures"));
    assert_eq!(
        stems,
        [
            "D_r",
            "D_u",
            "errors",
            "inputs",
            "paths",
            "velocities",
            "weights"
        ],
        "the PID's missing estimates leave D_u, D_r and weights to the runs that have them"
    );
    let labels = ["ft-ordcl", "ft-nn", "pid"];
    let summaries: Vec<Value> = labels
        .iter()
        .map(|l| json(&out.join(l).join("summary.json")))
        .collect();
    for (label, s) in labels.iter().zip(&summaries) {
        assert_eq!(s["controller"], *label);
        assert_eq!(s["status"], "completed");
        let csv = std::fs::read_to_string(out.join(label).join("timeseries.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 30_001, "{label}");
    }
    // Each run is the run `coxswain run --controller` makes, byte for byte.
    let alone = dir.path().join("alone");
    let o = Command::new(BIN)
        .arg("run")
        .arg(case1())
        .args(["--controller", "pid", "--out"])
        .arg(&alone)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for file in ["timeseries.csv", "summary.json"] {
        let a = std::fs::read(alone.join(file)).unwrap();
        let b = std::fs::read(out.join("pid").join(file)).unwrap();
        assert!(a == b, "{file} differs between compare and run");
    }

    // metrics.json and metrics.md agree with the summaries, column by column.
    let m = json(&out.join("metrics.json"));
    assert_eq!(m["scenario"], "case1");
    assert_eq!(m["controllers"], serde_json::json!(labels));
    let md = std::fs::read_to_string(out.join("metrics.md")).unwrap();
    let tables = common::checked_md_tables(&md, 2 + 3 + 2);
    assert_eq!(tables.len(), 1);
    assert_eq!(tables[0].rows.len(), 16);
    for row in &tables[0].rows {
        let key = row[0].rsplit(['(', ')']).nth(1).unwrap();
        let line = &m["metrics"][key];
        assert_eq!(row[1], line["unit"].as_str().unwrap(), "{key}");
        for (i, s) in summaries.iter().enumerate() {
            assert_eq!(line["values"][i], s["metrics"][key], "{key} {}", labels[i]);
            assert_eq!(
                row[2 + i],
                format_significant(s["metrics"][key].as_f64()),
                "{key}"
            );
        }
        for i in 1..3 {
            assert_eq!(
                row[4 + i],
                format_significant(line["ratios"][i].as_f64()),
                "{key}"
            );
        }
    }
    // PID estimates nothing.
    assert_eq!(m["metrics"]["rms_D_u_error"]["values"][2], Value::Null);

    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_eq!(html.matches("<pre class=\"controller\">").count(), 3);
    assert!(html.contains("<pre class=\"scenario\">"));
    assert!(html.contains("scheme = &quot;pid&quot;"));
}

#[test]
fn a_controller_file_changes_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tuned.toml");
    std::fs::write(
        &file,
        "scheme = \"ft-ordcl\"\nk_z2 = 1.1\n[rbf]\nwidth = 2.0\n",
    )
    .unwrap();
    let out = dir.path().join("cmp");
    let o = compare(&format!("ft-ordcl,tuned={}", file.display()), &out);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let a = json(&out.join("ft-ordcl/summary.json"));
    let b = json(&out.join("tuned/summary.json"));
    assert_eq!(b["controller"], "ft-ordcl");
    assert_ne!(a["metrics"]["iae_z_e"], b["metrics"]["iae_z_e"]);
    let m = json(&out.join("metrics.json"));
    assert_eq!(m["controllers"], serde_json::json!(["ft-ordcl", "tuned"]));
    assert_eq!(
        m["metrics"]["iae_z_e"]["values"][1],
        b["metrics"]["iae_z_e"]
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("k_z2 = 1.1"),
        "the resolved parameters are shown"
    );
    assert!(html.contains("width = 2"));
}

/// Asserts exit code 2, nothing written, and returns stderr.
fn refused(controllers: &str, dir: &Path) -> String {
    let out = dir.join("never");
    let o = compare(controllers, &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists(), "{controllers}: something was written");
    stderr(&o)
}

#[test]
fn a_key_the_scheme_fixes_names_both_keys() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("nn.toml");
    std::fs::write(&file, "scheme = \"ft-nn\"\nk_wu = 5\n").unwrap();
    let err = refused(&format!("ft-ordcl,nn={}", file.display()), dir.path());
    let prefix = file.display().to_string();
    let line = err
        .lines()
        .find(|l| l.contains(&format!("`{prefix}.k_wu` = 5")))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        line.contains(&format!("{prefix}.scheme = \"ft-nn\"")),
        "{line}"
    );
    assert!(line.contains("must be 0"), "{line}");
}

#[test]
fn bad_input_is_refused_with_every_problem() {
    let dir = tempfile::tempdir().unwrap();
    let err = refused("ft-ordcl,lqr", dir.path());
    assert!(
        err.contains(
            "--controllers \"lqr\": must be \"ft-ordcl\", \"ft-nn\", \"pid\", \"mpc\", \"heading-autopilot\" or \"open-loop\""
        ),
        "{err}"
    );
    let err = refused("ft-ordcl,ft-nn,ft-ordcl", dir.path());
    assert!(err.contains("label \"ft-ordcl\" is given twice"), "{err}");
    let err = refused("", dir.path());
    assert!(err.contains("empty item"), "{err}");

    // A broken file, a missing one, a range problem and a bad label, all in one go.
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "k_z1 = \n").unwrap();
    let range = dir.path().join("range.toml");
    std::fs::write(&range, "k_z1 = -1\ngain = 3\n").unwrap();
    let missing = dir.path().join("missing.toml");
    let err = refused(
        &format!(
            "a={},b={},c={},x/y={}",
            broken.display(),
            missing.display(),
            range.display(),
            range.display()
        ),
        dir.path(),
    );
    let problems: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
    assert!(problems.iter().any(|l| l.contains("invalid TOML")), "{err}");
    assert!(
        problems
            .iter()
            .any(|l| l.contains("cannot read the controller file")),
        "{err}"
    );
    let r = range.display().to_string();
    assert!(
        problems
            .iter()
            .any(|l| l.contains(&format!("`{r}.k_z1` = -1: must be"))),
        "{err}"
    );
    assert!(
        problems
            .iter()
            .any(|l| l.contains(&format!("`{r}.gain` = 3: unknown key"))),
        "{err}"
    );
    assert!(
        problems.iter().any(|l| l.contains("label \"x/y\"")),
        "{err}"
    );
}

#[test]
fn a_failed_run_keeps_its_files_and_exits_with_1() {
    let dir = tempfile::tempdir().unwrap();
    // The reference run's weight-update stability number peaks near 0.78 (docs/scenario.md).
    let file = dir.path().join("fragile.toml");
    std::fs::write(&file, "stability_limit = 0.5\n").unwrap();
    let out = dir.path().join("cmp");
    let o = compare(&format!("pid,fragile={}", file.display()), &out);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("error: case1 with fragile: run failed"),
        "{}",
        stderr(&o)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("1 completed, 1 failed"), "{stdout}");
    let s = json(&out.join("fragile/summary.json"));
    assert_eq!(s["status"], "failed");
    let rows = std::fs::read_to_string(out.join("fragile/timeseries.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(s["rows"].as_u64(), Some(rows as u64 - 1));
    assert_eq!(json(&out.join("pid/summary.json"))["status"], "completed");
    for file in ["metrics.md", "metrics.json", "report.html"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("data-status=\"failed\""));
    // The PID run completed: the figures of the steady-state window are drawn.
    assert!(out.join("figures/errors.svg").is_file());
    assert!(!html.contains("without the panels of the steady-state window"));
}

#[test]
fn runs_failing_before_the_steady_window_get_no_steady_state_panels() {
    let dir = tempfile::tempdir().unwrap();
    // 30 s with a 10 s steady-state window, which begins at t = 20 s; |u| passes the 0.5 m/s
    // bound within the first seconds (cli_faults' divergence test), long before it.
    let file = dir.path().join("short.toml");
    std::fs::write(
        &file,
        "name = \"short\"\nduration = 30\n[metrics]\nsteady_window = 10\n[limits]\nmax_speed = 0.5\n",
    )
    .unwrap();
    let out = dir.path().join("cmp");
    let o = Command::new(BIN)
        .arg("compare")
        .arg(&file)
        .args(["--controllers", "ft-ordcl,pid", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    for r in ["ft-ordcl", "pid"] {
        let s = json(&out.join(r).join("summary.json"));
        assert_eq!(s["status"], "failed", "{r}");
        assert!(
            s["last_state"]["t"].as_f64().is_none_or(|t| t < 20.0),
            "{s}"
        );
    }
    let figures = out.join("figures");
    for stem in ["paths", "weights"] {
        assert!(figures.join(format!("{stem}.svg")).is_file(), "{stem}");
    }
    // The figures of the steady-state window keep their whole-run panels only.
    for stem in ["errors", "D_u", "D_r", "inputs", "velocities"] {
        let svg = std::fs::read_to_string(figures.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("whole run"), "{stem}");
        // A panel of the last seconds is titled "…, last N s (t = A–B s)".
        assert!(
            !svg.contains(" s (t = "),
            "{stem} has no panel of the last seconds"
        );
    }
    let note = "errors, D_u, D_r, inputs, velocities: the whole run only, without the panels of \
                the steady-state window (the last 10 s): every run failed before it began at t \
                = 20 s.";
    assert!(
        stderr(&o).contains(&format!("note: {note}")),
        "{}",
        stderr(&o)
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains(note),
        "the report says which figures are missing"
    );
}

//! `coxswain run` on the shipped scenarios: the files, their columns and keys (the contract of
//! issue 2), the `--controller` override and `--log-every`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

const SUMMARY_KEYS: [&str; 6] = [
    "scenario",
    "controller",
    "status",
    "error",
    "steps",
    "metrics",
];
const METRIC_KEYS: [&str; 16] = [
    "iae_z_e",
    "ise_z_e",
    "itae_z_e",
    "iae_theta_e",
    "ise_theta_e",
    "itae_theta_e",
    "ss_max_abs_z_e",
    "ss_max_abs_theta_e",
    "settling_time_z_e",
    "settling_time_theta_e",
    "rms_D_u_error",
    "rms_D_r_error",
    "max_abs_tau_u",
    "max_abs_tau_r",
    "int_abs_tau_u",
    "int_abs_tau_r",
];
const HEADER: &str = "t,x,y,phi,u,v,r,x_d,y_d,z_e,theta_e,u_e,r_e,alpha_u,alpha_r,tau_u,tau_r,D_u,D_u_hat,D_r,D_r_hat,W_u_norm,W_r_norm,E_u,E_r";

fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

fn run(args: &[&str], out: &Path) -> (std::process::Output, String, Value) {
    let o = Command::new(BIN)
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (o, csv, summary)
}

fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn shipped_scenarios_write_both_files_with_the_contracted_columns_and_keys() {
    for (file, name) in [("case1.toml", "case1"), ("case2.toml", "case2")] {
        let dir = tempfile::tempdir().unwrap();
        let (o, csv, s) = run(&[scenario(file).to_str().unwrap()], dir.path());
        assert_eq!(o.status.code(), Some(0), "{o:?}");
        assert_eq!(csv.lines().next(), Some(HEADER));
        let rows = rows(&csv);
        // 300 s at h = 0.01 s: k = 0..=30000, t = k·h exactly.
        assert_eq!(rows.len(), 30_001);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r.len(), 25);
            assert_eq!(r[0], k as f64 * 0.01, "row {k}");
            assert!(r.iter().all(|v| v.is_finite()));
        }
        for key in SUMMARY_KEYS {
            assert!(s.get(key).is_some(), "summary.json lacks {key}");
        }
        assert_eq!(s["scenario"], name);
        assert_eq!(s["controller"], "ft-ordcl");
        assert_eq!(s["status"], "completed");
        assert_eq!(s["error"], Value::Null);
        assert_eq!(s["steps"], 30_000);
        let metrics = s["metrics"].as_object().unwrap();
        for key in METRIC_KEYS {
            let v = &metrics[key];
            assert!(v.is_f64() || v.is_u64(), "{key} = {v}");
        }
        // The steady-state window's max |z_e| is the max over the CSV's last 100 s.
        let ss = rows
            .iter()
            .filter(|r| r[0] >= 200.0)
            .map(|r| r[9].abs())
            .fold(0.0, f64::max);
        assert_eq!(metrics["ss_max_abs_z_e"].as_f64(), Some(ss));
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains("completed") && stdout.contains("steady-state max |e|"),
            "{stdout}"
        );
    }
}

#[test]
fn controller_flag_overrides_the_scheme() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let case1 = scenario("case1.toml");
    let (_, _, ordcl) = run(&[case1.to_str().unwrap()], a.path());
    let (o, _, nn) = run(
        &[case1.to_str().unwrap(), "--controller", "ft-nn"],
        b.path(),
    );
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(nn["controller"], "ft-nn");
    // FT-NN's steady error is ~100× FT-ORDCL's (SPEC §11); 10× is a safe bound.
    let z = |s: &Value| s["metrics"]["ss_max_abs_z_e"].as_f64().unwrap();
    assert!(z(&nn) > 10.0 * z(&ordcl), "{} vs {}", z(&nn), z(&ordcl));
}

#[test]
fn log_every_keeps_every_kth_row_and_the_same_metrics() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let case2 = scenario("case2.toml");
    let (_, full, s_full) = run(&[case2.to_str().unwrap()], a.path());
    let (o, thin, s_thin) = run(&[case2.to_str().unwrap(), "--log-every", "7"], b.path());
    assert_eq!(o.status.code(), Some(0));
    let full: Vec<&str> = full.lines().collect();
    let thin: Vec<&str> = thin.lines().collect();
    // Header + rows k = 0, 7, …, 29995: ⌊30000/7⌋ + 1 = 4286 rows, each identical to the full
    // run's row k.
    assert_eq!(thin.len(), 1 + 4286);
    for (i, line) in thin.iter().enumerate().skip(1) {
        assert_eq!(*line, full[1 + (i - 1) * 7]);
    }
    assert_eq!(s_full["metrics"], s_thin["metrics"]);
    let o = Command::new(BIN)
        .args(["run", case2.to_str().unwrap(), "--log-every", "0", "--out"])
        .arg(b.path().join("zero"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!b.path().join("zero").exists());
}

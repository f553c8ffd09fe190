//! Numerical faults and the safety of outputs, end to end through the `coxswain` binary:
//! failed runs (exit code 1) keep their finite rows and a `"status": "failed"` summary,
//! successful runs exit 0, Ctrl-C exits 130 leaving nothing, and runs are deterministic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use serde_json::Value;
use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

struct Run {
    _dir: TempDir,
    out: PathBuf,
    output: Output,
}

impl Run {
    fn summary(&self) -> Value {
        serde_json::from_slice(&std::fs::read(self.out.join("summary.json")).unwrap()).unwrap()
    }

    fn csv(&self) -> String {
        std::fs::read_to_string(self.out.join("timeseries.csv")).unwrap()
    }

    fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.output.stderr).into_owned()
    }

    fn code(&self) -> Option<i32> {
        self.output.status.code()
    }
}

fn run(text: &str, extra: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let output = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    Run {
        _dir: dir,
        out,
        output,
    }
}

/// Parses the CSV; asserts the header, no `NaN`/`inf`/empty field, and returns the rows.
fn finite_rows(csv: &str) -> Vec<Vec<f64>> {
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    let schema = coxswain::log::LogSchema::new(coxswain::control::ftordcl::CHANNELS, true);
    assert_eq!(header, schema.names().collect::<Vec<_>>().join(","));
    let lower = csv.to_ascii_lowercase();
    assert!(
        !lower.contains("nan") && !lower.contains("inf"),
        "non-finite text in the CSV"
    );
    lines
        .map(|l| {
            let row: Vec<f64> = l.split(',').map(|f| f.parse::<f64>().unwrap()).collect();
            assert_eq!(row.len(), 25);
            assert!(row.iter().all(|v| v.is_finite()));
            row
        })
        .collect()
}

/// The files of `dir`, by name.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn assert_failed(r: &Run, error_contains: &[&str]) -> Vec<Vec<f64>> {
    assert_eq!(r.code(), Some(1), "stderr: {}", r.stderr());
    assert_eq!(names(&r.out), ["summary.json", "timeseries.csv"]);
    let s = r.summary();
    assert_eq!(s["status"], "failed");
    let error = s["error"].as_str().unwrap();
    for part in error_contains {
        assert!(error.contains(part), "{part:?} not in {error:?}");
    }
    assert!(r.stderr().contains("error: run failed: "), "{}", r.stderr());
    let rows = finite_rows(&r.csv());
    assert_eq!(s["rows"].as_u64().unwrap() as usize, rows.len());
    // The last good state is the last CSV row (none when the first step failed). serde_json
    // parses floats to within an ulp only (its `float_roundtrip` feature is off), hence the
    // tolerance: the writer itself prints shortest round-trip digits.
    let ls = &s["last_state"];
    match rows.last() {
        None => assert!(ls.is_null()),
        Some(last) => {
            for (i, key) in ["t", "x", "y", "phi", "u", "v", "r"].iter().enumerate() {
                let json = ls[key].as_f64().unwrap();
                let tolerance = 2.0 * f64::EPSILON * json.abs().max(last[i].abs());
                assert!(
                    (json - last[i]).abs() <= tolerance,
                    "last_state.{key}: {json} vs {}",
                    last[i]
                );
            }
        }
    }
    rows
}

#[test]
fn unstable_weight_update_fails_with_its_numbers() {
    // Paper gains, step 0.02, tau_d 0.1: h*gamma_u*k_wu*|p|^2 reaches 2 at t = 0.06 s.
    let r = run(
        "duration = 2\nstep = 0.02\n[controller]\ntau_d = 0.1\n",
        &[],
    );
    let rows = assert_failed(
        &r,
        &[
            "t = 0.06 s",
            "forward-Euler update of W_u is unstable",
            "h*gamma*k_w*|p|^2",
            "h = 0.02 s",
            "gamma = 100",
            "k_w = 50",
            "tau_d = 0.1 s",
        ],
    );
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.02, 0.04]);
}

#[test]
fn stability_warning_once_above_one() {
    // tau_d = 0.06 at step 0.01 peaks at about 1.12: a warning, not a failure.
    let r = run("duration = 2\n[controller]\ntau_d = 0.06\n", &[]);
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    let warnings: Vec<&str> = r
        .stderr()
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .map(|_| "w")
        .collect();
    assert_eq!(warnings.len(), 1, "{}", r.stderr());
    assert!(r.stderr().contains("h*gamma*k_w*|p|^2 reached"));
    let s = r.summary();
    assert_eq!(s["warnings"].as_array().unwrap().len(), 1);
    let max = s["max_weight_update_stability"].as_f64().unwrap();
    assert!(max > 1.0 && max < 2.0, "{max}");
}

#[test]
fn divergence_fails() {
    let r = run("duration = 10\n[limits]\nmax_speed = 0.5\n", &[]);
    assert_failed(
        &r,
        &[
            "divergence: |u|",
            "exceeds the bound 5e-1",
            "state (x, y, phi, u, v, r)",
        ],
    );
}

#[test]
fn input_divergence_fails() {
    let r = run("duration = 10\n[limits]\nmax_tau_u = 1000\n", &[]);
    let rows = assert_failed(&r, &["t = 0 s", "divergence: |tau_u|"]);
    assert!(rows.is_empty());
}

#[test]
fn range_singularity_fails() {
    // z_s starts at 22.4 m and falls towards z0 = 10 m: below min_z_s = 22 m it is "singular".
    let r = run("duration = 10\n[controller]\nmin_z_s = 22\n", &[]);
    assert_failed(&r, &["singularity of alpha_r (28)", "below 2.2e1 m"]);
}

#[test]
fn bearing_singularity_fails() {
    let r = run("duration = 10\n[controller]\nmin_cos_theta_e = 0.9\n", &[]);
    assert_failed(&r, &["singularity of alpha_u (13)", "|cos(theta_e)|"]);
}

#[test]
fn completed_run_exits_0_with_finite_rows() {
    let r = run("duration = 3\n", &[]);
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    assert_eq!(names(&r.out), ["summary.json", "timeseries.csv"]);
    let s = r.summary();
    assert_eq!(s["status"], "completed");
    assert!(s["error"].is_null());
    assert_eq!(finite_rows(&r.csv()).len(), 301);
    // Decimated: rows 0, 10, …, 300.
    let r = run("duration = 3\n", &["--log-every", "10"]);
    assert_eq!(finite_rows(&r.csv()).len(), 31);
}

#[test]
fn outputs_are_bit_identical_across_runs() {
    let text = "duration = 5\n[disturbance]\ncase = 2\n";
    let a = run(text, &[]);
    let b = run(text, &[]);
    assert_eq!(a.code(), Some(0));
    assert_eq!(b.code(), Some(0));
    assert_eq!(
        std::fs::read(a.out.join("timeseries.csv")).unwrap(),
        std::fs::read(b.out.join("timeseries.csv")).unwrap()
    );
    let strip = |mut v: Value| {
        v.as_object_mut().unwrap().remove("scenario");
        v
    };
    assert_eq!(strip(a.summary()), strip(b.summary()));
}

#[test]
fn ctrl_c_leaves_nothing_under_a_final_name() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, "duration = 1e5\n").unwrap();
    let out = dir.path().join("out");
    let child = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        // 10⁴ rows: a CSV estimate that fits any disk (the free-space check stays out of it).
        .args(["--log-every", "1000"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait (up to 30 s, for a loaded machine) until the run is under way: its temporary CSV
    // exists in --out.
    let started = std::time::Instant::now();
    while !out.is_dir() || names(&out).is_empty() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "the run never started"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    // Nothing stands under a final name yet.
    assert!(!out.join("timeseries.csv").exists() && !out.join("summary.json").exists());
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "stderr: {stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    // The run created --out and left nothing in it, so it removed it again.
    assert!(
        !out.exists(),
        "leftover --out: {:?}",
        out.is_dir().then(|| names(&out))
    );
}

#[test]
fn non_finite_plant_quantity_fails_before_it_is_logged() {
    // Finite coefficients whose sum overflows: the lumped D_u of (42) is inf − inf at t = 0.
    let r = run(
        "duration = 1\n[disturbance]\ndisturbance_scale = 1e306\n",
        &[],
    );
    let rows = assert_failed(&r, &["t = 0 s", "the plant's D_u is not finite"]);
    assert!(rows.is_empty());
}

#[test]
fn non_finite_state_fails() {
    // Vanishing inertia: the first RK4 step overflows.
    let r = run(
        "duration = 1\n[vessel]\nm11 = 1e-300\nm22 = 1e-300\nm33 = 1e-300\n",
        &[],
    );
    let rows = assert_failed(&r, &["t = 0.01 s", "the plant state is not finite"]);
    assert_eq!(rows.len(), 1);
}

#[test]
fn non_finite_control_fails() {
    let r = run("duration = 1\n[controller]\nz0 = 1e308\n", &[]);
    assert_failed(&r, &["t = 0 s", "tau_u is not finite"]);
}

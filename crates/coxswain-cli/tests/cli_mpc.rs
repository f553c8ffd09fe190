//! The MPC baseline (CONTROL §3) through the `coxswain` binary: its bad input (one line
//! naming the key, exit 2, nothing written), and a run whose every command keeps the limits.

use std::path::PathBuf;
use std::process::{Command, Output};

use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

/// A short Case-1 run with the MPC: 20 s at h = 0.01 s, T_s = 0.1 s.
const BASE: &str = "name = \"mpc\"\nduration = 20.0\nstep = 0.01\n";

fn run(dir: &TempDir, text: &str) -> (Output, PathBuf, PathBuf) {
    let file = dir.path().join("s.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    (o, file, out)
}

/// Asserts exit 2, nothing written, and a problem line naming `key` = `value` with `rule`.
fn rejects(controller: &str, key: &str, value: &str, rule: &str) {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("{BASE}[controller]\nscheme = \"mpc\"\n{controller}\n");
    let (o, file, out) = run(&dir, &text);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!out.exists(), "--out must not be created on bad input");
    let wanted = format!(
        "error: {}: key `controller.{key}` = {value}: ",
        file.display()
    );
    assert!(
        err.lines()
            .any(|l| l.starts_with(&wanted) && l.contains(rule)),
        "no line {wanted:?} with {rule:?} in:\n{err}"
    );
}

#[test]
fn horizon_zero_is_rejected() {
    rejects(
        "horizon = 0",
        "horizon",
        "0",
        "must be an integer from 1 to 200",
    );
}

#[test]
fn a_period_that_is_not_a_whole_number_of_steps_is_rejected() {
    rejects(
        "period = 0.015",
        "period",
        "0.015",
        "must be a whole number (at least 1) of steps of 0.01 s",
    );
    // Shorter than one step: zero steps per period.
    rejects(
        "period = 0.004",
        "period",
        "0.004",
        "must be a whole number",
    );
}

#[test]
fn limits_with_min_at_or_above_max_are_rejected() {
    rejects(
        "tau_u_min = 2e5\ntau_u_max = 1e5",
        "tau_u_min",
        "200000",
        "must be below tau_u_max = 100000",
    );
    rejects("tau_r_max = 0", "tau_r_max", "0", "must be finite and > 0");
    rejects(
        "rate_u = -1",
        "rate_u",
        "-1",
        "must be > 0 (inf for no bound)",
    );
}

#[test]
fn non_positive_weights_are_rejected_where_not_allowed() {
    rejects("q_p = 0", "q_p", "0", "must be finite and > 0");
    rejects("r_u = -1e-12", "r_u", "-1e-12", "must be finite and >= 0");
    rejects(
        "disturbance_gain = 1.5",
        "disturbance_gain",
        "1.5",
        "must be at most 1",
    );
}

/// The time series' column `name`.
fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// Over a run with an actuator whose limits are tighter than the MPC's defaults, the MPC
/// takes the actuator's limits and rates (the world-following keys), and every command is
/// within them and changes by at most ρ T_s, only at a solve.
#[test]
fn every_command_keeps_the_limits_it_took_from_the_actuator() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{BASE}[controller]\nscheme = \"mpc\"\n[actuator]\ntau_u_min = -1e5\ntau_u_max = 1.5e5\ntau_r_max = 3e6\nrate_u = 1e5\nrate_r = 2e6\n"
    );
    let (o, _, out) = run(&dir, &text);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let tau_u = column(&csv, "tau_u");
    let tau_r = column(&csv, "tau_r");
    let status = column(&csv, "mpc_status");
    assert_eq!(tau_u.len(), 2001);
    // ρ T_s with T_s = 0.1 s; a command changes only at a solve (every tenth step).
    // Plus rounding: the bound τ_prev ± ρ T_s and this difference are each rounded once (an
    // ulp of |τ| ≤ 3e6 is below 1e-9).
    let (du, dr) = (1e5 * 0.1 + 1e-9, 2e6 * 0.1 + 1e-9);
    let (mut prev_u, mut prev_r) = (0.0, 0.0);
    let mut at_limit = 0;
    for k in 0..tau_u.len() {
        assert!(
            (-1e5..=1.5e5).contains(&tau_u[k]),
            "tau_u[{k}] = {}",
            tau_u[k]
        );
        assert!(
            (-3e6..=3e6).contains(&tau_r[k]),
            "tau_r[{k}] = {}",
            tau_r[k]
        );
        assert!(
            (tau_u[k] - prev_u).abs() <= du,
            "step {k}: Δτ_u = {}",
            tau_u[k] - prev_u
        );
        assert!(
            (tau_r[k] - prev_r).abs() <= dr,
            "step {k}: Δτ_r = {}",
            tau_r[k] - prev_r
        );
        if k % 10 != 0 {
            assert_eq!((tau_u[k], tau_r[k]), (prev_u, prev_r), "held at step {k}");
            assert_eq!(status[k], 0.0);
        } else {
            assert!(
                status[k] == 1.0 || status[k] == 2.0,
                "step {k}: status {}",
                status[k]
            );
        }
        if tau_u[k] == 1.5e5 || tau_u[k] == -1e5 || tau_r[k].abs() == 3e6 {
            at_limit += 1;
        }
        (prev_u, prev_r) = (tau_u[k], tau_r[k]);
    }
    // The start is 190 m from the desired point: the limits are reached, so the test bites.
    assert!(
        at_limit > 0,
        "no command at a limit: the limits were never tested"
    );
    // No wall-clock time by default: the column is 0 and the run reproducible.
    assert!(column(&csv, "mpc_solve_time").iter().all(|t| *t == 0.0));
}

/// A period longer than the nominal model's shortest time constant is refused: the supply
/// vessel's sway, m22 / d22 = 177.9e3 / 147e3 = 1.210 s (at T_s = 10 s one RK4 step of the
/// prediction is past its stability limit, and the run ended in `mpc_cost is not finite`).
#[test]
fn a_period_beyond_the_models_time_constant_is_rejected() {
    rejects(
        "period = 10.0",
        "period",
        "10",
        "must be at most 1.210 s, the nominal model's shortest time constant",
    );
    rejects("period = 1.5", "period", "1.5", "must be at most 1.210 s");
}

/// The MPC on CyberShip II (`scenarios/cs2-circle.toml`, 4650 times lighter than the supply
/// vessel) with the supply vessel's limits: refused before anything is written, each default
/// limit named with the key to set (it ended at 0.4 s in `mpc_cost is not finite (NaN)`).
/// With the limits given it runs.
#[test]
fn on_cybership_ii_the_supply_vessels_limits_are_refused() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/cs2-circle.toml"))
        .unwrap()
        .replace("duration = 200.0", "duration = 1.0");
    let run_mpc = |text: &str| {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("cs2.toml");
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join("out");
        let o = Command::new(BIN)
            .arg("run")
            .arg(&file)
            .args(["--controller", "mpc", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        (o, file, out.exists(), dir)
    };
    let (o, file, written, _dir) = run_mpc(&text);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!written, "--out must not be created on bad input");
    for (key, value) in [
        ("tau_u_min", "-300000"),
        ("tau_u_max", "300000"),
        ("tau_r_max", "5000000"),
    ] {
        let wanted = format!(
            "error: {}: key `controller.{key}` = {value}: is the supply vessel's default",
            file.display()
        );
        assert!(
            err.lines().any(|l| l.starts_with(&wanted)
                && l.contains("m11 = 25.8 kg")
                && l.contains("set controller.tau_u_min, tau_u_max and tau_r_max")),
            "no line {wanted:?} in:\n{err}"
        );
    }
    // An [actuator]'s limits are limits given: FT-ORDCL's peaks on this circle are 9.6 N and
    // 3.2 N·m, so twice those.
    let (o, _, written, _dir) = run_mpc(&format!(
        "{text}\n[actuator]\ntau_u_min = -20.0\ntau_u_max = 20.0\ntau_r_max = 6.5\n"
    ));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(written);
}

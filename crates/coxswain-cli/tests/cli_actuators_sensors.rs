//! `[actuator]` and `[sensor]` end to end through the `coxswain` binary: bad values exit with
//! code 2, every problem named on its own line, nothing written; a configured model adds its
//! columns and metrics, and only then; the same seed writes the same bytes.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;

use common::{stderr, sweep_text};

/// The paper's Case 1 for `duration` seconds, with `extra` TOML appended.
fn scenario(duration: f64, extra: &str) -> String {
    common::shipped_scenario("case1", duration, extra)
}

/// `coxswain run` of `text` (written to `DIR/world.toml`): its output and `--out`.
fn run(dir: &Path, text: &str) -> (Output, PathBuf) {
    common::run_text(dir, "world.toml", text)
}

#[test]
fn bad_actuator_and_sensor_values_are_all_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        10.0,
        "[actuator]\ntau_u_min = 2e5\ntau_u_max = 1e5\ntau_r_max = -3e6\nrate_u = -1.0\n\
         time_constant = 0.001\n\n[sensor]\nnoise_x = -0.5\nsample_period = 0.015\n\
         delay = 0.025\nseed = -1\n",
    );
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists(), "--out must not be created on bad input");
    assert!(o.stdout.is_empty());
    let err = stderr(&o);
    for (key, value, rule) in [
        ("actuator.tau_u_min", "200000", "must be <= 0"),
        (
            "actuator.tau_u_min",
            "200000",
            "must not exceed tau_u_max = 100000",
        ),
        ("actuator.tau_r_max", "-3000000", "must be > 0"),
        ("actuator.rate_u", "-1", "must be > 0"),
        (
            "actuator.time_constant",
            "0.001",
            "at least the plant's RK4 step 0.01 s",
        ),
        ("sensor.noise_x", "-0.5", "must be finite and >= 0"),
        (
            "sensor.sample_period",
            "0.015",
            "must be a whole number of steps (step = 0.01 s)",
        ),
        (
            "sensor.delay",
            "0.025",
            "must be a whole number of steps (step = 0.01 s)",
        ),
        ("sensor.seed", "-1", "must be an integer from 0"),
    ] {
        let wanted = format!("key `{key}` = {value}: ");
        assert!(
            err.lines().any(|l| l.contains(&wanted) && l.contains(rule)),
            "no line with {wanted:?} and {rule:?} in:\n{err}"
        );
    }
    // One line per problem, each naming the file.
    let file = dir.path().join("world.toml").display().to_string();
    let lines = err
        .lines()
        .filter(|l| l.starts_with(&format!("error: {file}: key `")))
        .count();
    assert_eq!(lines, 9, "{err}");
}

#[test]
fn a_wrong_type_and_an_unknown_key_in_the_world_tables_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        10.0,
        "[actuator]\ntau_u_max = \"big\"\nlag = 1.0\n\n[sensor]\nnoise = 0.5\n",
    );
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
    let err = stderr(&o);
    for wanted in [
        "key `actuator.tau_u_max` = \"big\": must be a number",
        "key `actuator.lag` = 1.0: unknown key (expected one of: tau_u_min, tau_u_max",
        "key `sensor.noise` = 0.5: unknown key (expected one of: seed, noise_x",
    ] {
        assert!(err.contains(wanted), "{wanted:?} not in:\n{err}");
    }
}

fn header(out: &Path) -> Vec<String> {
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    csv.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect()
}

fn metrics(out: &Path) -> serde_json::Map<String, serde_json::Value> {
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    summary["metrics"].as_object().unwrap().clone()
}

/// Without the tables: today's 25 columns and 16 metrics. An empty `[actuator]` adds the
/// applied columns right after the command's and `time_saturated_*` (0: nothing clipped); an
/// empty `[sensor]` adds the measured state after the errors. The saturated scenario clips.
#[test]
fn a_configured_model_adds_its_columns_and_metrics_and_only_then() {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(dir.path(), &scenario(2.0, ""));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let plain = header(&out);
    assert_eq!(plain.len(), 25);
    assert!(
        !plain
            .iter()
            .any(|c| c.ends_with("_applied") || c.ends_with("_meas"))
    );
    assert!(!metrics(&out).contains_key("time_saturated_u"));
    assert_eq!(metrics(&out).len(), 16);

    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(dir.path(), &scenario(2.0, "[actuator]\n\n[sensor]\n"));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let world = header(&out);
    assert_eq!(world.len(), 25 + 2 + 6);
    let at = |name: &str| world.iter().position(|c| c == name).unwrap();
    assert_eq!(at("tau_u_applied"), at("tau_r") + 1);
    assert_eq!(at("tau_r_applied"), at("tau_r") + 2);
    assert_eq!(at("x_meas"), at("theta_e") + 1);
    assert_eq!(at("r_meas"), at("theta_e") + 6);
    let m = metrics(&out);
    assert_eq!(m["time_saturated_u"], 0.0);
    assert_eq!(m["time_saturated_r"], 0.0);

    // The saturated scenario's limits clip FT-ORDCL's start (peaks 2.8e5 N, 4.7e6 N·m).
    let dir = tempfile::tempdir().unwrap();
    let saturated =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1-saturated.toml");
    let text = std::fs::read_to_string(saturated)
        .unwrap()
        .replace("duration = 300.0", "duration = 5.0");
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let m = metrics(&out);
    assert!(m["time_saturated_u"].as_f64().unwrap() > 0.0, "{m:?}");
    assert!(m["max_abs_tau_u"].as_f64().unwrap() > 1.5e5, "{m:?}");
}

#[test]
fn the_same_seed_writes_the_same_bytes_and_another_seed_others() {
    let noisy = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1-noisy.toml");
    let text = std::fs::read_to_string(noisy)
        .unwrap()
        .replace("duration = 300.0", "duration = 3.0");
    let bytes = |text: &str| {
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(dir.path(), text);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        std::fs::read(out.join("timeseries.csv")).unwrap()
    };
    let a = bytes(&text);
    assert_eq!(a, bytes(&text));
    assert_ne!(a, bytes(&text.replace("seed = 1", "seed = 2")));
}

/// The shipped `sweeps/realistic.toml`, cut to 2 runs of 20 s on one seed (its CI cost): it
/// reads, runs every variant on the same draws, and draws each varied key within its range.
#[test]
fn the_realistic_sweep_runs_with_few_draws() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("sweeps/realistic.toml")).unwrap();
    assert!(text.contains("runs = 100"));
    assert!(text.contains("replicates = 3 "));
    let base = root.join("scenarios/case1-physical.toml");
    let text = text
        .replace("runs = 100", "runs = 2")
        .replace("replicates = 3 ", "replicates = 1 ")
        .replace(
            "\"../scenarios/case1-physical.toml\"",
            &format!("{:?}", base.display().to_string()),
        )
        .replace("[base_overrides]\n", "[base_overrides]\nduration = 20.0\n");
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = sweep_text(dir.path(), "realistic.toml", &text);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // The three controllers, their anti-windup (CONTROL §1, docs/control.md) and navigation
    // filter (CONTROL §2, docs/navigation.md) variants, and both remedies together.
    let names = [
        "ft-ordcl",
        "ft-nn",
        "pid",
        "ft-ordcl-aw",
        "pid-aw",
        "ft-ordcl-ekf",
        "pid-ekf",
        "ft-ordcl-aw-ekf",
        "pid-aw-ekf",
        "mpc",
        "mpc-ekf",
    ];
    assert_eq!(rows.len(), 2 * names.len());
    let variants: Vec<&str> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(variants, [names, names].concat());
    for (key, lo, hi) in [
        ("current_speed", 0.0, 0.5),
        ("current_direction", 0.0, std::f64::consts::TAU),
        ("actuator.tau_u_max", 1.5e5, 5.6e5),
        ("actuator.tau_u_min", -5.6e5, -1.0e5),
        ("actuator.tau_r_max", 3.0e6, 9.4e6),
        ("sensor.noise_scale", 0.0, 1.0),
        ("initial.x", 20.0, 50.0),
        ("initial.y", 170.0, 210.0),
        ("initial.phi", -0.3628318530717959, 0.2371681469282041),
        ("initial.u", -2.0, 2.0),
        ("reference.radius", 180.0, 220.0),
        ("reference.angular_rate", 0.016, 0.024),
    ] {
        let i = header.iter().position(|h| *h == key).unwrap();
        for row in &rows {
            let v: f64 = row[i].parse().unwrap();
            assert!((lo..=hi).contains(&v), "{key} = {v}");
        }
        // The same draws for every variant of a run.
        assert!(rows[0][i] == rows[1][i] && rows[1][i] == rows[2][i]);
    }
}

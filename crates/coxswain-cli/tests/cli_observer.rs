//! `[observer]` (the navigation filter of CONTROL §2) end to end through the `coxswain` binary:
//! bad values exit with code 2, every problem named on its own line, nothing written; the
//! filter adds its columns (estimate, NIS, and the bias forces with bias states), and only when
//! configured; the shipped 10 Hz scenario with the filter runs.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;

use common::stderr;

/// `scenarios/NAME.toml` cut to `duration` seconds, with `extra` TOML appended.
fn scenario(name: &str, duration: f64, extra: &str) -> String {
    common::shipped_scenario(name, duration, extra)
}

/// `coxswain run` of `text` (written to `DIR/observer.toml`): its output and `--out`.
fn run(dir: &Path, text: &str) -> (Output, PathBuf) {
    common::run_text(dir, "observer.toml", text)
}

/// The problem lines of `o` (`error: FILE: key …`).
fn problem_lines(dir: &Path, o: &Output) -> Vec<String> {
    let file = dir.join("observer.toml").display().to_string();
    stderr(o)
        .lines()
        .filter(|l| l.starts_with(&format!("error: {file}: key `")))
        .map(str::to_owned)
        .collect()
}

#[test]
fn bad_filter_values_are_all_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        "case1-noisy",
        10.0,
        "[observer]\nkind = \"ukf\"\nmeasure_x = false\nmeasure_y = false\nmeasure_phi = false\n\
         measure_u = false\nmeasure_v = false\nmeasure_r = false\nq_v = 0.0\nq_b_r = -1.0\n\
         r_x = -0.25\np0_phi = 0\nbias_time_constant = 0.0\n",
    );
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists(), "--out must not be created on bad input");
    assert!(o.stdout.is_empty());
    let lines = problem_lines(dir.path(), &o);
    for (key, value, rule) in [
        ("observer.kind", "\"ukf\"", "must be \"ekf\""),
        (
            "observer.measure_*",
            "false",
            "at least one channel (measure_x",
        ),
        ("observer.q_v", "0", "must be finite and > 0"),
        ("observer.q_b_r", "-1", "must be finite and > 0"),
        ("observer.r_x", "-0.25", "must be finite and >= 0"),
        ("observer.p0_phi", "0", "must be finite and > 0"),
        ("observer.bias_time_constant", "0", "must be > 0"),
    ] {
        let wanted = format!("key `{key}` = {value}: ");
        assert!(
            lines
                .iter()
                .any(|l| l.contains(&wanted) && l.contains(rule)),
            "no line with {wanted:?} and {rule:?} in:\n{}",
            stderr(&o)
        );
    }
    assert_eq!(lines.len(), 7, "{}", stderr(&o));
}

#[test]
fn a_filter_needs_a_sensor_and_its_keys_are_checked_by_name_and_type() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        "case1",
        10.0,
        "[observer]\nbias = \"yes\"\nmeasured = [\"x\"]\n",
    );
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
    let err = stderr(&o);
    for wanted in [
        "key `observer.bias` = \"yes\": must be true or false",
        "key `observer.measured` = [\"x\"]: unknown key (expected one of: kind, measure_x",
        "key `observer` = a table: needs a [sensor] table",
    ] {
        assert!(err.contains(wanted), "{wanted:?} not in:\n{err}");
    }
}

fn header(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    text.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect()
}

/// The filter's columns come after the measured state, the bias's only with bias states, and
/// none without `[observer]`; every value is a finite number.
#[test]
fn the_filter_adds_its_columns_and_only_then() {
    let estimate = ["x_hat", "y_hat", "phi_hat", "u_hat", "v_hat", "r_hat"];
    let bias = ["b_u_hat", "b_v_hat", "b_r_hat"];
    for (extra, with_filter, with_bias) in [
        ("", false, false),
        ("[observer]\n", true, false),
        ("[observer]\nkind = \"ekf\"\nbias = true\n", true, true),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(dir.path(), &scenario("case1-noisy-10hz", 2.0, extra));
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let h = header(&out);
        let has = |c: &str| h.iter().any(|n| n == c);
        for c in estimate.iter().chain(&["nis", "nis_dof"]) {
            assert_eq!(has(c), with_filter, "{c} in {h:?}");
        }
        for c in bias {
            assert_eq!(has(c), with_bias, "{c} in {h:?}");
        }
        if with_filter {
            let after = h.iter().position(|n| n == "r_meas").unwrap();
            assert_eq!(h[after + 1], "x_hat");
            let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
            let dof = h.iter().position(|n| n == "nis_dof").unwrap();
            for (k, line) in text.lines().skip(1).enumerate() {
                let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
                assert!(values.iter().all(|v| v.is_finite()), "row {k}: {line}");
                // A sample every 10 steps (10 Hz at 0.01 s), all six channels measured.
                let want = if k % 10 == 0 { 6.0 } else { 0.0 };
                assert_eq!(values[dof], want, "row {k}");
            }
        }
    }
}

/// The shipped `scenarios/case1-noisy-10hz-ekf.toml`, cut to 20 s: it reads and completes; the
/// same file twice writes the same bytes.
#[test]
fn the_shipped_filter_scenario_runs() {
    let bytes = || {
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(dir.path(), &scenario("case1-noisy-10hz-ekf", 20.0, ""));
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        std::fs::read(out.join("timeseries.csv")).unwrap()
    };
    assert_eq!(bytes(), bytes());
}

//! The library's `compare` with a controller defined here, in the test: a constant surge
//! thrust, no channels, no estimates. It runs beside a registered scheme without any other
//! file knowing about it, and its files and metrics land where they belong.

mod common;

use std::path::Path;

use coxswain::control::{Channel, ControlError, ControlInput, ControlOutput, Controller};
use coxswain_cli::compare::{DrawOptions, compare_drawn};
use coxswain_studies::compare::{CompareOptions, Entry, compare};
use coxswain_studies::output::format_significant;
use coxswain_studies::scenario::{self, CheckedScenario};
use serde_json::Value;

/// `τ = (1e4 N, 0)` whatever happens.
struct ConstantThrust;

impl Controller for ConstantThrust {
    fn channels(&self) -> &[Channel] {
        &[]
    }

    fn step(
        &mut self,
        _input: &ControlInput,
        _diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        Ok(ControlOutput {
            tau_u: 1e4,
            tau_r: 0.0,
            estimate: None,
        })
    }

    fn reset(&mut self) {}
}

/// Case 1, shortened to 60 s (past the 50-s transient of the estimate errors).
fn short_case1() -> CheckedScenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.replace("duration = 300.0", "duration = 60.0");
    scenario::from_str(&text, "case1.toml", "case1").unwrap()
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_controller_defined_in_a_test_runs_through_compare() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let s = short_case1();
    let entries = vec![
        Entry::scheme(&s, "ft-ordcl", "case1.toml").unwrap(),
        Entry::custom("thrust", |_| Ok(Box::new(ConstantThrust) as _))
            .describe("tau_u = 1e4 N, tau_r = 0"),
    ];
    let (c, _) = compare_drawn(
        &s,
        entries,
        &out,
        &CompareOptions::default(),
        &DrawOptions::default(),
    )
    .unwrap();
    assert_eq!(c.runs.len(), 2);
    assert_eq!(c.failed().count(), 0);

    // The toy's time series: the simulator's columns only, the constant thrust in them.
    let csv = std::fs::read_to_string(out.join("thrust/timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("t,x,y,phi,u,v,r,x_d,y_d,z_e,theta_e,tau_u,tau_r,D_u,D_r")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6001);
    assert!(rows.iter().all(|r| r.split(',').nth(11) == Some("10000")));
    let summary = json(&out.join("thrust/summary.json"));
    assert_eq!(summary["controller"], "thrust");
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["metrics"]["rms_D_u_error"], Value::Null);
    assert_eq!(summary["metrics"]["max_abs_tau_u"], 1e4);
    let ordcl = json(&out.join("ft-ordcl/summary.json"));
    assert_eq!(ordcl["controller"], "ft-ordcl");
    assert!(ordcl["metrics"]["rms_D_u_error"].is_f64());

    // metrics.json: each controller's values in its own place.
    let m = json(&out.join("metrics.json"));
    assert_eq!(m["scenario"], "case1");
    assert_eq!(m["controllers"], serde_json::json!(["ft-ordcl", "thrust"]));
    let metrics = m["metrics"].as_object().unwrap();
    assert_eq!(metrics.len(), coxswain::metrics::METRICS.len());
    for (key, line) in metrics {
        assert_eq!(line["values"][0], ordcl["metrics"][key], "{key}");
        assert_eq!(line["values"][1], summary["metrics"][key], "{key}");
        assert_eq!(line["ratios"][0], Value::Null, "{key}");
        match (line["values"][1].as_f64(), line["values"][0].as_f64()) {
            (Some(a), Some(b)) if b != 0.0 => {
                assert_eq!(line["ratios"][1].as_f64(), Some(a / b), "{key}")
            }
            _ => assert_eq!(line["ratios"][1], Value::Null, "{key}"),
        }
    }
    assert_eq!(metrics["rms_D_u_error"]["values"][1], Value::Null);

    // metrics.md: a valid table, each value in its controller's column.
    let md = std::fs::read_to_string(out.join("metrics.md")).unwrap();
    let tables = common::checked_md_tables(&md, 5);
    assert_eq!(tables.len(), 1);
    assert_eq!(
        tables[0].header,
        ["metric", "unit", "ft-ordcl", "thrust", "thrust / ft-ordcl"]
    );
    for row in &tables[0].rows {
        let key = row[0].rsplit(['(', ')']).nth(1).unwrap();
        let line = &metrics[key];
        assert_eq!(row[1], line["unit"].as_str().unwrap());
        assert_eq!(
            row[2],
            format_significant(line["values"][0].as_f64()),
            "{key}"
        );
        assert_eq!(
            row[3],
            format_significant(line["values"][1].as_f64()),
            "{key}"
        );
        assert_eq!(
            row[4],
            format_significant(line["ratios"][1].as_f64()),
            "{key}"
        );
    }
    let d_u = tables[0]
        .rows
        .iter()
        .find(|r| r[0].contains("rms_D_u_error"))
        .unwrap();
    assert_eq!(d_u[3], "–");

    // The report: the toy's description, the scheme's resolved parameters.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("tau_u = 1e4 N, tau_r = 0"));
    assert!(html.contains("scheme = &quot;ft-ordcl&quot;"));
    assert!(!html.contains("<script") && !html.contains("http://"));
}

#[test]
fn bad_entries_are_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let s = short_case1();
    let entries = vec![
        Entry::custom("a", |_| Ok(Box::new(ConstantThrust) as _)),
        Entry::custom("a", |_| Ok(Box::new(ConstantThrust) as _)),
        Entry::custom("figures", |_| Ok(Box::new(ConstantThrust) as _)),
        Entry::custom("broken", |_| anyhow::bail!("no such gain")),
    ];
    let Err(f) = compare(&s, entries, &out, &CompareOptions::default()) else {
        panic!("accepted");
    };
    assert_eq!(f.code, 2);
    assert!(f.message.contains("\"a\" is given twice"), "{}", f.message);
    assert!(f.message.contains("\"figures\""), "{}", f.message);
    assert!(
        f.message
            .contains("broken: cannot build the controller: no such gain"),
        "{}",
        f.message
    );
    assert!(!out.exists());
    let Err(f) = compare(&s, Vec::new(), &out, &CompareOptions::default()) else {
        panic!("accepted");
    };
    assert!(f.message.contains("no controllers"), "{}", f.message);
    assert!(!out.exists());
}

#[test]
fn the_table_check_sees_an_unescaped_pipe() {
    let good = "| metric | a |\n|---|---:|\n| max \\|x\\| | 1 |\n";
    assert_eq!(common::checked_md_tables(good, 2)[0].rows[0][0], "max |x|");
    let bad = "| metric | a |\n|---|---:|\n| max |x| | 1 |\n";
    assert_eq!(common::raw_cells(bad.lines().nth(2).unwrap()).len(), 4);
    assert!(std::panic::catch_unwind(|| common::checked_md_tables(bad, 2)).is_err());
}

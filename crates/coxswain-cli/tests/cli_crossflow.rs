//! The hull's cross-flow drag (BOATS §1.2) through the `coxswain` binary and the scenario
//! reader: `vessels/supply-crossflow.toml` is the supply vessel with it and checks; a run on it
//! brakes sway as the closed form of its sway equation says, where the paper's uncertain
//! dynamics make the same sway escape; a bad `[crossflow]` table exits with code 2, naming its
//! key, and writes nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use coxswain::vessel::{CrossFlowSpec, DragCoefficient, VesselParams, VesselSpec};
use coxswain_studies::scenario;

mod common;

use common::has_line as has;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The vessel file `name` of the repository, as a scenario in another directory names it.
fn vessel(name: &str) -> String {
    repo().join("vessels").join(name).display().to_string()
}

/// A scenario on `vessel_file` coasting open loop (no input) from pure sway `v0`, with SPEC
/// §2's uncertainty scaled by `f` and no disturbance, for `duration` s.
fn coasting(vessel_file: &str, v0: f64, f: f64, duration: f64) -> String {
    format!(
        "name = \"coast\"\nduration = {duration}\nstep = 0.01\nvessel = {vessel_file:?}\n\n\
         [initial]\nx = 0.0\ny = 0.0\nphi = 0.0\nu = 0.0\nv = {v0}\nr = 0.0\n\n\
         [disturbance]\nuncertainty_scale = {f}\ndisturbance_scale = 0\n\n\
         [reference]\nkind = \"line\"\nx0 = 0.0\ny0 = 0.0\nvx = 1.0\nvy = 0.0\n\n\
         [controller]\nscheme = \"open-loop\"\nschedule = [[0, 0, 0]]\n"
    )
}

/// Runs `text` as a scenario: the exit code, stderr and the `(t, v)` rows of its time series.
fn run(text: &str) -> (Option<i32>, String, Vec<(f64, f64)>) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let o: Output = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap_or_default();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let rows = match (col("t"), col("v")) {
        (Some(t), Some(v)) => lines
            .map(|l| {
                let cells: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
                (cells[t], cells[v])
            })
            .collect(),
        _ => Vec::new(),
    };
    (o.status.code(), stderr, rows)
}

/// `a = d22 / m22` (1/s) and `b = c / m22` (1/m) of the supply vessel's sway equation
/// `v̇ = −a v − b |v| v` with its hull's cross-flow drag, `c = ½ ρ T C_d (21 L / 20)` (every
/// strip sees `v` in pure sway).
fn sway_coefficients() -> (f64, f64) {
    let p = VesselParams::SUPPLY_VESSEL;
    let c_d = coxswain::vessel::hoerner(7.0, 1.1);
    (
        p.d22 / p.m22,
        0.5 * 1025.0 * 1.1 * c_d * 1.05 * 32.0 / p.m22,
    )
}

#[test]
fn the_supply_crossflow_file_is_the_supply_vessel_with_its_hulls_crossflow_drag() {
    let load = |file: &str| {
        scenario::from_str(&format!("vessel = {:?}\n", vessel(file)), "x.toml", "x")
            .unwrap_or_else(|e| panic!("{file}: {e}"))
    };
    let (plain, with) = (load("supply.toml"), load("supply-crossflow.toml"));
    let hull = CrossFlowSpec::new(32.0, 7.0, 1.1, DragCoefficient::Hoerner);
    assert_eq!(with.vessel.spec, VesselSpec::supply().with_crossflow(hull));
    assert_eq!(plain.vessel.spec, VesselSpec::supply());
    // The same wind geometry and hull as the supply vessel's file.
    assert_eq!(with.wind_geometry(), plain.wind_geometry());
    assert_eq!(with.hull(), plain.hull());
    let h = with.hull().unwrap();
    assert_eq!((h.length, h.beam, h.draft), (32.0, 7.0, 1.1));
    // `check` accepts it and says which C_d it uses.
    let o = Command::new(BIN)
        .arg("check")
        .arg(vessel("supply-crossflow.toml"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    let c_d = coxswain::vessel::hoerner(7.0, 1.1);
    assert!(
        stdout.contains("ok (vessel file") && stdout.contains(&format!("C_d = {c_d}")),
        "{stdout}"
    );
}

#[test]
fn coasting_sway_is_braked_by_the_crossflow_drag_as_its_closed_form_says() {
    // Without f and τ_e, u = r = 0 stay 0 (the cross-flow's yaw moment of pure sway cancels
    // over the symmetric stations to rounding) and the sway equation is, with w = 1/v:
    //   supply.toml:           v̇ = −a v,          v(t) = v0 e^{−a t};
    //   supply-crossflow.toml: v̇ = −a v − b v²,   v(t) = 1 / ((1/v0 + b/a) e^{a t} − b/a),
    // below the former for every t > 0.
    let (a, b) = sway_coefficients();
    let v0 = 3.0;
    let (code, err, plain) = run(&coasting(&vessel("supply.toml"), v0, 0.0, 20.0));
    assert_eq!(code, Some(0), "{err}");
    let (code, err, with) = run(&coasting(&vessel("supply-crossflow.toml"), v0, 0.0, 20.0));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(plain.len(), 2001);
    assert_eq!(with.len(), plain.len());
    for (&(t, v), &(t2, v_cf)) in plain.iter().zip(&with).skip(1) {
        assert_eq!(t, t2);
        let linear = v0 * (-a * t).exp();
        let quadratic = 1.0 / ((1.0 / v0 + b / a) * (a * t).exp() - b / a);
        // RK4 at h = 0.01 s with a h = 0.008: relative errors far below 1e-8.
        assert!(
            (v - linear).abs() <= 1e-8 * linear,
            "t = {t}: {v} vs {linear}"
        );
        assert!(
            (v_cf - quadratic).abs() <= 1e-8 * quadratic,
            "t = {t}: {v_cf} vs {quadratic}"
        );
        assert!(v_cf < v, "t = {t}: {v_cf} vs {v}");
    }
    // At 20 s the quadratic drag has taken b v0 / (a + b v0) = 18 % more off the sway.
    let (v, v_cf) = (plain[2000].1, with[2000].1);
    let ratio = (1.0 - (-a * 20.0f64).exp()) * b * v0 / a;
    assert!((v / v_cf - (1.0 + ratio)).abs() < 1e-6, "{v} / {v_cf}");
}

#[test]
fn sway_from_6_m_s_escapes_with_the_papers_f_and_decays_with_the_crossflow_drag() {
    // With f_v = 0.2 d22 |v| v the net sway damping d22 v (1 − 0.2 |v|) is negative above
    // 5 m/s: v(t) = 1 / (0.2 − (0.2 − 1/v0) e^{a t}) reaches the divergence bound of 100 m/s
    // at t = ln(30 (0.2 − 1/100)) / a = 2.106 s, and the run fails (exit code 1).
    let (a, b) = sway_coefficients();
    let (code, err, rows) = run(&coasting(&vessel("supply.toml"), 6.0, 1.0, 20.0));
    assert_eq!(code, Some(1), "{err}");
    let t100 = (30.0f64 * (0.2 - 0.01)).ln() / a;
    let &(t_last, v_last) = rows.last().unwrap();
    assert!(
        t_last < t100 && t100 <= t_last + 0.01 + 1e-9,
        "last row at {t_last} s (v = {v_last}), bound at {t100} s"
    );
    // One step before the bound v is above 1 / (0.2 − 0.19 e^{−0.01 a}) = 86.5 m/s.
    assert!(v_last > 86.0, "{v_last}");
    assert!(err.contains("divergence: |v| ="), "{err}");
    // f off, the hull's cross-flow drag on: the same sway decays to the closed form's value.
    let (code, err, rows) = run(&coasting(&vessel("supply-crossflow.toml"), 6.0, 0.0, 20.0));
    assert_eq!(code, Some(0), "{err}");
    let &(t, v) = rows.last().unwrap();
    let want = 1.0 / ((1.0 / 6.0 + b / a) * (a * t).exp() - b / a);
    assert!((v - want).abs() <= 1e-8 * want, "{v} vs {want}");
    assert!(rows.windows(2).all(|w| w[1].1 < w[0].1), "not monotone");
}

/// Runs a scenario on the vessel file `body` (written beside it); asserts exit 2 and that
/// nothing was written, and returns the problem lines.
fn rejected(body: &str) -> Vec<String> {
    let lines = common::rejected_run(
        BIN,
        "vessel = \"boat.toml\"\n[disturbance]\nuncertainty_scale = 0\n",
        &[("boat.toml", body)],
    );
    assert!(
        lines.iter().all(|l| l.contains("boat.toml")),
        "a line without the vessel file: {lines:#?}"
    );
    lines
}

/// The supply vessel's file with `table` as its `[crossflow]`.
fn boat(table: &str) -> String {
    let supply = std::fs::read_to_string(repo().join("vessels/supply.toml")).unwrap();
    format!("{supply}\n[crossflow]\n{table}")
}

#[test]
fn a_bad_crossflow_table_is_refused_naming_its_key() {
    let positive = "must be finite and > 0";
    let lines = rejected(&boat("L = 0.0\nB = -7.0\nT = inf\nC_d = -0.5\nrho = nan\n"));
    assert_eq!(lines.len(), 5, "{lines:#?}");
    has(&lines, &["key `vessel.crossflow.L` = 0:", positive]);
    has(&lines, &["key `vessel.crossflow.B` = -7:", positive]);
    has(&lines, &["key `vessel.crossflow.T` = inf:", positive]);
    has(&lines, &["key `vessel.crossflow.C_d` = -0.5:", positive]);
    has(&lines, &["key `vessel.crossflow.rho` = nan:", positive]);
    // A C_d that is neither a number nor "hoerner", a missing key, an unknown one: each once.
    let lines = rejected(&boat("L = 32.0\nB = 7.0\nC_d = \"hörner\"\nCd = 1\n"));
    assert_eq!(lines.len(), 3, "{lines:#?}");
    has(
        &lines,
        &[
            "key `vessel.crossflow.C_d` = \"hörner\"",
            "must be a number > 0 or \"hoerner\"",
        ],
    );
    has(
        &lines,
        &["key `vessel.crossflow.T` = (missing)", "is required"],
    );
    has(&lines, &["key `vessel.crossflow.Cd` = 1", "unknown key"]);
    // A dimension that is not a number.
    let lines = rejected(&boat("L = \"long\"\nB = 7.0\nT = 1.1\nC_d = 1\n"));
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(
        &lines,
        &["key `vessel.crossflow.L` = \"long\"", "must be a number"],
    );
}

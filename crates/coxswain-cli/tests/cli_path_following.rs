//! Path following (BOATS §4, §5) through the `coxswain` binary: `scenarios/otter-alos.toml`
//! writes the route's columns and metrics; every bad `[route]` or `[guidance]` exits with
//! code 2 on one line naming the key, the value and the rule, and writes nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `scenarios/otter-alos.toml` with `from` replaced by `to` (the vessel path made absolute,
/// since the copy lives elsewhere).
fn variant(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(repo().join("scenarios/otter-alos.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    let vessel = repo().join("vessels/otter.toml").display().to_string();
    text.replace("\"../vessels/otter.toml\"", &format!("{vessel:?}"))
        .replace(from, to)
}

/// Runs `text`: exit code, stderr, and the output directory.
fn run(text: &str, dir: &Path) -> (Option<i32>, String, PathBuf) {
    let (o, out) = common::run_text(dir, "s.toml", text);
    (o.status.code(), common::stderr(&o), out)
}

#[test]
fn a_route_writes_its_columns_and_metrics() {
    let dir = tempfile::tempdir().unwrap();
    // 120 s: the first two legs of the densified route (the first switch is near 68 s).
    let text = variant("duration = 600.0", "duration = 120.0");
    let (code, err, out) = run(&text, dir.path());
    assert_eq!(code, Some(0), "{err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for col in [
        "psi_ref",
        "x_e",
        "y_e",
        "psi_d",
        "r_d",
        "waypoint",
        "beta_hat",
        "psi_tilde",
        "z_psi",
    ] {
        assert!(header.contains(&col), "{col} not in {header:?}");
    }
    assert!(!header.contains(&"y_int"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let m = &summary["metrics"];
    // One switch by 120 s (waypoint 2 at (0, 100) is reached after about 68 s at 1.4 m/s).
    assert_eq!(m["waypoints_reached"].as_f64(), Some(1.0));
    let t = m["time_last_waypoint"].as_f64().unwrap();
    assert!((60.0..80.0).contains(&t), "{t}");
    // The cross-track error stays within the look-ahead distance.
    let max = m["max_abs_y_e"].as_f64().unwrap();
    assert!(max > 0.0 && max < 10.0, "{max}");
    assert!(m["rms_y_e"].as_f64().unwrap() <= max);
    // Scored on the route: none of the tracking task's z_e, θ_e metrics.
    for d in coxswain::metrics::METRICS {
        assert_eq!(m.get(d.key).is_none(), d.scores_task, "{}", d.key);
    }
    // One leg per switch, the first from t = 0: the legs' times add up to the last switch's.
    let legs: Vec<f64> = m["time_per_leg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(legs, [t]);
    assert_eq!(m["mean_time_per_leg"].as_f64(), Some(t));
    assert_eq!(m["max_time_per_leg"].as_f64(), Some(t));
}

/// Over 300 s several legs are flown: `time_per_leg` lists one time per waypoint reached, the
/// differences of the switch times, so they add up to the last switch's time; the mean is
/// that time over the waypoints, the max the largest.
#[test]
fn time_per_leg_lists_the_legs_between_switches() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, out) = run(&variant("duration = 600.0", "duration = 300.0"), dir.path());
    assert_eq!(code, Some(0), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let m = &summary["metrics"];
    let legs: Vec<f64> = m["time_per_leg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let reached = m["waypoints_reached"].as_f64().unwrap();
    assert!(reached >= 3.0, "{reached}");
    assert_eq!(legs.len() as f64, reached);
    assert!(legs.iter().all(|t| *t > 0.0), "{legs:?}");
    let last = m["time_last_waypoint"].as_f64().unwrap();
    let total: f64 = legs.iter().sum();
    // A telescoping sum of times on the 0.05 s grid: equal to rounding.
    assert!((total - last).abs() < 1e-9, "{total} against {last}");
    let mean = m["mean_time_per_leg"].as_f64().unwrap();
    assert!((mean - last / reached).abs() < 1e-12, "{mean}");
    let max = legs.iter().copied().fold(0.0, f64::max);
    assert_eq!(m["max_time_per_leg"].as_f64(), Some(max));
}

/// `compare`'s tables of a path-following run list the route's metrics (the same values as
/// `run`'s summary.json) and none of the tracking task's z_e, θ_e.
#[test]
fn compare_tables_score_the_route() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, variant("duration = 600.0", "duration = 120.0")).unwrap();
    let out = dir.path().join("cmp");
    let o = Command::new(BIN)
        .args([
            "compare",
            file.to_str().unwrap(),
            "--controllers",
            "heading-autopilot",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let metrics = &table["metrics"];
    for d in coxswain::metrics::METRICS {
        assert_eq!(metrics.get(d.key).is_none(), d.scores_task, "{}", d.key);
    }
    let run_dir = tempfile::tempdir().unwrap();
    let (_, run_out) = common::run_text(
        run_dir.path(),
        "s.toml",
        &variant("duration = 600.0", "duration = 120.0"),
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_out.join("summary.json")).unwrap())
            .unwrap();
    for d in coxswain::metrics::ROUTE_METRICS {
        assert_eq!(
            metrics[d.key]["values"][0], summary["metrics"][d.key],
            "{}",
            d.key
        );
    }
    let md = std::fs::read_to_string(out.join("metrics.md")).unwrap();
    assert!(
        md.contains("`mean_time_per_leg`") && !md.contains("z_e"),
        "{md}"
    );
    // The figures: the route's, and not the tracking task's paths and errors (whose desired
    // point a route run does not steer toward).
    let svgs = svg_stems(&out);
    let has = |stem: &str| svgs.iter().any(|s| s == stem);
    assert!(has("route") && has("route-errors"), "{svgs:?}");
    assert!(!has("paths") && !has("errors"), "{svgs:?}");
}

/// The stems of every SVG file under `dir`.
fn svg_stems(dir: &std::path::Path) -> Vec<String> {
    let mut stems = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            stems.extend(svg_stems(&path));
        } else if path.extension().is_some_and(|e| e == "svg") {
            stems.push(path.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    stems
}

#[test]
fn a_trajectory_run_has_no_route_columns_or_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, out) = run(
        &std::fs::read_to_string(repo().join("scenarios/case1.toml"))
            .unwrap()
            .replace("duration = 300.0", "duration = 1.0"),
        dir.path(),
    );
    assert_eq!(code, Some(0), "{err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert!(!csv.lines().next().unwrap().contains("y_e"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(!summary.contains("rms_y_e") && !summary.contains("waypoints_reached"));
}

#[test]
fn bad_routes_and_guidance_exit_2_naming_the_key_and_write_nothing() {
    let route = "waypoints = [[0, 0], [0, 200], [150, 200], [150, -50], [-100, -50], [-100, 250], [200, 250]]";
    let cases = [
        (
            route.to_string(),
            "waypoints = [[0, 0]]".to_string(),
            "key `route.waypoints` = 1: a route needs at least two waypoints",
        ),
        // Densified by 2, the shortest leg is 75 m (150 m halved).
        (
            "r_switch = 5.0".into(),
            "r_switch = 80.0".into(),
            "key `guidance.r_switch` = 80: must not exceed the shortest leg of the route",
        ),
        (
            "delta = 10.0".into(),
            "delta = 0.0".into(),
            "key `guidance.delta` = 0: must be finite and > 0",
        ),
        (
            "k_f = 0.3".into(),
            "k_f = -0.3".into(),
            "key `guidance.k_f` = -0.3: must be finite and > 0",
        ),
        (
            "kind = \"alos\"".into(),
            "kind = \"pure-pursuit\"".into(),
            "key `guidance.kind` = \"pure-pursuit\": must be one of \"los\", \"ilos\", \"alos\"",
        ),
        (
            format!("[route]\n{route}\ndensify = 2\n"),
            String::new(),
            "needs a [route] table",
        ),
    ];
    for (from, to, want) in cases {
        let dir = tempfile::tempdir().unwrap();
        let (code, err, out) = run(&variant(&from, &to), dir.path());
        assert_eq!(code, Some(2), "{want}: {err}");
        assert!(err.contains(want), "{want} not in {err}");
        assert!(!out.exists(), "{want}: an output was written");
    }
}

/// The printed summary of a path-following run scores the route (its metrics as summary.json
/// has them), not the tracking task's z_e, θ_e, whose point at rest means nothing here; a
/// trajectory-tracking run prints z_e, θ_e and no route.
#[test]
fn the_printed_summary_scores_the_route_or_the_tracking_task() {
    let dir = tempfile::tempdir().unwrap();
    let print = |text: &str, name: &str| {
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join(name);
        let o = Command::new(BIN)
            .args([
                "run",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        (String::from_utf8(o.stdout).unwrap(), summary)
    };
    let (route, summary) = print(&variant("duration = 600.0", "duration = 120.0"), "route");
    assert!(
        !route.contains("z_e") && !route.contains("theta_e"),
        "{route}"
    );
    let line = |label: &str| {
        route
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no {label} in {route}"))
            .to_owned()
    };
    assert_eq!(
        line("waypoints reached").split_whitespace().last(),
        Some("1")
    );
    let rms = summary["metrics"]["rms_y_e"].as_f64().unwrap();
    let printed: f64 = line("RMS of y_e")
        .split_whitespace()
        .nth(3)
        .unwrap()
        .parse()
        .unwrap();
    // Four significant digits.
    assert!(
        (printed - rms).abs() <= 5e-4 * rms,
        "{printed} against {rms}"
    );
    assert!(line("last waypoint at").ends_with(" s"));
    let case1 = std::fs::read_to_string(repo().join("scenarios/case1.toml"))
        .unwrap()
        .replace("duration = 300.0", "duration = 1.0");
    let (tracking, _) = print(&case1, "tracking");
    assert!(
        tracking.contains("z_e") && !tracking.contains("y_e"),
        "{tracking}"
    );
}

/// `scenarios/otter-wind-waves.toml`, SIMotter's route at sea (sea state 2–3, Beaufort 4):
/// the sea's columns are logged, the realised elevation's 4·std(ζ) is the scenario's
/// H_s = 0.5 m within the record's sampling error, and ALOS still flies the route: the
/// cross-track error stays inside the look-ahead distance Δ = 10 m, larger than in calm water
/// (`otter-alos`'s 1.46 m RMS, docs/path-following.md), and most waypoints are reached.
#[test]
fn the_otter_flies_its_route_in_wind_and_waves() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("scenarios/otter-wind-waves.toml"))
        .unwrap()
        .replace(
            "\"../vessels/otter.toml\"",
            &format!(
                "{:?}",
                repo().join("vessels/otter.toml").display().to_string()
            ),
        );
    let (code, err, out) = run(&text, dir.path());
    assert_eq!(code, Some(0), "{err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in ["wave_zeta", "wave_X", "wind_X", "wind_Y", "y_e", "beta_hat"] {
        assert!(header.contains(&col), "{col} not in {header:?}");
    }
    let zeta_at = header.iter().position(|c| *c == "wave_zeta").unwrap();
    let zeta: Vec<f64> = lines
        .map(|l| l.split(',').nth(zeta_at).unwrap().parse().unwrap())
        .collect();
    let mean = zeta.iter().sum::<f64>() / zeta.len() as f64;
    let var = zeta.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / zeta.len() as f64;
    let hs = 4.0 * var.sqrt();
    // A 600-s record of a sea peaking at 3.5 s holds some 170 wave periods: its H_s estimate
    // has a standard error of a few per cent, and the moving boat meets the waves at
    // encounter frequencies; 20 % is several standard errors.
    assert!((hs - 0.5).abs() < 0.1, "4·std(ζ) = {hs}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let m = &summary["metrics"];
    let (rms, max) = (
        m["rms_y_e"].as_f64().unwrap(),
        m["max_abs_y_e"].as_f64().unwrap(),
    );
    assert!(max < 10.0, "max |y_e| = {max} m: beyond Δ");
    assert!(rms > 1.463 && rms <= max, "RMS y_e = {rms} m");
    // Calm water reaches 7 of the 12 in 600 s; the sea slows the boat by at most a leg or two.
    let reached = m["waypoints_reached"].as_f64().unwrap();
    assert!((5.0..=7.0).contains(&reached), "{reached}");
    assert!(m.get("iae_z_e").is_none());
    // docs/path-following.md's at-sea column is this run, to the digits it prints.
    let doc = std::fs::read_to_string(repo().join("docs/path-following.md")).unwrap();
    let section = &doc[doc.find("## At sea").expect("an At sea section")..];
    let at_sea = |row: &str| -> String {
        let line = section
            .lines()
            .find(|l| l.starts_with(&format!("| {row} |")))
            .unwrap_or_else(|| panic!("no row {row} in docs/path-following.md"));
        let cell = line
            .trim_end_matches('|')
            .rsplit('|')
            .next()
            .unwrap()
            .trim();
        cell.trim_end_matches(" m")
            .trim_end_matches(" s")
            .to_owned()
    };
    let shown = |key: &str, digits: usize| format!("{:.*}", digits, m[key].as_f64().unwrap());
    assert_eq!(at_sea(r"RMS \|y_e\|"), shown("rms_y_e", 3));
    assert_eq!(at_sea(r"max \|y_e\|"), shown("max_abs_y_e", 3));
    assert_eq!(at_sea("waypoints reached"), shown("waypoints_reached", 0));
    assert_eq!(at_sea("mean time per leg"), shown("mean_time_per_leg", 2));
}

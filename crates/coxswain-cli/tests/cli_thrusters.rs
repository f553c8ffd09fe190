//! Thrusters and thrust allocation (BOATS §2, §3) through the `coxswain` binary: the Otter's
//! two propellers (`vessels/otter.toml`) under both allocators, their columns and metric, the
//! anti-windup fed what allocation achieved, and every bad thruster or allocation table refused
//! naming its key, with exit code 2 and nothing written.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

mod common;

use common::has_line as has;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Otter's file, as a scenario in another directory names it.
fn otter() -> String {
    repo().join("vessels/otter.toml").display().to_string()
}

/// A scenario on vessel file `vessel` along a line at 1 m/s, `step` s, `duration` s, with
/// `controller` (the `[controller]` table's body) and `extra` tables.
fn scenario(vessel: &str, step: f64, duration: f64, controller: &str, extra: &str) -> String {
    format!(
        "name = \"thrusters\"\nduration = {duration}\nstep = {step}\nvessel = {vessel:?}\n\n\
         [initial]\nx = 5.0\ny = -5.0\nphi = 0.0\nu = 0.0\nv = 0.0\nr = 0.0\n\n\
         [disturbance]\ncase = 0\n\n\
         [reference]\nkind = \"line\"\nx0 = 0.0\ny0 = 0.0\nvx = 1.0\nvy = 0.0\n\n\
         {extra}\n[controller]\n{controller}\n"
    )
}

/// The open-loop controller asking `(τ_u, τ_r)` throughout.
fn constant(tau_u: f64, tau_r: f64) -> String {
    format!("scheme = \"open-loop\"\nschedule = [[0, {tau_u}, {tau_r}]]")
}

/// Runs `text`; the time series by column and `summary.json`.
fn run(text: &str) -> (HashMap<String, Vec<f64>>, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = common::run_text(dir.path(), "s.toml", text);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns: HashMap<String, Vec<f64>> = HashMap::new();
    for line in lines {
        for (name, cell) in header.iter().zip(line.split(',')) {
            columns
                .entry(name.clone())
                .or_default()
                .push(cell.parse().unwrap());
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    (columns, serde_json::from_str(&summary).unwrap())
}

/// τ_c = (300 N, 20 N·m) asks more surge than the Otter's two propellers give (2 · 119.68 N).
/// The pseudo-inverse clips both to n_max and the yaw is lost: τ_r_applied → 0. The QP
/// (yaw weighted 100 to 1) keeps it: τ_r_applied → 20 − 0.028 N·m (the optimum derived in
/// crates/coxswain/tests/thrusters.rs), giving up surge instead: τ_u_applied → 188.8 N.
#[test]
fn the_otter_under_both_allocators_logs_its_thrusters_and_keeps_or_loses_the_yaw() {
    let f_max = 0.01108 * 103.93086427398005_f64.powi(2);
    let (pinv, summary) = run(&scenario(&otter(), 0.05, 5.0, &constant(300.0, 20.0), ""));
    for name in [
        "tau_u_applied",
        "tau_r_applied",
        "n_c_left",
        "n_left",
        "f_left",
        "n_c_right",
        "n_right",
        "f_right",
    ] {
        assert!(pinv.contains_key(name), "no column {name}");
    }
    assert!(
        !pinv.contains_key("tau_v_applied"),
        "two fixed propellers push no sway"
    );
    let last = |c: &HashMap<String, Vec<f64>>, name: &str| *c[name].last().unwrap();
    assert!(
        (last(&pinv, "tau_u_applied") - 2.0 * f_max).abs() < 1e-6,
        "{}",
        last(&pinv, "tau_u_applied")
    );
    assert!(last(&pinv, "tau_r_applied").abs() < 1e-6);
    // Each row's force is its held speed's: f = k_pos n|n| ahead.
    for (n, f) in pinv["n_left"].iter().zip(&pinv["f_left"]) {
        let k = if *n > 0.0 { 0.01108 } else { 0.006445 };
        assert!((f - k * n * n.abs()).abs() <= 1e-12 * f_max);
    }
    // Both saturate from the first period to the last but one (100 periods of 0.05 s).
    let metrics = &summary["metrics"];
    assert_eq!(metrics["time_saturated_left"].as_f64(), Some(5.0));
    assert_eq!(metrics["time_saturated_right"].as_f64(), Some(5.0));

    let (qp, summary) = run(&scenario(
        &otter(),
        0.05,
        5.0,
        &constant(300.0, 20.0),
        "[allocation]\nkind = \"qp\"\n",
    ));
    assert!(
        (last(&qp, "tau_r_applied") - 19.9718).abs() < 1e-3,
        "{}",
        last(&qp, "tau_r_applied")
    );
    assert!((last(&qp, "tau_u_applied") - 188.80).abs() < 0.01);
    // The left propeller on a bound throughout: what its shaft reaches in a period while it
    // spins up (z = h/T_n = 0.5), then n_max. The right one only in the first period, when
    // from rest both reach at most n = ±51 rad/s and the QP spends it all on yaw (+29.9 N
    // left, −16.7 N right); after it the right one's 69 N lies within its reach.
    let metrics = &summary["metrics"];
    assert_eq!(
        metrics["time_saturated_left"].as_f64(),
        Some(5.0),
        "{metrics}"
    );
    assert_eq!(
        metrics["time_saturated_right"].as_f64(),
        Some(0.05),
        "{metrics}"
    );
}

/// The PID's anti-windup (CONTROL §1) on the Otter is fed τ_applied − τ_c, what the thrusters
/// delivered: row by row, ξ_u(k+1) = e^{−k_ξ h} ξ_u(k) + (1 − e^{−k_ξ h}) / (k_ξ m̂11) ·
/// (τ_u_applied(k) − τ_u(k)), with k_ξ = 1 /s and m̂11 the Otter's 85.28 kg (the same for yaw
/// with m̂33). Its limits come from the box the propellers span.
#[test]
fn every_anti_windup_is_fed_what_the_thrusters_delivered() {
    let pid = "scheme = \"pid\"\nk_z1 = 0.05\nk_z2 = 0.5\niota_z = 0.1\nk_theta1 = 0.01\n\
               k_theta2 = 1.0\niota_theta = 0.3\nk_pu = 68.0\nk_iu = 85.0\nk_pr = 80.0\n\
               k_ir = 40.0\ni_max_u = 1.0\ni_max_r = 0.5\nt_f = 0.1\nanti_windup = true";
    let (c, _) = run(&scenario(&otter(), 0.05, 20.0, pid, ""));
    let (m11, m33, h) = (85.281_521_009_576_4, 40.044921875, 0.05_f64);
    let decay = (-h).exp();
    let (gu, gr) = ((1.0 - decay) / m11, (1.0 - decay) / m33);
    let mut moved = 0;
    for k in 0..c["t"].len() - 1 {
        let du = c["tau_u_applied"][k] - c["tau_u"][k];
        let dr = c["tau_r_applied"][k] - c["tau_r"][k];
        let xu = decay * c["xi_u"][k] + gu * du;
        let xr = decay * c["xi_r"][k] + gr * dr;
        assert!(
            (c["xi_u"][k + 1] - xu).abs() <= 1e-12 * xu.abs().max(1e-3),
            "k = {k}"
        );
        assert!(
            (c["xi_r"][k + 1] - xr).abs() <= 1e-12 * xr.abs().max(1e-3),
            "k = {k}"
        );
        moved += usize::from(du != 0.0);
    }
    // The shafts' lag alone makes the thrusters deliver less than asked at the start.
    assert!(moved > 0);
}

/// Runs `text` (a scenario in a directory with the vessel file `boat.toml` = `body`) and
/// expects it refused: exit 2, nothing written; the error lines.
fn rejected(text: &str, body: &str) -> Vec<String> {
    common::rejected_run(BIN, text, &[("boat.toml", body)])
}

/// The Otter's file with its second propeller's `key = value` line replaced by `line` (or
/// `line` added to it when `key` is absent).
fn boat(key: &str, line: &str) -> String {
    let text = std::fs::read_to_string(repo().join("vessels/otter.toml")).unwrap();
    let at = text.rfind("[[thruster]]").unwrap();
    let (head, tail) = text.split_at(at);
    let mut tail: Vec<String> = tail.lines().map(String::from).collect();
    match tail.iter().position(|l| l.starts_with(&format!("{key} ="))) {
        Some(i) => tail[i] = line.to_string(),
        None => tail.push(line.to_string()),
    }
    format!("{head}{}\n", tail.join("\n"))
}

fn refused(key: &str, line: &str, expect: &[&str]) {
    let text = scenario("boat.toml", 0.05, 1.0, &constant(10.0, 0.0), "");
    let lines = rejected(&text, &boat(key, line));
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(&lines, expect);
    has(&lines, &["boat.toml"]);
}

#[test]
fn a_bad_thruster_is_refused_naming_its_key() {
    refused(
        "n_min",
        "n_min = 200.0",
        &["key `vessel.thruster.right.n_min` = 200", "must be < n_max"],
    );
    refused(
        "k_pos",
        "k_pos = 0.0",
        &[
            "key `vessel.thruster.right.k_pos` = 0",
            "must be finite and > 0",
        ],
    );
    refused(
        "k_neg",
        "k_neg = -1.0",
        &[
            "key `vessel.thruster.right.k_neg` = -1",
            "must be finite and > 0",
        ],
    );
    // h = 0.05 s against T_n = 0.01 s: h / T_n = 5 > 1.
    refused(
        "T_n",
        "T_n = 0.01",
        &["key `vessel.thruster.right.T_n` = 0.01", "h / T_n <= 1"],
    );
    refused(
        "kind",
        "kind = \"jet\"",
        &[
            "key `vessel.thruster.right.kind` = \"jet\"",
            "\"propeller\", \"tunnel\" or \"azimuth\"",
        ],
    );
    refused(
        "name",
        "name = \"left\"",
        &["key `vessel.thruster.left.name`", "names two thrusters"],
    );
    refused(
        "k_pos",
        "",
        &[
            "key `vessel.thruster.right.k_pos` = (missing)",
            "is required",
        ],
    );
    refused(
        "nmax",
        "nmax = 3",
        &["key `vessel.thruster.right.nmax` = 3", "unknown key"],
    );
    // An azimuth whose sector has no width.
    refused(
        "kind",
        "kind = \"azimuth\"\nsector = [0.5, 0.5]",
        &[
            "key `vessel.thruster.right.sector` = 0",
            "alpha_min < alpha_max",
        ],
    );
}

#[test]
fn allocation_and_actuator_rules_are_refused_naming_their_key() {
    // An allocation for a vessel without thrusters.
    let supply = std::fs::read_to_string(repo().join("vessels/supply.toml")).unwrap();
    let text = scenario(
        "boat.toml",
        0.05,
        1.0,
        &constant(10.0, 0.0),
        "[allocation]\nkind = \"qp\"\n",
    );
    let lines = rejected(&text, &supply);
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(
        &lines,
        &["key `allocation`", "needs a vessel with thrusters"],
    );
    let otter = std::fs::read_to_string(repo().join("vessels/otter.toml")).unwrap();
    for (extra, expect) in [
        (
            "[allocation]\nkind = \"lsq\"\n",
            [
                "key `allocation.kind` = \"lsq\"",
                "\"pseudo-inverse\" or \"qp\"",
            ],
        ),
        (
            "[allocation]\nkind = \"qp\"\nepsilon = 0\n",
            ["key `allocation.epsilon` = 0", "must be finite and > 0"],
        ),
        (
            "[actuator]\ntau_u_max = 100.0\n",
            ["key `actuator`", "its thrusters are its actuators"],
        ),
    ] {
        let lines = rejected(
            &scenario("boat.toml", 0.05, 1.0, &constant(10.0, 0.0), extra),
            &otter,
        );
        assert_eq!(lines.len(), 1, "{lines:#?}");
        has(&lines, &expect);
    }
    // A tunnel thruster's sway force is held over the period: one plant substep.
    let tunnel = boat("kind", "kind = \"tunnel\"");
    let text = scenario("boat.toml", 0.05, 1.0, &constant(10.0, 0.0), "")
        .replace("step = 0.05\n", "step = 0.05\nplant_substeps = 2\n");
    let lines = rejected(&text, &tunnel);
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(
        &lines,
        &[
            "key `plant_substeps` = 2",
            "must be 1 for a vessel with a tunnel thruster",
        ],
    );
    // An azimuth with the QP.
    let azimuth = boat("kind", "kind = \"azimuth\"\nsector = [-1.0, 1.0]");
    let lines = rejected(
        &scenario(
            "boat.toml",
            0.05,
            1.0,
            &constant(10.0, 0.0),
            "[allocation]\nkind = \"qp\"\n",
        ),
        &azimuth,
    );
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(
        &lines,
        &[
            "key `vessel.thruster.right.kind`",
            "not available with allocation kind = \"qp\"",
        ],
    );
}

/// A scenario writing its vessel inline gives it thrusters as `[[vessel.thruster]]` tables:
/// CyberShip II with a propeller either side and a tunnel thruster forward, whose sway force
/// has its own column (`tau_v_applied`). Asked for `τ_u = 4 N`, `τ_r = 0.5 N·m`, the
/// pseudo-inverse of the three columns (1, 0, 0.2), (1, 0, −0.2), (0, 1, 0.5) gives the
/// tunnel thruster f_y = 0 (no sway asked for) and the two propellers 2 ∓ 1.25 N, within their
/// 119.7 N: the plant receives the command once the shafts have settled.
#[test]
fn an_inline_vessel_takes_thrusters_and_a_tunnel_thrusters_sway_is_logged() {
    let propeller = |name: &str, l_y: f64| {
        format!(
            "[[vessel.thruster]]\nname = \"{name}\"\nkind = \"propeller\"\nl_y = {l_y}\n\
             k_pos = 0.01108\nk_neg = 0.006445\nn_min = -101.73666550381692\n\
             n_max = 103.93086427398005\nT_n = 0.1\n"
        )
    };
    let tunnel = "[[vessel.thruster]]\nname = \"bow\"\nkind = \"tunnel\"\nl_x = 0.5\n\
                  k_pos = 0.001\nk_neg = 0.001\nn_min = -100.0\nn_max = 100.0\n";
    let vessel = format!(
        "[vessel]\nmodel = \"cybership2\"\n{}{}{tunnel}",
        propeller("port", -0.2),
        propeller("starboard", 0.2)
    );
    let text = scenario("unused", 0.05, 3.0, &constant(4.0, 0.5), "")
        .replace("vessel = \"unused\"\n", "")
        .replace("[disturbance]", &format!("{vessel}\n[disturbance]"));
    let (c, summary) = run(&text);
    for name in [
        "tau_v_applied",
        "n_c_bow",
        "n_bow",
        "f_bow",
        "n_port",
        "f_starboard",
    ] {
        assert!(c.contains_key(name), "no column {name}");
    }
    let last = |name: &str| *c[name].last().unwrap();
    assert!(
        (last("tau_u_applied") - 4.0).abs() < 1e-9,
        "{}",
        last("tau_u_applied")
    );
    assert!(
        (last("tau_r_applied") - 0.5).abs() < 1e-9,
        "{}",
        last("tau_r_applied")
    );
    assert!(last("tau_v_applied").abs() < 1e-12);
    assert!(
        (last("f_port") - (2.0 + 1.25)).abs() < 1e-9,
        "{}",
        last("f_port")
    );
    assert_eq!(summary["metrics"]["time_saturated_bow"].as_f64(), Some(0.0));
}

/// Mean of `x`² over the rows from `t0` on, square-rooted; and the largest |x| there.
fn rms_and_max(t: &[f64], x: &[f64], t0: f64) -> (f64, f64) {
    let tail: Vec<f64> = t
        .iter()
        .zip(x)
        .filter(|(t, _)| **t >= t0)
        .map(|(_, x)| *x)
        .collect();
    let rms = (tail.iter().map(|x| x * x).sum::<f64>() / tail.len() as f64).sqrt();
    (rms, tail.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
}

/// SIMotter's ALOS route with a surge demand the propellers cannot meet
/// (`scenarios/otter-alos-qp.toml`: τ_X = 300 N against the 2 × 119.7 N they give at n_max):
/// the QP, weighting yaw 100:1 over surge, gives up speed and keeps the heading; the
/// pseudo-inverse clips both shafts at n_max, which leaves no yaw moment, and loses it. The
/// measured heading errors ψ − ψ_d after the 50-s transient (docs/thrusters.md) are 0.19 rad RMS
/// (QP) against 0.90 (pseudo-inverse); the bounds below sit between them with room for either
/// to move by a third.
#[test]
fn under_saturation_the_qp_keeps_the_heading_the_pseudo_inverse_loses() {
    let qp = std::fs::read_to_string(repo().join("scenarios/otter-alos-qp.toml")).unwrap();
    let qp = qp.replace("\"../vessels/otter.toml\"", &format!("{:?}", otter()));
    let i = qp
        .find("\n[allocation]")
        .expect("the scenario's [allocation] table");
    let pinv = qp[..i].to_string();
    let heading = |cols: &HashMap<String, Vec<f64>>| {
        let e: Vec<f64> = cols["phi"]
            .iter()
            .zip(&cols["psi_d"])
            .map(|(p, d)| {
                (p - d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI
            })
            .collect();
        rms_and_max(&cols["t"], &e, 50.0)
    };
    let (q_cols, q_sum) = run(&qp);
    let (p_cols, p_sum) = run(&pinv);
    let (q_rms, q_max) = heading(&q_cols);
    let (p_rms, p_max) = heading(&p_cols);
    assert!(
        q_rms < 0.3 && q_max < std::f64::consts::FRAC_PI_2,
        "QP: {q_rms} {q_max}"
    );
    assert!(
        p_rms > 0.6 && p_max > std::f64::consts::FRAC_PI_2,
        "pseudo-inverse: {p_rms} {p_max}"
    );
    // Both saturate for most of the run: the demand is above what the shafts give.
    for s in [&q_sum, &p_sum] {
        assert!(
            s["metrics"]["time_saturated_left"].as_f64().unwrap() > 200.0,
            "{s}"
        );
    }
    // The route's errors follow: the QP stays near its route, the pseudo-inverse does not.
    let y = |s: &serde_json::Value| s["metrics"]["rms_y_e"].as_f64().unwrap();
    assert!(
        y(&q_sum) < 2.0 && y(&p_sum) > 2.0 * y(&q_sum),
        "{} {}",
        y(&q_sum),
        y(&p_sum)
    );
}

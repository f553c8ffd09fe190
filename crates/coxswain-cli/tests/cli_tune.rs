//! `coxswain tune`'s contracts with the designer: only the controller's and the navigation
//! filter's keys are tuned (the task, the plant, the conditions and the scoring refused,
//! exit 2, nothing written; the actuator with `co_design = true`), and `best.toml` works as
//! written in `compare`, `run` and `sweep` on the shipped scenarios it fits.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{BIN, shipped_scenario, stderr};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn scenario_path(name: &str) -> String {
    root()
        .join(format!("scenarios/{name}.toml"))
        .display()
        .to_string()
}

fn coxswain(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// A tune file on `base` (a shipped scenario's name) cut to 10-s runs with a drawn current:
/// 2 training and 2 validation draws, `top` lines at the top level, `overrides` in
/// `[base_overrides]`, `tune` as the `[tune]` table.
fn tune_text(base: &str, top: &str, overrides: &str, tune: &str) -> String {
    format!(
        "base = \"{}\"\ntrain_runs = 2\ntrain_seed = 1\nvalidate_runs = 2\nvalidate_seed = 2\n\
         budget = 6\nseed = 3\nobjective = \"mean(iae_z_e)\"\nfailure_penalty = 1e4\n{top}\n\
         [base_overrides]\nduration = 10.0\nmetrics = {{ steady_window = 2.5, transient = 2.5 }}\n\
         {overrides}\n[vary]\ncurrent_speed = {{ uniform = [0.0, 0.5] }}\n[tune]\n{tune}\n",
        scenario_path(base)
    )
}

/// `coxswain check` of a tune file `text`: the output.
fn check(dir: &Path, name: &str, text: &str) -> Output {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    coxswain(&["check", path.to_str().unwrap()])
}

/// The keys of the list (the run's set-up, the plant, the conditions, the scoring, the
/// task) are refused naming the key, exit 2, and `tune --out` writes nothing; the actuator's
/// limit is refused without `co_design` and accepted with it; the navigation filter's keys and
/// the controller's are accepted.
#[test]
fn only_the_designers_keys_are_tunable() {
    let dir = tempfile::tempdir().unwrap();
    let refused: [(&str, &str); 10] = [
        ("duration", "the task"),
        ("step", "the task"),
        ("m11", "the conditions or the plant"),
        ("wave_hs", "the conditions or the plant"),
        ("current_direction", "the conditions or the plant"),
        ("sensor.noise_scale", "the conditions or the plant"),
        ("metrics.steady_window", "the scoring"),
        ("limits.max_tau_u", "the scoring"),
        ("reference.angular_rate", "the task"),
        ("controller.z0", "the task"),
    ];
    for (i, (key, what)) in refused.iter().enumerate() {
        let text = tune_text(
            "case1-saturated-aw-ekf",
            "",
            "",
            &format!("{key} = {{ min = 0.5, max = 2.0 }}"),
        );
        let path = dir.path().join(format!("refused{i}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let o = coxswain(&[
            "tune",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{key}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{key}: {err}");
        assert!(lines[0].contains(&format!("`tune.{key}`")), "{key}: {err}");
        assert!(lines[0].contains(what), "{key}: {err}");
        assert!(lines[0].contains("not a design choice"), "{key}: {err}");
        assert!(lines[0].contains(path.to_str().unwrap()), "{err}");
        assert!(!out.exists(), "{key}: wrote {}", out.display());
    }
    let limit = "actuator.tau_u_max = { min = 1.0e5, max = 3.0e5 }";
    let o = check(
        dir.path(),
        "no-co-design",
        &tune_text("case1-saturated-aw-ekf", "", "", limit),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`tune.actuator.tau_u_max`") && err.contains("co_design = true"),
        "{err}"
    );
    for (name, top, tune) in [
        ("co-design", "co_design = true", limit),
        (
            "observer",
            "",
            "observer.q_u = { min = 1e-4, max = 1e-1, scale = \"log\" }",
        ),
        (
            "controller",
            "",
            "controller.k_u2 = { min = 6.5e2, max = 6.5e4, scale = \"log\" }",
        ),
    ] {
        let o = check(
            dir.path(),
            name,
            &tune_text("case1-saturated-aw-ekf", top, "", tune),
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
}

/// The TOML of `best.toml` without its comments, as a sweep variant's table or a scenario's
/// `[controller]` takes it.
fn best_lines(best: &str) -> String {
    best.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// FT-ORDCL with anti-windup on the navigation filter, tuned on `case1-saturated-aw-ekf`: its
/// `best.toml` has no infinite line and no limit (the tuner tuned none: the limits come from
/// the scenario's `[actuator]`), and runs as written in `compare` on both shipped scenarios
/// with anti-windup and an actuator, in `run` as the scenario's `[controller]`, and in `sweep`
/// as a variant.
#[test]
fn best_toml_runs_as_written_in_compare_run_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("aw.toml");
    std::fs::write(
        &path,
        tune_text(
            "case1-saturated-aw-ekf",
            "",
            "",
            "controller.k_u2 = { min = 6.5e2, max = 6.5e4, scale = \"log\" }\n\
             controller.k_xi_u = { min = 0.1, max = 10.0, scale = \"log\" }",
        ),
    )
    .unwrap();
    let out = dir.path().join("tuned");
    let o = coxswain(&[
        "tune",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best_path = out.join("best.toml");
    let best = std::fs::read_to_string(&best_path).unwrap();
    let body = best_lines(&best);
    assert!(!body.contains("inf"), "{best}");
    for key in ["tau_u_min", "tau_u_max", "tau_r_max", "rate_u", "rate_r"] {
        assert!(
            !body.lines().any(|l| l.starts_with(&format!("{key} ="))),
            "{key} in {best}"
        );
    }
    assert!(body.contains("anti_windup = true"), "{best}");
    assert!(body.lines().any(|l| l.starts_with("k_u2 = ")), "{best}");

    for scenario in ["case1-saturated-aw-ekf", "case1-saturated-aw"] {
        let cmp = dir.path().join(format!("cmp-{scenario}"));
        let o = coxswain(&[
            "compare",
            &scenario_path(scenario),
            "--controllers",
            &format!("tuned={}", best_path.display()),
            "--out",
            cmp.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{scenario}: {}", stderr(&o));
        assert!(cmp.join("tuned/summary.json").is_file(), "{scenario}");
    }

    // `run`: the shipped scenario with best.toml as its [controller] (the task's z0 kept).
    let shipped = shipped_scenario("case1-saturated-aw-ekf", 10.0, "");
    let cut = shipped.find("[controller]").unwrap();
    let rest = &shipped[cut..];
    let after = rest.find("\n[actuator]").unwrap();
    let text = format!(
        "{}[controller]\nz0 = 10.0\n{body}{}",
        &shipped[..cut],
        &rest[after..]
    );
    let run_dir = dir.path().join("run");
    std::fs::create_dir(&run_dir).unwrap();
    let (o, run_out) = common::run_text(&run_dir, "tuned.toml", &text);
    assert!(o.status.success(), "{text}\n{}", stderr(&o));
    assert!(run_out.join("summary.json").is_file());

    // `sweep`: best.toml as a variant beside the defaults.
    let sweep = format!(
        "base = \"{}\"\nruns = 2\nseed = 4\n[base_overrides]\nduration = 10.0\n\
         [vary]\ncurrent_speed = {{ uniform = [0.0, 0.5] }}\n\
         [variants]\ndefault = {{}}\n[variants.tuned]\n{body}",
        scenario_path("case1-saturated-aw-ekf")
    );
    let sweep_dir = dir.path().join("sweep");
    std::fs::create_dir(&sweep_dir).unwrap();
    let (o, sweep_out) = common::sweep_text(&sweep_dir, "s.toml", &sweep);
    assert!(o.status.success(), "{sweep}\n{}", stderr(&o));
    let runs = std::fs::read_to_string(sweep_out.join("runs.csv")).unwrap();
    assert_eq!(runs.lines().filter(|l| l.contains("tuned")).count(), 2);
}

/// A PID tune file on Case 1 cut to 10-s runs (3 training draws, 2 validation draws), with
/// `top` lines at the top level and `overrides` in `[base_overrides]`.
fn pid_text(top: &str, overrides: &str) -> String {
    tune_text(
        "case1",
        top,
        &format!("controller = {{ scheme = \"pid\" }}\n{overrides}"),
        "controller.k_pu = { min = 9.6e3, max = 9.6e5, scale = \"log\" }\n\
         controller.k_pr = { min = 1.27e6, max = 1.27e8, scale = \"log\" }",
    )
}

/// `coxswain tune` of `text` into `DIR/NAME`: the output and the directory.
fn tune(dir: &Path, name: &str, text: &str) -> (Output, PathBuf) {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    let out = dir.join(name);
    let o = coxswain(&[
        "tune",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    (o, out)
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The chance constraint's bad input: ε outside (0, 1), a CVaR level outside (0, 1), too
/// few certification draws to ever certify, a missing or reused certification seed, a
/// certification key without ε: one line naming the key, exit 2, nothing written.
#[test]
fn chance_constraint_bad_input_names_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str); 9] = [
        ("epsilon = 0.0\ncertify_seed = 9", "epsilon", "> 0 and < 1"),
        ("epsilon = 1.0\ncertify_seed = 9", "epsilon", "> 0 and < 1"),
        ("epsilon = -0.5\ncertify_seed = 9", "epsilon", "> 0 and < 1"),
        // 1 − 0.05^(1/58) = 0.0503 > 5 %: 58 draws without a failure cannot certify 5 %.
        (
            "epsilon = 0.05\ncertify_seed = 9\ncertify_runs = 58",
            "certify_runs",
            "at least 59",
        ),
        ("epsilon = 0.05", "certify_seed", "is required"),
        (
            "epsilon = 0.05\ncertify_seed = 1",
            "certify_seed",
            "must differ",
        ),
        (
            "epsilon = 0.05\ncertify_seed = 2",
            "certify_seed",
            "must differ",
        ),
        ("certify_runs = 100", "certify_runs", "needs `epsilon`"),
        (
            "epsilon = 0.05\ncertify_seed = 9\ncertify_candidates = 0",
            "certify_candidates",
            "1 to 1000",
        ),
    ];
    for (i, (top, key, rule)) in cases.iter().enumerate() {
        let (o, out) = tune(dir.path(), &format!("bad{i}"), &pid_text(top, ""));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{top}: {err}");
        assert_eq!(err.lines().count(), 1, "{top}: {err}");
        assert!(
            err.contains(&format!("`{key}`")) && err.contains(rule),
            "{top}: {err}"
        );
        assert!(!out.exists(), "{top}: wrote {}", out.display());
    }
    let text = pid_text("", "").replace("mean(iae_z_e)", "cvar(iae_z_e, 1.0)");
    let (o, out) = tune(dir.path(), "cvar", &text);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`objective`") && err.contains("0 < level < 1"),
        "{err}"
    );
    assert!(!out.exists());
}

/// A chance-constrained tune that can be met: PID on 10-s runs of Case 1 with a current of at
/// most 0.5 m/s and no actuator, sensor or filter (nothing in 10 s to diverge on), ε = 10 %,
/// a CVaR objective. Without `certify_runs` it certifies on the fewest draws that can,
/// ⌈ln 0.05 / ln 0.9⌉ = ⌈28.43⌉ = 29; with no failure among them the bound is
/// 1 − 0.05^(1/29), and the certificate is in summary.json, best.toml and the output.
#[test]
fn a_met_chance_constraint_is_certified_on_fresh_draws() {
    let dir = tempfile::tempdir().unwrap();
    let text = pid_text("epsilon = 0.1\ncertify_seed = 7", "")
        .replace("mean(iae_z_e)", "cvar(iae_z_e, 0.9)");
    let (o, out) = tune(dir.path(), "met", &text);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    let c = &s["certificate"];
    assert_eq!(c["runs"], 29, "{c}");
    assert_eq!(c["seed"], 7);
    assert_eq!(c["met"], true, "{c}");
    assert_eq!(c["failures"], 0, "{c}");
    assert_eq!(c["draws"], 29, "{c}");
    let bound = c["upper_bound"].as_f64().unwrap();
    assert!(
        (bound - (1.0 - 0.05f64.powf(1.0 / 29.0))).abs() < 1e-12,
        "{bound}"
    );
    assert!(bound <= 0.1);
    // The winner is the certified candidate, and the validation ran it.
    assert_eq!(s["best"]["index"], c["index"]);
    let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
    assert!(best.contains("Certificate met"), "{best}");
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("Certificate met"), "{printed}");
    // The validation's failure test and its verdict.
    let f = &s["validation"]["failures"];
    assert!(f["mcnemar_p"].as_f64().is_some(), "{f}");
    assert!(
        ["better", "not distinguishable", "worse"].contains(&f["verdict"].as_str().unwrap()),
        "{f}"
    );
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("<h2>Certificate</h2>"), "report");
}

/// A constraint no candidate can meet: a divergence bound of 1 N on |τ_u| (below any
/// command the PID gives at the start) fails every run. The race drops each candidate at its
/// first decision, after one chunk of 16 draws (29 draws allow no failure at ε = 10 %), and
/// the certificate says it is not met.
#[test]
fn an_unmet_chance_constraint_is_reported_not_certified() {
    let dir = tempfile::tempdir().unwrap();
    let text = pid_text(
        "epsilon = 0.1\ncertify_seed = 7",
        "limits = { max_tau_u = 1.0 }",
    );
    let (o, out) = tune(dir.path(), "unmet", &text);
    assert!(o.status.success(), "{}", stderr(&o));
    let c = summary(&out)["certificate"].clone();
    assert_eq!(c["met"], false, "{c}");
    assert_eq!(c["most_failures_allowed"], 0, "{c}");
    assert_eq!(c["draws"], 16, "{c}");
    assert_eq!(c["failures"], 16, "{c}");
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("Certificate NOT met"), "{printed}");
}

/// The evaluations of `history.csv` without the index and generation: the parameters, the
/// objective and the failures.
fn evaluations(out: &Path) -> Vec<String> {
    std::fs::read_to_string(out.join("history.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.splitn(3, ',').nth(2).unwrap().to_owned())
        .collect()
}

/// Plain restarts: 2 runs of a 12-evaluation budget at population 6 (4 + ⌊3 ln 2⌋ for 2
/// parameters) are one generation each; the second is exactly a fresh study with the next
/// seed, its generation numbered after the first's; the summary gives each run's best and
/// their spread, whose lowest is the study's best. `restarts = 0` is refused.
#[test]
fn restarts_are_independent_runs_with_the_next_seeds() {
    let dir = tempfile::tempdir().unwrap();
    let two = pid_text("restarts = 2", "").replace("budget = 6", "budget = 12");
    let (o, out) = tune(dir.path(), "two", &two);
    assert!(o.status.success(), "{}", stderr(&o));
    let next = pid_text("", "").replace("seed = 3", "seed = 4");
    let (o, single) = tune(dir.path(), "single", &next);
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (evaluations(&out), evaluations(&single));
    assert_eq!(a.len(), 12);
    assert_eq!(a[6..], b[..], "the second run is the study with seed 4");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let generations: Vec<&str> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(generations, [["0"; 6], ["1"; 6]].concat());
    let s = summary(&out);
    let r = &s["restarts"];
    assert_eq!(r["count"], 2, "{r}");
    assert_eq!(r["runs"][1]["seed"], 4, "{r}");
    assert_eq!(r["runs"][1]["evaluations"], serde_json::json!([6, 12]));
    let lo = r["best_objective_spread"][0].as_f64().unwrap();
    let hi = r["best_objective_spread"][1].as_f64().unwrap();
    assert!(lo <= hi);
    assert_eq!(lo, s["best"]["objective"].as_f64().unwrap());
    // Without restarts the summary has no such entry.
    assert!(summary(&single).get("restarts").is_none());

    for (name, top, rule) in [
        ("zero", "restarts = 0", "must be 1 to 100"),
        ("thin", "restarts = 2", "at least one generation"),
    ] {
        let (o, out) = tune(dir.path(), name, &pid_text(top, ""));
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains("`restarts`") && err.contains(rule), "{err}");
        assert!(!out.exists());
    }
}

/// The failures column of `history.csv`, one per evaluation.
fn failures(out: &Path) -> Vec<String> {
    std::fs::read_to_string(out.join("history.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().to_owned())
        .collect()
}

/// Margins: a constraint past which every run lies (|θ_e| ≤ 1e-9 rad, while Case 1 starts
/// with a heading error) makes every training run of every evaluation a failure; a penalty
/// whose limit no run reaches (|θ_e| of 1000 rad, against the few radians a 10-s run can
/// turn) adds nothing, so the history is the plain study's, byte for byte; a margin on a
/// column the run does not have is refused naming it.
#[test]
fn margins_count_near_failures_and_name_missing_columns() {
    let dir = tempfile::tempdir().unwrap();
    let (o, plain) = tune(dir.path(), "plain", &pid_text("", ""));
    assert!(o.status.success(), "{}", stderr(&o));
    let tight = pid_text("[margins]\nmax_abs_theta_e = { limit = 1e-9 }", "");
    let (o, out) = tune(dir.path(), "tight", &tight);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        failures(&out).iter().all(|f| f == "2"),
        "{:?}",
        failures(&out)
    );
    let loose = pid_text(
        "[margins]\nmax_abs_theta_e = { limit = 1000.0, weight = 5.0 }",
        "",
    );
    let (o, out) = tune(dir.path(), "loose", &loose);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(out.join("history.csv")).unwrap(),
        std::fs::read_to_string(plain.join("history.csv")).unwrap()
    );
    for (name, margin, key, rule) in [
        (
            "nosat",
            "time_saturated_u = { limit = 1.0 }",
            "margins.time_saturated_u",
            "no [actuator]",
        ),
        (
            "unknown",
            "max_abs_z_e = { limit = 1.0 }",
            "margins.max_abs_z_e",
            "unknown margin",
        ),
        (
            "negative",
            "max_abs_theta_e = { limit = -1.0 }",
            "margins.max_abs_theta_e.limit",
            "> 0",
        ),
    ] {
        let text = pid_text(&format!("[margins]\n{margin}"), "");
        let (o, out) = tune(dir.path(), name, &text);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!("`{key}`")) && err.contains(rule),
            "{err}"
        );
        assert!(!out.exists());
    }
    // The MPC declares no α_u: a margin on it is refused, naming the column.
    let mpc = pid_text("[margins]\npeak_abs_alpha_u = { limit = 5.0 }", "")
        .replace("scheme = \"pid\"", "scheme = \"mpc\"")
        .replace(
            "controller.k_pu = { min = 9.6e3, max = 9.6e5, scale = \"log\" }",
            "controller.q_psi = { min = 1.0, max = 100.0, scale = \"log\" }",
        )
        .replace(
            "controller.k_pr = { min = 1.27e6, max = 1.27e8, scale = \"log\" }",
            "controller.q_p = { min = 0.1, max = 10.0, scale = \"log\" }",
        );
    let (o, out) = tune(dir.path(), "mpc", &mpc);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`margins.peak_abs_alpha_u`") && err.contains("no column alpha_u"),
        "{err}"
    );
    assert!(!out.exists());
}

/// Hard-corner sampling's bad input: a factor that is not drawn, a stratum with no draws,
/// counts that do not sum to `train_runs`, weights that do not sum to 1 or are negative,
/// edges that do not span the drawn range: one line naming the key, exit 2, nothing written.
/// (The drawn factor of `tune_text` is `current_speed = { uniform = [0.0, 0.5] }`, and
/// `train_runs = 2`.)
#[test]
fn strata_bad_input_names_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cs = "factor = \"current_speed\"\nedges = [0.0, 0.25, 0.5]";
    let cases: [(String, &str, &str); 7] = [
        (
            "factor = \"actuator.tau_r_max\"\nedges = [0.0, 1.0, 2.0]\nruns = [1, 1]".into(),
            "strata.factor",
            "is not a drawn key",
        ),
        (
            format!("{cs}\nruns = [2, 0]"),
            "strata.runs",
            "has no draws",
        ),
        (
            format!("{cs}\nruns = [1, 2]"),
            "strata.runs",
            "must sum to train_runs = 2",
        ),
        (
            format!("{cs}\nruns = [1, 1]\nweights = [0.5, 0.6]"),
            "strata.weights",
            "must sum to 1",
        ),
        (
            format!("{cs}\nruns = [1, 1]\nweights = [1.5, -0.5]"),
            "strata.weights",
            ">= 0",
        ),
        (
            "factor = \"current_speed\"\nedges = [0.0, 0.6, 0.5]\nruns = [1, 1]".into(),
            "strata.edges",
            "must increase",
        ),
        (
            "factor = \"current_speed\"\nedges = [0.1, 0.25, 0.5]\nruns = [1, 1]".into(),
            "strata.edges",
            "from the drawn range's 0",
        ),
    ];
    for (i, (strata, key, rule)) in cases.iter().enumerate() {
        let text = pid_text(&format!("[strata]\n{strata}"), "");
        let (o, out) = tune(dir.path(), &format!("strata{i}"), &text);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{strata}: {err}");
        assert_eq!(err.lines().count(), 1, "{strata}: {err}");
        assert!(
            err.contains(&format!("`{key}`")) && err.contains(rule),
            "{strata}: {err}"
        );
        assert!(!out.exists(), "{strata}: wrote {}", out.display());
    }
}

/// The `default` rows of `validation/runs.csv` (the draws and the defaults' metrics).
fn default_rows(out: &Path) -> Vec<String> {
    std::fs::read_to_string(out.join("validation/runs.csv"))
        .unwrap()
        .lines()
        .filter(|l| l.contains(",default,"))
        .map(String::from)
        .collect()
}

/// Strata change the training draws only: with the current stratified (one draw in each half
/// of its range, as likely as each other), the search sees other draws (history.csv differs),
/// while the certification and the validation draw the true distribution: the defaults'
/// validation rows are those of the same study without strata, byte for byte.
#[test]
fn strata_train_on_the_corners_and_validate_on_the_true_draws() {
    let dir = tempfile::tempdir().unwrap();
    let top = "epsilon = 0.1\ncertify_seed = 7";
    let plain = pid_text(top, "");
    let strata = pid_text(
        &format!(
            "{top}\n[strata]\nfactor = \"current_speed\"\nedges = [0.0, 0.25, 0.5]\nruns = [1, 1]"
        ),
        "",
    );
    let (o, a) = tune(dir.path(), "plain", &plain);
    assert!(o.status.success(), "{}", stderr(&o));
    let (o, b) = tune(dir.path(), "strata", &strata);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(
        evaluations(&a),
        evaluations(&b),
        "the training draws differ"
    );
    let rows = default_rows(&a);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows, default_rows(&b), "the validation draws are the same");
    assert_eq!(summary(&b)["certificate"]["runs"], 29);
}

/// The defaults enter the certification race: with the surge gain searched 10 to 100 times
/// below the PID's default k_pu = 9.6e4 (the defaults lie outside the box, so no candidate
/// is them), the defaults score best on the training draws (checked here, not assumed), 10-s
/// runs fail nothing, and the defaults are certified first: the tuner returns them and says
/// so (summary.json's `best.defaults`, best.toml's first line, the printed certificate).
#[test]
fn certified_defaults_that_score_best_are_returned() {
    let dir = tempfile::tempdir().unwrap();
    let text = tune_text(
        "case1",
        "epsilon = 0.1\ncertify_seed = 7",
        "controller = { scheme = \"pid\" }",
        "controller.k_pu = { min = 9.6e2, max = 9.6e3, scale = \"log\" }",
    );
    let (o, out) = tune(dir.path(), "defaults", &text);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    let default = s["default_training"]["objective"].as_f64().unwrap();
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let header: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "objective").unwrap();
    for line in history.lines().skip(1) {
        let objective: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert!(default < objective, "the defaults score best: {line}");
    }
    let c = &s["certificate"];
    assert_eq!(c["met"], true, "{c}");
    assert_eq!(c["defaults"], true, "{c}");
    assert_eq!(c["raced"][0]["defaults"], true, "{c}");
    assert_eq!(
        c["raced"].as_array().unwrap().len(),
        1,
        "the race stops there"
    );
    assert_eq!(s["best"]["defaults"], true);
    assert!(s["best"]["index"].is_null());
    assert_eq!(s["parameters"][0]["best"], s["parameters"][0]["default"]);
    let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
    assert!(
        best.lines().next().unwrap().contains("the defaults"),
        "{best}"
    );
    let k_pu = best
        .lines()
        .find_map(|l| l.strip_prefix("k_pu = "))
        .expect("best.toml's k_pu");
    assert_eq!(k_pu.parse::<f64>().unwrap(), 9.6e4, "{best}");
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(printed.contains("certified by the defaults"), "{printed}");
}

//! Bad input, end to end through the `coxswain` binary: for every rule of docs/scenario.md a
//! scenario that breaks it exits with code 2, names file, key, value and rule on one stderr
//! line, and writes nothing (the `--out` directory is not even created).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

/// A temporary directory holding one scenario file.
struct Case {
    dir: TempDir,
    file: PathBuf,
}

impl Case {
    fn new(text: &str) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("bad.toml");
        std::fs::write(&file, text).unwrap();
        Self { dir, file }
    }

    fn out(&self) -> PathBuf {
        self.dir.path().join("out")
    }

    fn run(&self) -> Output {
        Command::new(BIN)
            .arg("run")
            .arg(&self.file)
            .arg("--out")
            .arg(self.out())
            .output()
            .unwrap()
    }
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The stderr lines that report problems of `file`.
fn problem_lines(o: &Output, file: &Path) -> Vec<String> {
    let f = file.display().to_string();
    stderr(o)
        .lines()
        .filter(|l| l.starts_with(&format!("error: {f}: ")))
        .map(str::to_string)
        .collect()
}

/// Runs `text`, asserts exit code 2, nothing written, and one line naming `key`, `value` and
/// containing `rule`; returns every problem line.
fn rejects(text: &str, key: &str, value: &str, rule: &str) -> Vec<String> {
    let case = Case::new(text);
    let o = case.run();
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(&o));
    assert!(
        !case.out().exists(),
        "--out must not be created on bad input"
    );
    assert!(
        o.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let lines = problem_lines(&o, &case.file);
    let wanted = if value.is_empty() {
        format!("key `{key}`: ")
    } else {
        format!("key `{key}` = {value}: ")
    };
    assert!(
        lines
            .iter()
            .any(|l| l.contains(&wanted) && l.contains(rule)),
        "no line with {wanted:?} and {rule:?} in:\n{}",
        stderr(&o)
    );
    lines
}

#[test]
fn missing_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("nope.toml");
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
    let lines = problem_lines(&o, &file);
    assert_eq!(lines.len(), 1, "{}", stderr(&o));
    assert!(
        lines[0].contains("cannot read the scenario file"),
        "{}",
        lines[0]
    );
}

#[test]
fn malformed_toml_one_line_with_line_and_column() {
    let case = Case::new("name = \"x\"\nstep = 0.01\nduration = = 3\n");
    let o = case.run();
    assert_eq!(o.status.code(), Some(2));
    assert!(!case.out().exists());
    let lines = problem_lines(&o, &case.file);
    assert_eq!(lines.len(), 1, "{}", stderr(&o));
    assert!(
        lines[0].contains("invalid TOML at line 3, column"),
        "{}",
        lines[0]
    );
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
}

#[test]
fn unknown_keys() {
    rejects(
        "stepp = 0.01\n",
        "stepp",
        "0.01",
        "unknown key (expected one of:",
    );
    rejects("[vessel]\nm44 = 1\n", "vessel.m44", "1", "unknown key");
    rejects(
        "[controller.rbf]\ncentres_u = [0]\n",
        "controller.rbf.centres_u",
        "[0]",
        "unknown key",
    );
    rejects("[extra]\na = 1\n", "extra", "{ a = 1 }", "unknown key");
    // A circle key on a line reference.
    rejects(
        "[reference]\nkind = \"line\"\nradius = 3\n",
        "reference.radius",
        "3",
        "unknown key",
    );
}

#[test]
fn wrong_types() {
    rejects("step = \"fast\"\n", "step", "\"fast\"", "must be a number");
    rejects("name = 3\n", "name", "3", "must be a string");
    rejects(
        "[controller]\nobserver = 1\n",
        "controller.observer",
        "1",
        "must be true or false",
    );
    rejects("initial = 3\n", "initial", "3", "must be a table");
    rejects(
        "[controller.rbf]\ncenters_u = [1, \"a\"]\n",
        "controller.rbf.centers_u",
        "[1, \"a\"]",
        "must be an array of numbers",
    );
    rejects(
        "[controller.rbf]\ninput_scale = [1, 2]\n",
        "controller.rbf.input_scale",
        "[1.0, 2.0]",
        "must have exactly 3 numbers",
    );
    rejects(
        "[disturbance]\ncase = 1.5\n",
        "disturbance.case",
        "1.5",
        "must be 0 (none), 1 or 2",
    );
}

#[test]
fn bad_enumerations() {
    rejects(
        "[disturbance]\ncase = 7\n",
        "disturbance.case",
        "7",
        "must be 0 (none), 1 or 2",
    );
    rejects(
        "[reference]\nkind = \"spiral\"\n",
        "reference.kind",
        "\"spiral\"",
        "must be \"circle\", \"line\", \"lemniscate\" or \"waypoints\"",
    );
    rejects(
        "[controller]\nscheme = \"lqr\"\n",
        "controller.scheme",
        "\"lqr\"",
        "must be \"ft-ordcl\", \"ft-nn\", \"pid\", \"mpc\", \"heading-autopilot\" or \"open-loop\"",
    );
}

#[test]
fn non_positive_step_and_duration() {
    rejects("step = 0\n", "step", "0", "must be finite and > 0");
    rejects("step = -0.01\n", "step", "-0.01", "must be finite and > 0");
    rejects("step = nan\n", "step", "nan", "must be finite and > 0");
    rejects("duration = 0\n", "duration", "0", "must be finite and > 0");
    rejects(
        "duration = -5\n",
        "duration",
        "-5",
        "must be finite and > 0",
    );
    rejects(
        "duration = inf\n",
        "duration",
        "inf",
        "must be finite and > 0",
    );
}

#[test]
fn plant_substeps_must_be_a_positive_integer() {
    rejects(
        "plant_substeps = 0\n",
        "plant_substeps",
        "0",
        "must be an integer from 1 to 1000",
    );
    rejects(
        "plant_substeps = 2.5\n",
        "plant_substeps",
        "2.5",
        "must be an integer",
    );
}

#[test]
fn step_must_not_exceed_duration() {
    rejects(
        "duration = 1\nstep = 2\n",
        "step",
        "2",
        "must not exceed duration = 1 s",
    );
}

#[test]
fn too_many_steps() {
    rejects(
        "duration = 1e6\nstep = 1e-6\n",
        "duration",
        "1000000",
        "must be at most 1e9 steps",
    );
}

#[test]
fn non_positive_mass_and_negative_damping() {
    rejects(
        "[vessel]\nm11 = 0\n",
        "vessel.m11",
        "0",
        "must be finite and > 0",
    );
    rejects(
        "[vessel]\nm33 = -1\n",
        "vessel.m33",
        "-1",
        "must be finite and > 0",
    );
    rejects(
        "[vessel]\nd11 = -1\n",
        "vessel.d11",
        "-1",
        "must be finite and >= 0",
    );
    rejects(
        "[vessel]\nd33 = -0.5\n",
        "vessel.d33",
        "-0.5",
        "must be finite and >= 0",
    );
    rejects(
        "[controller]\nm11 = 0\n",
        "controller.m11",
        "0",
        "must be finite and > 0",
    );
}

#[test]
fn non_finite_values() {
    rejects("[initial]\nx = inf\n", "initial.x", "inf", "must be finite");
    rejects(
        "[initial]\nphi = nan\n",
        "initial.phi",
        "nan",
        "must be finite",
    );
    rejects(
        "[disturbance]\nphase_shift = inf\n",
        "disturbance.phase_shift",
        "inf",
        "must be finite",
    );
    rejects(
        "[disturbance]\nf_u_scale = nan\n",
        "disturbance.f_u_scale",
        "nan",
        "must be finite",
    );
    rejects(
        "[reference]\nangular_rate = inf\n",
        "reference.angular_rate",
        "inf",
        "must be finite",
    );
    rejects(
        "[reference]\nkind = \"line\"\nvx = nan\n",
        "reference.vx",
        "nan",
        "must be finite",
    );
}

#[test]
fn reference_rules() {
    rejects(
        "[reference]\nradius = 0\n",
        "reference.radius",
        "0",
        "must be finite and > 0",
    );
}

#[test]
fn controller_gain_rules() {
    rejects(
        "[controller]\nz0 = 0\n",
        "controller.z0",
        "0",
        "must be finite and > 0",
    );
    rejects(
        "[controller]\nz0 = -3\n",
        "controller.z0",
        "-3",
        "must be finite and > 0",
    );
    rejects(
        "[controller]\nk_u2 = -1\n",
        "controller.k_u2",
        "-1",
        "must be finite and >= 0",
    );
    rejects(
        "[controller]\niota_u = 0\n",
        "controller.iota_u",
        "0",
        "must be finite and > 0",
    );
    rejects(
        "[controller]\ngamma_u = -100\n",
        "controller.gamma_u",
        "-100",
        "must be finite and >= 0",
    );
    rejects(
        "[controller]\nstability_limit = 3\n",
        "controller.stability_limit",
        "3",
        "must be at most 2",
    );
    rejects(
        "[controller]\nmin_cos_theta_e = 1\n",
        "controller.min_cos_theta_e",
        "1",
        "must be below 1",
    );
    rejects(
        "[controller]\nt_f = 0.004\n",
        "controller.t_f",
        "0.004",
        "must exceed step / 2 = 0.005 s",
    );
}

#[test]
fn window_must_be_at_least_one_step() {
    rejects(
        "[controller]\ntau_d = 0.005\n",
        "controller.tau_d",
        "0.005",
        "must be at least one step (step = 0.01 s)",
    );
    rejects(
        "[controller]\ntau_d = 0\n",
        "controller.tau_d",
        "0",
        "must be finite and > 0",
    );
}

#[test]
fn window_must_fit_in_memory() {
    rejects(
        "duration = 100\nstep = 1e-4\n[controller]\nt_f = 0.05\ntau_d = 50\n",
        "controller.tau_d",
        "50",
        "must hold at most 16777216",
    );
}

#[test]
fn rbf_rules() {
    rejects(
        "[controller.rbf]\nwidth = 0\n",
        "controller.rbf.width",
        "0",
        "must be finite and > 0",
    );
    rejects(
        "[controller.rbf]\nwidth = -1.5\n",
        "controller.rbf.width",
        "-1.5",
        "must be finite and > 0",
    );
    rejects(
        "[controller.rbf]\ncenters_v = []\n",
        "controller.rbf.centers_v",
        "0",
        "must list at least one centre",
    );
    rejects(
        "[controller.rbf]\ninput_scale = [2.5, 0, 0.1]\n",
        "controller.rbf.input_scale",
        "0",
        "must be finite and > 0",
    );
    let big: Vec<String> = (0..50).map(|i| i.to_string()).collect();
    let grid = big.join(", ");
    rejects(
        &format!(
            "[controller.rbf]\ncenters_u = [{grid}]\ncenters_v = [{grid}]\ncenters_r = [{grid}]\n"
        ),
        "controller.rbf",
        "125000",
        "must have at most 100000 nodes",
    );
}

#[test]
fn metrics_and_limits_rules() {
    rejects(
        "[metrics]\ntransient = -1\n",
        "metrics.transient",
        "-1",
        "must be finite and >= 0",
    );
    rejects(
        "[metrics]\nsteady_window = 0\n",
        "metrics.steady_window",
        "0",
        "must be finite and > 0",
    );
    rejects(
        "[limits]\nmax_speed = 0\n",
        "limits.max_speed",
        "0",
        "must be > 0 (inf for no bound)",
    );
    rejects(
        "[limits]\nmax_tau_r = nan\n",
        "limits.max_tau_r",
        "nan",
        "must be > 0",
    );
}

/// `phi = π − 0.0628` with the paper's position and circle: the desired point `(0, 200)` is
/// then ahead of the beam line. Checked here: `x_e = 20 cos φ − 10 sin φ < 0`, so
/// `|θ_e| = |atan2(y_e, x_e)| > π/2`.
#[test]
fn initial_bearing_past_half_pi() {
    let phi = std::f64::consts::PI - 0.0628;
    let (dx, dy) = (20.0 - 0.0, 190.0 - 200.0);
    let x_e = dx * phi.cos() + dy * phi.sin();
    let y_e = -dx * phi.sin() + dy * phi.cos();
    let theta_e = y_e.atan2(x_e);
    assert!(
        x_e < 0.0 && theta_e.abs() > std::f64::consts::FRAC_PI_2,
        "theta_e = {theta_e}"
    );
    let lines = rejects(
        &format!("[initial]\nphi = {phi}\n"),
        "initial",
        &theta_e.to_string(),
        "the initial |theta_e| must be < pi/2",
    );
    assert_eq!(lines.len(), 1);
}

/// The vessel on the desired point: `z_s(0) = 0`.
#[test]
fn initial_distance_must_be_positive() {
    rejects(
        "[initial]\nx = 0\ny = 200\n",
        "initial",
        "0",
        "the initial distance z_s to the desired point must be > 0",
    );
}

#[test]
fn every_problem_of_a_file_is_reported_one_line_each() {
    let text = "step = -1\nduration = 0\n[vessel]\nm22 = 0\nd22 = -2\n[controller]\nz0 = 0\nk_z1 = -1\n[controller.rbf]\nwidth = 0\ncenters_u = []\n[limits]\nmax_yaw_rate = -1\n";
    let lines = rejects(text, "step", "-1", "must be finite and > 0");
    for (key, value) in [
        ("duration", "0"),
        ("vessel.m22", "0"),
        ("vessel.d22", "-2"),
        ("controller.z0", "0"),
        ("controller.k_z1", "-1"),
        ("controller.rbf.width", "0"),
        ("controller.rbf.centers_u", "0"),
        ("limits.max_yaw_rate", "-1"),
    ] {
        let wanted = format!("key `{key}` = {value}: ");
        assert!(
            lines.iter().any(|l| l.contains(&wanted)),
            "{wanted} missing from {lines:#?}"
        );
    }
    assert_eq!(lines.len(), 9, "{lines:#?}");
    // Parse-pass problems are all reported too.
    let lines = rejects(
        "step = \"a\"\nbogus = 1\n[vessel]\nm11 = true\n",
        "step",
        "\"a\"",
        "must be a number",
    );
    assert_eq!(lines.len(), 3, "{lines:#?}");
    // Type, name and range problems together: all four, and the vessel's broken m11 once
    // (the controller's nominal m11 inherits it but is not reported a second time).
    let lines = rejects(
        "step = -0.01\ncontoller = 3\n[controller]\nk_z1 = -1\ntau_d = \"x\"\n[vessel]\nm11 = 0\n",
        "controller.tau_d",
        "\"x\"",
        "must be a number",
    );
    for wanted in [
        "key `contoller` = 3: unknown key",
        "key `step` = -0.01: must be finite and > 0",
        "key `vessel.m11` = 0: must be finite and > 0",
        "key `controller.k_z1` = -1: must be finite and >= 0",
    ] {
        assert!(
            lines.iter().any(|l| l.contains(wanted)),
            "{wanted} missing from {lines:#?}"
        );
    }
    assert_eq!(lines.len(), 5, "{lines:#?}");
}

#[test]
fn check_reports_every_file_and_exits_2() {
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let bad = Case::new("step = 0\n[vessel]\nd11 = -1\n");
    let o = Command::new(BIN)
        .arg("check")
        .arg(&good)
        .arg(&bad.file)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(problem_lines(&o, &bad.file).len(), 2, "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("ok (case1, 30000 steps)"));
    let o = Command::new(BIN).arg("check").arg(&good).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
}

/// `check` tells every kind of file apart by its keys and validates it as its command would:
/// one ok line per good file, naming its kind; every problem of the bad ones, under their own
/// keys (exit code 2).
#[test]
fn check_tells_every_file_kind_apart() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let good = [
        ("scenarios/case1.toml", "ok (case1, 30000 steps)"),
        (
            "sweeps/ablation.toml",
            "ok (sweep file ablation, 200 runs x 4 variants of ",
        ),
        (
            "tune/pid-realistic.toml",
            "ok (tune file pid-realistic, 4 parameters, ",
        ),
        (
            "scenarios/controllers/cs2-pid.toml",
            "ok (controller file, scheme pid, checked on <the default scenario>)",
        ),
        (
            "vessels/cybership2.toml",
            "ok (vessel file, model custom, M11 = 25.8 kg, M22 = 33.8 kg, M33 = 2.76 kg·m²)",
        ),
    ];
    let o = Command::new(BIN)
        .arg("check")
        .args(good.iter().map(|(f, _)| repo.join(f)))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(stdout.lines().count(), good.len(), "{stdout}");
    for ((file, ok), line) in good.iter().zip(stdout.lines()) {
        assert!(
            line.starts_with(&format!("{}: {ok}", repo.join(file).display())),
            "{line}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let controller = write("ctl.toml", "scheme = \"pid\"\nk_pu = -1\n");
    let vessel = write(
        "ves.toml",
        "model = \"custom\"\nmass = [[1, 0], [0, 1]]\nlinear_damping = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
    );
    let sweep = write("sw.toml", "base = \"ves.toml\"\nruns = 0\n");
    let o = Command::new(BIN)
        .arg("check")
        .args([&controller, &vessel, &sweep])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    for wanted in [
        format!(
            "error: {}: key `k_pu` = -1: must be finite and >= 0",
            controller.display()
        ),
        format!(
            "error: {}: key `mass` = [[1, 0], [0, 1]]: must be an array of rows of 3 numbers each",
            vessel.display()
        ),
        format!("error: {}: key `runs` = 0: must be >= 1", sweep.display()),
    ] {
        assert!(
            err.lines().any(|l| l.starts_with(&wanted)),
            "{wanted} in {err}"
        );
    }
    assert!(o.stdout.is_empty(), "no ok line for a bad file");
}

#[test]
fn out_that_is_a_file_is_bad_input() {
    let case = Case::new("duration = 0.1\n");
    std::fs::write(case.out(), "x").unwrap();
    let o = case.run();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("exists and is not a directory"));
}

#[test]
fn bad_arguments_exit_2() {
    let o = Command::new(BIN).arg("run").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let o = Command::new(BIN)
        .args(["run", "x.toml", "--out", "o", "--log-every", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn shipped_scenarios_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            coxswain_studies::scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

/// FT-NN is FT-ORDCL with `k_wu = k_wr = 0`: a file that names the scheme and sets a fixed key
/// to another value is an error naming both keys.
#[test]
fn ft_nn_with_a_recorded_data_weight_is_a_contradiction() {
    let lines = rejects(
        "[controller]\nscheme = \"ft-nn\"\nk_wu = 50\nk_wr = 0\n",
        "controller.k_wu",
        "50",
        "must be 0 with controller.scheme = \"ft-nn\"",
    );
    assert_eq!(
        lines.len(),
        1,
        "k_wr = 0 agrees with the scheme: {lines:#?}"
    );
    let lines = rejects(
        "[controller]\nscheme = \"ft-nn\"\nk_wu = 1\nk_wr = 2\n",
        "controller.k_wr",
        "2",
        "must be 0 with controller.scheme = \"ft-nn\"",
    );
    assert_eq!(lines.len(), 2, "{lines:#?}");
}

/// Switching the scheme from outside the file keeps the file's keys and gives the new
/// scheme's fixed keys its values: the shipped scenario (which writes `k_wu = 50` out) runs as
/// FT-NN with `--controller ft-nn`.
#[test]
fn switching_the_scheme_from_the_command_line_is_no_contradiction() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        "duration = 1\n[controller]\nscheme = \"ft-ordcl\"\nk_wu = 50\nk_wr = 50\n",
    )
    .unwrap();
    let o = Command::new(BIN)
        .arg("run")
        .arg(&scenario)
        .args(["--controller", "ft-nn", "--out"])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(summary.contains("\"controller\": \"ft-nn\""), "{summary}");
}

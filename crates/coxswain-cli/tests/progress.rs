//! Progress off a terminal (stderr captured is not one): `run` and `sweep` print one plain
//! line at each 10 % of their work on stderr, `compare` one per tenth of its runs, figures and
//! report; stdout is what it was without progress.

use std::path::Path;
use std::process::{Command, Output};

fn coxswain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .output()
        .expect("the coxswain binary runs")
}

/// The lines of `o`'s stderr that start with `prefix`.
fn lines(o: &Output, prefix: &str) -> Vec<String> {
    String::from_utf8_lossy(&o.stderr)
        .lines()
        .filter(|l| l.starts_with(prefix))
        .map(str::to_owned)
        .collect()
}

/// The ten lines of `total` units: tenth k is reached by the smallest count n with
/// 10 n ≥ k · total, i.e. n = ⌈k · total / 10⌉.
fn tenths(what: &str, total: u64, unit: &str) -> Vec<String> {
    (1..=10)
        .map(|k| {
            format!(
                "{what}: {} % ({} of {total} {unit})",
                10 * k,
                (k * total).div_ceil(10)
            )
        })
        .collect()
}

#[test]
fn run_prints_a_line_at_each_tenth_of_its_steps() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    // 20 s at h = 0.01 s: steps k = 0..=2000, 2001 observed.
    std::fs::write(&file, "duration = 20\n").unwrap();
    let out = dir.path().join("out");
    let o = coxswain(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(lines(&o, "run: "), tenths("run", 2001, "steps"));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.starts_with("s with FT-ORDCL: completed (2000 steps)\n"),
        "{stdout}"
    );
    assert!(!stdout.contains(" % "), "no progress on stdout: {stdout}");
}

#[test]
fn sweep_prints_a_line_at_each_tenth_of_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let file = dir.path().join("sweep.toml");
    std::fs::write(
        &file,
        format!(
            "base = {:?}\nruns = 7\nseed = 1\n[base_overrides]\nduration = 2.0\n\
             metrics = {{ steady_window = 1.0, transient = 0.5 }}\n[vary]\n\
             disturbance_scale = {{ uniform = [0.5, 1.5] }}\n",
            base.canonicalize().unwrap().display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = coxswain(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(lines(&o, "sweep: "), tenths("sweep", 7, "runs"));
    // stdout starts with the sweep's own summary ("sweep: 7 runs x 1 variants …"), no progress.
    assert!(!String::from_utf8_lossy(&o.stdout).contains(" % ("));
}

#[test]
fn compare_counts_its_figures_and_report() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, "duration = 2\n").unwrap();
    let out = dir.path().join("cmp");
    let o = coxswain(&[
        "compare",
        file.to_str().unwrap(),
        "--controllers",
        "pid,ft-ordcl",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want: Vec<String> = (1..=10).map(|k| format!("compare: {} %", 10 * k)).collect();
    assert_eq!(lines(&o, "compare: "), want);
    // Two runs of 201 steps are 402 units; the figures and the report are tens of thousands:
    // the simulation alone reaches no tenth, so the lines come with the figures and report,
    // written by then.
    assert!(out.join("report.html").is_file());
}

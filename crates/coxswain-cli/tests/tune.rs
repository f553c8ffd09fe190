//! `coxswain tune`: the outputs, determinism (the same file gives the same bytes), resume
//! after SIGINT to the uninterrupted result, bad input, and
//! docs/tune.md's key table generated from the key list.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn case1() -> String {
    root()
        .join("scenarios/case1.toml")
        .canonicalize()
        .unwrap()
        .display()
        .to_string()
}

fn coxswain(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A PID study on short (`duration` s) runs of Case 1 with a drawn current: `budget`
/// evaluations of two gains over 3 training draws, 4 validation draws. `extra` is appended.
fn tune_file(dir: &Path, name: &str, duration: f64, budget: usize, extra: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "base = \"{}\"\ntrain_runs = 3\ntrain_seed = 1\nvalidate_runs = 4\nvalidate_seed = 2\n\
             budget = {budget}\nseed = 5\nobjective = \"mean(iae_z_e)\"\nfailure_penalty = 1e4\n\
             {extra}\n[base_overrides]\nduration = {duration}\n\
             metrics = {{ steady_window = {w}, transient = {w} }}\ncontroller = {{ scheme = \"pid\" }}\n\
             [vary]\ncurrent_speed = {{ uniform = [0.0, 0.5] }}\n\
             [tune]\ncontroller.k_pu = {{ min = 9.6e3, max = 9.6e5, scale = \"log\" }}\n\
             controller.k_pr = {{ min = 1.27e6, max = 1.27e8, scale = \"log\" }}\n",
            case1(),
            w = duration / 4.0
        ),
    )
    .unwrap();
    path
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The outputs compared byte for byte between two runs of the same study.
const COMPARED: [&str; 5] = [
    "history.csv",
    "best.toml",
    "summary.json",
    "convergence.svg",
    "validation/runs.csv",
];

#[test]
fn the_same_file_gives_the_same_outputs_whatever_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let file = tune_file(dir.path(), "t", 20.0, 12, "");
    let f = file.to_str().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let o = coxswain(&["tune", f, "--out", a.to_str().unwrap(), "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = coxswain(&["tune", f, "--out", b.to_str().unwrap(), "--threads", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for name in COMPARED {
        assert_eq!(read(&a.join(name)), read(&b.join(name)), "{name}");
    }
    // history.csv: a header and one line per evaluation of the budget, in order, each with
    // its generation (population 4 + floor(3 ln 2) = 6: generations 0 and 1).
    let history = read(&a.join("history.csv"));
    let lines: Vec<&str> = history.lines().collect();
    assert_eq!(
        lines[0],
        "index,generation,controller.k_pu,controller.k_pr,objective,failures"
    );
    assert_eq!(lines.len(), 13);
    for (i, line) in lines[1..].iter().enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0], i.to_string());
        assert_eq!(cells[1], (i / 6).to_string());
        let k_pu: f64 = cells[2].parse().unwrap();
        assert!((9.6e3..=9.6e5).contains(&k_pu), "{line}");
    }
    // No journal is left; the report and figure are there.
    assert!(!a.join("tune.journal").exists());
    for name in [
        "report.html",
        "convergence.png",
        "convergence.pdf",
        "validation/report.html",
    ] {
        assert!(a.join(name).is_file(), "{name}");
    }
    let summary: serde_json::Value = serde_json::from_str(&read(&a.join("summary.json"))).unwrap();
    assert_eq!(summary["validation"]["default"]["runs"], 4);
    assert_eq!(summary["budget"], 12);
    // The best evaluation is the history's lowest objective.
    let best = summary["best"]["objective"].as_f64().unwrap();
    let lowest = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(4).unwrap().parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(best, lowest);
}

#[test]
fn best_toml_is_a_controller_file_compare_takes() {
    let dir = tempfile::tempdir().unwrap();
    let file = tune_file(dir.path(), "t", 10.0, 6, "");
    let out = dir.path().join("out");
    let o = coxswain(&[
        "tune",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let best = read(&out.join("best.toml"));
    assert!(best.contains("scheme = \"pid\""), "{best}");
    // The tuned value in best.toml is the history's best, in the same digits.
    let history = read(&out.join("history.csv"));
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let index = summary["best"]["index"].as_u64().unwrap() as usize;
    let row: Vec<&str> = history.lines().nth(index + 1).unwrap().split(',').collect();
    let k_pu: f64 = row[2].parse().unwrap();
    let line = best.lines().find(|l| l.starts_with("k_pu = ")).unwrap();
    assert_eq!(line["k_pu = ".len()..].parse::<f64>().unwrap(), k_pu);
    let scenario = dir.path().join("short.toml");
    std::fs::write(&scenario, "duration = 5.0\n").unwrap();
    let cmp = dir.path().join("cmp");
    let spec = format!("tuned={}", out.join("best.toml").display());
    let o = coxswain(&[
        "compare",
        scenario.to_str().unwrap(),
        "--controllers",
        &format!("pid,{spec}"),
        "--out",
        cmp.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&read(&cmp.join("tuned/summary.json"))).unwrap();
    assert_eq!(summary["controller"], "pid", "{summary}");
}

#[test]
fn resume_after_sigint_gives_the_uninterrupted_outputs() {
    let dir = tempfile::tempdir().unwrap();
    // 300-s runs: a generation takes long enough to be interrupted after the first.
    let file = tune_file(dir.path(), "t", 300.0, 30, "");
    let f = file.to_str().unwrap();
    let whole = dir.path().join("whole");
    let o = coxswain(&[
        "tune",
        f,
        "--out",
        whole.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let part = dir.path().join("part");
    let child = Command::new(BIN)
        .args(["tune", f, "--out", part.to_str().unwrap(), "--threads", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let journal = part.join("tune.journal");
    let start = Instant::now();
    // Under way: the first generation (6 evaluations) is journaled.
    while std::fs::read_to_string(&journal).map_or(0, |t| t.lines().count()) < 7 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "never journaled"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    let err = stderr(&output);
    if output.status.code() == Some(0) {
        // Finished before the signal: nothing to resume (a very fast machine).
        return;
    }
    assert_eq!(output.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    assert!(err.contains("--resume"), "{err}");
    let recorded = read(&journal).lines().count() - 1;
    assert!(
        (6..30).contains(&recorded) && recorded.is_multiple_of(6),
        "{recorded}"
    );
    // Without --resume the partial tune is not overwritten.
    let o = coxswain(&["tune", f, "--out", part.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--resume continues it"),
        "{}",
        stderr(&o)
    );
    let o = coxswain(&[
        "tune",
        f,
        "--out",
        part.to_str().unwrap(),
        "--resume",
        "--threads",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains(&format!("{recorded} of 30 evaluations already done")));
    for name in COMPARED {
        assert_eq!(read(&whole.join(name)), read(&part.join(name)), "{name}");
    }
    assert!(!journal.exists());
}

#[test]
fn bad_input_names_the_key_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let ok = "controller.k_pu = { min = 1.0, max = 2.0 }";
    // (top-level lines replacing the common ones of the same keys, the [tune] line, the key
    // named, a piece of the rule.)
    let cases: [(&str, &str, &str, &str); 8] = [
        (
            "",
            "controller.k_nope = { min = 1.0, max = 2.0 }",
            "tune.controller.k_nope",
            "unknown parameter",
        ),
        (
            "",
            "controller.k_pu = { min = 2.0, max = 1.0 }",
            "tune.controller.k_pu.min",
            "must be below",
        ),
        (
            "",
            "controller.k_pu = { min = 0.0, max = 1.0, scale = \"log\" }",
            "tune.controller.k_pu.min",
            "scale = \"log\"",
        ),
        (
            "",
            "controller.k_pu = { min = 1.0, max = 2.0, scale = \"cubic\" }",
            "tune.controller.k_pu.scale",
            "\"linear\" or \"log\"",
        ),
        // One parameter: population 4 + floor(3 ln 1) = 4 > 3.
        ("budget = 3", ok, "budget", "population (4"),
        (
            "objective = \"mean(iae_zz)\"",
            ok,
            "objective",
            "unknown metric `iae_zz`",
        ),
        (
            "validate_seed = 1",
            ok,
            "validate_seed",
            "must differ from train_seed",
        ),
        ("optimizer = \"nelder-mead\"", ok, "optimizer", "cmaes"),
    ];
    for (i, (top, tune, key, rule)) in cases.iter().enumerate() {
        let mut text = String::new();
        let set = top.split(" = ").next().unwrap_or("");
        for line in [
            format!("base = \"{}\"", case1()),
            "train_runs = 2".into(),
            "train_seed = 1".into(),
            "validate_runs = 2".into(),
            "validate_seed = 2".into(),
            "budget = 10".into(),
            "objective = \"mean(iae_z_e)\"".into(),
            "failure_penalty = 1.0".into(),
        ] {
            if set.is_empty() || !line.starts_with(&format!("{set} =")) {
                text.push_str(&line);
                text.push('\n');
            }
        }
        text.push_str(&format!(
            "{top}\n[base_overrides]\ncontroller = {{ scheme = \"pid\" }}\n[tune]\n{tune}\n"
        ));
        let path = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = dir.path().join(format!("out{i}"));
        let o = coxswain(&[
            "tune",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{text}\n{err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(lines[0].contains(&format!("`{key}`")), "{key}: {err}");
        assert!(lines[0].contains(rule), "{rule}: {err}");
        assert!(lines[0].contains(path.to_str().unwrap()), "{err}");
        assert!(!out.exists(), "{key}: wrote {}", out.display());
    }
}

#[test]
fn docs_tune_md_has_the_generated_key_table() {
    let path = root().join("docs/tune.md");
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    let (begin, end) = (
        "<!-- tune keys: generated from TUNE_KEYS -->\n",
        "<!-- end of tune keys -->",
    );
    let table = coxswain_studies::tune::file::keys_markdown();
    let (Some(a), Some(b)) = (text.find(begin), text.find(end)) else {
        panic!("docs/tune.md lacks the key table markers");
    };
    let current = &text[a + begin.len()..b];
    if current != table {
        if std::env::var_os("COXSWAIN_BLESS").is_some() {
            let new = format!("{}{table}{}", &text[..a + begin.len()], &text[b..]);
            std::fs::write(&path, new).unwrap();
            return;
        }
        panic!(
            "docs/tune.md's key table differs from TUNE_KEYS: run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test tune` and review the diff"
        );
    }
    for k in coxswain_studies::tune::TUNE_KEYS {
        assert!(current.contains(&format!("| `{}` |", k.key)));
    }
}

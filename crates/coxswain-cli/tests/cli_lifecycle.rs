//! What a scheduler does to a process, and what coxswain does about it: SIGINT, SIGTERM and
//! SIGHUP stop `run`, `compare`, `reproduce` and `sweep` at the next step with 130, 143 and
//! 129, no temporary left and a true message; a SIGKILLed run's temporaries are removed by
//! the next run into the directory; a sweep SIGKILLed half-way resumes to byte-identical
//! outputs (`--fresh` starts over); two processes on one `--out`: one writes, the other exits
//! 2 naming the first; a closed standard output stops every subcommand quietly (exit 141);
//! and a million-run sweep stays under 100 MB.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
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

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

fn temporaries(dir: &Path) -> Vec<String> {
    files(dir)
        .into_iter()
        .filter(|f| f.ends_with(".tmp"))
        .collect()
}

fn spawn(args: &[&str]) -> Child {
    Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits (up to 60 s, for a loaded machine) until `cond` holds.
fn wait_until(what: &str, mut cond: impl FnMut() -> bool) {
    let start = Instant::now();
    while !cond() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "{what}: never happened"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, sig: &str) {
    let status = Command::new("kill")
        .args([&format!("-{sig}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn log_runs(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

/// A sweep of `runs` runs of `duration`-s scenarios, two variants.
fn sweep_file(dir: &Path, runs: usize, duration: f64) -> PathBuf {
    let path = dir.join(format!("sweep-{runs}-{duration}.toml"));
    std::fs::write(
        &path,
        format!(
            "base = \"{}\"\nruns = {runs}\nseed = 9\n[base_overrides]\nduration = {duration}\n\
             metrics = {{ steady_window = {w}, transient = {w} }}\n[vary]\n\
             disturbance_scale = {{ uniform = [0.5, 1.5] }}\n\
             uncertainty_scale = {{ uniform = [0.0, 2.0] }}\n\
             [variants]\nft-ordcl = {{ scheme = \"ft-ordcl\" }}\nft-nn = {{ scheme = \"ft-nn\" }}\n",
            case1(),
            w = duration / 4.0
        ),
    )
    .unwrap();
    path
}

// The 1e5-s runs of these tests log every 1000th step: their CSV estimate (10⁴ rows) fits any
// disk, so the free-space check never decides what they see.
#[test]
fn stop_signals_give_their_code_no_temporaries_and_a_true_message() {
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("long.toml");
    std::fs::write(&long, "duration = 1e5\n").unwrap();
    let long_s = long.to_str().unwrap();
    let sweep = sweep_file(dir.path(), 1000, 300.0);
    let sweep_s = sweep.to_str().unwrap();
    for (sig, code, name) in [
        ("TERM", 143, "SIGTERM"),
        ("HUP", 129, "SIGHUP"),
        ("INT", 130, "SIGINT"),
    ] {
        for command in ["run", "compare", "reproduce", "sweep"] {
            let out = dir.path().join(format!("{command}-{sig}"));
            let o = out.to_str().unwrap();
            let args: Vec<&str> = match command {
                "run" => vec!["run", long_s, "--out", o, "--log-every", "1000"],
                "compare" => vec![
                    "compare",
                    long_s,
                    "--controllers",
                    "ft-ordcl,pid",
                    "--out",
                    o,
                    "--log-every",
                    "1000",
                ],
                "reproduce" => vec!["reproduce", "--out", o],
                _ => vec!["sweep", sweep_s, "--out", o, "--threads", "1"],
            };
            let child = spawn(&args);
            // Under way: a temporary CSV exists (run, compare, reproduce), or the sweep has
            // recorded a run.
            wait_until(&format!("{command} starts"), || {
                if command == "sweep" {
                    log_runs(&out.join("progress.log")) >= 1
                } else {
                    !temporaries(&out).is_empty()
                }
            });
            signal(&child, sig);
            let output = child.wait_with_output().unwrap();
            let err = stderr(&output);
            assert_eq!(output.status.code(), Some(code), "{command} {sig}: {err}");
            assert!(
                err.contains(&format!("interrupted by {name}")),
                "{command}: {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
            assert_eq!(temporaries(&out), Vec::<String>::new(), "{command} {sig}");
            let left = files(&out);
            match command {
                "sweep" => {
                    // The message names the log and how many runs it holds: exactly what the
                    // log says.
                    let runs = log_runs(&out.join("progress.log"));
                    assert!(runs >= 1);
                    assert!(
                        err.contains(&format!("records {runs} of 1000 runs")),
                        "{err}"
                    );
                    assert_eq!(left, vec!["progress.log".to_string()]);
                }
                _ => {
                    // Nothing finished: nothing under a final name, and the message says so.
                    assert_eq!(left, Vec::<String>::new(), "{command} {sig}");
                    assert!(
                        err.contains("no output file was placed under its final name"),
                        "{command}: {err}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_killed_runs_temporaries_are_removed_by_the_next_run() {
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("long.toml");
    std::fs::write(&long, "duration = 1e5\n").unwrap();
    let short = dir.path().join("short.toml");
    std::fs::write(&short, "duration = 1\n").unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let mut child = spawn(&[
        "run",
        long.to_str().unwrap(),
        "--out",
        o,
        "--log-every",
        "1000",
    ]);
    wait_until("the run starts", || !temporaries(&out).is_empty());
    signal(&child, "KILL");
    child.wait().unwrap();
    let stale = temporaries(&out);
    assert!(!stale.is_empty(), "SIGKILL leaves the temporary behind");
    let again = Command::new(BIN)
        .args(["run", short.to_str().unwrap(), "--out", o])
        .output()
        .unwrap();
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(temporaries(&out), Vec::<String>::new());
    assert_eq!(files(&out), vec!["summary.json", "timeseries.csv"]);
}

/// The outputs a resumed sweep must reproduce byte for byte, the PDFs included.
fn sweep_outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    files(dir)
        .into_iter()
        .map(|f| {
            let bytes = std::fs::read(dir.join(&f)).unwrap();
            (f, bytes)
        })
        .collect()
}

#[test]
fn a_sweep_killed_half_way_resumes_to_identical_outputs() {
    let dir = tempfile::tempdir().unwrap();
    // 12 runs of 100 s, one thread: long enough to be caught half-way.
    let sweep = sweep_file(dir.path(), 12, 100.0);
    let s = sweep.to_str().unwrap();
    let reference = dir.path().join("reference");
    let r = Command::new(BIN)
        .args(["sweep", s, "--out", reference.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", stderr(&r));
    for (fresh, name) in [(false, "resumed"), (true, "fresh")] {
        let out = dir.path().join(name);
        let o = out.to_str().unwrap();
        let mut child = spawn(&["sweep", s, "--out", o, "--threads", "1"]);
        let log = out.join("progress.log");
        wait_until("half the runs", || log_runs(&log) >= 6);
        signal(&child, "KILL");
        child.wait().unwrap();
        let done = log_runs(&log);
        assert!((6..12).contains(&done), "killed after {done} of 12 runs");
        let mut args = vec!["sweep", s, "--out", o];
        if fresh {
            args.push("--fresh");
        }
        let again = Command::new(BIN).args(&args).output().unwrap();
        let err = stderr(&again);
        assert!(again.status.success(), "{err}");
        assert_eq!(
            err.contains(&format!("{done} of 12 runs already done")),
            !fresh,
            "{err}"
        );
        assert_eq!(sweep_outputs(&out), sweep_outputs(&reference), "{name}");
    }
    // A log of another sweep is not continued.
    let other = sweep_file(dir.path(), 13, 100.0);
    let out = dir.path().join("other");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(
        out.join("progress.log"),
        "coxswain sweep progress: hash 0 shard 0/1 runs 12 variants a vary b\n",
    )
    .unwrap();
    let o = Command::new(BIN)
        .args([
            "sweep",
            other.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--fresh"), "{}", stderr(&o));
}

#[test]
fn a_second_process_on_the_same_out_exits_2_naming_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("long.toml");
    std::fs::write(&long, "duration = 1e5\n").unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let first = spawn(&[
        "run",
        long.to_str().unwrap(),
        "--out",
        o,
        "--log-every",
        "1000",
    ]);
    wait_until("the first run writes", || !temporaries(&out).is_empty());
    let started = Instant::now();
    let second = Command::new(BIN)
        .args([
            "run",
            long.to_str().unwrap(),
            "--out",
            o,
            "--log-every",
            "1000",
        ])
        .output()
        .unwrap();
    let err = stderr(&second);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("coxswain process {}", first.id())),
        "{err}"
    );
    // At once: it did not start a 1e5-s run (which takes minutes).
    assert!(started.elapsed() < Duration::from_secs(30));
    // The first one alone writes: one temporary CSV, its own.
    let temps = temporaries(&out);
    assert_eq!(temps.len(), 1, "{temps:?}");
    assert!(temps[0].contains(&format!(".{}.", first.id())), "{temps:?}");
    signal(&first, "TERM");
    let output = first.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(143));
}

#[test]
fn a_closed_stdout_stops_every_subcommand_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.toml");
    std::fs::write(&short, "duration = 1\n").unwrap();
    let sh = short.to_str().unwrap();
    let sweep = sweep_file(dir.path(), 4, 1.0);
    let sw = sweep.to_str().unwrap();
    let d = |n: &str| dir.path().join(n).display().to_string();
    for i in 0..2 {
        let shard = Command::new(BIN)
            .args([
                "sweep",
                sw,
                "--shard",
                &format!("{i}/2"),
                "--out",
                &d(&format!("s{i}")),
            ])
            .output()
            .unwrap();
        assert!(shard.status.success());
    }
    let cases: Vec<Vec<String>> = vec![
        vec!["check".into(), sh.into(), sh.into()],
        vec!["run".into(), sh.into(), "--out".into(), d("run")],
        vec![
            "compare".into(),
            sh.into(),
            "--controllers".into(),
            "ft-ordcl,pid".into(),
            "--out".into(),
            d("compare"),
        ],
        vec!["reproduce".into(), "--out".into(), d("reproduce")],
        vec!["sweep".into(), sw.into(), "--out".into(), d("sweep")],
        vec![
            "sweep".into(),
            sw.into(),
            "--rerun".into(),
            "1".into(),
            "--out".into(),
            d("rerun"),
        ],
        vec!["merge".into(), d("s0"), d("s1"), "--out".into(), d("merge")],
    ];
    for args in cases {
        // `… | head -0`: the reading end is closed before anything is written.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(BIN)
            .args(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = stderr(&o);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(o.status.code(), Some(141), "{args:?}: {err}");
        // Nothing but the progress lines off a terminal ("run: 10 % (11 of 101 steps)"): no
        // message about the pipe.
        let progress = |l: &str| {
            l.split_once(": ").is_some_and(|(what, rest)| {
                ["run", "sweep", "compare", "reproduce"].contains(&what)
                    && rest
                        .split_once(" %")
                        .is_some_and(|(p, _)| p.parse::<u32>().is_ok())
            })
        };
        let other: Vec<&str> = err.lines().filter(|l| !progress(l)).collect();
        assert!(other.is_empty(), "{args:?}: {err}");
    }
    // The files written before the first line printed are complete.
    assert_eq!(
        files(&dir.path().join("run")),
        vec!["summary.json", "timeseries.csv"]
    );
    assert!(dir.path().join("sweep/summary.json").is_file());
    assert_eq!(temporaries(dir.path()), Vec::<String>::new());
}

#[test]
fn a_long_sweep_of_short_runs_stays_under_100_mb() {
    // The million runs, of a 0.05-s scenario (5 steps), one variant: memory must not
    // grow with the runs (the results stream to the progress log and runs.csv; the statistics
    // are spilled to disk and read back one metric at a time). About a minute in the test
    // build on 2 cores; the million rows (about 300 MB of runs.csv) would exceed the limit if
    // they were kept in memory.
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("million.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = \"{}\"\nruns = 1000000\nseed = 9\n[base_overrides]\nduration = 0.05\n\
             metrics = {{ steady_window = 0.0125, transient = 0.0125 }}\n[vary]\n\
             disturbance_scale = {{ uniform = [0.5, 1.5] }}\n\
             [variants]\nft-nn = {{ scheme = \"ft-nn\" }}\n",
            case1()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args([
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let runs_csv = std::fs::metadata(out.join("runs.csv")).unwrap().len();
    // SAFETY: getrusage only writes the struct it is given.
    let peak_kib = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        assert_eq!(libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage), 0);
        usage.ru_maxrss
    };
    assert!(
        peak_kib < 100 * 1024,
        "peak RSS {peak_kib} KiB (runs.csv {runs_csv} bytes)"
    );
    assert!(runs_csv > 200 * 1024 * 1024, "runs.csv {runs_csv} bytes");
}

#[test]
fn summary_rows_count_the_csv_rows_and_steps_the_steps() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    // 1 s at h = 0.01: 100 steps; every 7th row: k = 0, 7, …, 98, 15 rows.
    std::fs::write(&file, "duration = 1\n").unwrap();
    let out = dir.path().join("out");
    let o = Command::new(BIN)
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--log-every",
            "7",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv_rows = std::fs::read_to_string(out.join("timeseries.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(csv_rows, 15);
    assert_eq!(summary["rows"], 15);
    assert_eq!(summary["steps"], 100);
    let keys: Vec<&str> = summary
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    for (key, _) in coxswain_studies::output::SUMMARY_KEYS {
        assert!(keys.contains(&key), "{key} missing from {keys:?}");
    }
    for key in keys {
        assert!(
            coxswain_studies::output::SUMMARY_KEYS
                .iter()
                .any(|(k, _)| *k == key)
                || key.starts_with("max_"),
            "{key} is not documented in SUMMARY_KEYS"
        );
    }
}

#[test]
fn run_refuses_a_time_series_larger_than_the_free_space() {
    let dir = tempfile::tempdir().unwrap();
    // The longest run a scenario allows: 1e9 steps of 0.01 s, 1e9 + 1 rows of 25 columns;
    // the bound of a row is 25 bytes per column (24 characters of a shortest round-trip f64
    // and a separator), 625 GB in all.
    let file = dir.path().join("huge.toml");
    std::fs::write(&file, "duration = 1e7\n").unwrap();
    let estimate = (1e9 as u64 + 1) * 25 * 25;
    let st = rustix::fs::statvfs(dir.path()).unwrap();
    let free = st.f_bavail * st.f_frsize;
    assert!(
        free < estimate,
        "this test needs less than {estimate} bytes free in the temporary directory ({free})"
    );
    // `--out` in a directory that does not exist yet: the refused run leaves neither behind.
    let parent = dir.path().join("new");
    let out = parent.join("out");
    let refused = |out: &Path| {
        let o = Command::new(BIN)
            .args([
                "run",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("up to {estimate} bytes")), "{err}");
        assert!(err.contains("--log-every"), "{err}");
    };
    refused(&out);
    assert!(
        !out.exists() && !parent.exists(),
        "the refused run left its --out behind"
    );
    // A directory the user made beforehand stays, empty.
    let existing = dir.path().join("existing");
    std::fs::create_dir(&existing).unwrap();
    refused(&existing);
    assert_eq!(files(&existing), Vec::<String>::new());
}

/// `compare` on a file system too small for its runs: refused before any directory is made,
/// so neither `--out` nor a run's folder is left behind (the free space is checked for every
/// run's time series together, as `run_refuses_a_time_series_larger_than_the_free_space`
/// checks one run's).
#[test]
fn compare_refused_for_the_free_space_leaves_no_directory_behind() {
    let dir = tempfile::tempdir().unwrap();
    // 1e9 steps, 1e9 + 1 rows per run: more than the free space for any controller.
    let file = dir.path().join("huge.toml");
    std::fs::write(&file, "duration = 1e7\n").unwrap();
    let out = dir.path().join("c");
    let o = Command::new(BIN)
        .args([
            "compare",
            file.to_str().unwrap(),
            "--controllers",
            "ft-ordcl,pid",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("the time series of 2 runs would take up to"),
        "{err}"
    );
    assert!(err.contains("--log-every"), "{err}");
    assert!(
        !out.exists(),
        "the refused comparison left {} behind",
        out.display()
    );
    // A directory the user made beforehand stays, empty.
    std::fs::create_dir(&out).unwrap();
    let o = Command::new(BIN)
        .args([
            "compare",
            file.to_str().unwrap(),
            "--controllers",
            "ft-ordcl,pid",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}

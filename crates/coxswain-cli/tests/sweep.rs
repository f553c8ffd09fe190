//! `coxswain sweep` / `coxswain merge`: determinism across runs and thread counts, shards merged
//! byte-identical to one process, `--rerun K` reproducing row K, bad files rejected with exit
//! code 2 and nothing written, invalid draws and divergences counted, not fatal.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use coxswain_studies::sweep::Sweep;
use coxswain_studies::sweep::table::{Manifest, parse_runs_csv};

fn coxswain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .output()
        .expect("the coxswain binary runs")
}

fn base_scenario() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    root.canonicalize().unwrap().display().to_string()
}

/// A short sweep (20 s runs) in a temporary directory; `extra_vary` is added to `[vary]`.
fn sweep_file(dir: &Path, runs: usize, extra_vary: &str) -> PathBuf {
    let text = format!(
        r#"base = "{base}"
runs = {runs}
seed = 3
[base_overrides]
duration = 20.0
metrics = {{ steady_window = 5.0, transient = 5.0 }}
[vary]
disturbance_scale = {{ uniform = [0.5, 1.5] }}
disturbance_phase = {{ uniform = [0.0, 6.283185307179586] }}
uncertainty_scale = {{ uniform = [0.0, 2.0] }}
m22 = {{ relative_uniform = 0.1 }}
d11 = {{ relative_normal = 0.1 }}
initial.x = {{ normal = [20.0, 2.0] }}
{extra_vary}
[variants]
ft-ordcl = {{ scheme = "ft-ordcl" }}
ft-nn = {{ scheme = "ft-nn" }}
"#,
        base = base_scenario()
    );
    let path = dir.join("test-sweep.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Every file under `dir` (relative name, bytes), sorted by name.
fn every_file(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let name = p.strip_prefix(dir).unwrap().display().to_string();
                out.push((name, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn same_sweep_twice_and_any_thread_count_give_identical_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = sweep_file(dir.path(), 5, "");
    let s = sweep.to_str().unwrap();
    let outs: Vec<PathBuf> = ["a", "b", "c"].iter().map(|n| dir.path().join(n)).collect();
    ok(&coxswain(&[
        "sweep",
        s,
        "--out",
        outs[0].to_str().unwrap(),
        "--threads",
        "1",
    ]));
    ok(&coxswain(&[
        "sweep",
        s,
        "--out",
        outs[1].to_str().unwrap(),
        "--threads",
        "2",
    ]));
    ok(&coxswain(&["sweep", s, "--out", outs[2].to_str().unwrap()]));
    let first = read(&outs[0].join("runs.csv"));
    assert_eq!(first.lines().count(), 1 + 5 * 2, "{first}");
    for o in &outs[1..] {
        assert_eq!(read(&o.join("runs.csv")), first);
        assert_eq!(
            read(&o.join("summary.json")),
            read(&outs[0].join("summary.json"))
        );
    }
    for f in [
        "summary.md",
        "report.html",
        "manifest.json",
        "plots/iae_z_e.svg",
        "plots/iae_z_e.png",
        "plots/iae_z_e.pdf",
    ] {
        assert!(outs[0].join(f).is_file(), "{f} missing");
    }
    // Every file, byte for byte, the PDFs included (three processes: svg2pdf's resource
    // dictionaries, in hash order, would differ between them).
    let reference = every_file(&outs[0]);
    assert!(
        reference
            .iter()
            .filter(|(f, _)| f.ends_with(".pdf"))
            .count()
            >= 3,
        "{:?}",
        reference.iter().map(|(f, _)| f).collect::<Vec<_>>()
    );
    for o in &outs[1..] {
        let these = every_file(o);
        let names = |v: &[(String, Vec<u8>)]| v.iter().map(|(f, _)| f.clone()).collect::<Vec<_>>();
        assert_eq!(names(&these), names(&reference));
        let differ: Vec<&String> = these
            .iter()
            .zip(&reference)
            .filter(|(a, b)| a.1 != b.1)
            .map(|(a, _)| &a.0)
            .collect();
        assert!(differ.is_empty(), "{}: {differ:?} differ", o.display());
    }
    // The drawn values differ between runs (a stream per run) and are shared by the variants.
    let rows: Vec<Vec<&str>> = first
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][2..8], rows[1][2..8]);
    assert_ne!(rows[0][2..8], rows[2][2..8]);
    // Every metric column is in the header.
    let header = first.lines().next().unwrap();
    for key in coxswain::metrics::METRICS.iter().map(|d| d.key) {
        assert!(header.split(',').any(|c| c == key), "{key} not in {header}");
    }
}

#[test]
fn three_shards_merged_equal_one_process() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = sweep_file(dir.path(), 7, "");
    let s = sweep.to_str().unwrap();
    let whole = dir.path().join("whole");
    ok(&coxswain(&["sweep", s, "--out", whole.to_str().unwrap()]));
    let mut shards = Vec::new();
    for i in 0..3 {
        let d = dir.path().join(format!("shard{i}"));
        ok(&coxswain(&[
            "sweep",
            s,
            "--out",
            d.to_str().unwrap(),
            "--shard",
            &format!("{i}/3"),
        ]));
        assert!(
            !d.join("summary.json").exists(),
            "a shard writes runs.csv and manifest.json only"
        );
        shards.push(d.to_str().unwrap().to_string());
    }
    let merged = dir.path().join("merged");
    // Shards given in any order.
    let mut args = vec!["merge", &shards[2], &shards[0], &shards[1], "--out"];
    args.push(merged.to_str().unwrap());
    ok(&coxswain(&args));
    for f in [
        "runs.csv",
        "summary.json",
        "summary.md",
        "manifest.json",
        "report.html",
    ] {
        assert_eq!(read(&merged.join(f)), read(&whole.join(f)), "{f} differs");
    }

    // A missing shard, a duplicated shard, and a shard of another sweep are errors (exit 2).
    let bad = dir.path().join("bad");
    let o = coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    let o = coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        &shards[2],
        &shards[1],
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(&format!(
            "{}: shard 1/3 given twice (the same folder given twice)",
            shards[1]
        )),
        "{err}"
    );
    // A copy of a shard in another folder is the same shard given twice.
    let copy = dir.path().join("copy");
    std::fs::create_dir(&copy).unwrap();
    for f in ["manifest.json", "runs.csv"] {
        std::fs::copy(Path::new(&shards[2]).join(f), copy.join(f)).unwrap();
    }
    let o = coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        &shards[2],
        copy.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(&format!(
            "{}: shard 2/3 given twice ({} is shard 2/3 too)",
            copy.display(),
            shards[2]
        )),
        "{err}"
    );
    // Shards of a split into 2 and of a split into 3: one line, not a line per run.
    let half = dir.path().join("half");
    ok(&coxswain(&[
        "sweep",
        s,
        "--out",
        half.to_str().unwrap(),
        "--shard",
        "1/2",
    ]));
    let o = coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        half.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(&format!(
            "{}: shard 1/2, but {} is shard 0/3: shards of different N",
            half.display(),
            shards[0]
        )),
        "{err}"
    );
    let other_dir = tempfile::tempdir().unwrap();
    let other = sweep_file(other_dir.path(), 7, "d22 = { relative_normal = 0.05 }");
    let od = other_dir.path().join("o");
    ok(&coxswain(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        od.to_str().unwrap(),
        "--shard",
        "2/3",
    ]));
    let o = coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        od.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different sweep"));
    // The merge streams the shards in (run, variant) order: a shard whose rows are out of
    // that order is named, with the line.
    let shuffled = dir.path().join("shuffled");
    std::fs::create_dir(&shuffled).unwrap();
    std::fs::copy(
        Path::new(&shards[0]).join("manifest.json"),
        shuffled.join("manifest.json"),
    )
    .unwrap();
    let text = read(&Path::new(&shards[0]).join("runs.csv"));
    let mut lines: Vec<&str> = text.lines().collect();
    assert!(lines.len() > 3, "shard 0/3 of 7 runs has rows to swap");
    lines.swap(1, 2);
    std::fs::write(shuffled.join("runs.csv"), lines.join("\n") + "\n").unwrap();
    let o = coxswain(&[
        "merge",
        shuffled.to_str().unwrap(),
        &shards[1],
        &shards[2],
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("line 3") && err.contains("out of (run, variant) order"),
        "{err}"
    );
    assert!(!bad.exists(), "a failed merge writes nothing");
}

#[test]
fn rerun_reproduces_the_row_of_the_full_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = sweep_file(dir.path(), 4, "");
    let s = sweep.to_str().unwrap();
    let whole = dir.path().join("whole");
    ok(&coxswain(&[
        "sweep",
        s,
        "--out",
        whole.to_str().unwrap(),
        "--threads",
        "2",
    ]));
    let all = read(&whole.join("runs.csv"));
    let k = 2;
    let re = dir.path().join("re");
    let o = coxswain(&[
        "sweep",
        s,
        "--rerun",
        &k.to_string(),
        "--out",
        re.to_str().unwrap(),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{o:?}");
    let rerun = read(&re.join(format!("run-{k}.csv")));
    let expected: Vec<&str> = all
        .lines()
        .filter(|l| l.starts_with(&format!("{k},")))
        .collect();
    let got: Vec<&str> = rerun.lines().skip(1).collect();
    assert_eq!(got, expected);
    for v in ["ft-ordcl", "ft-nn"] {
        let d = re.join(format!("run-{k}-{v}"));
        let ts = read(&d.join("timeseries.csv"));
        assert!(ts.lines().count() > 100, "the time series is written");
        let summary: serde_json::Value =
            serde_json::from_str(&read(&d.join("summary.json"))).unwrap();
        let row = expected
            .iter()
            .find(|l| l.split(',').nth(1) == Some(v))
            .unwrap();
        let iae_col = all
            .lines()
            .next()
            .unwrap()
            .split(',')
            .position(|c| c == "iae_z_e")
            .unwrap();
        let iae: f64 = row.split(',').nth(iae_col).unwrap().parse().unwrap();
        assert_eq!(summary["metrics"]["iae_z_e"].as_f64(), Some(iae));
    }
    let o = coxswain(&[
        "sweep",
        s,
        "--rerun",
        "4",
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_sweep_files_exit_2_with_one_line_per_problem_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        format!(
            r#"base = "{}"
runs = 0
colour = "red"
[vary]
m11 = {{ relative_normal = -0.1 }}
m12 = {{ uniform = [0, 1] }}
d11 = {{ uniform = [2.0, 1.0] }}
disturbance_phase = {{ relative_normal = 0.1 }}
initial.x = {{ gaussian = [1, 2] }}
[variants]
a = {{ scheme = "ft-xx" }}
b = {{ k_z1 = -1.0 }}
c = {{ gain = 3.0 }}
"#,
            base_scenario()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = coxswain(&[
        "sweep",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    for needle in [
        "key `runs` = 0",
        "key `colour`",
        "key `vary.m11.relative_normal` = -0.1",
        "key `vary.m12`",
        "key `vary.d11.uniform`",
        "key `vary.disturbance_phase`",
        "key `vary.initial.x.gaussian`",
        "key `variants.a.scheme`",
        "key `variants.b.k_z1`",
        "key `variants.c.gain`",
    ] {
        assert!(err.contains(needle), "{needle:?} not in\n{err}");
    }
    assert!(err.lines().all(|l| l.starts_with("error: ")), "{err}");
    assert!(
        err.lines().filter(|l| l.contains("bad.toml: ")).count() >= 10,
        "{err}"
    );
    assert!(!out.exists(), "nothing is written for a bad sweep file");

    // A missing base file names the key and the resolved path.
    std::fs::write(&path, "base = \"nowhere.toml\"\nruns = 1\n").unwrap();
    let o = coxswain(&[
        "sweep",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("key `base`"));
    // A bad --shard.
    let good = sweep_file(dir.path(), 2, "");
    let o = coxswain(&[
        "sweep",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "3/3",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}

#[test]
fn invalid_draws_and_divergences_are_counted_not_fatal() {
    let dir = tempfile::tempdir().unwrap();
    // m11 ~ base (1 + 3 N): many draws are negative masses.
    let sweep = sweep_file(dir.path(), 6, "m11 = { relative_normal = 3.0 }");
    let out = dir.path().join("out");
    ok(&coxswain(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    let csv = read(&out.join("runs.csv"));
    let invalid = csv
        .lines()
        .filter(|l| l.contains(",failed,invalid draw: key `vessel.m11`"))
        .count();
    assert!(invalid >= 2, "expected some negative-mass draws:\n{csv}");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let failed: u64 = summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["failed"].as_u64().unwrap())
        .sum();
    let failed_rows = csv.lines().filter(|l| l.contains(",failed,")).count() as u64;
    assert_eq!(failed, failed_rows);
    assert!(failed_rows < 12, "some runs complete");
    // Why: the failure columns come last; an invalid draw names its first broken rule's key
    // and the drawn value (a negative mass), with no time; a completed run leaves them empty.
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",failure_kind,failure_quantity,failure_value,failure_time"),
        "{header}"
    );
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let tail = &f[f.len() - 4..];
        if line.contains(",completed,") {
            assert_eq!(tail, ["", "", "", ""], "{line}");
        } else if line.contains(",failed,invalid draw:") {
            assert_eq!(&tail[..2], ["invalid_draw", "vessel.m11"], "{line}");
            assert!(tail[2].parse::<f64>().unwrap() <= 0.0, "{line}");
            assert_eq!(tail[3], "", "{line}");
        } else {
            // A fault: a kind of the simulator's, at a time within the 20 s run.
            assert!(!["", "invalid_draw"].contains(&tail[0]), "{line}");
            let t: f64 = tail[3].parse().unwrap();
            assert!((0.0..=20.0).contains(&t), "{line}");
        }
    }
    let by_kind: u64 = summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["failures_by_kind"]["invalid_draw"].as_u64().unwrap_or(0))
        .sum();
    assert_eq!(by_kind, invalid as u64);
    // Where: the negative masses are the lowest m11 draws, so m11 ranks first, its AUC
    // (a failed run's m11 above a completed run's) below one half.
    for v in summary["variants"].as_array().unwrap() {
        let top = &v["where_it_fails"][0];
        assert_eq!(top["key"], "m11", "{v}");
        assert!(top["auc"].as_f64().unwrap() < 0.5, "{v}");
    }
    let md = read(&out.join("summary.md"));
    assert!(md.contains("\n## Failures by kind\n") && md.contains("\n## Where it fails\n"));
    let html = read(&out.join("report.html"));
    assert!(html.contains("id=\"failure-kinds\"") && html.contains("id=\"where-it-fails\""));
}

#[test]
fn draws_depend_on_seed_and_index_only_and_plant_errors_leave_the_controller_nominal() {
    let dir = tempfile::tempdir().unwrap();
    let path = sweep_file(
        dir.path(),
        50,
        "m11 = { relative_normal = 0.1 }\nm33 = { uniform = [5e7, 7e7] }",
    );
    let sweep = Sweep::load(&path).unwrap();
    assert_eq!(sweep.draw(17), sweep.draw(17));
    assert_ne!(sweep.draw(17), sweep.draw(18));
    let names: Vec<&str> = sweep.vary.iter().map(|(k, _)| k.name()).collect();
    assert_eq!(
        names,
        [
            "disturbance_scale",
            "disturbance_phase",
            "uncertainty_scale",
            "m11",
            "m22",
            "m33",
            "d11",
            "initial.x"
        ],
        "drawn in the fixed documented order, whatever the file order"
    );
    let draws = sweep.draw(5);
    for (k, d) in sweep.vary.iter().zip(&draws) {
        if k.0.name() == "m33" {
            assert!((5e7..7e7).contains(d));
        }
    }
    let s = sweep.scenario(0, 5, &draws);
    assert_eq!(s.vessel.spec.mass[0][0], draws[3]);
    assert_eq!(s.vessel.spec.mass[2][2], draws[5]);
    let nominal = |s: &coxswain_studies::scenario::Scenario, key| s.controller.params().number(key);
    assert_eq!(
        nominal(&s, "m11"),
        Some(sweep.base.vessel.spec.mass[0][0]),
        "the controller keeps the nominal m11"
    );
    assert_eq!(nominal(&s, "m33"), Some(sweep.base.vessel.spec.mass[2][2]));
    assert_eq!(s.duration, 20.0, "[base_overrides] applies");
    assert_eq!(s.disturbance.disturbance_scale, draws[0]);

    // Reading runs.csv back gives the same rows (shortest round-trip floats).
    let rows: Vec<_> = (0..3).flat_map(|k| sweep.run(k)).collect();
    let m: Manifest = sweep.manifest(0, 1);
    let text = coxswain_studies::sweep::table::runs_csv(&m, &rows);
    let back = parse_runs_csv(&m, &text, "runs.csv").unwrap();
    assert_eq!(coxswain_studies::sweep::table::runs_csv(&m, &back), text);
}

/// Every number key of the registry can be varied by its dotted name, controller and path
/// keys included, after the short-named keys in drawing order; a controller key is applied to
/// every variant whose family has it.
#[test]
fn any_number_key_can_be_varied_by_its_dotted_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = sweep_file(
        dir.path(),
        4,
        "controller.k_u2 = { uniform = [5e3, 8e3] }\nreference = { radius = { uniform = [150.0, 250.0] } }\nlimits.max_speed = { uniform = [50.0, 60.0] }",
    );
    let sweep = Sweep::load(&path).unwrap();
    let names: Vec<&str> = sweep.vary.iter().map(|(k, _)| k.name()).collect();
    // The short names first (registry order), then core dotted keys, the path's, the controller's.
    assert_eq!(
        names,
        [
            "disturbance_scale",
            "disturbance_phase",
            "uncertainty_scale",
            "m22",
            "d11",
            "initial.x",
            "limits.max_speed",
            "reference.radius",
            "controller.k_u2",
        ]
    );
    let draws = sweep.draw(2);
    for variant in 0..2 {
        let s = sweep.scenario(variant, 2, &draws);
        assert_eq!(s.controller.params().number("k_u2"), Some(draws[8]));
        assert_eq!(s.reference.params().number("radius"), Some(draws[7]));
        assert_eq!(s.limits.max_speed, draws[6]);
    }
    // Unknown dotted names are errors listing what can be varied.
    let bad = sweep_file(dir.path(), 4, "controller.k_zz = { uniform = [0, 1] }");
    let err = Sweep::load(&bad).unwrap_err().to_string();
    assert!(err.contains("key `vary.controller.k_zz`"), "{err}");
    assert!(err.contains("controller.k_u2"), "{err}");
}

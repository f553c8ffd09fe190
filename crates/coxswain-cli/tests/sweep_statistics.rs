//! `coxswain sweep`'s statistics and replicates, end to end: failures shown with their
//! Clopper–Pearson interval, comparisons against the baseline (every pair on request) with
//! their McNemar and signed-rank tests, `replicates` and `--seeds` drawing exactly what the
//! single-seed sweeps draw (with a `seed` column), sharded and merged as one process, and the
//! bad `baseline`, `pairs` and `replicates` values refused with exit code 2 and nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use coxswain_studies::statistics::{clopper_pearson, mcnemar};
use serde_json::Value;

fn coxswain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .output()
        .expect("the coxswain binary runs")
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

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A short sweep (10 s runs) of three variants whose uncertainty draws make some runs diverge
/// (the paper's `f` grows with |v|: a scale up to 4 escapes on some draws); `top` goes before
/// `[base_overrides]`.
fn sweep_file(dir: &Path, name: &str, runs: usize, seed: u64, top: &str) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let text = format!(
        r#"base = "{base}"
runs = {runs}
seed = {seed}
{top}
[base_overrides]
duration = 10.0
metrics = {{ steady_window = 2.0, transient = 2.0 }}
[vary]
disturbance_scale = {{ uniform = [0.5, 1.5] }}
uncertainty_scale = {{ uniform = [0.0, 4.0] }}
initial.v = {{ uniform = [-6.0, 6.0] }}
[variants]
ft-ordcl = {{ scheme = "ft-ordcl" }}
ft-nn = {{ scheme = "ft-nn" }}
pid = {{ scheme = "pid" }}
"#,
        base = base.canonicalize().unwrap().display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    coxswain(&args)
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&read(p)).unwrap()
}

#[test]
fn failures_carry_their_interval_and_pairs_their_tests() {
    let dir = tempfile::tempdir().unwrap();
    let file = sweep_file(dir.path(), "s", 12, 5, "");
    let out = dir.path().join("out");
    let o = sweep(&file, &out, &[]);
    ok(&o);
    let s = json(&out.join("summary.json"));
    let variants = s["variants"].as_array().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let md = read(&out.join("summary.md"));
    let html = read(&out.join("report.html"));
    for v in variants {
        let (k, n) = (v["failed"].as_u64().unwrap(), v["runs"].as_u64().unwrap());
        let ci = clopper_pearson(k, n).unwrap();
        assert_eq!(v["failure_ci95"][0].as_f64(), Some(ci.lo));
        assert_eq!(v["failure_ci95"][1].as_f64(), Some(ci.hi));
        // The same text in the printed lines, summary.md and the report.
        let shown = format!("{k} / {n} (");
        assert!(stdout.contains(&shown) && md.contains(&shown) && html.contains(&shown));
        // Every metric has its survivorship-free median: a number or "failed".
        let ranked = &v["metrics"]["iae_z_e"]["median_failed_worst"];
        assert!(ranked.is_f64() || ranked == "failed", "{ranked}");
    }
    assert!(md.contains("95 % CI"), "{md}");
    // Against the baseline (the first variant) only: 2 pairs of 3 variants.
    assert_eq!(s["baseline"], "ft-ordcl");
    assert_eq!(s["pairs_compared"], "baseline");
    let pairs = s["pairs"].as_array().unwrap();
    let names: Vec<(&str, &str)> = pairs
        .iter()
        .map(|p| (p["a"].as_str().unwrap(), p["b"].as_str().unwrap()))
        .collect();
    assert_eq!(names, [("ft-ordcl", "ft-nn"), ("ft-ordcl", "pid")]);
    let failed_runs = |name: &str| -> Vec<u64> {
        let v = variants.iter().find(|v| v["name"] == name).unwrap();
        v["failed_runs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap())
            .collect()
    };
    for p in pairs {
        // McNemar's counts are the failures of one variant alone.
        let (fa, fb) = (
            failed_runs(p["a"].as_str().unwrap()),
            failed_runs(p["b"].as_str().unwrap()),
        );
        let b = fa.iter().filter(|r| !fb.contains(r)).count() as u64;
        let c = fb.iter().filter(|r| !fa.contains(r)).count() as u64;
        assert_eq!(p["mcnemar"]["b"].as_u64(), Some(b));
        assert_eq!(p["mcnemar"]["c"].as_u64(), Some(c));
        assert_eq!(p["mcnemar"]["p"].as_f64(), Some(mcnemar(b, c).p));
        // The paired test of a main metric covers the runs both completed.
        let m = &p["metrics"]["iae_z_e"];
        let t = &m["paired"];
        assert_eq!(t["n"], m["n"]);
        assert!(
            t["wilcoxon_p"]
                .as_f64()
                .is_some_and(|p| (0.0..=1.0).contains(&p))
        );
        let est = t["hodges_lehmann"].as_f64().unwrap();
        if let Some(ci) = t["ci95"].as_array() {
            let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
            assert!(lo <= est && est <= hi, "{t}");
        }
    }

    // Every pair on request, from the command line or the file: the same three pairs.
    let all = dir.path().join("all");
    ok(&sweep(&file, &all, &["--all-pairs"]));
    let s_all = json(&all.join("summary.json"));
    assert_eq!(s_all["pairs_compared"], "all");
    assert_eq!(s_all["pairs"].as_array().unwrap().len(), 3);
    assert_eq!(
        s_all["pairs"][0], s["pairs"][0],
        "the baseline pairs are the same"
    );
    // runs.csv does not depend on what is compared.
    assert_eq!(read(&all.join("runs.csv")), read(&out.join("runs.csv")));
    // Another baseline: the pairs that name it, in variant order.
    let file = sweep_file(dir.path(), "b", 12, 5, "baseline = \"pid\"");
    let b = dir.path().join("b");
    ok(&sweep(&file, &b, &[]));
    let s_b = json(&b.join("summary.json"));
    let names: Vec<(&str, &str)> = s_b["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["a"].as_str().unwrap(), p["b"].as_str().unwrap()))
        .collect();
    assert_eq!(names, [("ft-ordcl", "pid"), ("ft-nn", "pid")]);
    assert!(read(&b.join("manifest.json")).contains("\"baseline\": \"pid\""));
}

#[test]
fn replicates_are_the_single_seed_sweeps_side_by_side() {
    let dir = tempfile::tempdir().unwrap();
    let runs = 4;
    let one = |seed: u64| {
        let file = sweep_file(dir.path(), &format!("seed{seed}"), runs, seed, "");
        let out = dir.path().join(format!("seed{seed}"));
        ok(&sweep(&file, &out, &[]));
        read(&out.join("runs.csv"))
    };
    let singles = [one(5), one(6), one(7)];
    // A single-seed sweep has no seed column.
    assert!(singles[0].starts_with("run,variant,"));
    let file = sweep_file(dir.path(), "rep", runs, 5, "replicates = 3");
    let rep = dir.path().join("rep");
    let o = sweep(&file, &rep, &[]);
    ok(&o);
    let csv = read(&rep.join("runs.csv"));
    assert!(csv.starts_with("run,seed,variant,"), "{csv}");
    // Replicate r's rows are seed 5 + r's rows with the seed column and run + r · runs.
    let mut lines = csv.lines().skip(1);
    for (r, single) in singles.iter().enumerate() {
        for line in single.lines().skip(1) {
            let (run, rest) = line.split_once(',').unwrap();
            let run: usize = run.parse().unwrap();
            let want = format!("{},{},{rest}", run + r * runs, 5 + r);
            assert_eq!(lines.next(), Some(want.as_str()));
        }
    }
    assert_eq!(lines.next(), None);
    // Pooled counts, the per-seed spread, and the same study from --seeds.
    let s = json(&rep.join("summary.json"));
    assert_eq!(s["seeds"], serde_json::json!([5, 6, 7]));
    for v in s["variants"].as_array().unwrap() {
        let per: Vec<u64> = v["per_seed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["failed"].as_u64().unwrap())
            .collect();
        assert_eq!(per.iter().sum::<u64>(), v["failed"].as_u64().unwrap());
        assert_eq!(v["runs"].as_u64(), Some(3 * runs as u64));
        assert_eq!(v["failed_per_seed_min"].as_u64(), per.iter().min().copied());
        assert_eq!(v["failed_per_seed_max"].as_u64(), per.iter().max().copied());
    }
    let listed = dir.path().join("listed");
    let plain = sweep_file(dir.path(), "plain", runs, 0, "");
    ok(&sweep(&plain, &listed, &["--seeds", "5,6,7"]));
    assert_eq!(read(&listed.join("runs.csv")), csv);

    // Two shards of the replicated study merge to the same files.
    let mut shards = Vec::new();
    for i in 0..2 {
        let d = dir.path().join(format!("shard{i}"));
        ok(&sweep(&file, &d, &["--shard", &format!("{i}/2")]));
        shards.push(d.to_str().unwrap().to_owned());
    }
    let merged = dir.path().join("merged");
    ok(&coxswain(&[
        "merge",
        &shards[0],
        &shards[1],
        "--out",
        merged.to_str().unwrap(),
    ]));
    for f in ["runs.csv", "summary.json", "summary.md", "manifest.json"] {
        assert_eq!(read(&merged.join(f)), read(&rep.join(f)), "{f}");
    }
    // Run 9 is run 1 of seed 7: --rerun reproduces its rows.
    let rerun = dir.path().join("rerun");
    // (exit code 1 when one of its variants failed)
    let o = coxswain(&[
        "sweep",
        file.to_str().unwrap(),
        "--rerun",
        "9",
        "--out",
        rerun.to_str().unwrap(),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{o:?}");
    let rows = read(&rerun.join("run-9.csv"));
    for line in rows.lines().skip(1) {
        assert!(csv.lines().any(|l| l == line), "{line}");
        assert!(line.starts_with("9,7,"), "{line}");
    }
}

#[test]
fn bad_baseline_pairs_replicates_bins_and_seeds_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let cases = [
        (
            "baseline = \"mpc\"",
            "key `baseline` = \"mpc\": must be one of the variants: ft-ordcl, ft-nn, pid",
        ),
        ("replicates = 0", "key `replicates` = 0: must be >= 1"),
        ("bins = 0", "key `bins` = 0: must be >= 1"),
        (
            "pairs = \"some\"",
            "key `pairs` = \"some\": must be \"baseline\"",
        ),
    ];
    for (top, want) in cases {
        let file = sweep_file(dir.path(), "bad", 2, 1, top);
        let o = sweep(&file, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{top}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("bad.toml: ") && err.contains(want),
            "{top}: {err}"
        );
        assert!(!out.exists(), "{top}: nothing written");
    }
    let file = sweep_file(dir.path(), "good", 2, 1, "");
    let o = sweep(&file, &out, &["--seeds", "4,4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--seeds 4,4: seed 4 is given twice"));
    assert!(!out.exists());
}

//! The tables of the long studies, checked against the commands that make them, each at its
//! shipped parameters: `sweeps/realistic.toml` (100 draws × 11 variants, the MPC's two among
//! them) at its seed 10 and at seed 11, `sweeps/sea.toml` (60 draws × 3 variants) at its seed 21
//! and at seed 22, `tune/pid-realistic.toml` and `tune/ftordcl-aw-realistic.toml` (200
//! evaluations × 20 training draws and 2 × 100 validation runs each). The second seed of a sweep
//! is what its page says it is: a copy of the shipped file with only `seed` changed (and its
//! `base` path made absolute, as the copy lives in a temporary directory).
//!
//! The tables are compared number by number at the digits they show, as the other tables of
//! this file; the result sentences around them (docs/tune.md's tuned gains here, the rest in
//! `sentences.rs`) through a template of their text, the numbers in it
//! read where the template has `{}`.
//!
//! Nothing of these tables is left out. Measured cost (the test build, which writes the same
//! numbers as the release build; user time on the shared 2-core machine, December 2026): the
//! realistic sweep 218 s at seed 10 and 254 s at seed 11, of which (measured apart, seed 10)
//! the nine variants without the MPC take 45 s and the two MPC variants 181 s (a QP every
//! 0.1 s, 0.9 s a run); the sea sweep 6 s per seed; the PID tune 47 s; the FT-ORDCL tune 397 s
//! (FT-ORDCL's networks and the filter's covariance update in each of its 4,200 runs). Some
//! 930 s of CPU, 7.7 minutes of two cores; the four tests run together took 1065 s of CPU at a
//! load of 5 to 9. The MPC variants at seed 11 (about 180 s of CPU) are the first to leave out
//! if CI needs the time.

use std::process::Command;

use serde_json::Value;

use super::sentences;
use super::{
    Drift, check_variants, csv_rows, name_of, repo, shown_in, sweep, sweep_file, tables_after,
    variant,
};

/// The shipped sweep `sweeps/NAME.toml` at its own seed `shipped` and at `other` (a copy of the
/// file with only its `seed` line changed and its `base` made absolute), run at once: each
/// seed's `summary.json` and `runs.csv`.
fn sweep_at_seeds(name: &str, shipped: u64, other: u64) -> [(Value, String); 2] {
    let file = repo().join("sweeps").join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&file).unwrap();
    let seed_line = format!("seed = {shipped}");
    assert_eq!(
        text.lines().filter(|l| l.starts_with("seed =")).count(),
        1,
        "{name}: one seed line"
    );
    assert!(text.lines().any(|l| l == seed_line), "{name}: {seed_line}");
    let base = text
        .lines()
        .find(|l| l.starts_with("base = \"../"))
        .expect("a base relative to the sweep file");
    let relative = base.split('"').nth(1).unwrap();
    let absolute = repo().join("sweeps").join(relative);
    let copy: String = text
        .lines()
        .map(|l| {
            if l == seed_line {
                format!("seed = {other}\n")
            } else if l == base {
                let absolute = format!("{:?}", absolute.display().to_string());
                format!("{}\n", l.replace(&format!("\"{relative}\""), &absolute))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let copy_file = dir.path().join(format!("{name}.toml"));
    std::fs::write(&copy_file, copy).unwrap();
    let [a, b] = std::thread::scope(|s| {
        let a = s.spawn(|| sweep_file(&file));
        let b = s.spawn(|| sweep_file(&copy_file));
        [a.join().unwrap(), b.join().unwrap()]
    });
    assert_eq!(a.0["seed"].as_u64(), Some(shipped));
    assert_eq!(b.0["seed"].as_u64(), Some(other));
    [a, b]
}

/// What a column of a table over seeds shows: the failures at the listed seeds (`50`, or
/// `50 / 38` for two), or a metric's median at one seed.
#[derive(Clone, Copy)]
enum Col {
    Failed(&'static [usize]),
    Median(&'static str, usize),
}

/// The columns of a table of both seeds: failed, median IAE z_e and median steady max |z_e| at
/// the first seed, then the same at the second.
const TWO_SEEDS: &[Col] = &[
    Col::Failed(&[0]),
    Col::Median("iae_z_e", 0),
    Col::Median("ss_max_abs_z_e", 0),
    Col::Failed(&[1]),
    Col::Median("iae_z_e", 1),
    Col::Median("ss_max_abs_z_e", 1),
];

/// Checks a table whose rows are variants (a row may hold several: `pid / pid-aw-ekf`, each
/// cell then one value per variant, `, `-separated) and whose columns are `cols`, against the
/// sweeps `seeds`; the header must be `header`. A value may carry a unit (`132.1 m·s`). Returns
/// the variants in the order of the rows.
fn check_seed_table(
    table: &[Vec<String>],
    header: &[&str],
    cols: &[Col],
    seeds: &[&Value],
    what: &str,
    drift: &mut Drift,
) -> Vec<String> {
    assert_eq!(table[0], header, "{what}: the header");
    let mut names = Vec::new();
    for row in &table[1..] {
        assert_eq!(row.len(), 1 + cols.len(), "{what}: {row:?}");
        let variants: Vec<String> = row[0].split(" / ").map(name_of).collect();
        for (cell, col) in row[1..].iter().zip(cols) {
            let parts: Vec<&str> = cell.split(", ").collect();
            assert_eq!(parts.len(), variants.len(), "{what}: {row:?}");
            for (part, name) in parts.iter().zip(&variants) {
                match *col {
                    Col::Failed(at) => {
                        let shown: Vec<&str> = part.split(" / ").collect();
                        assert_eq!(shown.len(), at.len(), "{what}: {row:?}");
                        for (s, &i) in shown.iter().zip(at) {
                            let seed = &seeds[i]["seed"];
                            let label = format!("{name} failed, seed {seed}");
                            drift.failures(what, &label, s, variant(seeds[i], name));
                        }
                    }
                    Col::Median(metric, i) => {
                        let shown = part.split_whitespace().next().unwrap();
                        let value = variant(seeds[i], name)["metrics"][metric]["median"]
                            .as_f64()
                            .unwrap();
                        let seed = &seeds[i]["seed"];
                        let label = format!("{name} median {metric}, seed {seed}");
                        drift.number(what, &label, shown, value, 1.0);
                    }
                }
            }
        }
        names.extend(variants);
    }
    names
}

/// Every variant's name, in the sweep's order.
fn variant_names(summary: &Value) -> Vec<String> {
    summary["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["name"].as_str().unwrap().to_owned())
        .collect()
}

#[test]
fn the_paper_plant_tables_are_what_the_stress_test_prints() {
    let [(s10, runs10), (s11, _)] = sweep_at_seeds("paper-plant", 10, 11);
    let both = [&s10, &s11];
    let all = variant_names(&s10);
    let (iae, ss) = ("iae_z_e", "ss_max_abs_z_e");
    let mut drift = Drift::default();

    // docs/control.md, every variant at both seeds.
    let tables = tables_after(
        "docs/control.md",
        "## The realistic draws on the paper's plant (a stress test), every remedy",
    );
    let names = check_seed_table(
        &tables[0],
        &[
            "variant",
            "failed, seed 10",
            "median IAE z_e (m·s)",
            "median steady max |z_e| (m)",
            "failed, seed 11",
            "median IAE z_e",
            "median steady max |z_e|",
        ],
        TWO_SEEDS,
        &both,
        "docs/control.md",
        &mut drift,
    );
    assert_eq!(
        names, all,
        "docs/control.md: every variant, in the sweep's order"
    );

    // docs/control.md, the anti-windup section's table.
    let tables = tables_after(
        "docs/control.md",
        "**`sweeps/paper-plant.toml`** (the realistic draws",
    );
    let names = check_seed_table(
        &tables[0],
        &[
            "variant",
            "failed (seed 10)",
            "median IAE z_e (m·s)",
            "median steady max |z_e| (m)",
            "failed (seed 11)",
        ],
        &[
            Col::Failed(&[0]),
            Col::Median(iae, 0),
            Col::Median(ss, 0),
            Col::Failed(&[1]),
        ],
        &both,
        "docs/control.md",
        &mut drift,
    );
    assert_eq!(names.len(), 5);

    // docs/navigation.md: the filter's variants and the three without it.
    let tables = tables_after(
        "docs/navigation.md",
        "## `sweeps/paper-plant.toml` (a stress test) with the filter",
    );
    let names = check_seed_table(
        &tables[0],
        &[
            "variant",
            "failed (seed 10)",
            "median IAE z_e",
            "median steady max |z_e|",
            "failed (seed 11, not tuned on)",
            "median IAE",
            "median steady max |z_e|",
        ],
        TWO_SEEDS,
        &both,
        "docs/navigation.md",
        &mut drift,
    );
    assert_eq!(names.len(), 5);

    // docs/control.md's schemes without a remedy: median [p5, p95] at seed 10, and the
    // failures by drawn condition.
    let anchor = "`coxswain sweep sweeps/paper-plant.toml --out paper-plant`, median [p5, p95]";
    let tables = tables_after("docs/control.md", anchor);
    check_failures_by_condition(&tables[1], &runs10, &mut drift);
    sentences::realistic(&s10, &s11, &mut drift);
    drift.finish();
    assert!(check_variants(&tables[0], &s10, "docs/control.md") >= 3 * (1 + 4 * 3));
}

/// docs/control.md's "Failures by drawn condition" table: per bin of a drawn key and per variant,
/// the failed runs and the runs in the bin, counted in seed 10's `runs.csv`.
fn check_failures_by_condition(table: &[Vec<String>], csv: &str, drift: &mut Drift) {
    let (header, rows) = csv_rows(csv);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (variant_col, status_col) = (col("variant"), col("status"));
    let yaw = col("actuator.tau_r_max");
    let noise = col("sensor.noise_scale");
    type Bin = (usize, fn(f64) -> bool);
    let bins: [(&str, Bin); 5] = [
        ("yaw limit < 4.7e6 N·m", (yaw, |x| x < 4.7e6)),
        (
            "yaw limit 4.7e6–7e6 N·m",
            (yaw, |x| (4.7e6..=7e6).contains(&x)),
        ),
        ("yaw limit > 7e6 N·m", (yaw, |x| x > 7e6)),
        ("noise < 0.25 ×", (noise, |x| x < 0.25)),
        ("noise > 0.75 ×", (noise, |x| x > 0.75)),
    ];
    assert_eq!(table[0], ["condition", "ft-ordcl", "ft-nn", "pid"]);
    assert_eq!(table.len(), 1 + bins.len(), "{table:?}");
    for (row, (label, (key, inside))) in table[1..].iter().zip(bins) {
        assert!(row[0].starts_with(label), "docs/control.md: {row:?}");
        for (cell, name) in row[1..].iter().zip(&table[0][1..]) {
            let runs: Vec<&Vec<&str>> = rows
                .iter()
                .filter(|r| r[variant_col] == name && inside(r[key].parse().unwrap()))
                .collect();
            let failed = runs.iter().filter(|r| r[status_col] != "completed").count();
            let (f, n) = cell.split_once(" / ").unwrap();
            let what = format!("{label}, {name}");
            drift.count(
                "docs/control.md",
                &format!("{what}: failed"),
                f,
                Some(failed as u64),
            );
            drift.count(
                "docs/control.md",
                &format!("{what}: runs"),
                n,
                Some(runs.len() as u64),
            );
        }
    }
}

/// docs/control.md's table of the realistic study on the physical plant: `sweeps/realistic.toml` as
/// shipped (100 draws on each of its three seeds), every variant's pooled failures with their
/// exact interval, the per-seed counts, and the median IAE of z_e over the completed runs and
/// with the failed runs ranked worst.
#[test]
fn the_physical_realistic_table_is_what_the_sweep_prints() {
    let summary = sweep("realistic");
    let seeds: Vec<u64> = summary["variants"][0]["per_seed"]
        .as_array()
        .expect("a replicated study")
        .iter()
        .map(|s| s["seed"].as_u64().unwrap())
        .collect();
    assert_eq!(seeds, [10, 11, 12], "the shipped seeds");
    let mut drift = Drift::default();
    let doc = "docs/control.md";
    let tables = tables_after(doc, "On `sweeps/realistic.toml` (the physical plant");
    let table = &tables[0];
    assert_eq!(
        table[0],
        [
            "variant",
            "failed of 300 (95 % CI)",
            "per seed 10 / 11 / 12",
            "median IAE z_e (m·s)",
            "median IAE z_e, failures worst",
        ],
        "{doc}: the header"
    );
    let mut names = Vec::new();
    for row in &table[1..] {
        assert_eq!(row.len(), 5, "{doc}: {row:?}");
        let name = name_of(&row[0]);
        let v = variant(&summary, &name);
        drift.failures(doc, &format!("{name} failed of 300"), &row[1], v);
        let per_seed: Vec<&str> = row[2].split(" / ").collect();
        assert_eq!(per_seed.len(), 3, "{doc}: {row:?}");
        for (shown, s) in per_seed.iter().zip(v["per_seed"].as_array().unwrap()) {
            let what = format!("{name} failed, seed {}", s["seed"]);
            drift.count(doc, &what, shown, s["failed"].as_u64());
        }
        let iae = &v["metrics"]["iae_z_e"];
        let median = iae["median"].as_f64().unwrap();
        drift.number(doc, &format!("{name} median iae_z_e"), &row[3], median, 1.0);
        let worst = &iae["median_failed_worst"];
        match worst.as_f64() {
            Some(x) => drift.number(doc, &format!("{name} median_failed_worst"), &row[4], x, 1.0),
            None => assert_eq!(
                (row[4].as_str(), worst.as_str()),
                ("failed", Some("failed")),
                "{doc}: {name}'s median with failures ranked worst"
            ),
        }
        names.push(name);
    }
    assert_eq!(
        names,
        variant_names(&summary),
        "{doc}: every variant, in order"
    );
    drift.finish();
}

#[test]
fn the_sea_tables_are_what_the_sweep_prints() {
    let [(s21, runs21), (s22, runs22)] = sweep_at_seeds("sea", 21, 22);
    let both = [&s21, &s22];
    let mut drift = Drift::default();
    let tables = tables_after("docs/world.md", "### The sea study (`sweeps/sea.toml`)");
    let names = check_seed_table(
        &tables[0],
        &[
            "variant",
            "failed, seed 21",
            "median IAE z_e (m·s)",
            "median steady max |z_e| (m)",
            "failed, seed 22",
            "median IAE z_e",
            "median steady max |z_e|",
        ],
        TWO_SEEDS,
        &both,
        "docs/world.md",
        &mut drift,
    );
    assert_eq!(names, variant_names(&s21));
    sentences::sea(&s21, [&runs21, &runs22], &mut drift);
    drift.finish();
}

/// Runs `coxswain tune tune/NAME.toml` and returns its `summary.json`.
fn tune(name: &str) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .arg("tune")
        .arg(repo().join("tune").join(format!("{name}.toml")))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// What a column of a tune table shows, default → tuned: the validation failures, a metric's
/// validation median, the tuned gains' paired win rate on a metric (one value, in percent), the
/// training objective (the defaults', the best evaluation's).
#[derive(Clone, Copy)]
enum TuneCol {
    Failed,
    Median(&'static str),
    Wins(&'static str),
    Objective,
}

/// Checks the row of `table` whose study cell starts with `study` (and names `tune/NAME.toml`)
/// against the tune's `summary`.
fn check_tune_row(
    table: &[Vec<String>],
    study: &str,
    name: &str,
    cols: &[TuneCol],
    summary: &Value,
    doc: &str,
    drift: &mut Drift,
) {
    let row = table[1..]
        .iter()
        .find(|r| r[0].starts_with(study))
        .unwrap_or_else(|| panic!("{doc}: no row {study}"));
    assert!(
        row[0].contains(&format!("`tune/{name}.toml`")),
        "{doc}: {row:?}"
    );
    assert_eq!(row.len(), 1 + cols.len(), "{doc}: {row:?}");
    let v = &summary["validation"];
    for (cell, col) in row[1..].iter().zip(cols) {
        // A cell may go on after its numbers (`115 → 410: survival bought with tracking`).
        let cell = cell.split(':').next().unwrap();
        let arrow = || {
            cell.split_once(" → ")
                .unwrap_or_else(|| panic!("{doc}: {cell}"))
        };
        match *col {
            TuneCol::Failed => {
                let (d, t) = arrow();
                let what = format!("{study} validation failures");
                drift.count(
                    doc,
                    &format!("{what}, default"),
                    d,
                    v["default"]["failed"].as_u64(),
                );
                drift.count(
                    doc,
                    &format!("{what}, tuned"),
                    t,
                    v["tuned"]["failed"].as_u64(),
                );
            }
            TuneCol::Median(metric) => {
                let (d, t) = arrow();
                for (shown, variant) in [(d, "default"), (t, "tuned")] {
                    let value = v[variant]["median"][metric].as_f64().unwrap();
                    let what = format!("{study} median {metric}, {variant}");
                    drift.number(doc, &what, shown, value, 1.0);
                }
            }
            TuneCol::Wins(metric) => {
                let shown = cell.trim_end_matches('%').trim();
                let value = 100.0 * v["win_rate_tuned"][metric].as_f64().unwrap();
                let what = format!("{study} tuned wins on {metric} (%)");
                drift.number(doc, &what, shown, value, 1.0);
            }
            TuneCol::Objective => {
                let (d, t) = arrow();
                let default = summary["default_training"]["objective"].as_f64().unwrap();
                let best = summary["best"]["objective"].as_f64().unwrap();
                let what = format!("{study} training objective");
                drift.number(doc, &format!("{what}, default"), d, default, 1.0);
                drift.number(doc, &format!("{what}, tuned"), t, best, 1.0);
            }
        }
    }
}

/// Checks one study's row in docs/tune.md's table (every column) and its tuned gains as
/// docs/tune.md lists them: for each
/// of `gains` (the parameter's key and how the page names it), `NAME DEFAULT → BEST`, the list
/// ending in `end`.
fn check_tune(
    study: &str,
    name: &str,
    gains: &[(&str, &str)],
    end: &str,
    summary: &Value,
    drift: &mut Drift,
) {
    use TuneCol::{Failed, Median, Objective, Wins};
    let full = [
        Failed,
        Median("iae_z_e"),
        Median("ss_max_abs_z_e"),
        Wins("iae_z_e"),
        Objective,
    ];
    {
        let doc = "docs/tune.md";
        let table = &tables_after(doc, "## Shipped studies")[0];
        assert_eq!(
            table[0],
            [
                "study",
                "validation failures (of 100), default → tuned",
                "median iae_z_e [m·s]",
                "median ss_max_abs_z_e [m]",
                "tuned wins on iae_z_e (paired)",
                "training objective",
            ],
            "{doc}"
        );
        check_tune_row(table, study, name, &full, summary, doc, drift);
    }

    let template: Vec<String> = gains
        .iter()
        .map(|(_, n)| format!("{n} {{}} → {{}}"))
        .collect();
    let template = format!("{study} {}{end}", template.join(", "));
    let shown = shown_in("docs/tune.md", &template);
    let parameters = summary["parameters"].as_array().unwrap();
    for (pair, (key, _)) in shown.chunks(2).zip(gains) {
        let p = parameters
            .iter()
            .find(|p| p["key"] == *key)
            .unwrap_or_else(|| panic!("no parameter {key}"));
        for (shown, which) in pair.iter().zip(["default", "best"]) {
            let value = p[which].as_f64().unwrap();
            drift.number(
                "docs/tune.md",
                &format!("{key}, {which}"),
                shown,
                value,
                1.0,
            );
        }
    }
    assert_eq!(
        shown.len(),
        2 * parameters.len(),
        "docs/tune.md: every tuned gain"
    );
}

#[test]
fn the_pid_tune_tables_are_what_the_tune_prints() {
    let summary = tune("pid-realistic");
    let gains = [
        ("controller.k_pu", "k_pu"),
        ("controller.k_iu", "k_iu"),
        ("controller.k_pr", "k_pr"),
        ("controller.k_ir", "k_ir"),
    ];
    let mut drift = Drift::default();
    check_tune("PID", "pid-realistic", &gains, ";", &summary, &mut drift);
    sentences::tune("PID", &summary, &mut drift);
    drift.finish();
}

#[test]
fn the_ftordcl_tune_tables_are_what_the_tune_prints() {
    let summary = tune("ftordcl-aw-realistic");
    let gains = [
        ("controller.k_z2", "k_z2"),
        ("controller.k_theta2", "k_θ2"),
        ("controller.k_u2", "k_u2"),
        ("controller.k_r2", "k_r2"),
        ("controller.gamma_u", "γ_u"),
        ("controller.gamma_r", "γ_r"),
        ("controller.k_xi_u", "k_ξ,u"),
        ("controller.k_xi_r", "k_ξ,r"),
    ];
    let mut drift = Drift::default();
    let study = "FT-ORDCL-AW + EKF";
    check_tune(
        study,
        "ftordcl-aw-realistic",
        &gains,
        ".",
        &summary,
        &mut drift,
    );
    sentences::tune(study, &summary, &mut drift);
    // docs/tune.md's sentence on the tuned medians.
    let shown = shown_in(
        "docs/tune.md",
        "the tuned gains halve its median IAE of z_e ({} → {} m·s, θ_e {} → {} rad·s)",
    );
    let v = &summary["validation"];
    for (s, (variant, metric)) in shown.iter().zip([
        ("default", "iae_z_e"),
        ("tuned", "iae_z_e"),
        ("default", "iae_theta_e"),
        ("tuned", "iae_theta_e"),
    ]) {
        let value = v[variant]["median"][metric].as_f64().unwrap();
        let what = format!("{study} median {metric}, {variant}");
        drift.number("docs/tune.md", &what, s, value, 1.0);
    }
    drift.finish();
}

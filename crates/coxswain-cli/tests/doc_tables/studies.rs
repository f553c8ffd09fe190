//! The tables of the long studies, checked against the commands that make them, each at its
//! shipped parameters: `sweeps/realistic.toml` (100 draws × 11 variants, the MPC's two among
//! them) at its seed 10 and at seed 11, `sweeps/sea.toml` (60 draws × 3 variants) at its seed 21
//! and at seed 22, and the chance-constrained tunes on the physical plant
//! `tune/pid-aw-ekf-physical.toml` and `tune/ftordcl-aw-ekf-physical.toml` (30 evaluations ×
//! 16 stratified training draws, the certification race, 2 × 300 validation runs each). The
//! second seed of a sweep is what its page says it is: a copy of the shipped file with only
//! `seed` changed (and its `base` path made absolute, as the copy lives in a temporary
//! directory). The MPC's tune (`tune/mpc-physical.toml`, some 760 s of CPU in the release
//! build) is not re-run: its row is dated on its page as measured by its command.
//!
//! The tables are compared number by number at the digits they show, as the other tables of
//! this file; the result sentences around the sweeps' tables through a template of their text
//! (`sentences.rs`), the numbers in it read where the template has `{}`.
//!
//! Measured cost (the test build, which writes the same numbers as the release build; user
//! time on the shared 2-core machine, December 2026): the realistic sweep 218 s at seed 10 and
//! 254 s at seed 11, of which (measured apart, seed 10) the nine variants without the MPC take
//! 45 s and the two MPC variants 181 s (a QP every 0.1 s, 0.9 s a run); the sea sweep 6 s per
//! seed; the physical PID tune 91 s and the physical FT-ORDCL tune 106 s at a load of 12 to 16
//! (they replaced the paper plant's two tunes, 47 s and 397 s). The MPC variants at seed 11 (about 180 s of
//! CPU) are the first to leave out if CI needs the time.

use std::process::Command;

use serde_json::Value;

use super::sentences;
use super::{
    Drift, check_variants, csv_rows, name_of, repo, sweep, sweep_file, tables_after, variant,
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

/// `a → b` split at the arrow.
fn arrow<'a>(doc: &str, cell: &'a str) -> (&'a str, &'a str) {
    cell.split_once(" → ")
        .unwrap_or_else(|| panic!("{doc}: `a → b`, not {cell:?}"))
}

/// A number as the page prints it, with the minus sign `−` of its text.
fn minus(shown: &str) -> String {
    shown.trim().replace('−', "-")
}

/// Checks the row of docs/tune.md's table of the chance-constrained studies on the physical
/// plant whose study cell is `study` against `summary`, every column:
///
/// - the certificate, `met: evaluation 22, 0 of 59 draws, bound 4.95 %` (or `not met`, or
///   `the defaults` for the winner), anything after a `;` a comment;
/// - the validation failures with their Clopper–Pearson intervals, `58 (15.0–24.3 %) → 15 (…)`;
/// - McNemar, `43 / 0, p 2.3e-13, better`;
/// - the median IAE of z_e, `137 → 557`;
/// - the Hodges–Lehmann estimate of default − tuned and its interval, `−428 (−480, −379)`.
fn check_physical_row(table: &[Vec<String>], study: &str, summary: &Value, drift: &mut Drift) {
    let doc = "docs/tune.md";
    let row = table[1..]
        .iter()
        .find(|r| r[0] == study)
        .unwrap_or_else(|| panic!("{doc}: no row {study}"));
    assert_eq!(row.len(), 6, "{doc}: {row:?}");
    let (c, v) = (&summary["certificate"], &summary["validation"]);
    assert_eq!(v["default"]["runs"].as_u64(), Some(300), "{study}");

    // The certificate.
    let cell = row[1].split(';').next().unwrap().replace('*', "");
    let (met, rest) = cell.split_once(": ").expect("`met: …` or `not met: …`");
    let shown_met = match met {
        "met" => true,
        "not met" => false,
        _ => panic!("{doc}: {study}: {cell:?}"),
    };
    if Some(shown_met) != c["met"].as_bool() {
        drift.0.push(format!(
            "{doc}: {study} certificate shown as {met}, the command gives met = {}",
            c["met"]
        ));
    }
    let parts: Vec<&str> = rest.split(", ").collect();
    assert_eq!(parts.len(), 3, "{doc}: {study}: {cell:?}");
    let winner = if c["defaults"].as_bool() == Some(true) {
        "the defaults".to_owned()
    } else {
        format!("evaluation {}", c["index"])
    };
    if parts[0] != winner {
        drift.0.push(format!(
            "{doc}: {study} certificate's winner shown as {}, the command gives {winner}",
            parts[0]
        ));
    }
    let (k, n) = parts[1]
        .trim_end_matches(" draws")
        .split_once(" of ")
        .unwrap_or_else(|| panic!("{doc}: `k of n draws`, not {:?}", parts[1]));
    let what = format!("{study} certificate");
    drift.count(doc, &format!("{what}: failed"), k, c["failures"].as_u64());
    drift.count(doc, &format!("{what}: draws"), n, c["draws"].as_u64());
    let bound = parts[2]
        .strip_prefix("bound ")
        .and_then(|b| b.strip_suffix(" %"))
        .unwrap_or_else(|| panic!("{doc}: `bound b %`, not {:?}", parts[2]));
    let value = c["upper_bound"].as_f64().unwrap();
    drift.number(doc, &format!("{what}: bound (%)"), bound, value, 0.01);

    // The validation failures and their intervals.
    let (d, t) = arrow(doc, &row[2]);
    for (shown, which) in [(d, "default"), (t, "tuned")] {
        let (count, interval) = shown
            .trim()
            .split_once(" (")
            .unwrap_or_else(|| panic!("{doc}: `k (lo–hi %)`, not {shown:?}"));
        let what = format!("{study} validation failures, {which}");
        drift.count(doc, &what, count, v[which]["failed"].as_u64());
        let (lo, hi) = interval
            .trim_end_matches(')')
            .trim_end_matches(" %")
            .split_once('–')
            .unwrap_or_else(|| panic!("{doc}: an interval lo–hi %, not {interval:?}"));
        let ci = &v[which]["failure_rate_ci95"];
        for (s, i, end) in [(lo, 0, "low"), (hi, 1, "high")] {
            let x = ci[i].as_f64().unwrap();
            drift.number(doc, &format!("{what}, 95 % CI {end} (%)"), s, x, 0.01);
        }
    }

    // McNemar.
    let f = &v["failures"];
    let parts: Vec<&str> = row[3].split(", ").collect();
    assert_eq!(parts.len(), 3, "{doc}: {study}: {:?}", row[3]);
    let (b, only_tuned) = parts[0].split_once(" / ").unwrap();
    drift.count(
        doc,
        &format!("{study} only default"),
        b,
        f["default_only"].as_u64(),
    );
    let what = format!("{study} only tuned");
    drift.count(doc, &what, only_tuned, f["tuned_only"].as_u64());
    let p = parts[1].strip_prefix("p ").expect("`p x`");
    let what = format!("{study} McNemar p");
    drift.number(doc, &what, p, f["mcnemar_p"].as_f64().unwrap(), 1.0);
    if Some(parts[2]) != f["verdict"].as_str() {
        drift.0.push(format!(
            "{doc}: {study} verdict shown as {}, the command gives {}",
            parts[2], f["verdict"]
        ));
    }

    // The median IAE of z_e.
    let (d, t) = arrow(doc, &row[4]);
    for (shown, which) in [(d, "default"), (t, "tuned")] {
        let value = v[which]["median"]["iae_z_e"].as_f64().unwrap();
        let what = format!("{study} median iae_z_e, {which}");
        drift.number(doc, &what, shown, value, 1.0);
    }

    // Hodges–Lehmann, default − tuned, and its interval.
    let hl = &v["paired_default_minus_tuned"]["iae_z_e"];
    let (estimate, interval) = row[5].split_once(" (").expect("`x (lo, hi)`");
    let (lo, hi) = interval.trim_end_matches(')').split_once(", ").unwrap();
    let what = format!("{study} Hodges–Lehmann");
    let x = hl["hodges_lehmann"].as_f64().unwrap();
    drift.number(doc, &what, &minus(estimate), x, 1.0);
    for (s, i, end) in [(lo, 0, "low"), (hi, 1, "high")] {
        let x = hl["ci95"][i].as_f64().unwrap();
        drift.number(doc, &format!("{what}, 95 % CI {end}"), &minus(s), x, 1.0);
    }
}

/// The table of docs/tune.md's physical studies, its header and the row of `study` (made by
/// `tune/NAME.toml`).
fn check_physical(study: &str, name: &str) {
    let summary = tune(name);
    let doc = "docs/tune.md";
    let tables = tables_after(doc, "### Chance-constrained studies on the physical plant");
    let table = &tables[0];
    assert_eq!(
        table[0],
        [
            "study",
            "certificate (ε = 5 %): winner, failed of draws, bound",
            "validation failures of 300, default → tuned (95 % CI)",
            "McNemar: only default / only tuned, p, verdict",
            "median iae_z_e [m·s], default → tuned",
            "Hodges–Lehmann default − tuned [m·s] (95 % CI)",
        ],
        "{doc}: the header"
    );
    let text = std::fs::read_to_string(repo().join(doc)).unwrap();
    assert!(
        text.contains(&format!("`tune/{name}.toml`")),
        "{doc} names tune/{name}.toml"
    );
    let mut drift = Drift::default();
    check_physical_row(table, study, &summary, &mut drift);
    drift.finish();
}

#[test]
fn the_physical_pid_tune_row_is_what_the_tune_prints() {
    check_physical("PID-AW + EKF", "pid-aw-ekf-physical");
}

#[test]
fn the_physical_ftordcl_tune_row_is_what_the_tune_prints() {
    check_physical("FT-ORDCL-AW + EKF", "ftordcl-aw-ekf-physical");
}

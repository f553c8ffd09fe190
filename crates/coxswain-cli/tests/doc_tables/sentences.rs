//! The result sentences around the long studies' tables (what fails, how often, which runs),
//! read through a template of their text (`shown_in`) and compared with the same sweeps'
//! outputs that `studies.rs` checks the tables against.

use serde_json::Value;

use super::{Drift, csv_rows, shown_in, variant};

/// A number a sentence shows: a count, or a value in units of `unit` of its own unit (0.01 for
/// cm of a value in m, 1 if the same).
pub enum Is {
    Count(Option<u64>),
    Value(f64, f64),
}

/// Checks the numbers `doc`'s sentence shows where `template` has `{}` against `expected`,
/// each with what it is (for the message).
pub fn check(drift: &mut Drift, doc: &str, template: &str, expected: &[(String, Is)]) {
    let shown = shown_in(doc, template);
    assert_eq!(shown.len(), expected.len(), "{doc}: {template}");
    for (s, (what, is)) in shown.iter().zip(expected) {
        match *is {
            Is::Count(n) => drift.count(doc, what, s, n),
            Is::Value(v, unit) => drift.number(doc, what, s, v, unit),
        }
    }
}

/// `name`'s failures in `summary` (`seed` for the message).
fn failed(summary: &Value, name: &str) -> (String, Is) {
    let what = format!("{name} failed, seed {}", summary["seed"]);
    (what, Is::Count(variant(summary, name)["failed"].as_u64()))
}

/// `name`'s median `metric` in `summary`, in units of `unit`.
fn median(summary: &Value, name: &str, metric: &str, unit: f64) -> (String, Is) {
    let what = format!("{name} median {metric}, seed {}", summary["seed"]);
    let value = variant(summary, name)["metrics"][metric]["median"]
        .as_f64()
        .unwrap();
    (what, Is::Value(value, unit))
}

/// The realistic study's sentences: docs/control.md's on the remedies, the MPC and the PID, and
/// docs/mpc.md's.
pub fn realistic(s10: &Value, s11: &Value, drift: &mut Drift) {
    let iae = "iae_z_e";
    // The MPC's failures and tracking, as docs/mpc.md and docs/control.md both state them.
    let mpc = [
        failed(s10, "mpc"),
        failed(s11, "mpc"),
        failed(s10, "mpc-ekf"),
        failed(s11, "mpc-ekf"),
        median(s10, "mpc-ekf", iae, 1.0),
        median(s11, "mpc-ekf", iae, 1.0),
    ];
    check(
        drift,
        "docs/mpc.md",
        "`mpc` fails {} and {} runs of 100 (seeds 10 and 11), `mpc-ekf` {} and {}, \
         with median IAE of z_e {} and {} m·s",
        &mpc,
    );
    let doc = "docs/control.md";
    check(
        drift,
        doc,
        "make FT-ORDCL fail {} and {} runs in 100 (from {} and {}), with the paper's tracking: \
         median IAE {} m·s and steady max |z_e| {} cm",
        &[
            failed(s10, "ft-ordcl-aw-ekf"),
            failed(s11, "ft-ordcl-aw-ekf"),
            failed(s10, "ft-ordcl"),
            failed(s11, "ft-ordcl"),
            median(s10, "ft-ordcl-aw-ekf", iae, 1.0),
            median(s10, "ft-ordcl-aw-ekf", "ss_max_abs_z_e", 0.01),
        ],
    );
    // The runs that still fail with both remedies, by index.
    let runs: Vec<(String, Is)> = variant(s10, "ft-ordcl-aw-ekf")["failed_runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                "a failed run of ft-ordcl-aw-ekf".to_owned(),
                Is::Count(r.as_u64()),
            )
        })
        .collect();
    check(
        drift,
        doc,
        "**What still fails** (runs {}, {} and {} of seed 10)",
        &runs,
    );
    check(
        drift,
        doc,
        "keeps failing about {} runs in 100 with both remedies",
        &[failed(s10, "pid-aw-ekf")],
    );
    check(
        drift,
        doc,
        "knows the limits by construction and fails {} and {} runs on the raw, noisy \
         measurement (46 and 57 with every input free: the blocked plan follows the noise \
         less), {} and {} on the filter's estimate (`mpc-ekf`), where it tracks as the PID on \
         the filter does: median IAE of z_e {} and {} m·s",
        &mpc,
    );
}

/// docs/world.md's sentences on the sea study: where the failures are (from both seeds'
/// `runs.csv`), which draws of seed 21 fail for whom, FT-ORDCL's steady error by wave height
/// and the other two's against it.
pub fn sea(s21: &Value, runs: [&str; 2], drift: &mut Drift) {
    let doc = "docs/world.md";
    // Every run of both seeds, and those that failed.
    let (mut total, mut failed) = (0u64, 0u64);
    for csv in runs {
        let (header, rows) = csv_rows(csv);
        let status = header.iter().position(|h| *h == "status").unwrap();
        total += rows.len() as u64;
        failed += rows.iter().filter(|r| r[status] != "completed").count() as u64;
    }
    check(
        drift,
        doc,
        "**No run fails on the physical plant**: {} of the {} runs of both seeds",
        &[
            ("failed runs of both seeds".into(), Is::Count(Some(failed))),
            ("runs of both seeds".into(), Is::Count(Some(total))),
        ],
    );

    // FT-ORDCL's steady error by wave height (seed 21: the first of `runs`).
    let (header, rows) = csv_rows(runs[0]);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (hs, name, status, ss) = (
        col("wave_hs"),
        col("variant"),
        col("status"),
        col("ss_max_abs_z_e"),
    );
    let in_bin = |lo: f64, hi: f64, what: &str, unit: f64| -> (String, Is) {
        let mut v: Vec<f64> = rows
            .iter()
            .filter(|r| r[name] == "ft-ordcl" && r[status] == "completed")
            .filter(|r| (lo..hi).contains(&r[hs].parse::<f64>().unwrap()))
            .map(|r| r[ss].parse().unwrap())
            .collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let m = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        (
            format!("ft-ordcl median ss_max_abs_z_e, H_s {what}"),
            Is::Value(m, unit),
        )
    };
    let m = |name: &str| {
        variant(s21, name)["metrics"]["ss_max_abs_z_e"]["median"]
            .as_f64()
            .unwrap()
    };
    check(
        drift,
        doc,
        "keeps the paper's transient (median IAE {} m·s against 132.3 on the calm Case 1) and a \
         median steady max |z_e| of {} cm (2.2 mm calm), growing with the sea: {} mm for \
         H_s < 1.25 m, {} cm for 1.25–2.5 m, {} m above. FT-NN's steady error is {} times \
         FT-ORDCL's, the PID's {} times",
        &[
            median(s21, "ft-ordcl", "iae_z_e", 1.0),
            median(s21, "ft-ordcl", "ss_max_abs_z_e", 0.01),
            in_bin(0.0, 1.25, "< 1.25 m", 1e-3),
            in_bin(1.25, 2.5, "1.25–2.5 m", 0.01),
            in_bin(2.5, f64::INFINITY, "≥ 2.5 m", 1.0),
            (
                "ft-nn's over ft-ordcl's".into(),
                Is::Value(m("ft-nn") / m("ft-ordcl"), 1.0),
            ),
            (
                "pid's over ft-ordcl's".into(),
                Is::Value(m("pid") / m("ft-ordcl"), 1.0),
            ),
        ],
    );
}

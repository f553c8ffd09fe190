//! Where a sweep fails, written out: each variant's [`VariantFactors`] in `summary.json`
//! ([`factors_json`]) and `summary.md` ([`factors_md`]), and the cells a front end's report
//! shows them with ([`method`], [`bin_cell`], [`edges`]).

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::factors::{Bin, Factor, VariantFactors};
use crate::output::{format_significant as fmt_num, json_number};

/// What the section says the statistics are, for `bins` bins.
pub fn method(bins: usize) -> String {
    format!(
        "Per varied key, the failure rate in {bins} quantile bins of its drawn values (equal counts of draws; failed / runs, and the exact Clopper–Pearson 95 % interval), and the keys ranked by their association with failure: |AUC − 0.5|, where the AUC is the probability that a failed run's value of the key is above a completed run's (ties count one half; 0.5: no association, above 0.5: failures at high values, below: at low values)."
    )
}

/// A bin as `failed/n (lo–hi %)` (`–` for an empty bin).
pub fn bin_cell(b: &Bin) -> String {
    match b.interval {
        None => "–".into(),
        Some(i) => format!(
            "{}/{} ({:.1}–{:.1} %)",
            b.failed,
            b.n,
            100.0 * i.lo,
            100.0 * i.hi
        ),
    }
}

/// A factor's bin edges, lowest first, comma-separated.
pub fn edges(f: &Factor) -> String {
    let mut e: Vec<String> = f.bins.iter().map(|b| fmt_num(Some(b.lo))).collect();
    if let Some(last) = f.bins.last() {
        e.push(fmt_num(Some(last.hi)));
    }
    e.join(", ")
}

/// A variant's `where_it_fails` in `summary.json`: its factors, ranked.
pub fn factors_json(vary: &[String], f: &VariantFactors) -> Value {
    let factors: Vec<Value> = f
        .ranked
        .iter()
        .map(|x| {
            let bins: Vec<Value> = x
                .bins
                .iter()
                .map(|b| {
                    json!({
                        "lo": json_number(Some(b.lo)),
                        "hi": json_number(Some(b.hi)),
                        "n": b.n,
                        "failed": b.failed,
                        "rate": json_number(b.rate()),
                        "ci95": b.interval.map_or(Value::Null, |i| json!([i.lo, i.hi])),
                    })
                })
                .collect();
            json!({
                "key": vary[x.key],
                "auc": json_number(x.auc),
                "association": json_number(x.auc.map(|_| x.association())),
                "bins": bins,
            })
        })
        .collect();
    Value::Array(factors)
}

/// `summary.md`'s section "Where it fails" for `variants` (name, failed runs, runs, factors):
/// nothing without a varied key or a failure.
pub fn factors_md<'a>(
    vary: &[String],
    bins: usize,
    variants: impl Iterator<Item = (&'a str, usize, usize, &'a VariantFactors)> + Clone,
) -> String {
    if vary.is_empty() || variants.clone().all(|(_, failed, _, _)| failed == 0) {
        return String::new();
    }
    let mut o = format!("\n## Where it fails\n\n{}\n", method(bins));
    for (name, failed, runs, f) in variants {
        let _ = write!(o, "\n### `{name}`: {failed} of {runs} runs failed\n\n");
        if failed == 0 {
            o.push_str("No failure.\n");
            continue;
        }
        o.push_str("| rank | key | AUC | bin edges |");
        for j in 1..=bins {
            let _ = write!(o, " bin {j} |");
        }
        o.push_str("\n|---|---|---|---|");
        o.push_str(&"---|".repeat(bins));
        o.push('\n');
        for (rank, x) in f.ranked.iter().enumerate() {
            let _ = write!(
                o,
                "| {} | {} | {} | {} |",
                rank + 1,
                vary[x.key],
                fmt_num(x.auc),
                edges(x)
            );
            for j in 0..bins {
                let _ = write!(o, " {} |", x.bins.get(j).map_or("–".into(), bin_cell));
            }
            o.push('\n');
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statistics::clopper_pearson;

    fn one() -> VariantFactors {
        let bin = |lo, hi, n, failed| Bin {
            lo,
            hi,
            n,
            failed,
            interval: clopper_pearson(failed as u64, n as u64).ok(),
        };
        VariantFactors {
            ranked: vec![Factor {
                key: 1,
                auc: Some(0.9),
                bins: vec![bin(0.0, 1.0, 10, 0), bin(1.0, 2.0, 10, 4)],
            }],
            map: None,
        }
    }

    #[test]
    fn the_tables_name_the_key_its_auc_and_each_bins_interval() {
        let vary = vec!["a".to_string(), "b".to_string()];
        let f = one();
        let none = VariantFactors::default();
        let md = factors_md(
            &vary,
            2,
            [("x", 4, 20, &f), ("y", 0, 20, &none)].into_iter(),
        );
        // 4 of 10: the beta quantiles B(0.025; 4, 7) = 0.1216 and B(0.975; 5, 6) = 0.7376
        // (Clopper and Pearson's tables; scipy.stats.beta.ppf gives the same). 0 of 10: 0
        // and 1 − 0.025^(1/10) = 0.3085.
        let line = "| 1 | b | 0.9000 | 0, 1.000, 2.000 | 0/10 (0.0–30.8 %) | 4/10 (12.2–73.8 %) |";
        assert!(md.contains(line), "{md}");
        assert!(
            md.contains("### `y`: 0 of 20 runs failed\n\nNo failure."),
            "{md}"
        );
        let json = factors_json(&vary, &f);
        assert_eq!(json[0]["key"], "b");
        assert_eq!(json[0]["bins"][1]["failed"], 4);
        assert!((json[0]["association"].as_f64().unwrap() - 0.4).abs() < 1e-12);
        // Nothing when no run failed.
        assert_eq!(factors_md(&vary, 2, [("y", 0, 20, &none)].into_iter()), "");
    }
}

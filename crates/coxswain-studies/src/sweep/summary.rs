//! `summary.json`, `summary.md` and the lines printed at the end of a sweep, from a
//! [`Summary`]: per variant its failures as `k / n (p %, 95 % CI lo–hi %)` (Clopper–Pearson)
//! and the per-seed spread of a replicated study, the main metrics over the completed runs
//! beside their median with the failed runs ranked worst, and the paired comparisons (the
//! McNemar test of the failures; per main metric the Hodges–Lehmann difference with its
//! interval and the Wilcoxon signed-rank p).

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::compare::{PairStat, PairedTest};
use super::factors::VariantFactors;
use super::factors_summary::{factors_json, factors_md};
use super::failures::kind_table_md;
use super::stats::{
    MAIN_METRICS, Stats, Summary, VariantSummary, fmt_num, metric_index, metric_info,
    metric_info_at,
};
use super::table::{DEFAULT_BINS, Manifest};
use crate::output::json_number;
use crate::statistics::{McNemar, Ranked};

/// A rate in percent with the digits it needs: one decimal from 0.1 %, two significant
/// digits below (`0.0037`), `0` for zero.
pub fn percent(x: f64) -> String {
    let v = 100.0 * x;
    if v == 0.0 {
        "0".into()
    } else if v >= 0.1 {
        format!("{v:.1}")
    } else {
        let digits = (1 - v.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}

/// A variant's failures: `k / n (p %, 95 % CI lo–hi %)`, the interval Clopper–Pearson's.
pub fn failures_text(v: &VariantSummary) -> String {
    match v.failure_interval() {
        None => format!("{} / {}", v.failed, v.runs),
        Some(i) => format!(
            "{} / {} ({} %, 95 % CI {}–{} %)",
            v.failed,
            v.runs,
            percent(v.failed as f64 / v.runs as f64),
            percent(i.lo),
            percent(i.hi)
        ),
    }
}

/// A replicated variant's per-seed spread: `min–max per seed` of the failure counts.
pub fn seed_spread_text(v: &VariantSummary) -> String {
    let (lo, hi) = v.seed_spread();
    format!("{lo}–{hi}")
}

/// The median with the failed runs ranked worst: a number, `failed`, or `–`.
pub fn ranked_text(r: Option<Ranked>) -> String {
    match r {
        Some(Ranked::Value(x)) => fmt_num(Some(x)),
        Some(Ranked::Failed) => "failed".into(),
        None => "–".into(),
    }
}

/// The cells of a variant's row of the main-metrics table (`summary.md` and the report): its
/// name, its failures, its per-seed spread when replicated, then per main metric the completed
/// runs' median [p5, p95] and the median with the failed runs ranked worst.
pub fn main_row_cells(m: &Manifest, v: &VariantSummary) -> Vec<String> {
    let mut cells = vec![v.name.clone(), failures_text(v)];
    if m.replicated() {
        cells.push(seed_spread_text(v));
    }
    for key in MAIN_METRICS {
        let k = metric_index(key);
        cells.push(median_p5_p95(v.stats[k].as_ref()));
        cells.push(ranked_text(v.ranked[k]));
    }
    cells
}

/// A pair's win rate and median ratio as a cell: `A wins / ratio` (`62.0 % / 0.93`; `–` for a
/// win rate without runs both completed), in `summary.md` and the report.
pub fn win_ratio_text(p: &PairStat) -> String {
    format!(
        "{} / {}",
        p.win_rate_a
            .map_or("–".into(), |x| format!("{:.1} %", 100.0 * x)),
        fmt_num(p.median_ratio)
    )
}

/// A p value: three significant digits, `< 1e-300` below the smallest shown.
pub fn p_text(p: Option<f64>) -> String {
    match p {
        None => "–".into(),
        Some(p) if p < 1e-300 => "< 1e-300".into(),
        Some(p) if p >= 0.001 => format!("{p:.3}"),
        Some(p) => format!("{p:.2e}"),
    }
}

/// A paired test as a cell: `Δ [lo, hi], p` (the Hodges–Lehmann difference A − B, its 95 %
/// interval, the Wilcoxon p), `–` without one.
pub fn paired_text(t: Option<&PairedTest>) -> String {
    match t {
        None => "–".into(),
        Some(t) => {
            let h = &t.hodges_lehmann;
            let interval = h.interval.map_or("–".into(), |i| {
                format!("[{}, {}]", fmt_num(Some(i.lo)), fmt_num(Some(i.hi)))
            });
            format!(
                "{} {interval}, p {}",
                fmt_num(Some(h.estimate)),
                p_text(t.wilcoxon.p)
            )
        }
    }
}

/// A McNemar test as a cell: `b / c, p`.
pub fn mcnemar_text(t: &McNemar) -> String {
    format!("{} / {}, p {}", t.b, t.c, p_text(Some(t.p)))
}

/// A paired test in `summary.json`: the differences, the Hodges–Lehmann estimate of A − B
/// and its 95 % interval, the Wilcoxon test (`null` without one); a sweep's and a tune's
/// validation's.
pub fn paired_json(t: Option<&PairedTest>) -> Value {
    match t {
        None => Value::Null,
        Some(t) => {
            let h = &t.hodges_lehmann;
            json!({
                "n": t.n,
                "median_difference": json_number(Some(t.median_difference)),
                "hodges_lehmann": json_number(Some(h.estimate)),
                "ci95": h.interval.map_or(Value::Null, |i| json!([json_number(Some(i.lo)), json_number(Some(i.hi))])),
                "wilcoxon_p": json_number(t.wilcoxon.p),
                "wilcoxon_method": t.wilcoxon.method.name(),
                "wilcoxon_r_plus": t.wilcoxon.r_plus,
                "nonzero": t.wilcoxon.nonzero,
            })
        }
    }
}

fn ranked_json(r: Option<Ranked>) -> Value {
    match r {
        Some(Ranked::Value(x)) => json_number(Some(x)),
        Some(Ranked::Failed) => json!("failed"),
        None => Value::Null,
    }
}

/// `summary.json`: every key it always had, and the intervals and tests beside them.
pub fn summary_json(m: &Manifest, s: &Summary) -> Value {
    let variants: Vec<Value> = s
        .variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let mut metrics = serde_json::Map::new();
            for (((key, unit, _), st), ranked) in metric_info().zip(&v.stats).zip(&v.ranked) {
                let mut value = match st {
                    None => json!({"unit": unit, "n": 0}),
                    Some(st) => json!({
                        "unit": unit,
                        "n": st.n,
                        "mean": json_number(Some(st.mean)),
                        "std": json_number(st.std),
                        "min": json_number(Some(st.min)),
                        "p5": json_number(Some(st.p5)),
                        "median": json_number(Some(st.median)),
                        "p95": json_number(Some(st.p95)),
                        "max": json_number(Some(st.max)),
                    }),
                };
                value["median_failed_worst"] = ranked_json(*ranked);
                metrics.insert(key.to_string(), value);
            }
            let interval = v.failure_interval();
            let mut out = json!({
                "name": v.name,
                "runs": v.runs,
                "completed": v.runs - v.failed,
                "failed": v.failed,
                "failed_runs": v.failed_runs,
                "failure_rate": json_number((v.runs > 0).then(|| v.failed as f64 / v.runs as f64)),
                "failure_ci95": interval.map_or(Value::Null, |i| json!([i.lo, i.hi])),
                "failures_by_kind": v.by_kind.to_json(),
                "where_it_fails": s.factors.get(i).map_or(Value::Null, |f| factors_json(&m.vary, f)),
                "metrics": metrics,
            });
            if m.replicated() {
                let (lo, hi) = v.seed_spread();
                out["per_seed"] = s
                    .seeds
                    .iter()
                    .zip(&v.per_seed)
                    .map(|(seed, (runs, failed))| json!({"seed": seed, "runs": runs, "failed": failed}))
                    .collect();
                out["failed_per_seed_min"] = json!(lo);
                out["failed_per_seed_max"] = json!(hi);
            }
            out
        })
        .collect();
    let pairs: Vec<Value> = s
        .pairs
        .iter()
        .zip(&s.failure_tests)
        .map(|((a, b, stats), f)| {
            let mut metrics = serde_json::Map::new();
            for ((key, _, _), p) in metric_info().zip(stats) {
                let mut value = json!({
                    "n": p.n,
                    "win_rate_a": json_number(p.win_rate_a),
                    "win_rate_b": json_number(p.win_rate_b),
                    "median_ratio_a_over_b": json_number(p.median_ratio),
                });
                if MAIN_METRICS.contains(&key) {
                    value["paired"] = paired_json(p.test.as_ref());
                }
                metrics.insert(key.to_string(), value);
            }
            json!({
                "a": m.variants[*a],
                "b": m.variants[*b],
                "mcnemar": {"b": f.b, "c": f.c, "p": f.p},
                "metrics": metrics,
            })
        })
        .collect();
    let mut out = json!({
        "sweep": m.sweep,
        "hash": m.hash,
        "runs": m.runs,
        "seed": m.seed,
        "vary": m.vary,
        "variants": variants,
        "baseline": m.variants[s.baseline],
        "pairs_compared": if s.all_pairs { "all" } else { "baseline" },
        "pairs": pairs,
        "coxswain_version": env!("CARGO_PKG_VERSION"),
    });
    if m.replicated() {
        out["seeds"] = json!(s.seeds);
        out["runs_per_seed"] = json!(m.runs_per_seed);
    }
    if m.bins != DEFAULT_BINS {
        out["bins"] = json!(m.bins);
    }
    out
}

/// The cells n, mean, std, median, p5, p95 of a statistic ("0" and "–" when no run defines
/// it), for the Markdown and HTML tables alike.
pub fn stats_cells(st: Option<&Stats>) -> [String; 6] {
    match st {
        Some(st) => [
            st.n.to_string(),
            fmt_num(Some(st.mean)),
            fmt_num(st.std),
            fmt_num(Some(st.median)),
            fmt_num(Some(st.p5)),
            fmt_num(Some(st.p95)),
        ],
        None => [
            "0".into(),
            "–".into(),
            "–".into(),
            "–".into(),
            "–".into(),
            "–".into(),
        ],
    }
}

/// A statistic as "median [p5, p95]", or "–" when no run defines it.
pub fn median_p5_p95(st: Option<&Stats>) -> String {
    match st {
        Some(st) => format!(
            "{} [{}, {}]",
            fmt_num(Some(st.median)),
            fmt_num(Some(st.p5)),
            fmt_num(Some(st.p95))
        ),
        None => "–".into(),
    }
}

/// The study in one line: runs, variants, seeds, what varies, the hash.
fn study_line(m: &Manifest) -> String {
    let seeds = if m.replicated() {
        format!(
            "{} runs on each of {} seeds ({})",
            m.runs_per_seed,
            m.seeds.len(),
            m.seeds
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        )
    } else {
        format!("seed {}", m.seed)
    };
    format!(
        "{} runs × {} variants, {seeds}, varied: {}. Hash `{}`.",
        m.runs,
        m.variants.len(),
        if m.vary.is_empty() {
            "nothing".into()
        } else {
            m.vary.join(", ")
        },
        m.hash
    )
}

/// The comparisons' heading and how to read them.
pub fn comparisons_intro(m: &Manifest, s: &Summary) -> String {
    format!(
        "{} On the same draws; A is the variant listed first. McNemar: b = runs A failed and B completed, c = the reverse, exact two-sided p. Per metric, on the runs both completed: the Hodges–Lehmann estimate of A − B [its 95 % interval], and the Wilcoxon signed-rank p.",
        if s.all_pairs {
            "Every pair of variants.".to_string()
        } else {
            format!(
                "Each variant against the baseline, `{}`.",
                m.variants[s.baseline]
            )
        }
    )
}

/// `summary.md`: per variant its failures with their interval and the main metrics, the
/// paired comparisons, then every metric's statistics.
pub fn summary_md(m: &Manifest, s: &Summary) -> String {
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(w, "# Sweep `{}`\n", m.sweep);
    let _ = writeln!(w, "{}\n", study_line(m));
    let _ = writeln!(
        w,
        "## Main metrics: median [p5, p95] over completed runs; median over all runs with failures ranked worst\n"
    );
    let _ = writeln!(
        w,
        "Failures: count / runs (rate, exact Clopper–Pearson 95 % interval){}.\n",
        if m.replicated() {
            "; per seed: the fewest and most failures of one seed"
        } else {
            ""
        }
    );
    let mut head = "| variant | failed |".to_string();
    let mut rule = "|---|---|".to_string();
    if m.replicated() {
        head.push_str(" per seed |");
        rule.push_str("---|");
    }
    for key in MAIN_METRICS {
        let (_, unit, _) = metric_info_at(metric_index(key));
        let _ = write!(head, " {key} ({unit}) | all runs |");
        rule.push_str("---|---|");
    }
    let _ = writeln!(w, "{head}\n{rule}");
    for v in &s.variants {
        let _ = writeln!(w, "| {} |", main_row_cells(m, v).join(" | "));
    }
    if !s.pairs.is_empty() {
        let _ = writeln!(
            w,
            "\n## Paired comparisons\n\n{}\n",
            comparisons_intro(m, s)
        );
        let mut head = "| A vs B | failures b / c, p |".to_string();
        let mut rule = "|---|---|".to_string();
        for key in MAIN_METRICS {
            let _ = write!(head, " {key}: A − B [95 %], p (n) |");
            rule.push_str("---|");
        }
        let _ = writeln!(w, "{head}\n{rule}");
        for ((a, b, stats), f) in s.pairs.iter().zip(&s.failure_tests) {
            let _ = write!(
                w,
                "| {} vs {} | {} |",
                m.variants[*a],
                m.variants[*b],
                mcnemar_text(f)
            );
            for key in MAIN_METRICS {
                let p: &PairStat = &stats[metric_index(key)];
                let _ = write!(w, " {} (n = {}) |", paired_text(p.test.as_ref()), p.n);
            }
            w.push('\n');
        }
        let _ = writeln!(
            w,
            "\nWin rate (A lower than B, runs both completed) / median ratio A/B:\n"
        );
        let mut head = "| A vs B |".to_string();
        let mut rule = "|---|".to_string();
        for key in MAIN_METRICS {
            let _ = write!(head, " {key}: A wins / ratio |");
            rule.push_str("---|");
        }
        let _ = writeln!(w, "{head}\n{rule}");
        for (a, b, stats) in &s.pairs {
            let _ = write!(w, "| {} vs {} |", m.variants[*a], m.variants[*b]);
            for key in MAIN_METRICS {
                let _ = write!(w, " {} |", win_ratio_text(&stats[metric_index(key)]));
            }
            w.push('\n');
        }
    }
    let _ = writeln!(w, "\n## Every metric\n");
    let _ = writeln!(
        w,
        "| variant | metric | n | mean | std | median | p5 | p95 |\n|---|---|---|---|---|---|---|---|"
    );
    for v in &s.variants {
        for ((key, unit, _), st) in metric_info().zip(&v.stats) {
            let _ = writeln!(
                w,
                "| {} | {key} ({unit}) | {} |",
                v.name,
                stats_cells(st.as_ref()).join(" | ")
            );
        }
    }
    let failed: Vec<String> = s
        .variants
        .iter()
        .filter(|v| v.failed > 0)
        .map(|v| {
            let shown: Vec<String> = v
                .failed_runs
                .iter()
                .take(20)
                .map(ToString::to_string)
                .collect();
            format!(
                "- {}: {} failed (runs {}{})",
                v.name,
                v.failed,
                shown.join(", "),
                if v.failed_runs.len() > 20 {
                    ", …"
                } else {
                    ""
                }
            )
        })
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(
            w,
            "\n## Failures\n\n{}\n\nSee the `error` column of runs.csv; re-run one with `coxswain sweep SWEEP --rerun K --out DIR`.",
            failed.join("\n")
        );
    }
    o.push_str(&kind_table_md(
        s.variants.iter().map(|v| (v.name.as_str(), &v.by_kind)),
    ));
    o.push_str(&factors_md(&m.vary, m.bins, factor_rows(s)));
    o
}

/// Per variant: its name, failed runs, runs and factors (none for a summary without them),
/// for the section "Where it fails" of `summary.md` and the report.
pub fn factor_rows(
    s: &Summary,
) -> impl Iterator<Item = (&str, usize, usize, &VariantFactors)> + Clone {
    s.variants
        .iter()
        .zip(&s.factors)
        .map(|(v, f)| (v.name.as_str(), v.failed, v.runs, f))
}

/// A few lines for the terminal: per variant, its failures with their interval (and the
/// per-seed spread when replicated), and the median of the first main metrics over the
/// completed runs and over every run with the failures ranked worst.
pub fn console_summary(s: &Summary) -> String {
    let mut o = String::new();
    for v in &s.variants {
        let _ = write!(o, "  {:<16} failed {}", v.name, failures_text(v));
        if v.per_seed.len() > 1 {
            let _ = write!(o, ", per seed {}", seed_spread_text(v));
        }
        for key in &MAIN_METRICS[..2] {
            let k = metric_index(key);
            let med = v.stats[k].map(|st| st.median);
            let _ = write!(
                o,
                "  median {key} {} (all runs {})",
                fmt_num(med),
                ranked_text(v.ranked[k])
            );
        }
        o.push('\n');
    }
    o
}

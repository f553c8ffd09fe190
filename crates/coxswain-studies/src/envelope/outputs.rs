//! The envelope's tables: `envelope.csv` (every level of every variant, with its exact
//! interval), `envelope.json` (each variant's critical value, interval and fit), `envelope.md`
//! and the console lines.

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::analysis::{Analysis, Interval, VariantEnvelope};
use super::file::Envelope;
use super::fit::{Crossing, Fit};
use crate::output::{format_significant as sig, json_number, push_float};

/// The method, as the outputs state it.
pub const METHOD: &str = "logistic regression of failure on the key (in ln of the key for a positive range) by maximum likelihood over every level's count; the critical value is where the fitted curve equals p*, inside the range only; its 95 % interval is the percentile interval of the refitted crossings over bootstrap resamples of whole draws (each draw keeps its runs at every level, the common random numbers)";

/// p* in per cent, as written (`5` for 0.05).
pub fn percent(p: f64) -> String {
    crate::scenario::problem::number(100.0 * p)
}

/// `envelope.csv`: one line per variant and level.
pub fn envelope_csv(a: &Analysis) -> String {
    let mut o = String::from("variant,level,value,runs,failures,rate,ci_lo,ci_hi\n");
    let mut buf = zmij::Buffer::new();
    for v in &a.variants {
        for (i, l) in v.levels.iter().enumerate() {
            let _ = write!(o, "{},{i},", v.name);
            push_float(&mut o, &mut buf, l.value);
            let _ = write!(o, ",{},{},", l.runs, l.failures);
            push_float(&mut o, &mut buf, l.failures as f64 / l.runs as f64);
            o.push(',');
            push_float(&mut o, &mut buf, l.ci.0);
            o.push(',');
            push_float(&mut o, &mut buf, l.ci.1);
            o.push('\n');
        }
    }
    o
}

/// What a variant's result says, in words: the critical value and its interval, or why there
/// is none.
pub fn verdict(env: &Envelope, v: &VariantEnvelope) -> String {
    let (lo, hi) = (env.levels[0], env.levels[env.levels.len() - 1]);
    let p = format!("{} %", percent(env.p_star));
    match (&v.fit, v.crossing, v.critical) {
        (Fit::NoFailures, ..) => "no run failed at any level".into(),
        (Fit::AllFailures, ..) => "every run failed at every level".into(),
        (Fit::NotConverged, ..) => {
            "the fit did not converge (the failures separate the levels: a step, no finite slope)"
                .into()
        }
        (_, Some(Crossing::Below), _) => format!(
            "the fitted failure probability stays below {p} over the whole range [{}, {}]",
            sig(Some(lo)),
            sig(Some(hi))
        ),
        (_, Some(Crossing::Above), _) => format!(
            "the fitted failure probability stays above {p} over the whole range [{}, {}]",
            sig(Some(lo)),
            sig(Some(hi))
        ),
        (_, _, Some(x)) => match v.interval {
            Some(i) => format!(
                "{} (95 % interval {}, {} % of the value)",
                sig(Some(x)),
                interval_text(&i),
                sig(Some(100.0 * i.relative_width(x)))
            ),
            None => format!(
                "{} (no interval: {} of {} bootstrap refits failed)",
                sig(Some(x)),
                v.refits_failed,
                env.bootstrap
            ),
        },
        _ => "no crossing".into(),
    }
}

/// `[lo, hi]`, an open end written `≤ lo` or `≥ hi`.
fn interval_text(i: &Interval) -> String {
    format!(
        "{}{}–{}{}",
        if i.lo_open { "≤ " } else { "" },
        sig(Some(i.lo)),
        if i.hi_open { "≥ " } else { "" },
        sig(Some(i.hi))
    )
}

/// `envelope.json`.
pub fn envelope_json(env: &Envelope, a: &Analysis) -> Value {
    let variants: Vec<Value> = a
        .variants
        .iter()
        .map(|v| {
            let fit = match v.fit {
                Fit::Converged {
                    curve,
                    iterations,
                    deviance,
                } => json!({
                    "status": "converged", "a": curve.a, "b": curve.b,
                    "iterations": iterations, "deviance": deviance,
                }),
                Fit::NoFailures => json!({"status": "no failures"}),
                Fit::AllFailures => json!({"status": "all failures"}),
                Fit::NotConverged => json!({"status": "not converged"}),
            };
            let crossing = match v.crossing {
                None => Value::Null,
                Some(Crossing::At(_)) => json!("inside the range"),
                Some(Crossing::Below) => json!("below p* over the range"),
                Some(Crossing::Above) => json!("above p* over the range"),
            };
            let interval = v.interval.map_or(
                Value::Null,
                |i| json!({"lo": i.lo, "hi": i.hi, "lo_open": i.lo_open, "hi_open": i.hi_open}),
            );
            let relative = match (v.critical, v.interval) {
                (Some(x), Some(i)) => json_number(Some(i.relative_width(x))),
                _ => Value::Null,
            };
            let levels: Vec<Value> = v
                .levels
                .iter()
                .map(|l| {
                    json!({
                        "value": l.value, "runs": l.runs, "failures": l.failures,
                        "rate": l.failures as f64 / l.runs as f64,
                        "ci_lo": l.ci.0, "ci_hi": l.ci.1,
                    })
                })
                .collect();
            json!({
                "name": v.name,
                "critical": json_number(v.critical),
                "interval": interval,
                "relative_width": relative,
                "crossing": crossing,
                "verdict": verdict(env, v),
                "monotone_critical": json_number(v.monotone),
                "refits_failed": v.refits_failed,
                "fit": fit,
                "levels": levels,
            })
        })
        .collect();
    json!({
        "envelope": env.name,
        "envelope_file": env.file,
        "sweep_file": env.sweep.file,
        "base_file": env.sweep.base_file.display().to_string(),
        "key": env.key.name(),
        "p_star": env.p_star,
        "draws": env.draws,
        "levels": env.levels,
        "scale": if env.transform.log { "log" } else { "linear" },
        "seed": env.sweep.seed,
        "bootstrap": env.bootstrap,
        "confidence": super::fit::CONFIDENCE,
        "method": METHOD,
        "hash": env.hash,
        "coxswain_version": env!("CARGO_PKG_VERSION"),
        "variants": variants,
    })
}

/// `envelope.md`: the critical values, then every level's count.
pub fn envelope_md(env: &Envelope, a: &Analysis) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# Envelope `{}`: `{}` at p* = {} %\n",
        env.name,
        env.key.name(),
        percent(env.p_star)
    );
    let _ = writeln!(
        o,
        "{} draws of every other key of `{}` (seed {}) at each of {} levels of `{}` from {} to {}; {} bootstrap resamples of the draws.\n",
        env.draws,
        env.sweep.file,
        env.sweep.seed,
        env.levels.len(),
        env.key.name(),
        sig(env.levels.first().copied()),
        sig(env.levels.last().copied()),
        env.bootstrap
    );
    o.push_str(
        "| variant | critical value | 95 % interval | width / value | monotone check | result |\n|---|---|---|---|---|---|\n",
    );
    for v in &a.variants {
        let (interval, width) = match (v.critical, v.interval) {
            (Some(x), Some(i)) => (
                interval_text(&i),
                format!("{} %", sig(Some(100.0 * i.relative_width(x)))),
            ),
            _ => ("–".into(), "–".into()),
        };
        let _ = writeln!(
            o,
            "| {} | {} | {interval} | {width} | {} | {} |",
            v.name,
            sig(v.critical),
            sig(v.monotone),
            verdict(env, v)
        );
    }
    let _ = write!(
        o,
        "\nMethod: {METHOD}. The monotone check is where the failure rates, made monotone (pool adjacent violators), reach p*, interpolated between levels.\n\n## Failures by level\n\nFailed runs of {} at each level, with the exact (Clopper–Pearson) 95 % interval of the rate.\n\n| `{}` |",
        env.draws,
        env.key.name()
    );
    for v in &a.variants {
        let _ = write!(o, " {} |", v.name);
    }
    o.push_str("\n|---|");
    o.push_str(&"---|".repeat(a.variants.len()));
    o.push('\n');
    for (i, x) in env.levels.iter().enumerate() {
        let _ = write!(o, "| {} |", sig(Some(*x)));
        for v in &a.variants {
            let l = &v.levels[i];
            let _ = write!(
                o,
                " {} ({}–{} %) |",
                l.failures,
                sig(Some(100.0 * l.ci.0)),
                sig(Some(100.0 * l.ci.1))
            );
        }
        o.push('\n');
    }
    o
}

/// The console's lines: one per variant.
pub fn console(env: &Envelope, a: &Analysis) -> String {
    let width = a.variants.iter().map(|v| v.name.len()).max().unwrap_or(0);
    let mut o = format!(
        "critical {} at p* = {} % (95 % bootstrap intervals):\n",
        env.key.name(),
        percent(env.p_star)
    );
    for v in &a.variants {
        let _ = writeln!(o, "  {:<width$}  {}", v.name, verdict(env, v));
    }
    o
}

//! The data outputs of a tune: `best.toml` (a controller file), `history.csv` and
//! `summary.json`, and what its figure and report are drawn from ([`Outcome`], [`Study`]).

use std::fmt::Write as _;

use serde_json::{Value, json};

use super::chance::{Certificate, Raced, upper_bound};
use super::file::{Scale, Tune};
use super::journal::{Evaluation, number};
use crate::output::json_number;
use crate::scenario::controllers::{FROM_ACTUATOR, INHERITED};
use crate::statistics::McNemar;
use crate::sweep::stats::{MAIN_METRICS, Summary, fmt_num, metric_index};
use crate::sweep::summary::paired_json;

/// What the summary and report say about one run of the search.
#[derive(Debug, Clone)]
pub struct Outcome<'a> {
    /// Every evaluation, in order.
    pub history: &'a [Evaluation],
    /// The best of them.
    pub best: &'a Evaluation,
    /// The defaults' objective and failures over the training draws.
    pub default: (f64, usize),
    /// The validation summary (variants `default`, `tuned`).
    pub validation: &'a Summary,
    /// The winner's certificate (with a chance constraint).
    pub certificate: Option<&'a Certificate>,
}

/// `history.csv`: `index,generation,<parameters>,objective,failures`, one line per
/// evaluation (numbers as shortest round-trip decimals, `inf` for an objective with no
/// completed run).
pub fn history_csv(tune: &Tune, history: &[Evaluation]) -> String {
    let mut o = String::from("index,generation");
    for p in &tune.params {
        o.push(',');
        o.push_str(p.key.name());
    }
    o.push_str(",objective,failures\n");
    for e in history {
        o.push_str(&e.line());
        o.push('\n');
    }
    o
}

/// `best.toml`: the base scenario's controller with the tuned values, as a controller file
/// (`scheme` and every key, as `coxswain compare --controllers NAME=FILE` reads it); the
/// keys that follow the scenario's world (the nominal inertia, the model's damping, the
/// actuator's limits) are left out unless the scenario set them or they were tuned, so that
/// the file takes them from the scenario it is used with (no `inf` limit). Tuned parameters
/// that are not controller keys are listed in comments.
pub fn best_toml(
    tune: &Tune,
    best: &Evaluation,
    default: (f64, usize),
    certificate: Option<&Certificate>,
) -> String {
    let s = tune.with_values(&best.values);
    let mut o = String::new();
    let which = match certificate {
        Some(c) if c.raced[c.winner].defaults => {
            "the defaults, certified before every tuned candidate".to_owned()
        }
        _ => format!("evaluation {} of {}", best.index, tune.budget),
    };
    let _ = writeln!(
        o,
        "# {}: tuned by `coxswain tune {}` (hash {}), {which}.",
        tune.name, tune.file, tune.hash
    );
    let _ = writeln!(
        o,
        "# Objective {} over {} training draws (seed {}): {} with {} failed (defaults: {} with {} failed).",
        tune.objective.text,
        tune.train_runs(),
        tune.sweep.seed,
        fmt_num(Some(best.objective)),
        best.failures,
        fmt_num(Some(default.0)),
        default.1
    );
    if let Some(c) = certificate {
        let _ = writeln!(o, "# {}", certificate_text(c));
    }
    let _ = writeln!(
        o,
        "# A controller file: `coxswain compare SCENARIO --controllers tuned=best.toml`."
    );
    for (p, v) in tune.params.iter().zip(&best.values) {
        if !p.key.name().starts_with("controller.") {
            let _ = writeln!(
                o,
                "# Also tuned, a scenario key (set it in the scenario): {} = {}",
                p.key.name(),
                number(*v)
            );
        }
    }
    let _ = writeln!(o, "scheme = \"{}\"", s.controller.kind().scheme);
    // The keys that follow the scenario's world (the nominal inertia, the model's damping,
    // the limits anti-windup and the MPC take from the actuator) are left to the scenario
    // the file is used with, unless the base scenario set them or they were tuned.
    let world = s.world_defaults();
    let follows = |key: &str| {
        INHERITED.contains(&key)
            || FROM_ACTUATOR.contains(&key)
            || world.iter().any(|(k, _)| *k == key)
    };
    for line in s.controller.params().to_toml().lines() {
        let key = line.split(" = ").next().unwrap_or("");
        if follows(key) && !s.controller.is_explicit(key) {
            continue;
        }
        o.push_str(line);
        o.push('\n');
    }
    o
}

/// `summary.json`'s `restarts`: each optimizer run's seed, evaluations and best (index,
/// objective, failures), and the spread of those bests (lowest, highest).
pub fn restarts_json(tune: &Tune, history: &[Evaluation]) -> Value {
    let mut start = 0;
    let mut runs = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (r, end) in tune.restart_ends().into_iter().enumerate() {
        let part = &history[start.min(history.len())..end.min(history.len())];
        if let Some(b) = part
            .iter()
            .reduce(|a, b| if b.objective < a.objective { b } else { a })
        {
            lo = lo.min(b.objective);
            hi = hi.max(b.objective);
            runs.push(json!({
                "seed": tune.seed.wrapping_add(r as u64),
                "evaluations": [start, end],
                "best_index": b.index,
                "best_objective": json_number(Some(b.objective)),
                "best_failures": b.failures,
            }));
        }
        start = end;
    }
    json!({
        "count": tune.restarts,
        "runs": runs,
        "best_objective_spread": [json_number(Some(lo)), json_number(Some(hi))],
    })
}

/// The validation's verdict on the failures from the exact McNemar test of default (A)
/// against tuned (B) at 5 %: `better` when the tuned gains fail significantly less often
/// (fewer draws only they fail than only the defaults fail), `worse` when more, else `not
/// distinguishable`.
pub fn verdict(t: &McNemar) -> &'static str {
    match (t.p < 0.05, t.c.cmp(&t.b)) {
        (true, std::cmp::Ordering::Less) => "better",
        (true, std::cmp::Ordering::Greater) => "worse",
        _ => "not distinguishable",
    }
}

/// The certificate in one sentence: met or not, the winner's failures, draws, bound and ε.
pub fn certificate_text(c: &Certificate) -> String {
    let w = &c.raced[c.winner];
    format!(
        "Certificate {}: P(fail) <= {} {} by {}: {} failed of {} fresh draws (seed {}), Clopper–Pearson one-sided 95 % upper bound {}{}",
        if c.met() { "met" } else { "NOT met" },
        number(c.chance.epsilon),
        if c.met() {
            "certified"
        } else {
            "not certified"
        },
        raced_name(w),
        w.failures,
        w.draws,
        c.chance.certify_seed,
        fmt_num(Some(c.bound())),
        if c.met() {
            String::new()
        } else {
            format!(
                " (the {} candidates raced all exceed the {} failures {} draws allow)",
                c.raced.len(),
                c.most_failures
                    .map_or_else(|| "no".into(), |m| m.to_string()),
                c.chance.certify_runs
            )
        }
    )
}

/// A raced candidate as the outputs name it: `evaluation N`, or `the defaults (the base
/// scenario's values)`.
pub fn raced_name(r: &Raced) -> String {
    if r.defaults {
        "the defaults (the base scenario's values)".into()
    } else {
        format!("evaluation {}", r.index)
    }
}

/// A raced candidate's `index` in `summary.json`: its evaluation, `null` for the defaults.
fn raced_index(r: &Raced) -> Value {
    if r.defaults {
        Value::Null
    } else {
        json!(r.index)
    }
}

/// `summary.json`'s `certificate`: the constraint, the winner's counts and bound, the race.
pub fn certificate_json(c: &Certificate) -> Value {
    let w = &c.raced[c.winner];
    let raced: Vec<Value> = c
        .raced
        .iter()
        .map(|r| {
            json!({
                "index": raced_index(r),
                "defaults": r.defaults,
                "draws": r.draws,
                "failures": r.failures,
                "certified": r.certified,
                "upper_bound": json_number(Some(upper_bound(r.failures as u64, r.draws as u64))),
            })
        })
        .collect();
    json!({
        "epsilon": c.chance.epsilon,
        "confidence": 0.95,
        "method": "Clopper–Pearson one-sided upper bound",
        "met": c.met(),
        "seed": c.chance.certify_seed,
        "runs": c.chance.certify_runs,
        "most_failures_allowed": c.most_failures,
        "index": raced_index(w),
        "defaults": w.defaults,
        "draws": w.draws,
        "failures": w.failures,
        "upper_bound": json_number(Some(c.bound())),
        "raced": raced,
    })
}

/// A parameter scale's name in the tune file (`linear`, `log`).
pub fn scale_name(s: Scale) -> &'static str {
    match s {
        Scale::Linear => "linear",
        Scale::Log => "log",
    }
}

/// `summary.json`.
pub fn summary_json(tune: &Tune, out: &Outcome<'_>) -> Value {
    let params: Vec<Value> = tune
        .params
        .iter()
        .zip(&out.best.values)
        .map(|(p, v)| {
            json!({
                "key": p.key.name(),
                "min": p.min,
                "max": p.max,
                "scale": scale_name(p.scale),
                "default": json_number(Some(p.default)),
                "best": v,
            })
        })
        .collect();
    let variant = |i: usize| {
        let v = &out.validation.variants[i];
        let mut medians = serde_json::Map::new();
        for key in MAIN_METRICS {
            medians.insert(
                key.into(),
                json_number(v.stats[metric_index(key)].map(|s| s.median)),
            );
        }
        let ci = v
            .failure_interval()
            .map_or(Value::Null, |i| json!([i.lo, i.hi]));
        json!({ "runs": v.runs, "failed": v.failed, "failure_rate_ci95": ci, "median": medians })
    };
    let mut win = serde_json::Map::new();
    let mut ratio = serde_json::Map::new();
    let mut paired = serde_json::Map::new();
    if let Some((_, _, stats)) = out.validation.pairs.first() {
        for key in MAIN_METRICS {
            let p = stats[metric_index(key)];
            win.insert(key.into(), json_number(p.win_rate_b));
            ratio.insert(key.into(), json_number(p.median_ratio));
            paired.insert(key.into(), paired_json(p.test.as_ref()));
        }
    }
    let failures = out
        .validation
        .failure_tests
        .first()
        .map_or(Value::Null, |t| {
            json!({
                "default_only": t.b,
                "tuned_only": t.c,
                "mcnemar_p": t.p,
                "verdict": verdict(t),
            })
        });
    let mut summary = json!({
        "tune": tune.name,
        "tune_file": tune.file,
        "hash": tune.hash,
        "coxswain": env!("CARGO_PKG_VERSION"),
        "optimizer": "cmaes",
        "seed": tune.seed,
        "budget": tune.budget,
        "population": tune.population,
        "sigma0": tune.sigma0,
        "objective": tune.objective.text,
        "failure_penalty": tune.failure_penalty,
        "train": { "runs": tune.train_runs(), "seed": tune.sweep.seed },
        "validate": { "runs": tune.validate_runs, "seed": tune.validate_seed },
        "parameters": params,
        "best": {
            "index": out.best.index,
            "generation": out.best.generation,
            "objective": json_number(Some(out.best.objective)),
            "failures": out.best.failures,
        },
        "default_training": {
            "objective": json_number(Some(out.default.0)),
            "failures": out.default.1,
        },
        "validation": {
            "default": variant(0),
            "tuned": variant(1),
            "win_rate_tuned": win,
            "median_ratio_default_over_tuned": ratio,
            "failures": failures,
            "paired_default_minus_tuned": paired,
        },
    });
    if let (Some(c), Value::Object(map)) = (out.certificate, &mut summary) {
        map.insert("certificate".into(), certificate_json(c));
        // The defaults may win the race: then they are the best, with no evaluation.
        let w = &c.raced[c.winner];
        if let Some(Value::Object(best)) = map.get_mut("best") {
            best.insert("defaults".into(), json!(w.defaults));
            if w.defaults {
                best.insert("index".into(), Value::Null);
                best.insert("generation".into(), Value::Null);
            }
        }
    }
    if let (true, Value::Object(map)) = (tune.restarts > 1, &mut summary) {
        map.insert("restarts".into(), restarts_json(tune, out.history));
    }
    summary
}

/// What the convergence figure shows besides the evaluations.
#[derive(Debug, Clone)]
pub struct Study<'a> {
    /// The objective's expression.
    pub objective: &'a str,
    /// The objective's penalty per failed training run.
    pub penalty: f64,
    /// Training runs per candidate.
    pub train_runs: usize,
    /// The parameters' names, in the tune file's order.
    pub names: Vec<String>,
    /// Each evaluation's parameters in the optimizer's units (0 at the minimum, 1 at the
    /// maximum), in `history`'s order.
    pub units: Vec<Vec<f64>>,
    /// The optimizer's step size σ of each generation, in the same units.
    pub sigmas: Vec<f64>,
}

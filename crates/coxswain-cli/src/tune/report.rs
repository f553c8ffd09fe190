//! The outputs of a tune: `best.toml` (a controller file), `history.csv`, `summary.json` and
//! `report.html` (default against tuned on the validation draws, the convergence figure).

use crate::html::{STUDY_CSS, escape, page_end, page_start};
use std::fmt::Write as _;

use serde_json::{Value, json};

use super::file::{Scale, Tune};
use super::journal::{Evaluation, number};
use crate::output::json_number;
use crate::scenario::controllers::INHERITED;
use crate::sweep::stats::{MAIN_METRICS, Summary, fmt_num, metric_index, metric_info_at};

/// What the report says about one run of the search.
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
/// nominal inertia it takes from the plant is left out unless the scenario set it. Tuned
/// parameters that are not controller keys are listed in comments.
pub fn best_toml(tune: &Tune, best: &Evaluation, default: (f64, usize)) -> String {
    let s = tune.with_values(&best.values);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "# {}: tuned by `coxswain tune {}` (hash {}), evaluation {} of {}.",
        tune.name, tune.file, tune.hash, best.index, tune.budget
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
    for line in s.controller.params().to_toml().lines() {
        let key = line.split(" = ").next().unwrap_or("");
        if INHERITED.contains(&key) && !s.controller.is_explicit(key) {
            continue;
        }
        o.push_str(line);
        o.push('\n');
    }
    o
}

fn scale_name(s: Scale) -> &'static str {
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
        json!({ "runs": v.runs, "failed": v.failed, "median": medians })
    };
    let mut win = serde_json::Map::new();
    let mut ratio = serde_json::Map::new();
    if let Some((_, _, stats)) = out.validation.pairs.first() {
        for key in MAIN_METRICS {
            let p = stats[metric_index(key)];
            win.insert(key.into(), json_number(p.win_rate_b));
            ratio.insert(key.into(), json_number(p.median_ratio));
        }
    }
    json!({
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
        },
    })
}

/// The self-contained `report.html`: the study, the tuned values, default against tuned on
/// the validation draws, the convergence figure (`svg`, inlined).
pub fn report_html(tune: &Tune, out: &Outcome<'_>, figure: (&str, &str, &str)) -> String {
    let mut o = String::new();
    page_start(
        &mut o,
        env!("CARGO_PKG_VERSION"),
        &format!("Tune {}", tune.name),
        &[STUDY_CSS, "figure svg{display:block;max-width:none}"],
    );
    let _ = write!(
        o,
        "<h1>Tune <code>{name}</code></h1>\n<p>CMA-ES, {budget} evaluations (population {pop}, seed {seed}), each over {train} training draws (seed {tseed}); objective <code>{obj}</code> + {pen} per failed run. Validation: {val} other draws (seed {vseed}). Hash <code>{hash}</code>; coxswain {ver}.</p>\n",
        name = escape(&tune.name),
        budget = tune.budget,
        pop = tune.population,
        seed = tune.seed,
        train = tune.train_runs(),
        tseed = tune.sweep.seed,
        obj = escape(&tune.objective.text),
        pen = fmt_num(Some(tune.failure_penalty)),
        val = tune.validate_runs,
        vseed = tune.validate_seed,
        hash = tune.hash,
        ver = env!("CARGO_PKG_VERSION"),
    );
    o.push_str("<h2>Parameters</h2>\n<table><thead><tr><th>key</th><th>range</th><th>scale</th><th>default</th><th>tuned</th></tr></thead><tbody>\n");
    for (p, v) in tune.params.iter().zip(&out.best.values) {
        let _ = writeln!(
            o,
            "<tr><td><code>{}</code></td><td>[{}, {}]</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(p.key.name()),
            fmt_num(Some(p.min)),
            fmt_num(Some(p.max)),
            scale_name(p.scale),
            fmt_num(Some(p.default)),
            fmt_num(Some(*v))
        );
    }
    let _ = writeln!(
        o,
        "</tbody></table>\n<p>Training objective: defaults {} ({} failed of {}), tuned {} ({} failed; evaluation {}).</p>",
        fmt_num(Some(out.default.0)),
        out.default.1,
        tune.train_runs(),
        fmt_num(Some(out.best.objective)),
        out.best.failures,
        out.best.index
    );
    o.push_str("<h2>Validation: default against tuned</h2>\n<table class=\"validation\"><thead><tr><th>metric</th><th>default: median</th><th>tuned: median</th><th>tuned wins (paired)</th><th>median of default/tuned (paired)</th></tr></thead><tbody>\n");
    let v = &out.validation.variants;
    let _ = writeln!(
        o,
        "<tr><td>failed runs</td><td>{} of {}</td><td>{} of {}</td><td></td><td></td></tr>",
        v[0].failed, v[0].runs, v[1].failed, v[1].runs
    );
    for key in MAIN_METRICS {
        let k = metric_index(key);
        let (_, unit, label) = metric_info_at(k);
        let pair = out.validation.pairs.first().map(|(_, _, s)| s[k]);
        let _ = writeln!(
            o,
            "<tr><td>{} [{}]</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(label),
            escape(unit),
            fmt_num(v[0].stats[k].map(|s| s.median)),
            fmt_num(v[1].stats[k].map(|s| s.median)),
            pair.and_then(|p| p.win_rate_b)
                .map_or("–".into(), |w| format!(
                    "{:.0} % of {}",
                    100.0 * w,
                    pair.map_or(0, |p| p.n)
                )),
            fmt_num(pair.and_then(|p| p.median_ratio)),
        );
    }
    o.push_str("</tbody></table>\n<p>Paired: on each validation draw both ran; \"tuned wins\" is the fraction of the draws where both completed on which tuned's value is lower (the sweep statistics' win rate). The validation sweep's own report: <a href=\"validation/report.html\">validation/report.html</a>.</p>\n");
    let (title, caption, svg) = figure;
    let _ = write!(
        o,
        "<h2>Convergence</h2>\n<figure>{svg}<figcaption><b>{}</b> {}</figcaption></figure>\n",
        escape(title),
        escape(caption)
    );
    page_end(&mut o);
    o
}

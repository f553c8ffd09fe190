//! `report.html` of a tune: default against tuned on the validation draws, the convergence
//! figure.

use std::fmt::Write as _;

use coxswain_studies::sweep::stats::{MAIN_METRICS, fmt_num, metric_index, metric_info_at};
use coxswain_studies::sweep::summary::p_text;
use coxswain_studies::tune::Tune;
use coxswain_studies::tune::chance::upper_bound;
use coxswain_studies::tune::outputs::{Outcome, certificate_text, raced_name, scale_name, verdict};

use crate::html::{STUDY_CSS, escape, page_end, page_start};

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
        "</tbody></table>\n<p>Training objective: defaults {} ({} failed of {}), tuned {} ({} failed; {}).</p>",
        fmt_num(Some(out.default.0)),
        out.default.1,
        tune.train_runs(),
        fmt_num(Some(out.best.objective)),
        out.best.failures,
        if out.best.index == out.history.len() {
            "the defaults".to_owned()
        } else {
            format!("evaluation {}", out.best.index)
        }
    );
    if let Some(c) = out.certificate {
        let _ = writeln!(
            o,
            "<h2>Certificate</h2>\n<p><b>{}</b></p>\n<table><thead><tr><th>evaluation</th><th>certification draws run</th><th>failed</th><th>one-sided 95 % upper bound</th><th>certified</th></tr></thead><tbody>",
            escape(&certificate_text(c))
        );
        for r in &c.raced {
            let _ = writeln!(
                o,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&raced_name(r)),
                r.draws,
                r.failures,
                fmt_num(Some(upper_bound(r.failures as u64, r.draws as u64))),
                if r.certified { "yes" } else { "no" }
            );
        }
        let _ = writeln!(
            o,
            "</tbody></table>\n<p>The race: the search's best candidates and the defaults by training objective, in that order, each dropped once its failures exceed the {} that {} draws allow with the bound at most ε = {}; the first to finish within them is the winner.</p>",
            c.most_failures
                .map_or_else(|| "none".into(), |m| m.to_string()),
            c.chance.certify_runs,
            fmt_num(Some(c.chance.epsilon))
        );
    }
    o.push_str("<h2>Validation: default against tuned</h2>\n<table class=\"validation\"><thead><tr><th>metric</th><th>default: median</th><th>tuned: median</th><th>tuned wins (paired)</th><th>median of default/tuned (paired)</th></tr></thead><tbody>\n");
    let v = &out.validation.variants;
    let rate = |i: usize| {
        v[i].failure_interval().map_or(String::new(), |c| {
            format!(
                " (95 % CI {} – {} %)",
                fmt_num(Some(100.0 * c.lo)),
                fmt_num(Some(100.0 * c.hi))
            )
        })
    };
    let test = out.validation.failure_tests.first();
    let _ = writeln!(
        o,
        "<tr><td>failed runs</td><td>{} of {}{}</td><td>{} of {}{}</td><td>{}</td><td></td></tr>",
        v[0].failed,
        v[0].runs,
        rate(0),
        v[1].failed,
        v[1].runs,
        rate(1),
        test.map_or(String::new(), |t| format!(
            "{}: only default failed {}, only tuned {}, McNemar p {}",
            verdict(t),
            t.b,
            t.c,
            p_text(Some(t.p))
        ))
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

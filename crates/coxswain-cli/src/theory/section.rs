//! What the theory measures of one case's runs, for `metrics.json` and the report: each
//! scheme's certificate, convergence type and settling at the bands, and the run without the
//! finite-time terms beside them.

use std::fmt::Write as _;

use serde_json::{Value, json};

use crate::html::escape;
use coxswain_studies::output::{format_significant as fmt, json_number};
use coxswain_studies::theory::bands::Settling;
use coxswain_studies::theory::certificate::CertificateRun;
use coxswain_studies::theory::convergence::Convergence;

/// The measures of one run's errors.
#[derive(Debug, Clone)]
pub struct ErrorMeasures {
    /// The run's label, e.g. `FT-ORDCL`.
    pub label: String,
    /// Its key in `metrics.json`, e.g. `ft-ordcl`.
    pub key: String,
    /// IAE of `z_e` (m·s).
    pub iae_z_e: f64,
    /// The convergence type of `z_e`.
    pub z_e: Convergence,
    /// The convergence type of `θ_e`.
    pub theta_e: Convergence,
    /// `z_e`'s settling at the bands and fractions.
    pub settling: Settling,
    /// The certificate (FT-ORDCL and FT-NN), `None` for the run without the finite-time
    /// terms, which is measured for its convergence only.
    pub certificate: Option<CertificateRun>,
}

impl ErrorMeasures {
    /// The measures as `metrics.json` holds them.
    pub fn to_json(&self) -> Value {
        let times = |v: &[(f64, Option<f64>)]| -> Vec<Value> {
            v.iter().map(|(x, t)| json!([x, json_number(*t)])).collect()
        };
        let mut m = json!({
            "label": self.label,
            "iae_z_e": json_number(Some(self.iae_z_e)),
            "convergence_z_e": self.z_e.to_json(),
            "convergence_theta_e": self.theta_e.to_json(),
            "settling_z_e": times(&self.settling.bands),
            "fraction_times_z_e": times(&self.settling.fractions),
        });
        if let Some(c) = &self.certificate {
            m["certificate"] = certificate_json(c);
        }
        m
    }
}

/// A run's certificate as `metrics.json` and `compare`'s `certificate.json` hold it.
pub fn certificate_json(run: &CertificateRun) -> Value {
    let c = &run.certificate;
    let terms = |terms: &[coxswain::control::certificate::Term]| -> Vec<Value> {
        terms
            .iter()
            .map(|t| json!({"symbol": t.symbol, "value": json_number(Some(t.value)), "holds": t.holds()}))
            .collect()
    };
    let b = &c.bounds;
    json!({
        "holds": c.holds(),
        "a": json_number(Some(c.a)),
        "h": json_number(Some(c.h)),
        "b": json_number(Some(c.b)),
        "s": c.s,
        "mu": [json_number(Some(c.mu[0])), json_number(Some(c.mu[1]))],
        "phi_limit": [json_number(Some(c.phi_limit[0])), json_number(Some(c.phi_limit[1]))],
        "a_terms": terms(&c.a_terms),
        "h_terms": terms(&c.h_terms),
        "bounds": {
            "phi_max": [json_number(Some(b.phi_max[0])), json_number(Some(b.phi_max[1]))],
            "w_star_sq": [json_number(Some(b.w_star_sq[0])), json_number(Some(b.w_star_sq[1]))],
            "upsilon": [json_number(Some(b.upsilon[0])), json_number(Some(b.upsilon[1]))],
            "delta_max": [json_number(Some(b.delta_max[0])), json_number(Some(b.delta_max[1]))],
            "v0": json_number(Some(b.v0)),
        },
        "residual": json_number(c.bound.map(|b| b.residual)),
        "z_e_radius": json_number(c.bound.map(|b| b.z_e_radius)),
        "settling_time": json_number(c.bound.and_then(|b| b.settling_time)),
        "v_end": json_number(run.v.last().copied()),
        "error": run.error,
    })
}

/// One case's measures: the schemes in order, then the run without the finite-time terms.
#[derive(Debug, Clone)]
pub struct CaseTheory {
    /// The case number.
    pub case: u32,
    /// FT-ORDCL, FT-NN, and FT-ORDCL without the finite-time terms.
    pub runs: Vec<ErrorMeasures>,
}

impl CaseTheory {
    /// The case as `metrics.json`'s `theory.case{N}` holds it.
    pub fn to_json(&self) -> Value {
        Value::Object(
            self.runs
                .iter()
                .map(|r| (r.key.clone(), r.to_json()))
                .collect(),
        )
    }
}

fn time(t: Option<f64>) -> String {
    t.map_or("never".to_owned(), |t| format!("{} s", fmt(Some(t))))
}

/// One run's certificate as the reports show it: the verdict with its constants and bounds
/// (`data-run` = `key`), then the table of the premises' terms.
pub fn certificate_html(h: &mut String, key: &str, label: &str, c: &CertificateRun) {
    let cert = &c.certificate;
    let verdict = if cert.holds() {
        "the premises hold"
    } else {
        "a premise fails"
    };
    let _ = writeln!(
        h,
        "<p class=\"certificate\" data-run=\"{}\"><b>{}</b>: {verdict}. a = {}, h = {}, \
         b = {}; ϖ = {} against the limit √(ϑ/4) = {}; μ<sub>u</sub> = {}, \
         μ<sub>r</sub> = {}; V(0) = {}, V at the end = {}{}.</p>",
        escape(key),
        escape(label),
        fmt(Some(cert.a)),
        fmt(Some(cert.h)),
        fmt(Some(cert.b)),
        fmt(Some(cert.bounds.phi_max[0])),
        fmt(Some(cert.phi_limit[0])),
        fmt(Some(cert.mu[0])),
        fmt(Some(cert.mu[1])),
        fmt(Some(cert.bounds.v0)),
        fmt(c.v.last().copied()),
        match &cert.bound {
            Some(b) => format!(
                "; V ≤ b/(as) = {} (|z_e| ≤ {} m) within T = {}",
                fmt(Some(b.residual)),
                fmt(Some(b.z_e_radius)),
                time(b.settling_time)
            ),
            None => String::new(),
        }
    );
    h.push_str(
        "<table class=\"premises\">\n<thead><tr><th>term of a or h</th>\
         <th class=\"num\">value</th><th>premise (&gt; 0)</th></tr></thead>\n<tbody>\n",
    );
    for (kind, t) in cert
        .a_terms
        .iter()
        .map(|t| ("a", t))
        .chain(cert.h_terms.iter().map(|t| ("h", t)))
    {
        let _ = writeln!(
            h,
            "<tr><td>{kind}: {}</td><td class=\"num\">{}</td><td>{}</td></tr>",
            escape(t.symbol),
            fmt(Some(t.value)),
            if t.holds() { "holds" } else { "fails" }
        );
    }
    h.push_str("</tbody>\n</table>\n");
}

/// The report's section: per case, the certificate of each scheme and the convergence table.
pub fn render(cases: &[CaseTheory]) -> String {
    let mut h = String::new();
    h.push_str(
        "<section id=\"theory\">\n<h2>Theorem 1 and the convergence type</h2>\n<p>Theorem 1 \
         (SPEC §13) bounds V̇ ≤ −aV − hV<sup>1/2</sup> + b (67) and concludes that V enters \
         V ≤ b/(as) within T (70) when a &gt; 0 and h &gt; 0. Its constants are computed from \
         the gains and from bounds measured on each run, with the weights at the run’s end \
         standing for the ideal weights W*: ϖ is the largest ‖Φ‖ of the run, Υ the largest \
         |ḋ| of the lumped disturbance d = D − W*ᵀΦ by differences of consecutive steps, \
         δ<sub>m</sub> = τ<sub>d</sub> max |d|; s = ½. The convergence type fits the decay \
         rate −d ln|e|/dt against |e| between levels a factor √2 apart, from 30 % of the \
         initial error down to twice the steady ripple: a slope β ≤ −0.25 is finite-time, \
         |β| &lt; 0.25 exponential.</p>\n",
    );
    for case in cases {
        let n = case.case;
        let _ = writeln!(h, "<h3 id=\"theory-case{n}\">Case {n}</h3>");
        for r in &case.runs {
            if let Some(c) = &r.certificate {
                certificate_html(&mut h, &r.key, &r.label, c);
            }
        }
        h.push_str(
            "<table class=\"convergence\">\n<thead><tr><th>run</th><th>z_e</th>\
             <th class=\"num\">rate (1/s)</th><th class=\"num\">slope β</th><th>θ_e</th>\
             <th class=\"num\">IAE z_e (m·s)</th><th>settling at the bands</th>\
             <th>to 10 %, 1 % of z_e(0)</th></tr></thead>\n<tbody>\n",
        );
        for r in &case.runs {
            let bands = r
                .settling
                .bands
                .iter()
                .map(|(b, t)| format!("{b} m: {}", time(*t)))
                .collect::<Vec<_>>()
                .join("; ");
            let fractions = r
                .settling
                .fractions
                .iter()
                .map(|(_, t)| time(*t))
                .collect::<Vec<_>>()
                .join("; ");
            let _ = writeln!(
                h,
                "<tr data-run=\"{}\"><td>{}</td><td>{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td>\
                 <td>{}</td></tr>",
                escape(&r.key),
                escape(&r.label),
                r.z_e.verdict.name(),
                fmt(r.z_e.rate),
                fmt(r.z_e.slope),
                r.theta_e.verdict.name(),
                fmt(Some(r.iae_z_e)),
                escape(&bands),
                escape(&fractions)
            );
        }
        h.push_str("</tbody>\n</table>\n");
    }
    h.push_str("</section>\n");
    h
}

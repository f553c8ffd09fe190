//! The envelope's `report.html`: the tables and the figure inlined.

use std::fmt::Write as _;

use coxswain_studies::envelope::Envelope;
use coxswain_studies::envelope::analysis::Analysis;
use coxswain_studies::envelope::outputs::{METHOD, percent, verdict};
use coxswain_studies::output::format_significant as sig;

use crate::html::{STUDY_CSS, escape, page_end, page_start};

/// The self-contained `report.html`: the tables and the figure inlined.
pub fn report_html(env: &Envelope, a: &Analysis, svg: &str, caption: &str) -> String {
    let mut o = String::new();
    let title = format!("Envelope {}", env.name);
    page_start(
        &mut o,
        env!("CARGO_PKG_VERSION"),
        &title,
        &[
            STUDY_CSS,
            "figure svg{display:block;width:100%;height:auto}",
        ],
    );
    let _ = write!(
        o,
        "<h1>Envelope <code>{}</code></h1>\n<p>The critical <code>{}</code> at p* = {} %: {} draws of <code>{}</code> (seed {}) at {} levels; {} bootstrap resamples. Hash <code>{}</code>.</p>\n<table><tr><th>variant</th><th>critical value</th><th>result</th></tr>\n",
        escape(&env.name),
        escape(env.key.name()),
        percent(env.p_star),
        env.draws,
        escape(&env.sweep.file),
        env.sweep.seed,
        env.levels.len(),
        env.bootstrap,
        env.hash
    );
    for v in &a.variants {
        let _ = writeln!(
            o,
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&v.name),
            sig(v.critical),
            escape(&verdict(env, v))
        );
    }
    let _ = write!(
        o,
        "</table>\n<p>{}.</p>\n<figure id=\"envelope\"><div style=\"max-width:{}px\">{svg}</div><figcaption>{} Files: <a href=\"plots/envelope.svg\">SVG</a>, <a href=\"plots/envelope.png\">PNG</a>, <a href=\"plots/envelope.pdf\">PDF</a>.</figcaption></figure>\n<footer><p>Written by coxswain <span id=\"version\">{}</span>.</p></footer>\n",
        escape(METHOD),
        2 * crate::figures::FigureWidth::DOUBLE_COLUMN.px(),
        escape(caption),
        env!("CARGO_PKG_VERSION")
    );
    page_end(&mut o);
    o
}

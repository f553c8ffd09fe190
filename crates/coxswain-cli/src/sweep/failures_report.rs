//! The report's sections on why and where runs fail: the failed runs by variant and kind
//! ([`kind_table_html`]) and, per variant, its varied keys ranked with their quantile bins
//! ([`factors_html`]); the same tables as `summary.md`'s, from the same cells.

use std::fmt::Write as _;

use coxswain_studies::output::format_significant as fmt_num;
use coxswain_studies::sweep::factors::VariantFactors;
use coxswain_studies::sweep::factors_summary::{bin_cell, edges, method};
use coxswain_studies::sweep::failures::{KindCounts, kind_table};

use crate::html::escape;

/// The report's section "Failures by kind": the [`kind_table`] in HTML, or nothing when no
/// run failed.
pub fn kind_table_html<'a>(
    variants: impl Iterator<Item = (&'a str, &'a KindCounts)> + Clone,
) -> String {
    let Some((head, rows)) = kind_table(variants) else {
        return String::new();
    };
    let mut o = String::from(
        "<h2 id=\"failure-kinds\">Failures by kind</h2>\n<p>Failed runs by variant and by the first bound or check they tripped (the <code>failure_kind</code> column of runs.csv).</p>\n<table><tr><th>variant</th>",
    );
    for k in &head {
        let _ = write!(o, "<th><code>{k}</code></th>");
    }
    o.push_str("</tr>\n");
    for (v, counts) in rows {
        let _ = write!(o, "<tr><td>{}</td>", escape(v));
        for n in counts {
            let _ = write!(o, "<td>{n}</td>");
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</table>\n");
    o
}

/// The report's section "Where it fails" (as `summary.md`'s), with `figures(i)` (HTML) after
/// variant `i`'s table; nothing without a varied key or a failure.
pub fn factors_html<'a>(
    vary: &[String],
    bins: usize,
    variants: impl Iterator<Item = (&'a str, usize, usize, &'a VariantFactors)> + Clone,
    mut figures: impl FnMut(usize) -> String,
) -> String {
    if vary.is_empty() || variants.clone().all(|(_, failed, _, _)| failed == 0) {
        return String::new();
    }
    let mut o = format!(
        "<h2 id=\"where-it-fails\">Where it fails</h2>\n<p>{}</p>\n",
        escape(&method(bins))
    );
    for (i, (name, failed, runs, f)) in variants.enumerate() {
        let _ = writeln!(
            o,
            "<h3><code>{}</code>: {failed} of {runs} runs failed</h3>",
            escape(name)
        );
        if failed == 0 {
            o.push_str("<p>No failure.</p>\n");
            continue;
        }
        o.push_str("<table><tr><th>rank</th><th>key</th><th>AUC</th><th>bin edges</th>");
        for j in 1..=bins {
            let _ = write!(o, "<th>bin {j}</th>");
        }
        o.push_str("</tr>\n");
        for (rank, x) in f.ranked.iter().enumerate() {
            let _ = write!(
                o,
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td>",
                rank + 1,
                escape(&vary[x.key]),
                fmt_num(x.auc),
                edges(x)
            );
            for j in 0..bins {
                let cell = x.bins.get(j).map_or("–".into(), bin_cell);
                let _ = write!(o, "<td>{}</td>", escape(&cell));
            }
            o.push_str("</tr>\n");
        }
        o.push_str("</table>\n");
        o.push_str(&figures(i));
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain_studies::statistics::clopper_pearson;
    use coxswain_studies::sweep::factors::{Bin, Factor};

    #[test]
    fn the_sections_show_the_kinds_that_occur_and_each_variants_factors() {
        let mut a = KindCounts::default();
        a.add("yaw_escape");
        let none = KindCounts::default();
        let html = kind_table_html([("a<b", &a), ("c", &none)].into_iter());
        assert!(
            html.contains("<th><code>yaw_escape</code></th></tr>\n<tr><td>a&lt;b</td><td>1</td></tr>\n<tr><td>c</td><td>0</td></tr>"),
            "{html}"
        );
        assert_eq!(kind_table_html([("c", &none)].into_iter()), "");
        let f = VariantFactors {
            ranked: vec![Factor {
                key: 1,
                auc: Some(0.9),
                bins: vec![Bin {
                    lo: 0.0,
                    hi: 1.0,
                    n: 10,
                    failed: 4,
                    interval: clopper_pearson(4, 10).ok(),
                }],
            }],
            map: None,
        };
        let vary = ["a".to_string(), "b".to_string()];
        let html = factors_html(&vary, 1, [("x", 4, 10, &f)].into_iter(), |_| {
            "<figure>".into()
        });
        // 4 of 10: Clopper–Pearson 12.2–73.8 % (the beta quantiles B(0.025; 4, 7) and
        // B(0.975; 5, 6)).
        assert!(
            html.contains(
                "<td><code>b</code></td><td>0.9000</td><td>0, 1.000</td><td>4/10 (12.2–73.8 %)</td>"
            ),
            "{html}"
        );
        assert!(html.ends_with("</table>\n<figure>"), "{html}");
    }
}

//! The figures of where a sweep fails, per variant with failures: the failure probability
//! against its most influential key (each quantile bin at its drawn range, with the
//! Clopper–Pearson 95 % interval as a bar), and the map of its two most influential keys (the
//! runs as dots, the failed ones marked). Drawn as the box plots are (the figures' scene and
//! renderer), each variant in its box plots' colour.

use std::path::Path;

use anyhow::Result;
use coxswain_studies::output::format_significant;
use coxswain_studies::sweep::factors::{Factor, FailureMap, VariantFactors};
use coxswain_studies::sweep::stats::Summary;

use super::plot::{PlotInfo, VARIANT_COLOURS};
use crate::figures::FigureWidth;
use crate::figures::axes::Axis;
use crate::figures::fit::{fit, title_line};
use crate::figures::font::cap_height;
use crate::figures::scene::{
    Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX, text_width,
};

const H: f64 = 460.0;
const INK: Rgb = Rgb::hex(0x282828);
const MUTED: Rgb = Rgb::hex(0x8C8C8C);
const GRID: Rgb = Rgb::hex(0xE1E1E1);
const TITLE_FONT: f64 = 22.0;
const AXIS_FONT: f64 = 17.0;
const TICK_FONT: f64 = 15.0;

/// The plot area and the value-to-position maps of a frame.
struct Frame {
    scene: Scene,
    x: Axis,
    y: Axis,
    left: f64,
    top: f64,
    pw: f64,
    ph: f64,
}

impl Frame {
    fn px(&self, v: f64) -> f64 {
        self.left + self.pw * (v - self.x.lo) / (self.x.hi - self.x.lo)
    }

    fn py(&self, v: f64) -> f64 {
        self.top + self.ph * (1.0 - (v - self.y.lo) / (self.y.hi - self.y.lo))
    }
}

/// A scene `width` wide with a title, two linear axes, their ticks (those with room) and
/// titles.
fn frame(title: &str, x: Axis, y: Axis, width: FigureWidth, id: &str) -> Frame {
    let px = (width.px(), 2 * (H / UNITS_PER_PX / 2.0).round() as u32);
    let (w, h) = (
        (f64::from(px.0) * UNITS_PER_PX).round(),
        (f64::from(px.1) * UNITS_PER_PX).round(),
    );
    let tick = TextStyle::new(TICK_FONT, INK).markup(Markup::Plain);
    let widest = y
        .ticks
        .iter()
        .map(|&t| text_width(&y.format(t), &tick))
        .fold(0.0, f64::max);
    let (left, right, top, bottom) = ((widest + 44.0).max(80.0), 24.0, 48.0, 70.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let mut scene = Scene::scaled(w as u32, h as u32, px, id);
    // Plain text: a variant's or key's `_` is not a subscript.
    let heading = TextStyle::new(TITLE_FONT, INK)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    title_line(&mut scene, title, &heading, w);
    let f = Frame {
        scene,
        x,
        y,
        left,
        top,
        pw,
        ph,
    };
    let mut f = f;
    let crisp = |v: f64| v.floor() + 0.5;
    let (grid, ink) = (Stroke::solid(GRID, 1.0), Stroke::solid(INK, 1.0));
    // y ticks, at least a label height apart.
    let mut last: Option<f64> = None;
    for &t in f.y.ticks.clone().iter().rev() {
        let yy = crisp(f.py(t));
        if last.is_some_and(|l| yy - l < cap_height(TICK_FONT) + 6.0) {
            continue;
        }
        last = Some(yy);
        f.scene.line(left, yy, left + pw, yy, &grid);
        f.scene.line(left - 5.0, yy, left, yy, &ink);
        let label = f.y.format(t);
        f.scene.text(
            left - 8.0,
            yy + cap_height(TICK_FONT) / 2.0,
            &label,
            &tick.anchor(Anchor::End),
        );
    }
    // x ticks, each label clear of the last one drawn and inside the figure.
    let centred = tick.anchor(Anchor::Middle);
    let mut right_end = f64::NEG_INFINITY;
    for &t in f.x.ticks.clone().iter() {
        let xx = crisp(f.px(t));
        let label = f.x.format(t);
        let half = text_width(&label, &centred) / 2.0;
        if xx - half < right_end + 8.0 || xx + half > w - 2.0 || xx - half < 2.0 {
            continue;
        }
        right_end = xx + half;
        f.scene.line(xx, top, xx, top + ph, &grid);
        f.scene.line(xx, top + ph, xx, top + ph + 5.0, &ink);
        f.scene
            .text(xx, top + ph + 8.0 + cap_height(TICK_FONT), &label, &centred);
    }
    let axis_style = TextStyle::new(AXIS_FONT, INK)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    let x_title = fit(&f.x.title(), &axis_style, pw, 1, 0.7);
    f.scene
        .text(left + pw / 2.0, h - 12.0, &x_title.lines[0], &x_title.style);
    let y_title = fit(&f.y.title(), &axis_style, ph, 1, 0.7);
    f.scene.text(
        6.0 + 0.76 * y_title.style.size,
        top + ph / 2.0,
        &y_title.lines[0],
        &y_title.style.rotate(-90.0),
    );
    f.scene.line(crisp(left), top, crisp(left), top + ph, &ink);
    f.scene
        .line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);
    f
}

/// The failure probability of `variant` against its most influential key `f` (named
/// `key`): each bin's rate as a dot at its range's midpoint, the range as a thin line, the
/// 95 % interval as a bar. (title, caption, scene).
fn rate_scene(
    variant: &str,
    key: &str,
    f: &Factor,
    colour: Rgb,
    width: FigureWidth,
) -> Option<(String, String, Scene)> {
    let (first, last) = (f.bins.first()?, f.bins.last()?);
    let top = f
        .bins
        .iter()
        .filter_map(|b| b.interval.map(|i| i.hi))
        .fold(0.0, f64::max);
    let x = Axis::padded(first.lo, last.hi, key);
    let y = Axis::linear(0.0, top.max(0.05), 5.0, "failure probability");
    let title = format!("{variant}: failures against {key}");
    let caption = format!(
        "The failure rate of {variant} in {} quantile bins of {key}, its most influential key (AUC {}): dot, the rate at the bin's midpoint; horizontal line, the bin's range of drawn values; vertical bar, the exact Clopper–Pearson 95 % interval.",
        f.bins.len(),
        format_significant(f.auc)
    );
    let mut fr = frame(&title, x, y, width, &format!("fail-{variant}-rate-"));
    let stroke = Stroke::solid(colour, 2.0);
    let thin = Stroke::solid(colour, 1.0);
    fr.scene.begin_group("bins");
    for b in &f.bins {
        let (Some(rate), Some(i)) = (b.rate(), b.interval) else {
            continue;
        };
        let (x0, x1) = (fr.px(b.lo), fr.px(b.hi));
        let cx = (x0 + x1) / 2.0;
        let (lo, hi) = (fr.py(i.lo), fr.py(i.hi));
        fr.scene.line(x0, fr.py(rate), x1, fr.py(rate), &thin);
        fr.scene.line(cx, lo, cx, hi, &stroke);
        for yy in [lo, hi] {
            fr.scene.line(cx - 5.0, yy, cx + 5.0, yy, &stroke);
        }
        fr.scene.circle(cx, fr.py(rate), 4.0, colour);
    }
    fr.scene.end_group();
    Some((title, caption, fr.scene))
}

/// The map of `variant`'s two most influential keys: completed runs as grey dots, failed
/// runs as larger dots in the variant's colour. (title, caption, scene).
fn map_scene(
    variant: &str,
    keys: (&str, &str),
    map: &FailureMap,
    colour: Rgb,
    width: FigureWidth,
) -> Option<(String, String, Scene)> {
    let range = |v: &mut dyn Iterator<Item = f64>| {
        v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
    };
    let (x0, x1) = range(&mut map.points.iter().map(|p| p.0));
    let (y0, y1) = range(&mut map.points.iter().map(|p| p.1));
    if !(x0.is_finite() && y0.is_finite()) {
        return None;
    }
    let failed = map.points.iter().filter(|p| p.2).count();
    let title = format!("{variant}: where it fails");
    let caption = format!(
        "The {} runs of {variant} drawn ({} of the sweep's {}), at their values of its two most influential keys, {} and {}: grey, completed; coloured, the {failed} failed.",
        map.points.len(),
        if map.points.len() < map.runs {
            "the first"
        } else {
            "all"
        },
        map.runs,
        keys.0,
        keys.1
    );
    let mut fr = frame(
        &title,
        Axis::padded(x0, x1, keys.0),
        Axis::padded(y0, y1, keys.1),
        width,
        &format!("fail-{variant}-map-"),
    );
    fr.scene.begin_group("completed");
    for p in map.points.iter().filter(|p| !p.2) {
        let (x, y) = (fr.px(p.0), fr.py(p.1));
        fr.scene.circle(x, y, 2.0, MUTED);
    }
    fr.scene.end_group();
    fr.scene.begin_group("failed");
    for p in map.points.iter().filter(|p| p.2) {
        let (x, y) = (fr.px(p.0), fr.py(p.1));
        fr.scene.circle(x, y, 4.0, colour);
    }
    fr.scene.end_group();
    Some((title, caption, fr.scene))
}

/// The scenes of variant `i` (`name`) with failures: the rate against its top key, and the
/// map of its top two; `(slug, title, caption, scene)`.
fn scenes(
    i: usize,
    name: &str,
    vary: &[String],
    f: &VariantFactors,
    width: FigureWidth,
) -> Vec<(String, String, String, Scene)> {
    let colour = VARIANT_COLOURS[i % VARIANT_COLOURS.len()];
    let mut out = Vec::new();
    if let Some(top) = f.ranked.first()
        && let Some((t, c, s)) = rate_scene(name, &vary[top.key], top, colour, width)
    {
        out.push((format!("fail-{name}-rate"), t, c, s));
    }
    if let Some(map) = &f.map
        && let Some((t, c, s)) = map_scene(
            name,
            (&vary[map.keys.0], &vary[map.keys.1]),
            map,
            colour,
            width,
        )
    {
        out.push((format!("fail-{name}-map"), t, c, s));
    }
    out
}

/// The failure figures of every variant with a failed run, `width` wide: `(variant index,
/// slug, title, caption, SVG)` per figure.
pub fn failure_figures<'a>(
    vary: &[String],
    variants: impl Iterator<Item = (&'a str, usize, &'a VariantFactors)>,
    width: FigureWidth,
) -> Vec<(usize, String, String, String, String)> {
    let mut out = Vec::new();
    for (i, (name, failed, f)) in variants.enumerate() {
        if failed == 0 {
            continue;
        }
        for (slug, title, caption, scene) in scenes(i, name, vary, f, width) {
            let svg = scene.finish(&title, &caption);
            out.push((i, slug, title, caption, svg));
        }
    }
    out
}

/// Draws the failure figures of every variant with a failed run into `dir` (which exists) as
/// `fail-<variant>-{rate,map}.{svg,png,pdf}`, each written atomically, `width` wide (`None`:
/// 3.5 in); `(variant index, plot)` per figure.
pub fn render_failures(
    dir: &Path,
    s: &Summary,
    width: Option<FigureWidth>,
) -> Result<Vec<(usize, PlotInfo)>> {
    let width = width.unwrap_or(FigureWidth::SINGLE_COLUMN);
    let variants = s.variants.iter().zip(&s.factors);
    let figures = failure_figures(
        &s.vary,
        variants.map(|(v, f)| (v.name.as_str(), v.failed, f)),
        width,
    );
    let mut out = Vec::new();
    for (i, slug, title, caption, svg) in figures {
        out.push((i, PlotInfo::write(dir, &slug, title, caption, svg, width)?));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain_studies::statistics::clopper_pearson;
    use coxswain_studies::sweep::factors::Bin;

    fn factors() -> VariantFactors {
        let bins = (0..5)
            .map(|j| {
                let (n, k): (usize, usize) = (20, [0, 0, 1, 3, 12][j]);
                Bin {
                    lo: 1.0e6 + 4.0e5 * j as f64,
                    hi: 1.4e6 + 4.0e5 * j as f64,
                    n,
                    failed: k,
                    interval: clopper_pearson(k as u64, n as u64).ok(),
                }
            })
            .collect();
        VariantFactors {
            ranked: vec![
                Factor {
                    key: 1,
                    auc: Some(0.93),
                    bins,
                },
                Factor {
                    key: 0,
                    auc: Some(0.6),
                    bins: Vec::new(),
                },
            ],
            map: Some(FailureMap {
                keys: (1, 0),
                runs: 100,
                points: (0..100)
                    .map(|k| (1e6 + 2e4 * k as f64, (k % 7) as f64 * 0.3, k >= 84))
                    .collect(),
            }),
        }
    }

    #[test]
    fn failure_figures_lay_out_at_every_paper_width() {
        let vary = vec![
            "disturbance_scale".to_string(),
            "actuator.tau_r_max".to_string(),
        ];
        let f = factors();
        for name in ["pid", "ft-ordcl-aw-ekf-long-variant-name"] {
            for width in crate::figures::layout_tests::widths() {
                let width = width.unwrap_or(FigureWidth::SINGLE_COLUMN);
                let drawn = scenes(0, name, &vary, &f, width);
                assert_eq!(drawn.len(), 2);
                for (slug, _, caption, scene) in &drawn {
                    assert!(caption.contains("actuator.tau_r_max"), "{caption}");
                    crate::figures::layout_tests::check_scene(scene, &format!("{slug} at {width}"));
                }
            }
        }
    }

    #[test]
    fn the_figures_are_drawn_for_variants_with_failures_only() {
        let vary = vec!["a_x".to_string(), "b_y".to_string()];
        let f = factors();
        let none = VariantFactors::default();
        let plots = failure_figures(
            &vary,
            [("y", 0, &none), ("x", 16, &f)].into_iter(),
            FigureWidth::SINGLE_COLUMN,
        );
        let slugs: Vec<(usize, &str)> = plots.iter().map(|p| (p.0, p.1.as_str())).collect();
        assert_eq!(slugs, [(1, "fail-x-rate"), (1, "fail-x-map")]);
        // Five bins: five interval bars; 16 failed runs of the map's 100 (k = 84..99).
        let rate = roxmltree::Document::parse(&plots[0].4).unwrap();
        let map = roxmltree::Document::parse(&plots[1].4).unwrap();
        let circles = |d: &roxmltree::Document, class: &str| {
            d.descendants()
                .filter(|n| n.attribute("class") == Some(class))
                .flat_map(|g| g.descendants().filter(|c| c.has_tag_name("circle")))
                .count()
        };
        assert_eq!(circles(&rate, "bins"), 5);
        // The keys are named as written (an `_` is no subscript, which would split `b_y`
        // into `b` and a subscript `y`): the rate's x axis (with its scale, `[×10⁶]`), the
        // map's two axes.
        let titled = |d: &roxmltree::Document, key: &str| {
            d.descendants().filter(|n| n.has_tag_name("text")).any(|n| {
                let text: String = n
                    .descendants()
                    .filter(|c| c.is_text())
                    .filter_map(|c| c.text())
                    .collect();
                text == key || text.starts_with(&format!("{key} ["))
            })
        };
        assert!(titled(&rate, "b_y"));
        assert!(titled(&map, "b_y") && titled(&map, "a_x"));
        assert_eq!(
            (circles(&map, "failed"), circles(&map, "completed")),
            (16, 84)
        );
    }
}

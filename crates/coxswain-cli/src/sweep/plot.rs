//! The sweep's box plots (one per main metric, one box per variant) and the self-contained
//! `report.html`. The plots are drawn as the figures are: one SVG scene, from which the PNG is
//! rendered and the PDF converted, with the same embedded font.
//!
//! A box spans the 25th–75th percentiles with a line at the median; the whiskers reach the 5th
//! and 95th percentiles; the runs outside them are dots. The value axis is logarithmic when
//! every value is positive and they span more than a factor of 30.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::figures::axes::{Axis, superscript};
use crate::figures::fit::{fit, shorten, title_line};
use crate::figures::font::cap_height;
use crate::figures::render::write_svg_png_pdf;
use crate::figures::scene::{
    Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX, text_width,
};
use crate::figures::{FigureWidth, PNG_SCALE};
use crate::html::escape;
use coxswain_studies::sweep::stats::{
    MAIN_METRICS, Stats, Summary, fmt_num, metric_index, metric_info_at,
};
use coxswain_studies::sweep::summary::percent;

/// The plot's height in drawing units (1.5 per CSS pixel: 307 px, 3.2 in).
const H: u32 = 460;
const INK: Rgb = Rgb::hex(0x282828);
const MUTED: Rgb = Rgb::hex(0x666666);
const GRID: Rgb = Rgb::hex(0xE1E1E1);
const GRID_LIGHT: Rgb = Rgb::hex(0xF1F1F1);
// The figures' sizes (drawing units), so that a plot beside a figure reads alike.
const TITLE_FONT: f64 = 22.0;
const AXIS_FONT: f64 = 17.0;
const TICK_FONT: f64 = 15.0;
const NAME_FONT: f64 = 16.0;
const COUNT_FONT: f64 = 14.0;
const LEFT_MIN: f64 = 80.0;
const RIGHT: f64 = 20.0;

/// One written plot.
#[derive(Debug, Clone)]
pub struct PlotInfo {
    /// The metric key.
    pub metric: String,
    /// The title shown above the plot.
    pub title: String,
    /// What the plot shows beyond its title: how to read the boxes, the runs behind them, the
    /// scale.
    pub caption: String,
    /// The SVG text (also inlined in the report).
    pub svg: String,
    /// The SVG file.
    pub svg_path: PathBuf,
    /// The PNG file (rendered from the SVG).
    pub png_path: PathBuf,
    /// The PDF file (converted from the SVG).
    pub pdf_path: PathBuf,
    /// The printed width in CSS pixels (the SVG's `width`).
    pub width_px: u32,
}

impl PlotInfo {
    /// Writes the plot's `svg` as `dir/<stem>.{svg,png,pdf}` and describes it (`stem` is also
    /// its `metric`, the report's anchor).
    pub fn write(
        dir: &Path,
        stem: &str,
        title: String,
        caption: String,
        svg: String,
        width: FigureWidth,
    ) -> Result<Self> {
        let files = write_svg_png_pdf(&svg, &dir.join(stem), &title)?;
        Ok(Self {
            metric: stem.into(),
            title,
            caption,
            svg,
            svg_path: files.svg,
            png_path: files.png,
            pdf_path: files.pdf,
            width_px: width.px(),
        })
    }

    /// The plot as the report shows it: the SVG inlined, its caption and its files.
    pub fn html(&self) -> String {
        format!(
            "<figure id=\"{metric}\"><div style=\"max-width:{}px\">{}</div><figcaption><strong>{}.</strong> {} Files: \
             <a href=\"plots/{metric}.svg\">SVG</a>, <a href=\"plots/{metric}.png\">PNG</a>, \
             <a href=\"plots/{metric}.pdf\">PDF</a>.</figcaption></figure>\n",
            // The plot fills the column, up to twice its print size (its PNG's pixels).
            self.width_px * PNG_SCALE,
            self.svg,
            escape(&self.title),
            escape(&self.caption),
            metric = escape(&self.metric),
        )
    }
}

/// The value axis: its ticks with their labels, light grid lines, the 0–1 position of a value
/// on it, and its label (with the unit scaled as the ticks are).
struct ValueAxis {
    ticks: Vec<(f64, String)>,
    minor: Vec<f64>,
    position: Box<dyn Fn(f64) -> f64>,
    title: String,
}

/// A linear axis as the figures draw it (plain decimals, the unit scaled by an SI prefix), or a
/// logarithmic one with its decades labelled 10ⁿ and light lines at 2× and 5×.
fn value_axis(lo: f64, hi: f64, log: bool, label: &str) -> ValueAxis {
    if log {
        let (a, b) = (
            lo.log10().floor(),
            hi.log10().ceil().max(lo.log10().floor() + 1.0),
        );
        let ticks = (a as i32..=b as i32)
            .map(|e| (10f64.powi(e), format!("10{}", superscript(&e.to_string()))))
            .collect();
        let minor = (a as i32..b as i32)
            .flat_map(|e| [2.0, 5.0].map(|m| m * 10f64.powi(e)))
            .collect();
        ValueAxis {
            ticks,
            minor,
            position: Box::new(move |v: f64| (v.log10() - a) / (b - a)),
            title: format!("{label}, log scale"),
        }
    } else {
        let axis = Axis::padded(lo, hi, label);
        let (lo, hi) = (axis.lo, axis.hi);
        ValueAxis {
            ticks: axis.ticks.iter().map(|&t| (t, axis.format(t))).collect(),
            minor: axis.minor.clone(),
            position: Box::new(move |v: f64| (v - lo) / (hi - lo)),
            title: axis.title(),
        }
    }
}

/// One colour per variant, distinct for up to eleven (then they repeat; each box is also
/// named under it): Paul Tol's colour-blind-safe "muted" scheme (nine colours), then the blue
/// of his "bright" scheme and the orange of his "light" one.
pub(crate) const VARIANT_COLOURS: [Rgb; 11] = [
    Rgb::hex(0xCC6677),
    Rgb::hex(0x332288),
    Rgb::hex(0xDDCC77),
    Rgb::hex(0x117733),
    Rgb::hex(0x88CCEE),
    Rgb::hex(0x882255),
    Rgb::hex(0x44AA99),
    Rgb::hex(0x999933),
    Rgb::hex(0xAA4499),
    Rgb::hex(0x4477AA),
    Rgb::hex(0xEE8866),
];

/// The vertical distance between the lines under a box.
const LABEL_STEP: f64 = 20.0;
/// The most lines a variant's name wraps onto.
const NAME_LINES: usize = 3;

/// The pieces of the text under a variant's box: how many runs the box holds, its failures
/// and their 95 % Clopper–Pearson interval (`n = 97, 3 / 100 failed (0.6–8.5 %)`).
fn count_pieces(v: &coxswain_studies::sweep::stats::VariantSummary, n: usize) -> Vec<String> {
    // Each piece carries the space before it; the interval may break after its dash.
    let mut pieces = vec![
        format!("n = {n},"),
        format!(" {} / {}", v.failed, v.runs),
        " failed".to_owned(),
    ];
    if let Some(i) = v.failure_interval() {
        pieces.push(format!(" ({}–", percent(i.lo)));
        pieces.push(format!("{} %)", percent(i.hi)));
    }
    pieces
}

/// A variant's name in pieces it may wrap between: after each `-` or `_`.
fn name_pieces(name: &str) -> Vec<String> {
    let mut pieces = vec![String::new()];
    for c in name.chars() {
        pieces.last_mut().expect("one piece").push(c);
        if c == '-' || c == '_' {
            pieces.push(String::new());
        }
    }
    pieces.retain(|p| !p.is_empty());
    pieces
}

/// `pieces` joined by `sep` into as few lines as fit `room` in `style`, at most `max` (the
/// last taking the rest); a line still too wide is shortened with an ellipsis.
fn pack(pieces: &[String], sep: &str, style: &TextStyle, room: f64, max: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for p in pieces {
        let full = lines.len() >= max;
        match lines.last_mut() {
            Some(l) if full || text_width(&format!("{l}{sep}{p}"), style) <= room => {
                l.push_str(sep);
                l.push_str(p);
            }
            _ => lines.push(p.clone()),
        }
    }
    lines
        .iter()
        .map(|l| shorten(l.trim(), style, room))
        .collect()
}

/// The largest scale (down to 0.7) of `style` at which every one of `pieces` fits `room`.
fn scale_to_fit<'a>(pieces: impl Iterator<Item = &'a String>, style: &TextStyle, room: f64) -> f64 {
    let widest = pieces
        .map(|p| text_width(p.trim(), style))
        .fold(0.0, f64::max);
    if widest <= room {
        1.0
    } else {
        (room / widest).max(0.7)
    }
}

/// The lines under the variants' boxes, in `slot` units of width: each name (wrapped), then
/// its count and failures (wrapped), and the two font sizes, the same for every variant (the
/// largest, down to 0.7 of the plot's own, at which no piece needs shortening).
type Labels = (Vec<(Vec<String>, Vec<String>)>, f64, f64);

fn labels(s: &Summary, k: usize, slot: f64) -> Labels {
    let room = slot - 8.0;
    let pieces: Vec<(Vec<String>, Vec<String>)> = s
        .variants
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let mut names = name_pieces(&v.name);
            if i == s.baseline && s.variants.len() > 1 {
                names.push(" (baseline)".to_owned());
            }
            (names, count_pieces(v, v.stats[k].map_or(0, |st| st.n)))
        })
        .collect();
    let plain = |size: f64| TextStyle::new(size, INK).markup(Markup::Plain);
    let name_size =
        NAME_FONT * scale_to_fit(pieces.iter().flat_map(|p| &p.0), &plain(NAME_FONT), room);
    let count_size =
        COUNT_FONT * scale_to_fit(pieces.iter().flat_map(|p| &p.1), &plain(COUNT_FONT), room);
    let lines = pieces
        .iter()
        .map(|(names, counts)| {
            (
                pack(names, "", &plain(name_size), room, NAME_LINES),
                pack(counts, "", &plain(count_size), room, 5),
            )
        })
        .collect();
    (lines, name_size, count_size)
}

/// The width (drawing units) the plots of `s` take by default: one column (3.5 in) if every
/// variant's name and count fit in it, else two (7 in).
fn default_width(s: &Summary) -> FigureWidth {
    let name = TextStyle::new(NAME_FONT, INK).markup(Markup::Plain);
    let count = TextStyle::new(COUNT_FONT, INK).markup(Markup::Plain);
    let slot = s
        .variants
        .iter()
        .map(|v| {
            let n = v.runs.saturating_sub(v.failed);
            // The count on one line, its interval on the next.
            let pieces = count_pieces(v, n);
            let (count_line, interval) = pieces.split_at(pieces.len().min(3));
            text_width(&v.name, &name)
                .max(text_width(&count_line.concat(), &count))
                .max(text_width(interval.concat().trim(), &count))
        })
        .fold(0.0, f64::max)
        + 16.0;
    // The widest tick labels of a value axis are about 60 units.
    let needed = LEFT_MIN + 60.0 + RIGHT + slot * s.variants.len() as f64;
    let single = FigureWidth::SINGLE_COLUMN;
    if needed <= f64::from(single.px()) * UNITS_PER_PX {
        single
    } else {
        FigureWidth::DOUBLE_COLUMN
    }
}

/// The plot of `metric`: (title, caption, SVG), or `None` if no variant has a value.
fn box_plot(metric: &str, s: &Summary, width: FigureWidth) -> Option<(String, String, String)> {
    let (title, caption, scene) = box_scene(metric, s, width)?;
    let svg = scene.finish(&title, &caption);
    Some((title, caption, svg))
}

/// The plot of `metric` drawn into a scene: (title, caption, scene).
fn box_scene(metric: &str, s: &Summary, width: FigureWidth) -> Option<(String, String, Scene)> {
    let k = metric_index(metric);
    let (_, unit, label) = metric_info_at(k);
    let all: Vec<Stats> = s.variants.iter().filter_map(|v| v.stats[k]).collect();
    if all.is_empty() {
        return None;
    }
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), st| {
            (a.min(st.min), b.max(st.max))
        });
    let log = lo > 0.0 && hi / lo > 30.0;
    let axis = value_axis(lo, hi, log, &format!("{label} [{unit}]"));
    let title = format!("{label} by variant");
    let completed: usize = all.iter().map(|st| st.n).sum();
    let runs: usize = s.variants.iter().map(|v| v.runs).sum();
    let caption = format!(
        "{completed} of {runs} runs, completed with the metric defined, over {} variants. Box: \
         25th–75th percentile; thick line: median; whiskers: 5th and 95th percentiles; dots: the \
         runs beyond them. Under each box: its runs, its variant's failures and their exact 95 % \
         (Clopper–Pearson) interval.{}",
        s.variants.len(),
        if log {
            format!(
                " Logarithmic axis: the values span a factor of {}.",
                fmt_num(Some(hi / lo))
            )
        } else {
            String::new()
        }
    );

    let tick = TextStyle::new(TICK_FONT, INK).markup(Markup::Plain);
    let widest = axis
        .ticks
        .iter()
        .map(|(_, l)| text_width(l, &tick))
        .fold(0.0, f64::max);
    let px = (
        width.px(),
        2 * (f64::from(H) / UNITS_PER_PX / 2.0).round() as u32,
    );
    let w = (f64::from(px.0) * UNITS_PER_PX).round();
    let (left, right, top) = ((widest + 44.0).max(LEFT_MIN), RIGHT, 48.0);
    let pw = w - left - right;
    let slot = pw / s.variants.len() as f64;
    // The lines under the boxes: two (a name, a count) in the plot's own height, and the
    // plot grows by a line's step for each line more that a wrapped label needs.
    let (labels, name_size, count_size) = labels(s, k, slot);
    let lines = labels
        .iter()
        .map(|(a, b)| a.len() + b.len())
        .max()
        .unwrap_or(2)
        .max(2);
    let extra = LABEL_STEP * (lines - 2) as f64;
    let px = (px.0, px.1 + 2 * (extra / UNITS_PER_PX / 2.0).ceil() as u32);
    let h = (f64::from(px.1) * UNITS_PER_PX).round();
    let bottom = 84.0 + (h - f64::from(H)).max(0.0);
    let ph = h - top - bottom;
    let y = |v: f64| top + ph * (1.0 - (axis.position)(v));
    let crisp = |v: f64| v.floor() + 0.5;
    let mut scene = Scene::scaled(w as u32, h as u32, px, &format!("{metric}-"));
    // The title shrinks, or is shortened, where the plot is too narrow for it.
    let heading = TextStyle::new(TITLE_FONT, INK).anchor(Anchor::Middle);
    title_line(&mut scene, &title, &heading, w);
    // Only the ticks whose labels have room (at least one label height apart).
    let tick_h = cap_height(TICK_FONT);
    let ticks: Vec<&(f64, String)> = {
        let mut kept: Vec<&(f64, String)> = Vec::new();
        for t in axis.ticks.iter().rev() {
            if kept.last().is_none_or(|k| y(t.0) - y(k.0) >= tick_h + 6.0) {
                kept.push(t);
            }
        }
        kept
    };
    let light = Stroke::solid(GRID_LIGHT, 1.0);
    for &t in &axis.minor {
        let yy = crisp(y(t));
        if yy > top && yy < top + ph {
            scene.line(left, yy, left + pw, yy, &light);
        }
    }
    let grid = Stroke::solid(GRID, 1.0);
    let ink = Stroke::solid(INK, 1.0);
    for (t, text) in ticks {
        let yy = crisp(y(*t));
        scene.line(left, yy, left + pw, yy, &grid);
        scene.line(left - 5.0, yy, left, yy, &ink);
        scene.text(
            left - 8.0,
            yy + cap_height(TICK_FONT) / 2.0,
            text,
            &tick.anchor(Anchor::End),
        );
    }
    let axis_title = fit(
        &axis.title,
        &TextStyle::new(AXIS_FONT, INK).anchor(Anchor::Middle),
        ph,
        1,
        0.7,
    );
    scene.text(
        6.0 + 0.76 * axis_title.style.size,
        top + ph / 2.0,
        &axis_title.lines[0],
        &axis_title.style.rotate(-90.0),
    );
    scene.line(crisp(left), top, crisp(left), top + ph, &ink);
    scene.line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);
    let name = TextStyle::new(name_size, INK)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    let count = TextStyle::new(count_size, MUTED)
        .anchor(Anchor::Middle)
        .markup(Markup::Plain);
    for ((i, v), (names, counts)) in s.variants.iter().enumerate().zip(&labels) {
        let c = VARIANT_COLOURS[i % VARIANT_COLOURS.len()];
        let cx = left + slot * (i as f64 + 0.5);
        let hw = (slot * 0.3).min(60.0);
        // The name (wrapped after `-` and `_`), then the count and the failures with their
        // interval (wrapped between words), a line each.
        let mut yy = top + ph + 24.0;
        for line in names {
            scene.text(cx, yy, line, &name);
            yy += LABEL_STEP;
        }
        for line in counts {
            scene.text(cx, yy, line, &count);
            yy += LABEL_STEP;
        }
        let Some(st) = v.stats[k] else { continue };
        scene.begin_group("box");
        for (a, b) in [(st.p5, st.q1), (st.q3, st.p95)] {
            scene.line(crisp(cx), y(a), crisp(cx), y(b), &ink);
        }
        for p in [st.p5, st.p95] {
            scene.line(cx - hw / 2.0, crisp(y(p)), cx + hw / 2.0, crisp(y(p)), &ink);
        }
        scene.rect_with_opacity(
            cx - hw,
            y(st.q3),
            2.0 * hw,
            (y(st.q1) - y(st.q3)).max(0.5),
            Some(c),
            0.45,
            Some(&Stroke::solid(c, 1.0)),
        );
        scene.line(
            cx - hw,
            y(st.median),
            cx + hw,
            y(st.median),
            &Stroke::solid(INK, 3.0),
        );
        // One dot per quarter pixel: more would draw over each other (and a dot per run
        // would grow the plot with the sweep).
        let mut drawn = std::collections::HashSet::new();
        for &x in &v.beyond[k] {
            let yy = y(x);
            if drawn.insert((yy * 4.0).round() as i64) {
                scene.circle(cx, yy, 2.5, c);
            }
        }
        scene.end_group();
    }
    let key = fit(
        "box: quartiles · line: median · whiskers: 5th–95th percentile",
        &count,
        w - 16.0,
        1,
        0.8,
    );
    scene.text(w / 2.0, h - 10.0, &key.lines[0], &key.style);
    Some((title, caption, scene))
}

/// Draws the box plot of every main metric that has values into `dir` (created if missing) as
/// `<metric>.svg`, `<metric>.png` and `<metric>.pdf`, each written atomically, `width` wide
/// (`None`: 3.5 in, or 7 in if the variants' names need it).
pub fn render_all(dir: &Path, s: &Summary, width: Option<FigureWidth>) -> Result<Vec<PlotInfo>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let width = width.unwrap_or_else(|| default_width(s));
    let mut out = Vec::new();
    for metric in MAIN_METRICS {
        let Some((title, caption, svg)) = box_plot(metric, s, width) else {
            continue;
        };
        out.push(PlotInfo::write(dir, metric, title, caption, svg, width)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use coxswain_studies::sweep::stats::VariantSummary;

    fn summary(values: &[&[f64]]) -> Summary {
        summary_of("iae_z_e", values)
    }

    /// A summary of the metric `key` only: one variant per list of `values`.
    fn summary_of(key: &str, values: &[&[f64]]) -> Summary {
        let k = metric_index(key);
        let variants = values
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let mut stats = vec![None; coxswain::metrics::METRICS.len()];
                let mut beyond = vec![Vec::new(); coxswain::metrics::METRICS.len()];
                stats[k] = Stats::of(v);
                if let Some(st) = stats[k] {
                    beyond[k] = v
                        .iter()
                        .copied()
                        .filter(|&x| x < st.p5 || x > st.p95)
                        .collect();
                }
                VariantSummary {
                    name: format!("variant_{i}"),
                    runs: v.len() + 1,
                    failed: 1,
                    failed_runs: vec![v.len()],
                    by_kind: Default::default(),
                    stats,
                    beyond,
                    ranked: vec![None; coxswain::metrics::METRICS.len()],
                    per_seed: vec![(v.len() + 1, 1)],
                }
            })
            .collect();
        Summary {
            variants,
            pairs: Vec::new(),
            failure_tests: Vec::new(),
            baseline: 0,
            all_pairs: false,
            seeds: vec![1],
            factors: Vec::new(),
            vary: Vec::new(),
        }
    }

    #[test]
    fn value_axes_label_their_ticks_one_way() {
        // Logarithmic: decades only, as powers of ten, the unit as it is.
        let log = value_axis(0.002, 0.3, true, "steady-state max |z_e| [m]");
        let labels: Vec<&str> = log.ticks.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(labels, ["10⁻³", "10⁻²", "10⁻¹", "10⁰"]);
        assert_eq!(log.title, "steady-state max |z_e| [m], log scale");
        // Linear: plain decimals, the unit scaled (1.8e5–3e5 N is 180–300 kN).
        let lin = value_axis(1.8e5, 3.0e5, false, "max |τ_u| [N]");
        assert_eq!(lin.title, "max |τ_u| [kN]");
        assert!(
            lin.ticks.iter().any(|(v, l)| *v == 2.0e5 && l == "200"),
            "{:?}",
            lin.ticks
        );
        assert!(
            lin.ticks
                .iter()
                .all(|(_, l)| l.chars().all(|c| c.is_ascii_digit() || c == '.'))
        );
    }

    #[test]
    fn a_box_plot_names_its_metric_and_unit_and_says_more_than_its_title() {
        let dir = tempfile::tempdir().unwrap();
        let s = summary(&[&[1.0, 2.0, 3.0, 4.0, 50.0], &[100.0, 200.0, 300.0]]);
        let plots = render_all(dir.path(), &s, None).unwrap();
        assert_eq!(plots.len(), 1, "only iae_z_e has values");
        let p = &plots[0];
        assert_eq!(p.metric, "iae_z_e");
        assert_eq!(p.title, "IAE of z_e by variant");
        assert!(p.caption.contains("8 of 10 runs") && p.caption.contains("Logarithmic"));
        assert!(!p.caption.contains(&p.title));
        for path in [&p.svg_path, &p.png_path, &p.pdf_path] {
            assert!(path.is_file(), "{}", path.display());
        }
        assert_eq!(std::fs::read_to_string(&p.svg_path).unwrap(), p.svg);
        let doc = roxmltree::Document::parse(&p.svg).unwrap();
        let texts: Vec<String> = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|t| {
                t.children()
                    .map(|c| match c.has_tag_name("tspan") {
                        true => format!("_{}", c.text().unwrap_or("")),
                        false => c.text().unwrap_or("").to_owned(),
                    })
                    .collect()
            })
            .collect();
        // The value axis names the metric and its unit; the variants keep their underscores.
        assert!(
            texts.contains(&"IAE of z_e [m·s], log scale".to_owned()),
            "{texts:?}"
        );
        assert!(texts.contains(&"variant_1".to_owned()), "{texts:?}");
        let again = crate::figures::rasterize(&p.svg).unwrap();
        // Two short variant names fit one column: 3.5 in at 96 px to the inch, 336 px wide;
        // 306 px high with a line under each box for the name and one for the count, and 14 px
        // more (a 20-unit line at 1.5 units per pixel, rounded up to an even count) for the
        // failures' interval on a line of its own. The PNG has two pixels per CSS pixel.
        assert_eq!((again.width, again.height), (672, 640));
    }

    #[test]
    fn box_plots_lay_out_at_every_paper_width() {
        // Two variants, and nine with long names (wider than a slot at 3.5 in).
        let few = summary(&[&[1.0, 2.0, 3.0, 4.0, 50.0], &[100.0, 200.0, 300.0]]);
        let row: &[f64] = &[1.0, 2.0, 3.0, 40.0];
        let mut many = summary(&[row; 9]);
        for (i, v) in many.variants.iter_mut().enumerate() {
            v.name = format!("ft-ordcl-with-observer-gain-{i}");
        }
        let linear = summary(&[&[1.0e5, 1.5e5, 2.0e5], &[1.2e5, 1.9e5]]);
        for s in [&few, &many, &linear] {
            for width in crate::figures::layout_tests::widths() {
                let width = width.unwrap_or_else(|| default_width(s));
                let (_, _, scene) = box_scene("iae_z_e", s, width).unwrap();
                crate::figures::layout_tests::check_scene(
                    &scene,
                    &format!("{} variants at {width}", s.variants.len()),
                );
            }
        }
    }

    #[test]
    fn eleven_variants_read_at_every_paper_width() {
        // The realistic study's eleven variants, with failures (so every count line has an
        // interval): no text outside its place or over another at any width, and, at the
        // default width and from 7 in, every name and interval whole (wrapped, never cut
        // short); a distinct colour each. (At 3.5 in and below a slot is under 30 units:
        // the labels are shortened there, the tables name every variant.)
        let names = [
            "ft-ordcl",
            "ft-nn",
            "pid",
            "ft-ordcl-aw",
            "pid-aw",
            "ft-ordcl-ekf",
            "pid-ekf",
            "ft-ordcl-aw-ekf",
            "pid-aw-ekf",
            "mpc",
            "mpc-ekf",
        ];
        let row: &[f64] = &[1.0, 2.0, 3.0, 40.0, 5.0, 6.0];
        let mut s = summary(&[row; 11]);
        for (i, (v, name)) in s.variants.iter_mut().zip(names).enumerate() {
            v.name = name.to_owned();
            v.runs = 50;
            v.failed = i % 4;
        }
        for width in crate::figures::layout_tests::widths() {
            let width = width.unwrap_or_else(|| default_width(&s));
            let (_, _, scene) = box_scene("iae_z_e", &s, width).unwrap();
            crate::figures::layout_tests::check_scene(&scene, &format!("11 variants at {width}"));
            if width.px() < FigureWidth::DOUBLE_COLUMN.px() {
                continue;
            }
            let texts: Vec<String> = scene.text_boxes().iter().map(|b| b.text.clone()).collect();
            assert!(texts.iter().all(|t| !t.contains('…')), "{width}: {texts:?}");
            // Each name reads whole once its wrapped lines are joined, in order.
            let joined = texts.concat();
            for name in names {
                assert!(joined.contains(name), "{name} at {width}: {texts:?}");
            }
            // The failures' interval of the variant with 3 of 50 failed (1.3–16.5 %), whole
            // once its lines (it may break after its dash) are joined.
            let ci = coxswain_studies::statistics::clopper_pearson(3, 50).unwrap();
            let interval = format!("({}–{} %)", percent(ci.lo), percent(ci.hi));
            assert!(joined.contains(&interval), "{interval}: {texts:?}");
        }
        for (i, a) in VARIANT_COLOURS.iter().enumerate() {
            assert!(!VARIANT_COLOURS[i + 1..].contains(a), "colour {i} repeats");
        }
    }

    #[test]
    fn every_metrics_box_plot_lays_out_at_every_paper_width() {
        // Each metric's own title and unit on the value axis (the longest, such as the RMS
        // estimation errors after the transient, at 2 in), for the three variants of the
        // sea and ablation sweeps, on a linear axis (values within a factor of 3) and a
        // logarithmic one (four decades).
        for def in coxswain::metrics::METRICS {
            let linear: [&[f64]; 3] = [&[1.0, 1.5, 2.0, 2.5], &[1.2, 1.9, 2.2], &[2.0, 2.9]];
            let log: [&[f64]; 3] = [&[1e-3, 1e-2, 2e-2], &[0.1, 0.3, 1.0], &[1.0, 5.0, 10.0]];
            for values in [linear, log] {
                let mut s = summary_of(def.key, &values);
                for (v, name) in s.variants.iter_mut().zip(["ft-ordcl", "ft-nn", "pid"]) {
                    v.name = name.to_owned();
                }
                for width in crate::figures::layout_tests::widths() {
                    let width = width.unwrap_or_else(|| default_width(&s));
                    let (_, _, scene) = box_scene(def.key, &s, width).unwrap();
                    crate::figures::layout_tests::check_scene(
                        &scene,
                        &format!("{} at {width}", def.key),
                    );
                }
            }
        }
    }
}

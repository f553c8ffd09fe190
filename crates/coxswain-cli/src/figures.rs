//! The figures of `coxswain reproduce`: per case, the paper's six figures (paths, tracking errors,
//! D_u, D_r, weight norms, control inputs; SPEC §10) and one body-velocity figure, FT-ORDCL and
//! FT-NN on the same axes.
//!
//! Every figure is described once as data (panels, series already decimated, decorations) and then
//! drawn twice from that description: into a PNG through plotters' bitmap backend, and into an SVG
//! through `SvgBackend`, a small plotters backend of this module that writes the text as glyph
//! outlines of the embedded DejaVu Sans, placed exactly where the bitmap backend puts its pixels.
//! So the two files look the same, and neither rendering nor viewing needs a system font.
//!
//! Long series (30,001 rows per run) are reduced before drawing: time series keep, per pixel
//! column, the first, last, smallest and largest sample (which draws the same picture as all of
//! them); paths keep the points at least about a pixel apart. Non-finite samples are never drawn:
//! a series is cut into separate pieces around them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, GlyphId, OutlineCurve, ScaleFont};
use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use rayon::prelude::*;

use crate::trace::Trace;

/// The embedded font, DejaVu Sans 2.37 (license: `assets/DejaVuSans-LICENSE.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The font family name the figures ask plotters for; registered to [`DEJAVU_SANS`].
/// The plotters font family under which the embedded font is registered.
pub(crate) const FAMILY: &str = "sans-serif";

/// One figure written by [`render_case`].
#[derive(Debug, Clone, PartialEq)]
pub struct FigureInfo {
    /// The figure's number (1–12 as in the paper, 13 and 14 for the body velocities).
    pub number: u32,
    /// The file stem, e.g. `fig01-case1-paths`; the files are `<stem>.svg` and `<stem>.png`.
    pub stem: String,
    /// A one-line title (the image itself shows it prefixed with `Fig. <number>`).
    pub title: String,
    /// What the figure shows and what to look for in it.
    pub caption: String,
    /// The SVG file.
    pub svg_path: PathBuf,
    /// The PNG file (same picture as the SVG).
    pub png_path: PathBuf,
}

/// Renders the figures of one case: the paper's six (first_number..first_number+5: paths, errors,
/// D_u, D_r, weights, inputs) plus the body-velocity figure (number `velocity_number`).
///
/// `ordcl` and `nn` are the FT-ORDCL and FT-NN runs of the case. Each figure is written as
/// `<stem>.svg` and `<stem>.png` into `figures_dir` (created if missing), with the stems
/// `fig{NN}-case{case}-{paths,errors,D_u,D_r,weights,inputs,velocities}`. The figures are drawn in
/// parallel; the result lists them in the order above.
pub fn render_case(
    case: u32,
    ordcl: &Trace,
    nn: &Trace,
    figures_dir: &Path,
    first_number: u32,
    velocity_number: u32,
) -> Result<Vec<FigureInfo>> {
    std::fs::create_dir_all(figures_dir)
        .with_context(|| format!("creating the figures folder {}", figures_dir.display()))?;
    register_fonts()?;
    let data = CaseData::new(case, ordcl, nn);
    let kinds = [
        (Kind::Paths, first_number),
        (Kind::Errors, first_number + 1),
        (Kind::Du, first_number + 2),
        (Kind::Dr, first_number + 3),
        (Kind::Weights, first_number + 4),
        (Kind::Inputs, first_number + 5),
        (Kind::Velocities, velocity_number),
    ];
    kinds
        .par_iter()
        .map(|&(kind, number)| {
            let figure = build_figure(kind, number, &data);
            let svg_path = figures_dir.join(format!("{}.svg", figure.stem));
            let png_path = figures_dir.join(format!("{}.png", figure.stem));
            render_png(&figure, &png_path)
                .with_context(|| format!("drawing {}", png_path.display()))?;
            render_svg(&figure, &svg_path)
                .with_context(|| format!("drawing {}", svg_path.display()))?;
            Ok(FigureInfo {
                number,
                stem: figure.stem,
                title: figure.title,
                caption: figure.caption,
                svg_path,
                png_path,
            })
        })
        .collect()
}

// ------------------------------------------------------------------------------------------------
// Fonts

fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| {
        FontRef::try_from_slice(DEJAVU_SANS).expect("the embedded DejaVu Sans is a valid font")
    })
}

/// Registers the embedded font with plotters (once) under the family name the figures use.
/// The sweep plots use it too.
pub(crate) fn register_fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        [FAMILY, "DejaVu Sans"].iter().all(|name| {
            plotters::style::register_font(name, FontStyle::Normal, DEJAVU_SANS).is_ok()
        })
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!(
            "the embedded DejaVu Sans font could not be registered"
        ))
    }
}

fn stroke(color: RGBColor, width: u32) -> ShapeStyle {
    Color::stroke_width(&color, width)
}

fn text_style(size: u32) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&INK)
}

// ------------------------------------------------------------------------------------------------
// Figure description

const INK: RGBColor = RGBColor(0x11, 0x11, 0x11);
const ORDCL_COLOR: RGBColor = RGBColor(0x00, 0x72, 0xB2);
const NN_COLOR: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
const GRID_BOLD: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
const GRID_LIGHT: RGBColor = RGBColor(0xF1, 0xF1, 0xF1);
const ORDCL_WIDTH: u32 = 2;
const NN_WIDTH: u32 = 3;

const TITLE_FONT: u32 = 26;
const LEGEND_FONT: u32 = 18;
const CAPTION_FONT: u32 = 19;
const TICK_FONT: u32 = 15;
const DESC_FONT: u32 = 17;

const OUTER_MARGIN: u32 = 8;
const LEGEND_HEIGHT: u32 = 32;
const Y_LABEL_AREA: u32 = 96;
const X_LABEL_AREA: u32 = 50;
const PLOT_MARGIN_RIGHT: u32 = 20;
const PLOT_MARGIN_TOP: u32 = 4;
const PLOT_MARGIN_BOTTOM: u32 = 6;

/// The times (s) at which the path figure draws the vessel outlines.
const OUTLINE_TIMES: [f64; 6] = [0.0, 25.0, 50.0, 100.0, 200.0, 300.0];
/// The length of the zoomed window at the end of the run (s).
const ZOOM_WINDOW: f64 = 100.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Paths,
    Errors,
    Du,
    Dr,
    Weights,
    Inputs,
    Velocities,
}

/// The file stems of the figures `coxswain reproduce` writes, in number order (a contract:
/// the unit tests check it against what [`render_case`] writes).
pub const REPRODUCE_STEMS: [&str; 14] = [
    "fig01-case1-paths",
    "fig02-case1-errors",
    "fig03-case1-D_u",
    "fig04-case1-D_r",
    "fig05-case1-weights",
    "fig06-case1-inputs",
    "fig07-case2-paths",
    "fig08-case2-errors",
    "fig09-case2-D_u",
    "fig10-case2-D_r",
    "fig11-case2-weights",
    "fig12-case2-inputs",
    "fig13-case1-velocities",
    "fig14-case2-velocities",
];

/// The pixel size (width, height) of the figure with file stem `stem`, PNG and SVG alike.
pub fn figure_size(stem: &str) -> Option<(u32, u32)> {
    KINDS
        .into_iter()
        .find(|k| stem.ends_with(&format!("-{}", k.slug())))
        .map(Kind::size)
}

const KINDS: [Kind; 7] = [
    Kind::Paths,
    Kind::Errors,
    Kind::Du,
    Kind::Dr,
    Kind::Weights,
    Kind::Inputs,
    Kind::Velocities,
];

impl Kind {
    fn slug(self) -> &'static str {
        match self {
            Kind::Paths => "paths",
            Kind::Errors => "errors",
            Kind::Du => "D_u",
            Kind::Dr => "D_r",
            Kind::Weights => "weights",
            Kind::Inputs => "inputs",
            Kind::Velocities => "velocities",
        }
    }

    /// The picture's size in pixels (the same for the PNG and the SVG).
    fn size(self) -> (u32, u32) {
        match self {
            Kind::Paths => (1200, 800),
            Kind::Velocities => (1200, 1100),
            _ => (1200, 900),
        }
    }
}

/// A figure: title, legend, and a grid of panels.
struct Figure {
    stem: String,
    title: String,
    caption: String,
    heading: String,
    size: (u32, u32),
    legend: Vec<LegendEntry>,
    rows: usize,
    /// Width of each column as a fraction of the figure.
    col_fracs: Vec<f64>,
    /// Row-major.
    panels: Vec<Panel>,
}

#[derive(Clone)]
enum Symbol {
    Line {
        color: RGBColor,
        width: u32,
        dashed: bool,
    },
    Ship(RGBColor),
    Dot,
}

struct LegendEntry {
    label: String,
    symbol: Symbol,
}

#[derive(Clone, Copy)]
enum Scale {
    Linear {
        step: f64,
    },
    /// The panel's values are log10 of the quantity; ticks sit at integer exponents.
    Log,
}

#[derive(Clone)]
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    minor: Vec<f64>,
    label: String,
    scale: Scale,
}

struct Series {
    segments: Vec<Vec<(f64, f64)>>,
    color: RGBColor,
    width: u32,
    dashed: bool,
}

enum Mark {
    Ship {
        x: f64,
        y: f64,
        phi: f64,
        length: f64,
        color: RGBColor,
    },
    Dot {
        x: f64,
        y: f64,
    },
    Label {
        x: f64,
        y: f64,
        text: String,
    },
}

struct Panel {
    caption: String,
    x: Axis,
    y: Axis,
    series: Vec<Series>,
    marks: Vec<Mark>,
    equal_aspect: bool,
}

// ------------------------------------------------------------------------------------------------
// Data preparation

/// One controller's run with its drawing style.
struct Run<'a> {
    trace: &'a Trace,
    color: RGBColor,
    width: u32,
}

struct CaseData<'a> {
    case: u32,
    /// Drawing order: FT-NN first (wider, underneath), then FT-ORDCL on top.
    runs: [Run<'a>; 2],
    t0: f64,
    t1: f64,
}

impl<'a> CaseData<'a> {
    fn new(case: u32, ordcl: &'a Trace, nn: &'a Trace) -> Self {
        let runs = [
            Run {
                trace: nn,
                color: NN_COLOR,
                width: NN_WIDTH,
            },
            Run {
                trace: ordcl,
                color: ORDCL_COLOR,
                width: ORDCL_WIDTH,
            },
        ];
        let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
        for run in &runs {
            for &t in run.trace.col("t") {
                if t.is_finite() {
                    t0 = t0.min(t);
                    t1 = t1.max(t);
                }
            }
        }
        if !(t0.is_finite() && t1.is_finite()) {
            (t0, t1) = (0.0, 1.0);
        } else if t1 <= t0 {
            t1 = t0 + 1.0;
        }
        Self { case, runs, t0, t1 }
    }

    fn ordcl(&self) -> &Run<'a> {
        &self.runs[1]
    }

    fn zoom_window(&self) -> (f64, f64) {
        ((self.t1 - ZOOM_WINDOW).max(self.t0), self.t1)
    }

    fn full_window(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
}

/// Splits (x, y) samples into runs of finite points.
fn finite_segments(xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut segments = Vec::new();
    let mut current = Vec::new();
    for (&x, &y) in xs.iter().zip(ys) {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            segments.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        segments.push(current);
    }
    segments
}

/// Keeps, per column of `columns` equal slices of [x0, x1], the first, last, smallest and largest
/// point (in their original order): drawn at that width, the result looks the same as the input.
/// Points outside [x0, x1] are dropped. The input must be ordered by x.
fn decimate_min_max(points: &[(f64, f64)], x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    let columns = columns.max(1);
    let span = x1 - x0;
    let mut out = Vec::new();
    let mut bucket: Option<(usize, [usize; 4])> = None; // (column, [first, min, max, last])
    let flush = |b: &[usize; 4], out: &mut Vec<(f64, f64)>| {
        let mut idx = *b;
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out.push(points[i]);
                last = i;
            }
        }
    };
    for (i, &(x, y)) in points.iter().enumerate() {
        if x < x0 || x > x1 {
            continue;
        }
        let col = if span > 0.0 {
            (((x - x0) / span * columns as f64) as usize).min(columns - 1)
        } else {
            0
        };
        match &mut bucket {
            Some((c, b)) if *c == col => {
                if y < points[b[1]].1 {
                    b[1] = i;
                }
                if y > points[b[2]].1 {
                    b[2] = i;
                }
                b[3] = i;
            }
            _ => {
                if let Some((_, b)) = &bucket {
                    flush(b, &mut out);
                }
                bucket = Some((col, [i; 4]));
            }
        }
    }
    if let Some((_, b)) = &bucket {
        flush(b, &mut out);
    }
    out
}

/// Keeps the points at least `tolerance` apart (and always the last one).
fn decimate_distance(points: &[(f64, f64)], tolerance: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        match out.last() {
            None => out.push(p),
            Some(&q) => {
                if (p.0 - q.0).hypot(p.1 - q.1) >= tolerance || i + 1 == points.len() {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// The samples of `y` against `t` within `window`, mapped by `map`, as finite pieces.
fn windowed(
    trace: &Trace,
    y: &[f64],
    window: (f64, f64),
    map: impl Fn(f64) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    let t = trace.col("t");
    let ys: Vec<f64> = y.iter().map(|&v| map(v)).collect();
    finite_segments(t, &ys)
        .into_iter()
        .map(|seg| {
            seg.into_iter()
                .filter(|&(t, _)| t >= window.0 && t <= window.1)
                .collect::<Vec<_>>()
        })
        .filter(|seg| !seg.is_empty())
        .collect()
}

fn value_range<'b>(segments: impl IntoIterator<Item = &'b Vec<(f64, f64)>>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for seg in segments {
        for &(_, y) in seg {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// The approximate pixel width of the plotting area of a panel in a column of `frac` of `width`.
fn plot_columns(width: u32, frac: f64) -> usize {
    ((width as f64 * frac) as usize)
        .saturating_sub((Y_LABEL_AREA + PLOT_MARGIN_RIGHT) as usize)
        .max(50)
}

// ------------------------------------------------------------------------------------------------
// Axes and ticks

/// A "nice" step (1, 2 or 5 × 10^k) for about `target` intervals over `span`.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = (span / target).abs();
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = if norm < 1.5 {
        1.0
    } else if norm < 3.0 {
        2.0
    } else if norm < 7.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last.max(first - 1))
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < step * 1e-9 { 0.0 } else { v }
        })
        .collect()
}

impl Axis {
    /// A linear axis over exactly [lo, hi] with about `target` major intervals.
    fn linear(lo: f64, hi: f64, target: f64, label: &str) -> Self {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let step = nice_step(hi - lo, target);
        let minor_step = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        Self {
            lo,
            hi,
            ticks: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor_step),
            label: label.to_owned(),
            scale: Scale::Linear { step },
        }
    }

    /// A linear axis enclosing [lo, hi] with a 5 % margin, ends rounded to minor ticks.
    /// The span is at least 2 % of the largest magnitude (1 if both are zero), so that a nearly
    /// constant signal is drawn flat with short tick labels rather than magnified to noise.
    fn padded(lo: f64, hi: f64, label: &str) -> Self {
        let magnitude = lo.abs().max(hi.abs());
        let min_span = if magnitude > 0.0 {
            magnitude * 0.02
        } else {
            1.0
        };
        let (lo, hi) = if hi - lo >= min_span {
            (lo, hi)
        } else {
            let mid = (lo + hi) / 2.0;
            (mid - min_span / 2.0, mid + min_span / 2.0)
        };
        let pad = (hi - lo) * 0.05;
        let (plo, phi) = (lo - pad, hi + pad);
        let step = nice_step(phi - plo, 6.0);
        let minor = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        let (rlo, rhi) = ((plo / minor).floor() * minor, (phi / minor).ceil() * minor);
        Self::linear(rlo, rhi, 6.0, label)
    }

    /// A log axis over the decades [lo_exp, hi_exp] (values are log10 of the quantity).
    fn log(lo_exp: i32, hi_exp: i32, label: &str) -> Self {
        let hi_exp = hi_exp.max(lo_exp + 1);
        let every = ((hi_exp - lo_exp) as f64 / 7.0).ceil().max(1.0) as i32;
        let ticks = (lo_exp..=hi_exp)
            .filter(|e| (e - lo_exp) % every == 0)
            .map(f64::from)
            .collect();
        let minor = if every == 1 {
            (lo_exp..hi_exp)
                .flat_map(|e| (2..10).map(move |k| e as f64 + (k as f64).log10()))
                .collect()
        } else {
            (lo_exp..=hi_exp).map(f64::from).collect()
        };
        Self {
            lo: lo_exp as f64,
            hi: hi_exp as f64,
            ticks,
            minor,
            label: label.to_owned(),
            scale: Scale::Log,
        }
    }

    /// The tick label of `v`.
    fn format(&self, v: f64) -> String {
        match self.scale {
            Scale::Log => format!("10{}", superscript(&format!("{}", v.round() as i64))),
            Scale::Linear { step } => {
                let max = self.ticks.iter().fold(0f64, |m, t| m.max(t.abs()));
                format_tick(v, step, max)
            }
        }
    }
}

fn mantissa(step: f64) -> f64 {
    (step / 10f64.powf(step.log10().floor())).round()
}

fn superscript(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            '-' => '⁻',
            other => other,
        })
        .collect()
}

/// A tick label: fixed notation with as many decimals as the step needs, or `m×10ᵉ` with one
/// exponent for the whole axis when its largest tick is ≥ 10⁶ or < 10⁻³.
fn format_tick(v: f64, step: f64, max_abs_tick: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".to_owned();
    }
    let step_exp = step.log10().floor() as i32;
    let text = if !(1e-3..1e6).contains(&max_abs_tick) {
        let e = max_abs_tick.log10().floor() as i32;
        let decimals = (e - step_exp).max(0) as usize;
        let m = v / 10f64.powi(e);
        format!("{m:.decimals$}×10{}", superscript(&e.to_string()))
    } else {
        let decimals = (-step_exp).max(0) as usize;
        format!("{v:.decimals$}")
    };
    text.replace('-', "−")
}

/// A plotters coordinate for an [`Axis`]: linear over [lo, hi], with the axis' own ticks (bold
/// grid lines and labels) and minor ticks (light grid lines).
struct AxisCoord {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    minor: Vec<f64>,
}

impl From<&Axis> for AxisCoord {
    fn from(a: &Axis) -> Self {
        Self {
            lo: a.lo,
            hi: a.hi,
            ticks: a.ticks.clone(),
            minor: a.minor.clone(),
        }
    }
}

impl Ranged for AxisCoord {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.hi - self.lo;
        let frac = if span > 0.0 {
            (value - self.lo) / span
        } else {
            0.5
        };
        let frac = if frac.is_finite() {
            frac.clamp(-1.0, 2.0)
        } else {
            0.5
        };
        limit.0 + ((limit.1 - limit.0) as f64 * frac).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Widens the smaller span of a data box so that one unit is as long on both axes.
fn equalize(x: &Axis, y: &Axis, plot: (u32, u32)) -> (Axis, Axis) {
    let (pw, ph) = (plot.0.max(1) as f64, plot.1.max(1) as f64);
    let scale = ((x.hi - x.lo) / pw).max((y.hi - y.lo) / ph);
    let (cx, cy) = ((x.lo + x.hi) / 2.0, (y.lo + y.hi) / 2.0);
    let (hx, hy) = (scale * pw / 2.0, scale * ph / 2.0);
    let target = 6.0 * (hx.max(hy) / hx.min(hy)).min(2.5);
    let step = nice_step(2.0 * hx.max(hy), target);
    let make = |lo: f64, hi: f64, label: &str| {
        let minor = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        Axis {
            lo,
            hi,
            ticks: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor),
            label: label.to_owned(),
            scale: Scale::Linear { step },
        }
    };
    (
        make(cx - hx, cx + hx, &x.label),
        make(cy - hy, cy + hy, &y.label),
    )
}

// ------------------------------------------------------------------------------------------------
// The figures

fn legend_runs(extra: Option<LegendEntry>) -> Vec<LegendEntry> {
    let mut v = vec![
        LegendEntry {
            label: "FT-ORDCL".to_owned(),
            symbol: Symbol::Line {
                color: ORDCL_COLOR,
                width: ORDCL_WIDTH,
                dashed: false,
            },
        },
        LegendEntry {
            label: "FT-NN".to_owned(),
            symbol: Symbol::Line {
                color: NN_COLOR,
                width: NN_WIDTH,
                dashed: false,
            },
        },
    ];
    v.extend(extra);
    v
}

fn dashed_black(label: &str) -> LegendEntry {
    LegendEntry {
        label: label.to_owned(),
        symbol: Symbol::Line {
            color: INK,
            width: 1,
            dashed: true,
        },
    }
}

/// A panel of one column against time over `window`, both runs, linear scale.
fn time_panel(
    data: &CaseData<'_>,
    column: &str,
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> Panel {
    let series: Vec<Series> = data
        .runs
        .iter()
        .map(|run| Series {
            segments: windowed(run.trace, run.trace.col(column), window, |v| v)
                .iter()
                .map(|s| decimate_min_max(s, window.0, window.1, columns))
                .collect(),
            color: run.color,
            width: run.width,
            dashed: false,
        })
        .collect();
    let (lo, hi) = value_range(series.iter().flat_map(|s| &s.segments)).unwrap_or((0.0, 1.0));
    Panel {
        caption,
        x: Axis::linear(window.0, window.1, 6.0, "t [s]"),
        y: Axis::padded(lo, hi, y_label),
        series,
        marks: Vec::new(),
        equal_aspect: false,
    }
}

/// A panel of log10 |values| against time over `window`, both runs. `values(run)` gives the
/// quantity per sample. The lower end is the 2nd percentile of the values (at most 10⁶ below the
/// top); smaller values (e.g. zero crossings) are drawn on the lower edge.
fn log_panel(
    data: &CaseData<'_>,
    values: impl Fn(&Trace) -> Vec<f64>,
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> Panel {
    let raw: Vec<Vec<Vec<(f64, f64)>>> = data
        .runs
        .iter()
        .map(|run| windowed(run.trace, &values(run.trace), window, f64::abs))
        .collect();
    let mut positive: Vec<f64> = raw
        .iter()
        .flatten()
        .flatten()
        .map(|&(_, y)| y)
        .filter(|&y| y > 0.0)
        .collect();
    positive.sort_unstable_by(f64::total_cmp);
    let (lo_exp, hi_exp) = if let (Some(&top), false) = (positive.last(), positive.is_empty()) {
        let p2 = positive[positive.len() / 50];
        let hi_exp = top.log10().ceil() as i32;
        let lo_exp = (p2.log10().floor() as i32).max(hi_exp - 6).min(hi_exp - 1);
        (lo_exp, hi_exp)
    } else {
        (-3, 0)
    };
    let floor = lo_exp as f64;
    let series = data
        .runs
        .iter()
        .zip(raw)
        .map(|(run, segments)| Series {
            segments: segments
                .iter()
                .map(|seg| {
                    let logged: Vec<(f64, f64)> = seg
                        .iter()
                        .map(|&(t, y)| {
                            let l = if y > 0.0 { y.log10() } else { floor };
                            (t, l.clamp(floor, hi_exp as f64))
                        })
                        .collect();
                    decimate_min_max(&logged, window.0, window.1, columns)
                })
                .collect(),
            color: run.color,
            width: run.width,
            dashed: false,
        })
        .collect();
    Panel {
        caption,
        x: Axis::linear(window.0, window.1, 6.0, "t [s]"),
        y: Axis::log(lo_exp, hi_exp, y_label),
        series,
        marks: Vec::new(),
        equal_aspect: false,
    }
}

fn zoom_caption(letter: char, what: &str, window: (f64, f64)) -> String {
    format!(
        "({letter}) {what}, last {:.0} s (t = {:.0}–{:.0} s)",
        window.1 - window.0,
        window.0,
        window.1
    )
}

fn build_figure(kind: Kind, number: u32, data: &CaseData<'_>) -> Figure {
    let case = data.case;
    let size = kind.size();
    let full = data.full_window();
    let zoom = data.zoom_window();
    let wide = plot_columns(size.0, 1.0);
    let left = plot_columns(size.0, 0.58);
    let right = plot_columns(size.0, 0.42);
    let two_cols = vec![0.58, 0.42];
    let (title, caption, legend, rows, col_fracs, panels) = match kind {
        Kind::Paths => {
            let (panel, ship_length) = paths_panel(data);
            (
                format!("Case {case}: desired and actual paths in the x–y plane"),
                format!(
                    "The desired path (dashed: the circle x_d = 200 sin 0.02t, y_d = 200 cos 0.02t, \
                     travelled clockwise) and the paths of FT-ORDCL and FT-NN from the same initial \
                     state, on axes of equal scale. Vessel outlines ({ship_length:.0} m long, not to \
                     scale, bow pointed) show position and heading φ at t = 0, 25, 50, 100, 200 and \
                     300 s (FT-ORDCL's drawn over FT-NN's); the black dots mark the desired point at those instants. Look for: both \
                     paths converge onto the circle within the first tens of seconds; in steady state \
                     the vessel sails astern (its bow points against the direction of travel) with the \
                     desired point about z0 = 10 m behind it on its centre line (SPEC §11), which is \
                     what the published equations do."
                ),
                legend_runs(Some(dashed_black("desired path"))).into_iter().chain([
                    LegendEntry {
                        label: "vessel outline".to_owned(),
                        symbol: Symbol::Ship(ORDCL_COLOR),
                    },
                    LegendEntry {
                        label: "desired point".to_owned(),
                        symbol: Symbol::Dot,
                    },
                ]).collect(),
                1,
                vec![1.0],
                vec![panel],
            )
        }
        Kind::Errors => (
            format!("Case {case}: tracking errors z_e and θ_e"),
            "Left: the distance error z_e = z_s − z0 and the angle error θ_e over the whole run, \
             showing the transient from the initial state. Right: |z_e| and |θ_e| over the last \
             100 s on a logarithmic scale, so that the steady state of both controllers is readable \
             although the curves overlap at full scale (dips to the lower edge are zero crossings). \
             Look for: both errors converge for both schemes; FT-ORDCL converges faster, and its \
             steady-state |z_e| should be roughly two orders of magnitude below FT-NN's (SPEC §11)."
                .to_owned(),
            legend_runs(None),
            2,
            two_cols,
            vec![
                time_panel(data, "z_e", full, left, "(a) z_e, whole run".into(), "z_e [m]"),
                log_panel(
                    data,
                    |t| t.col("z_e").to_vec(),
                    zoom,
                    right,
                    zoom_caption('b', "|z_e|, log scale", zoom),
                    "|z_e| [m]",
                ),
                time_panel(data, "theta_e", full, left, "(c) θ_e, whole run".into(), "θ_e [rad]"),
                log_panel(
                    data,
                    |t| t.col("theta_e").to_vec(),
                    zoom,
                    right,
                    zoom_caption('d', "|θ_e|, log scale", zoom),
                    "|θ_e| [rad]",
                ),
            ],
        ),
        Kind::Du | Kind::Dr => {
            let (d, d_hat, unit, channel) = if kind == Kind::Du {
                ("D_u", "D_u_hat", "N", "surge")
            } else {
                ("D_r", "D_r_hat", "N·m", "yaw")
            };
            let mut top = time_panel(
                data,
                d_hat,
                full,
                wide,
                format!("(a) {d} (dashed: true value, FT-ORDCL run) and the estimates {d_hat} of both schemes"),
                &format!("{d} [{unit}]"),
            );
            // The true D of the FT-ORDCL run, dashed black on top of the estimates.
            let ordcl = data.ordcl();
            let truth: Vec<Vec<(f64, f64)>> =
                windowed(ordcl.trace, ordcl.trace.col(d), full, |v| v)
                    .iter()
                    .map(|s| decimate_min_max(s, full.0, full.1, wide))
                    .collect();
            let all: Vec<&Vec<(f64, f64)>> = top
                .series
                .iter()
                .flat_map(|s| &s.segments)
                .chain(&truth)
                .collect();
            let (lo, hi) = value_range(all).unwrap_or((0.0, 1.0));
            top.y = Axis::padded(lo, hi, &format!("{d} [{unit}]"));
            top.series.push(Series {
                segments: truth,
                color: INK,
                width: 1,
                dashed: true,
            });
            let d_owned = d.to_owned();
            let d_hat_owned = d_hat.to_owned();
            let bottom = log_panel(
                data,
                move |t| {
                    t.col(&d_owned)
                        .iter()
                        .zip(t.col(&d_hat_owned))
                        .map(|(a, b)| a - b)
                        .collect()
                },
                zoom,
                wide,
                zoom_caption('b', &format!("estimation error |{d} − {d_hat}|, log scale"), zoom),
                &format!("|{d} − {d_hat}| [{unit}]"),
            );
            (
                format!("Case {case}: lumped {channel} uncertainty {d} and its estimates"),
                format!(
                    "Top: the lumped {channel} uncertainty {d} (dashed black: its true value in the \
                     FT-ORDCL run; the FT-NN run's is nearly the same) and each scheme's estimate \
                     {d_hat} = Ŵᵀ Φ + d̂ (network plus disturbance observer) over the whole run. \
                     Bottom: the estimation error |{d} − {d_hat}| over the last 100 s on a \
                     logarithmic scale. Look for: both estimates follow {d} after the transient; \
                     FT-ORDCL's estimation error should be much smaller than FT-NN's (for D_u roughly \
                     two orders of magnitude, SPEC §11), the effect of the recorded-data term."
                ),
                legend_runs(Some(dashed_black(&format!("true {d}")))),
                2,
                vec![1.0],
                vec![top, bottom],
            )
        }
        Kind::Weights => (
            format!("Case {case}: norms of the neural-network weights ‖Ŵ_u‖ and ‖Ŵ_r‖"),
            "The Euclidean norms of the weight vectors of the surge and yaw networks over the whole \
             run (both start at zero). Look for: the weights stay bounded for both schemes; with \
             the recorded-data term FT-ORDCL's weights settle to values that explain the recorded \
             data, whereas FT-NN's are driven by the tracking errors alone."
                .to_owned(),
            legend_runs(None),
            2,
            vec![1.0],
            vec![
                time_panel(data, "W_u_norm", full, wide, "(a) ‖Ŵ_u‖, surge network".into(), "‖Ŵ_u‖"),
                time_panel(data, "W_r_norm", full, wide, "(b) ‖Ŵ_r‖, yaw network".into(), "‖Ŵ_r‖"),
            ],
        ),
        Kind::Inputs => (
            format!("Case {case}: control inputs τ_u and τ_r"),
            "Left: the surge force τ_u and the yaw moment τ_r over the whole run, with the \
             transient. Right: the same over the last 100 s, where the two schemes' inputs overlap \
             at full scale. Look for: both inputs stay bounded and are of similar size for the two \
             schemes; they oscillate with the periodic disturbances in steady state."
                .to_owned(),
            legend_runs(None),
            2,
            two_cols,
            vec![
                time_panel(data, "tau_u", full, left, "(a) τ_u, whole run".into(), "τ_u [N]"),
                time_panel(data, "tau_u", zoom, right, zoom_caption('b', "τ_u", zoom), "τ_u [N]"),
                time_panel(data, "tau_r", full, left, "(c) τ_r, whole run".into(), "τ_r [N·m]"),
                time_panel(data, "tau_r", zoom, right, zoom_caption('d', "τ_r", zoom), "τ_r [N·m]"),
            ],
        ),
        Kind::Velocities => (
            format!("Case {case}: body-frame velocities u, v and r"),
            "Surge velocity u, sway velocity v and yaw rate r over the whole run (left) and over \
             the last 100 s (right). Not one of the paper's figures. Look for: u settles near \
             −4 m/s, i.e. the vessel sails astern along the 200 m circle at the desired 4 m/s \
             (SPEC §11), r near ±0.02 rad/s (the circle's turn rate), and the unactuated sway v \
             stays small and bounded."
                .to_owned(),
            legend_runs(None),
            3,
            two_cols,
            vec![
                time_panel(data, "u", full, left, "(a) u, whole run".into(), "u [m/s]"),
                time_panel(data, "u", zoom, right, zoom_caption('b', "u", zoom), "u [m/s]"),
                time_panel(data, "v", full, left, "(c) v, whole run".into(), "v [m/s]"),
                time_panel(data, "v", zoom, right, zoom_caption('d', "v", zoom), "v [m/s]"),
                time_panel(data, "r", full, left, "(e) r, whole run".into(), "r [rad/s]"),
                time_panel(data, "r", zoom, right, zoom_caption('f', "r", zoom), "r [rad/s]"),
            ],
        ),
    };
    let stem = format!("fig{number:02}-case{case}-{}", kind.slug());
    let heading = format!("Fig. {number}  ·  {title}");
    Figure {
        stem,
        title,
        caption,
        heading,
        size,
        legend,
        rows,
        col_fracs,
        panels,
    }
}

/// The index of the sample closest in time to `t`, if `t` lies within the run.
fn index_at(trace: &Trace, t: f64) -> Option<usize> {
    let ts = trace.col("t");
    let (first, last) = (*ts.first()?, *ts.last()?);
    if !(first.is_finite() && last.is_finite()) || t < first - 1e-9 || t > last + 1e-9 {
        return None;
    }
    let i = ts.partition_point(|&s| s < t);
    let candidates = [i.saturating_sub(1), i.min(ts.len() - 1)];
    candidates
        .into_iter()
        .min_by(|&a, &b| (ts[a] - t).abs().total_cmp(&(ts[b] - t).abs()))
}

/// The path panel, and the drawn vessel length (m).
fn paths_panel(data: &CaseData<'_>) -> (Panel, f64) {
    let ordcl = data.ordcl();
    let reference = finite_segments(ordcl.trace.col("x_d"), ordcl.trace.col("y_d"));
    let paths: Vec<Vec<Vec<(f64, f64)>>> = data
        .runs
        .iter()
        .map(|run| finite_segments(run.trace.col("x"), run.trace.col("y")))
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in reference.iter().chain(paths.iter().flatten()).flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-6);
    let tolerance = span / 1500.0;
    // About 35 px long on the drawing: big enough to show the heading.
    let ship_length = (span / 20.0).round().max(1.0);
    let centre = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);

    let mut series: Vec<Series> = data
        .runs
        .iter()
        .zip(&paths)
        .map(|(run, segments)| Series {
            segments: segments
                .iter()
                .map(|s| decimate_distance(s, tolerance))
                .collect(),
            color: run.color,
            width: run.width,
            dashed: false,
        })
        .collect();
    // The reference last, thin, so that it stays visible where the paths lie on it.
    series.push(Series {
        segments: reference
            .iter()
            .map(|s| decimate_distance(s, tolerance))
            .collect(),
        color: INK,
        width: 1,
        dashed: true,
    });

    let mut marks = Vec::new();
    for &t in &OUTLINE_TIMES {
        for run in &data.runs {
            let tr = run.trace;
            if let Some(i) = index_at(tr, t) {
                let (x, y, phi) = (tr.col("x")[i], tr.col("y")[i], tr.col("phi")[i]);
                if x.is_finite() && y.is_finite() && phi.is_finite() {
                    marks.push(Mark::Ship {
                        x,
                        y,
                        phi,
                        length: ship_length,
                        color: run.color,
                    });
                }
            }
        }
        if let Some(i) = index_at(ordcl.trace, t) {
            let (x, y) = (ordcl.trace.col("x_d")[i], ordcl.trace.col("y_d")[i]);
            if x.is_finite() && y.is_finite() {
                marks.push(Mark::Dot { x, y });
                let (dx, dy) = (x - centre.0, y - centre.1);
                let d = dx.hypot(dy);
                let (ux, uy) = if d > span * 1e-3 {
                    (dx / d, dy / d)
                } else {
                    (0.0, 1.0)
                };
                let off = span * 0.075;
                marks.push(Mark::Label {
                    x: x + ux * off,
                    y: y + uy * off,
                    text: format!("t = {t:.0} s"),
                });
            }
        }
    }
    // Room for the labels outside the curves.
    let pad = span * 0.14;
    let panel = Panel {
        caption: String::new(),
        x: Axis::linear(x0 - pad, x1 + pad, 6.0, "x [m]"),
        y: Axis::linear(y0 - pad, y1 + pad, 6.0, "y [m]"),
        series,
        marks,
        equal_aspect: true,
    };
    (panel, ship_length)
}

// ------------------------------------------------------------------------------------------------
// Drawing (generic over the backend, so that the PNG and the SVG are drawn by the same code)

type DrawResult = Result<()>;

fn draw_figure<DB>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let area = root.margin(OUTER_MARGIN, OUTER_MARGIN, OUTER_MARGIN, OUTER_MARGIN);
    let area = area.titled(&fig.heading, text_style(TITLE_FONT))?;
    let (legend_area, grid) = area.split_vertically(LEGEND_HEIGHT);
    draw_legend(&legend_area, &fig.legend)?;

    let rows = grid.split_evenly((fig.rows, 1));
    let (gw, _) = grid.dim_in_pixel();
    let mut panels = fig.panels.iter();
    for row in rows {
        let mut rest = row;
        for (c, frac) in fig.col_fracs.iter().enumerate() {
            let cell = if c + 1 == fig.col_fracs.len() {
                rest.clone()
            } else {
                let (cell, r) = rest.split_horizontally((gw as f64 * frac).round() as i32);
                rest = r;
                cell
            };
            if let Some(panel) = panels.next() {
                draw_panel(&cell, panel)?;
            }
        }
    }
    Ok(())
}

fn draw_legend<DB>(area: &DrawingArea<DB, Shift>, entries: &[LegendEntry]) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    // Four whole dashes of 8 px with gaps of 5 px.
    const SAMPLE: i32 = 47;
    const GAP: i32 = 8;
    const SPACING: i32 = 30;
    let style = text_style(LEGEND_FONT).pos(Pos::new(HPos::Left, VPos::Center));
    let widths: Vec<i32> = entries
        .iter()
        .map(|e| {
            area.estimate_text_size(&e.label, &style)
                .map(|(w, _)| w as i32)
        })
        .collect::<Result<_, _>>()?;
    let total: i32 = widths.iter().map(|w| SAMPLE + GAP + w).sum::<i32>()
        + SPACING * (entries.len() as i32 - 1).max(0);
    let (w, h) = area.dim_in_pixel();
    let cy = h as i32 / 2;
    let mut x = (w as i32 - total) / 2;
    for (entry, tw) in entries.iter().zip(widths) {
        match &entry.symbol {
            Symbol::Line {
                color,
                width,
                dashed,
            } => {
                let style = stroke(*color, *width);
                if *dashed {
                    area.draw(&DashedPathElement::new(
                        vec![(x, cy), (x + SAMPLE, cy)],
                        8,
                        5,
                        style,
                    ))?;
                } else {
                    area.draw(&PathElement::new(vec![(x, cy), (x + SAMPLE, cy)], style))?;
                }
            }
            Symbol::Ship(color) => {
                let pts: Vec<(i32, i32)> =
                    ship_outline((x + SAMPLE / 2) as f64, cy as f64, 0.0, SAMPLE as f64 * 0.7)
                        .iter()
                        .map(|&(px, py)| (px.round() as i32, py.round() as i32))
                        .collect();
                draw_ship_pixels(area, &pts, *color)?;
            }
            Symbol::Dot => {
                area.draw(&Circle::new((x + SAMPLE / 2, cy), 4, INK.filled()))?;
            }
        }
        area.draw(&Text::new(
            entry.label.clone(),
            (x + SAMPLE + GAP, cy),
            style.clone(),
        ))?;
        x += SAMPLE + GAP + tw + SPACING;
    }
    Ok(())
}

/// The outline of a ship-shaped polygon (pointed bow) of length `length`, centred at (x, y) and
/// pointing along `phi` (radians, counter-clockwise from +x), in the same units as x and y.
fn ship_outline(x: f64, y: f64, phi: f64, length: f64) -> Vec<(f64, f64)> {
    let (l, b) = (length, length * 0.36);
    let body = [
        (0.5 * l, 0.0),
        (0.2 * l, 0.5 * b),
        (-0.5 * l, 0.5 * b),
        (-0.5 * l, -0.5 * b),
        (0.2 * l, -0.5 * b),
    ];
    let (s, c) = phi.sin_cos();
    body.iter()
        .map(|&(bx, by)| (x + bx * c - by * s, y + bx * s + by * c))
        .collect()
}

/// The fill of a vessel outline: nearly opaque white with a tint of the run's colour, so that the
/// outline stands out from the path it lies on.
fn ship_fill(color: RGBColor) -> ShapeStyle {
    let RGBColor(r, g, b) = color;
    let tint = |c: u8| (255.0 - (255.0 - f64::from(c)) * 0.25).round() as u8;
    RGBColor(tint(r), tint(g), tint(b)).filled()
}

fn draw_ship_pixels<DB>(
    area: &DrawingArea<DB, Shift>,
    pts: &[(i32, i32)],
    color: RGBColor,
) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    area.draw(&Polygon::new(pts.to_vec(), ship_fill(color)))?;
    let mut closed = pts.to_vec();
    closed.push(pts[0]);
    area.draw(&PathElement::new(closed, stroke(color, 2)))?;
    Ok(())
}

fn draw_panel<DB>(cell: &DrawingArea<DB, Shift>, panel: &Panel) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let area = if panel.caption.is_empty() {
        cell.clone()
    } else {
        cell.titled(
            &panel.caption,
            text_style(CAPTION_FONT).pos(Pos::new(HPos::Center, VPos::Top)),
        )?
    };
    let (aw, ah) = area.dim_in_pixel();
    let plot = (
        aw.saturating_sub(Y_LABEL_AREA + PLOT_MARGIN_RIGHT),
        ah.saturating_sub(X_LABEL_AREA + PLOT_MARGIN_TOP + PLOT_MARGIN_BOTTOM),
    );
    let (xa, ya) = if panel.equal_aspect {
        equalize(&panel.x, &panel.y, plot)
    } else {
        (panel.x.clone(), panel.y.clone())
    };
    let x_spec = AxisCoord::from(&xa);
    let y_spec = AxisCoord::from(&ya);
    let mut chart = ChartBuilder::on(&area)
        .margin_right(PLOT_MARGIN_RIGHT)
        .margin_top(PLOT_MARGIN_TOP)
        .margin_bottom(PLOT_MARGIN_BOTTOM)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x_spec, y_spec)?;
    let xf = |v: &f64| xa.format(*v);
    let yf = |v: &f64| ya.format(*v);
    chart
        .configure_mesh()
        .x_desc(xa.label.as_str())
        .y_desc(ya.label.as_str())
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(text_style(TICK_FONT))
        .axis_desc_style(text_style(DESC_FONT))
        .bold_line_style(stroke(GRID_BOLD, 1))
        .light_line_style(stroke(GRID_LIGHT, 1))
        .axis_style(stroke(INK, 1))
        .draw()?;

    let clamp = |(x, y): (f64, f64)| (x.clamp(xa.lo, xa.hi), y.clamp(ya.lo, ya.hi));
    for series in &panel.series {
        let style = stroke(series.color, series.width);
        for seg in &series.segments {
            let pts: Vec<(f64, f64)> = seg.iter().map(|&p| clamp(p)).collect();
            if pts.len() < 2 {
                continue;
            }
            if series.dashed {
                chart.draw_series(DashedLineSeries::new(pts, 10, 7, style))?;
            } else {
                chart.draw_series(LineSeries::new(pts, style))?;
            }
        }
    }

    let plotting = chart.plotting_area();
    for mark in &panel.marks {
        match mark {
            Mark::Ship {
                x,
                y,
                phi,
                length,
                color,
            } => {
                let pts: Vec<(f64, f64)> = ship_outline(*x, *y, *phi, *length)
                    .into_iter()
                    .map(clamp)
                    .collect();
                plotting.draw(&Polygon::new(pts.clone(), ship_fill(*color)))?;
                let mut closed = pts.clone();
                closed.push(pts[0]);
                plotting.draw(&PathElement::new(closed, stroke(*color, 2)))?;
            }
            Mark::Dot { x, y } => {
                plotting.draw(&Circle::new(clamp((*x, *y)), 4, INK.filled()))?;
            }
            Mark::Label { x, y, text } => {
                let style = text_style(TICK_FONT).pos(Pos::new(HPos::Center, VPos::Center));
                plotting.draw(&Text::new(text.clone(), clamp((*x, *y)), style))?;
            }
        }
    }
    // A frame around the plotting area.
    plotting.draw(&Rectangle::new(
        [(xa.lo, ya.lo), (xa.hi, ya.hi)],
        stroke(INK, 1),
    ))?;
    Ok(())
}

// ------------------------------------------------------------------------------------------------
// Output: PNG

fn render_png(fig: &Figure, path: &Path) -> DrawResult {
    let (w, h) = fig.size;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = RasterBackend {
            inner: BitMapBackend::with_buffer(&mut buf, (w, h)),
        }
        .into_drawing_area();
        draw_figure(&root, fig)?;
        root.present()?;
    }
    let file = std::fs::File::create(path)?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Release: ~25 ms and ~80 kB for a typical figure. Fast would take ~4 ms but make files
    // ~2.3× larger; it is used in debug builds (tests), where Default is slow.
    encoder.set_compression(if cfg!(debug_assertions) {
        png::Compression::Fast
    } else {
        png::Compression::Default
    });
    encoder.set_filter(png::FilterType::Paeth);
    encoder.add_itxt_chunk("Title".to_owned(), fig.heading.clone())?;
    encoder.add_text_chunk("Software".to_owned(), "coxswain".to_owned())?;
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&buf)?;
    writer.finish()?;
    Ok(())
}

// ------------------------------------------------------------------------------------------------
// Text: one layout for both backends

/// Lays out `text` as plotters asks for it (size, anchor), with the embedded font: the glyphs with
/// their pen positions (on the baseline) in the text's own frame, whose origin is the anchor point,
/// before any rotation. Kerned, with sub-pixel positions. Vertically, the capital letters are
/// centred in plotters' text box (whose height plotters takes as size / 1.24 for its layout).
fn layout_glyphs<S: BackendTextStyle>(text: &str, style: &S) -> Vec<ab_glyph::Glyph> {
    let size = style.size() as f32;
    let scaled = font().as_scaled(size);
    let mut width = 0f32;
    let mut prev: Option<GlyphId> = None;
    let mut pens = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            width += scaled.kern(p, id);
        }
        pens.push((id, width));
        width += scaled.h_advance(id);
        prev = Some(id);
    }
    let height = size / 1.24;
    let cap = cap_height() * scaled.v_scale_factor();
    let left = match style.anchor().h_pos {
        HPos::Left => 0.0,
        HPos::Right => -width,
        HPos::Center => -width / 2.0,
    };
    let top = match style.anchor().v_pos {
        VPos::Top => 0.0,
        VPos::Center => -height / 2.0,
        VPos::Bottom => -height,
    };
    let baseline = top + height / 2.0 + cap / 2.0;
    pens.into_iter()
        .map(|(id, x)| id.with_scale_and_position(size, ab_glyph::point(left + x, baseline)))
        .collect()
}

/// The height of the capital letters, in font units.
fn cap_height() -> f32 {
    static CAP: OnceLock<f32> = OnceLock::new();
    *CAP.get_or_init(|| {
        let f = font();
        f.outline(f.glyph_id('H'))
            // ab_glyph's outline bounds run from the top (min.y) to the bottom (max.y).
            .map(|o| o.bounds.min.y.max(o.bounds.max.y))
            .unwrap_or(f.ascent_unscaled() * 0.7)
    })
}

/// (x, y) of the text frame rotated as plotters' `FontTransform` says.
fn rotate(transform: &FontTransform, x: f32, y: f32) -> (f32, f32) {
    match transform {
        FontTransform::None => (x, y),
        FontTransform::Rotate90 => (-y, x),
        FontTransform::Rotate180 => (-x, -y),
        FontTransform::Rotate270 => (y, -x),
    }
}

/// plotters' bitmap backend, with the text drawn by [`layout_glyphs`] (plotters' own ab_glyph
/// text drawing drops each glyph's side bearing and rounds the pen to whole pixels, which makes
/// the letter spacing uneven).
struct RasterBackend<'a> {
    inner: BitMapBackend<'a>,
}

impl RasterBackend<'_> {
    /// Fills the convex polygon `poly` (pixel coordinates, pixel p spanning [p, p + 1]): every
    /// pixel whose centre lies inside, by horizontal runs.
    fn fill_convex(&mut self, poly: &[(f64, f64)], color: BackendColor) -> RasterResult {
        let (w, h) = self.inner.get_size();
        let (ymin, ymax) = poly
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        if !(ymin.is_finite() && ymax.is_finite()) {
            return Ok(());
        }
        let y0 = ((ymin - 0.5).ceil() as i64).max(0);
        let y1 = ((ymax - 0.5).ceil() as i64 - 1).min(i64::from(h) - 1);
        for y in y0..=y1 {
            let yc = y as f64 + 0.5;
            let (mut xl, mut xr) = (f64::INFINITY, f64::NEG_INFINITY);
            for (k, &a) in poly.iter().enumerate() {
                let b = poly[(k + 1) % poly.len()];
                if (a.1 <= yc && yc <= b.1) || (b.1 <= yc && yc <= a.1) {
                    if a.1 == b.1 {
                        xl = xl.min(a.0.min(b.0));
                        xr = xr.max(a.0.max(b.0));
                    } else {
                        let x = a.0 + (yc - a.1) / (b.1 - a.1) * (b.0 - a.0);
                        xl = xl.min(x);
                        xr = xr.max(x);
                    }
                }
            }
            let x0 = ((xl - 0.5).ceil() as i64).max(0);
            let x1 = ((xr - 0.5).ceil() as i64 - 1).min(i64::from(w) - 1);
            if x0 <= x1 {
                self.inner
                    .draw_line((x0 as i32, y as i32), (x1 as i32, y as i32), &color)?;
            }
        }
        Ok(())
    }
}

type RasterResult =
    Result<(), DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

impl DrawingBackend for RasterBackend<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> RasterResult {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> RasterResult {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> RasterResult {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> RasterResult {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> RasterResult {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> RasterResult {
        self.inner.blit_bitmap(pos, size, src)
    }

    /// Wide lines as one filled rectangle per segment and a disc at every vertex (round joins and
    /// caps, as the SVG's `stroke-linejoin="round"`). plotters' own wide-line polygoniser
    /// makes long miter spikes at the sharp turns of dense, noisy series, and its polygon filler
    /// leaves stray pixels along thin steep shapes.
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> RasterResult {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let mut points: Vec<BackendCoord> = path.into_iter().collect();
        points.dedup();
        let width = style.stroke_width();
        if width <= 1 || points.len() < 2 {
            for pair in points.windows(2) {
                self.inner.draw_line(pair[0], pair[1], style)?;
            }
            return Ok(());
        }
        let half = f64::from(width) / 2.0;
        for pair in points.windows(2) {
            // Pixel p's centre is p + 0.5.
            let a = (f64::from(pair[0].0) + 0.5, f64::from(pair[0].1) + 0.5);
            let b = (f64::from(pair[1].0) + 0.5, f64::from(pair[1].1) + 0.5);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            let (nx, ny) = (-dy / len * half, dx / len * half);
            let quad = [
                (a.0 + nx, a.1 + ny),
                (b.0 + nx, b.1 + ny),
                (b.0 - nx, b.1 - ny),
                (a.0 - nx, a.1 - ny),
            ];
            self.fill_convex(&quad, color)?;
        }
        // Round joins and caps.
        for p in &points {
            let disc: Vec<(f64, f64)> = (0..16)
                .map(|k| {
                    let a = f64::from(k) * std::f64::consts::PI / 8.0;
                    (
                        f64::from(p.0) + 0.5 + half * a.cos(),
                        f64::from(p.1) + 0.5 + half * a.sin(),
                    )
                })
                .collect();
            self.fill_convex(&disc, color)?;
        }
        Ok(())
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> RasterResult {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let transform = style.transform();
        let (w, h) = self.inner.get_size();
        for glyph in layout_glyphs(text, style) {
            let mut result = Ok(());
            let Some(outlined) = font().outline_glyph(glyph) else {
                continue;
            };
            let bounds = outlined.px_bounds();
            let inner = &mut self.inner;
            outlined.draw(|gx, gy, coverage| {
                if coverage <= 0.0 || result.is_err() {
                    return;
                }
                // The pixel's centre, rotated, decides which target pixel it lands on.
                let cx = bounds.min.x + gx as f32 + 0.5;
                let cy = bounds.min.y + gy as f32 + 0.5;
                let (rx, ry) = rotate(&transform, cx, cy);
                let (px, py) = (pos.0 + rx.floor() as i32, pos.1 + ry.floor() as i32);
                if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
                    let c = BackendColor {
                        alpha: color.alpha * f64::from(coverage.min(1.0)),
                        rgb: color.rgb,
                    };
                    result = inner.draw_pixel((px, py), c);
                }
            });
            result?;
        }
        Ok(())
    }
}

// ------------------------------------------------------------------------------------------------
// Output: SVG

fn render_svg(fig: &Figure, path: &Path) -> DrawResult {
    let (w, h) = fig.size;
    let mut doc = SvgDoc::new(w, h);
    {
        let root = SvgBackend { doc: &mut doc }.into_drawing_area();
        draw_figure(&root, fig)?;
        root.present()?;
    }
    std::fs::write(path, doc.finish(&fig.heading, &fig.caption))?;
    Ok(())
}

/// The SVG being drawn: elements in drawing order, plus the glyph outlines they use.
struct SvgDoc {
    size: (u32, u32),
    body: String,
    /// Glyph id → SVG path data in font units (y up).
    glyphs: BTreeMap<u16, String>,
}

impl SvgDoc {
    fn new(w: u32, h: u32) -> Self {
        Self {
            size: (w, h),
            body: String::with_capacity(256 * 1024),
            glyphs: BTreeMap::new(),
        }
    }

    fn finish(self, title: &str, desc: &str) -> String {
        let (w, h) = self.size;
        let mut s = String::with_capacity(self.body.len() + 64 * 1024);
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
             version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">"
        );
        let _ = writeln!(s, "<title>{}</title>", xml_escape(title));
        let _ = writeln!(s, "<desc>{}</desc>", xml_escape(desc));
        s.push_str("<defs>\n");
        for (id, d) in &self.glyphs {
            let _ = writeln!(s, "<path id=\"g{id}\" d=\"{d}\"/>");
        }
        s.push_str("</defs>\n");
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }

    /// Records the outline of `id` (if not yet) and tells whether it has one.
    fn glyph(&mut self, id: GlyphId) -> bool {
        if let Some(d) = self.glyphs.get(&id.0) {
            return !d.is_empty();
        }
        let mut d = String::new();
        if let Some(outline) = font().outline(id) {
            let mut current: Option<ab_glyph::Point> = None;
            for curve in &outline.curves {
                let (start, end) = match curve {
                    OutlineCurve::Line(a, b) => (*a, *b),
                    OutlineCurve::Quad(a, _, b) => (*a, *b),
                    OutlineCurve::Cubic(a, _, _, b) => (*a, *b),
                };
                if current != Some(start) {
                    if current.is_some() {
                        d.push('Z');
                    }
                    let _ = write!(d, "M{} {}", num(start.x), num(start.y));
                }
                match curve {
                    OutlineCurve::Line(_, b) => {
                        let _ = write!(d, "L{} {}", num(b.x), num(b.y));
                    }
                    OutlineCurve::Quad(_, c, b) => {
                        let _ = write!(d, "Q{} {} {} {}", num(c.x), num(c.y), num(b.x), num(b.y));
                    }
                    OutlineCurve::Cubic(_, c1, c2, b) => {
                        let _ = write!(
                            d,
                            "C{} {} {} {} {} {}",
                            num(c1.x),
                            num(c1.y),
                            num(c2.x),
                            num(c2.y),
                            num(b.x),
                            num(b.y)
                        );
                    }
                }
                current = Some(end);
            }
            if current.is_some() {
                d.push('Z');
            }
        }
        let has = !d.is_empty();
        self.glyphs.insert(id.0, d);
        has
    }
}

/// A number for SVG attributes: at most two decimals, no trailing zeros.
fn num(v: f32) -> String {
    let r = (v * 100.0).round() / 100.0;
    if r == r.trunc() {
        format!("{}", r as i64)
    } else {
        let s = format!("{r:.2}");
        s.trim_end_matches('0').to_owned()
    }
}

fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The `points` attribute of a polyline or polygon: pixel centres, space-separated.
fn svg_points(points: impl IntoIterator<Item = BackendCoord>) -> String {
    let mut out = String::new();
    for (x, y) in points {
        let _ = write!(out, "{},{} ", x as f64 + HALF, y as f64 + HALF);
    }
    out.truncate(out.trim_end().len());
    out
}

fn svg_color(c: BackendColor) -> String {
    let (r, g, b) = c.rgb;
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn svg_opacity(attr: &str, c: BackendColor) -> String {
    if c.alpha >= 1.0 {
        String::new()
    } else {
        format!(" {attr}=\"{:.3}\"", c.alpha)
    }
}

/// A plotters backend writing SVG elements into an [`SvgDoc`]; text becomes glyph outlines of
/// the embedded font, placed as plotters' bitmap backend places its pixels.
struct SvgBackend<'a> {
    doc: &'a mut SvgDoc,
}

type SvgResult = Result<(), DrawingErrorKind<std::io::Error>>;

/// Stroked shapes are offset by half a pixel: the bitmap backend paints a 1-pixel line at x over
/// the pixel [x, x + 1], whose centre is x + 0.5.
const HALF: f64 = 0.5;

impl DrawingBackend for SvgBackend<'_> {
    type ErrorType = std::io::Error;

    fn get_size(&self) -> (u32, u32) {
        self.doc.size
    }

    fn ensure_prepared(&mut self) -> SvgResult {
        Ok(())
    }

    fn present(&mut self) -> SvgResult {
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> SvgResult {
        if color.alpha == 0.0 {
            return Ok(());
        }
        let _ = writeln!(
            self.doc.body,
            "<rect x=\"{}\" y=\"{}\" width=\"1\" height=\"1\" fill=\"{}\"{}/>",
            point.0,
            point.1,
            svg_color(color),
            svg_opacity("fill-opacity", color)
        );
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> SvgResult {
        let c = style.color();
        if c.alpha == 0.0 {
            return Ok(());
        }
        let _ = writeln!(
            self.doc.body,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\"{} stroke-width=\"{}\" \
             stroke-linecap=\"square\"/>",
            from.0 as f64 + HALF,
            from.1 as f64 + HALF,
            to.0 as f64 + HALF,
            to.1 as f64 + HALF,
            svg_color(c),
            svg_opacity("stroke-opacity", c),
            style.stroke_width()
        );
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> SvgResult {
        let c = style.color();
        if c.alpha == 0.0 {
            return Ok(());
        }
        let (x0, y0) = (
            upper_left.0.min(bottom_right.0),
            upper_left.1.min(bottom_right.1),
        );
        let (x1, y1) = (
            upper_left.0.max(bottom_right.0),
            upper_left.1.max(bottom_right.1),
        );
        if fill {
            let _ = writeln!(
                self.doc.body,
                "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" fill=\"{}\"{}/>",
                x1 - x0,
                y1 - y0,
                svg_color(c),
                svg_opacity("fill-opacity", c)
            );
        } else {
            let _ = writeln!(
                self.doc.body,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{}\"{} \
                 stroke-width=\"{}\"/>",
                x0 as f64 + HALF,
                y0 as f64 + HALF,
                x1 - x0,
                y1 - y0,
                svg_color(c),
                svg_opacity("stroke-opacity", c),
                style.stroke_width()
            );
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> SvgResult {
        let c = style.color();
        if c.alpha == 0.0 {
            return Ok(());
        }
        let points = svg_points(path);
        let _ = writeln!(
            self.doc.body,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\"{} stroke-width=\"{}\" \
             stroke-linejoin=\"round\" stroke-linecap=\"round\"/>",
            points,
            svg_color(c),
            svg_opacity("stroke-opacity", c),
            style.stroke_width()
        );
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> SvgResult {
        let c = style.color();
        if c.alpha == 0.0 {
            return Ok(());
        }
        let paint = if fill {
            format!(
                "fill=\"{}\"{}",
                svg_color(c),
                svg_opacity("fill-opacity", c)
            )
        } else {
            format!(
                "fill=\"none\" stroke=\"{}\"{} stroke-width=\"{}\"",
                svg_color(c),
                svg_opacity("stroke-opacity", c),
                style.stroke_width()
            )
        };
        let _ = writeln!(
            self.doc.body,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{radius}\" {paint}/>",
            center.0 as f64 + HALF,
            center.1 as f64 + HALF
        );
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> SvgResult {
        let c = style.color();
        if c.alpha == 0.0 {
            return Ok(());
        }
        let points = svg_points(vert);
        let _ = writeln!(
            self.doc.body,
            "<polygon points=\"{}\" fill=\"{}\"{}/>",
            points,
            svg_color(c),
            svg_opacity("fill-opacity", c)
        );
        Ok(())
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> SvgResult {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let rotate = match style.transform() {
            FontTransform::None => 0,
            FontTransform::Rotate90 => 90,
            FontTransform::Rotate180 => 180,
            FontTransform::Rotate270 => 270,
        };
        let mut uses = String::new();
        for glyph in layout_glyphs(text, style) {
            let factor = font().as_scaled(glyph.scale).scale_factor();
            let (id, at) = (glyph.id, glyph.position);
            if self.doc.glyph(id) {
                let _ = write!(
                    uses,
                    "<use xlink:href=\"#g{}\" transform=\"matrix({} 0 0 {} {} {})\"/>",
                    id.0,
                    factor.horizontal,
                    -factor.vertical,
                    num(at.x),
                    num(at.y)
                );
            }
        }
        let transform = if rotate == 0 {
            format!("translate({} {})", pos.0, pos.1)
        } else {
            format!("translate({} {}) rotate({rotate})", pos.0, pos.1)
        };
        let _ = writeln!(
            self.doc.body,
            "<g aria-label=\"{}\" fill=\"{}\"{} transform=\"{transform}\">{uses}</g>",
            xml_escape(text),
            svg_color(color),
            svg_opacity("fill-opacity", color)
        );
        Ok(())
    }
}

// ------------------------------------------------------------------------------------------------

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    const COLUMNS: [&str; 25] = [
        "t", "x", "y", "phi", "u", "v", "r", "x_d", "y_d", "z_e", "theta_e", "u_e", "r_e",
        "alpha_u", "alpha_r", "tau_u", "tau_r", "D_u", "D_u_hat", "D_r", "D_r_hat", "W_u_norm",
        "W_r_norm", "E_u", "E_r",
    ];

    /// A synthetic run shaped like the reference runs: a 200 m circle travelled clockwise at
    /// 4 m/s, the vessel sailing astern with the desired point z0 = 10 m behind it, exponentially
    /// decaying errors, and a steady error of size `steady` (FT-ORDCL ~1e-3, FT-NN ~1e-1).
    pub(crate) fn synthetic_trace(controller: &str, steady: f64, rows: usize) -> Trace {
        let mut trace = Trace::new("synthetic", controller, COLUMNS);
        let h = 300.0 / (rows - 1) as f64;
        for k in 0..rows {
            let t = k as f64 * h;
            let (x_d, y_d) = (200.0 * (0.02 * t).sin(), 200.0 * (0.02 * t).cos());
            // Direction of travel of the desired point; the vessel points the other way.
            let (vx, vy) = ((0.02 * t).cos(), -(0.02 * t).sin());
            let phi_ss = (-vy).atan2(-vx);
            let blend = (-t / 15.0).exp();
            let phi = phi_ss + blend * (-0.02 * std::f64::consts::PI - phi_ss);
            let z_e = 12.0 * (-t / 8.0).exp() + steady * (0.3 * t).sin();
            let theta_e = 0.4 * (-t / 6.0).exp() * t.cos() + steady * 0.1 * (0.2 * t).cos();
            let dist = 10.0 + z_e;
            let x = x_d + dist * phi.cos() + blend * 5.0;
            let y = y_d + dist * phi.sin() - blend * 3.0;
            let u = -4.0 * (1.0 - (-t / 5.0).exp());
            let v = 0.05 * (0.2 * t).sin() * (1.0 + blend);
            let r = -0.02 * (1.0 - blend) + 0.01 * blend * t.sin();
            let d_u = 8.6e4 + 2e4 * (0.3 * t).sin() + 1e4 * (0.2 * t).cos();
            let d_u_hat = d_u - (3e4 * (-t / 4.0).exp() + steady * 1e3 * (0.3 * t).cos());
            let d_r = -3e5 + 1e5 * (0.2 * t).sin() + 1e5 * (0.5 * t).cos();
            let d_r_hat = d_r - (1e5 * (-t / 4.0).exp() + steady * 1e4 * (0.5 * t).sin());
            let tau_u = -d_u_hat + 5e3 * (-t / 3.0).exp() * (3.0 * t).sin();
            let tau_r = -d_r_hat + 1e6 * (-t / 3.0).exp();
            let w_u = 1e3 * (1.0 - (-t / 20.0).exp()) / steady.sqrt();
            let w_r = 1e4 * (1.0 - (-t / 30.0).exp()) / steady.sqrt();
            let row = [
                t,
                x,
                y,
                phi,
                u,
                v,
                r,
                x_d,
                y_d,
                z_e,
                theta_e,
                0.1 * z_e,
                0.1 * theta_e,
                u - 0.1,
                r - 0.01,
                tau_u,
                tau_r,
                d_u,
                d_u_hat,
                d_r,
                d_r_hat,
                w_u,
                w_r,
                steady * (0.1 * t).sin(),
                steady * (0.1 * t).cos(),
            ];
            assert_eq!(row.len(), COLUMNS.len());
            trace.push_row(row);
        }
        trace
    }

    fn png_size(path: &Path) -> (u32, u32) {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        // Not blank: some pixels are dark (text, axes, curves).
        let dark = buf[..info.buffer_size()]
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c < 80))
            .count();
        assert!(
            dark > 1000,
            "{} looks blank ({dark} dark pixels)",
            path.display()
        );
        (info.width, info.height)
    }

    fn expected_size(stem: &str) -> (u32, u32) {
        figure_size(stem).expect("a figure stem")
    }

    fn check_svg(path: &Path, expect: (u32, u32)) -> String {
        let text = std::fs::read_to_string(path).unwrap();
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "svg");
        assert_eq!(root.attribute("width"), Some(expect.0.to_string().as_str()));
        assert_eq!(
            root.attribute("height"),
            Some(expect.1.to_string().as_str())
        );
        // Every <use> points at a defined glyph.
        let ids: std::collections::HashSet<&str> = doc
            .descendants()
            .filter_map(|n| n.attribute("id"))
            .collect();
        for node in doc.descendants().filter(|n| n.has_tag_name("use")) {
            let href = node
                .attribute(("http://www.w3.org/1999/xlink", "href"))
                .expect("use has xlink:href");
            assert!(ids.contains(&href[1..]), "undefined glyph {href}");
        }
        assert!(
            !text.contains("NaN") && !text.contains("inf"),
            "non-finite number in SVG"
        );
        // No <text>: text is drawn as outlines of the embedded font, inside the picture.
        // (That the SVG and the PNG look the same is checked by tests/browser.rs, which draws
        // both in Chromium and compares them.)
        assert!(doc.descendants().all(|n| !n.has_tag_name("text")));
        for g in doc
            .descendants()
            .filter(|n| n.attribute("aria-label").is_some())
        {
            let tr = g.attribute("transform").unwrap();
            let at: Vec<f64> = tr
                .trim_start_matches("translate(")
                .split([' ', ')'])
                .take(2)
                .map(|s| s.parse().unwrap())
                .collect();
            assert!(
                (0.0..=expect.0 as f64).contains(&at[0])
                    && (0.0..=expect.1 as f64).contains(&at[1]),
                "{}: text outside the picture: {tr}",
                path.display()
            );
        }
        doc.descendants()
            .filter_map(|n| n.attribute("aria-label"))
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn render_case_writes_all_fourteen_figures() {
        let dir = tempfile::tempdir().unwrap();
        let figures_dir = dir.path().join("figures");
        let ordcl = synthetic_trace("ft-ordcl", 1e-3, 30001);
        let nn = synthetic_trace("ft-nn", 1e-1, 30001);
        let started = std::time::Instant::now();
        let mut all = render_case(1, &ordcl, &nn, &figures_dir, 1, 13).unwrap();
        all.extend(render_case(2, &ordcl, &nn, &figures_dir, 7, 14).unwrap());
        eprintln!("14 figures (PNG + SVG) in {:?}", started.elapsed());
        let stems: Vec<&str> = all.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(
            stems,
            [
                "fig01-case1-paths",
                "fig02-case1-errors",
                "fig03-case1-D_u",
                "fig04-case1-D_r",
                "fig05-case1-weights",
                "fig06-case1-inputs",
                "fig13-case1-velocities",
                "fig07-case2-paths",
                "fig08-case2-errors",
                "fig09-case2-D_u",
                "fig10-case2-D_r",
                "fig11-case2-weights",
                "fig12-case2-inputs",
                "fig14-case2-velocities",
            ]
        );
        let numbers: Vec<u32> = all.iter().map(|f| f.number).collect();
        assert_eq!(numbers, [1, 2, 3, 4, 5, 6, 13, 7, 8, 9, 10, 11, 12, 14]);
        let mut files: Vec<String> = std::fs::read_dir(&figures_dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        files.sort();
        assert_eq!(files.len(), 28, "{files:?}");
        for fig in &all {
            assert_eq!(fig.svg_path, figures_dir.join(format!("{}.svg", fig.stem)));
            assert_eq!(fig.png_path, figures_dir.join(format!("{}.png", fig.stem)));
            let expect = expected_size(&fig.stem);
            assert_eq!(png_size(&fig.png_path), expect, "{}", fig.stem);
            let labels = check_svg(&fig.svg_path, expect);
            let svg = std::fs::read_to_string(&fig.svg_path).unwrap();
            let curves = svg.matches("<polyline").count();
            assert!(curves >= 4, "{}: {curves} polylines", fig.stem);
            assert!(
                labels.contains("FT-ORDCL") && labels.contains("FT-NN"),
                "{labels}"
            );
            assert!(labels.contains(&format!("Fig. {}", fig.number)), "{labels}");
            assert!(!fig.title.is_empty() && fig.caption.len() > 80);
        }
        // Axis labels with units.
        let labels = |stem: &str| {
            check_svg(
                &figures_dir.join(format!("{stem}.svg")),
                expected_size(stem),
            )
        };
        let paths = labels("fig01-case1-paths");
        for want in ["x [m]", "y [m]", "desired path", "t = 100 s"] {
            assert!(paths.contains(want), "{want} missing in {paths}");
        }
        let errors = labels("fig08-case2-errors");
        for want in ["t [s]", "z_e [m]", "θ_e [rad]", "|z_e| [m]", "10⁻³"] {
            assert!(errors.contains(want), "{want} missing in {errors}");
        }
        assert!(labels("fig03-case1-D_u").contains("D_u [N]"));
        assert!(labels("fig10-case2-D_r").contains("D_r [N·m]"));
        assert!(labels("fig05-case1-weights").contains("‖Ŵ_u‖"));
        let inputs = labels("fig12-case2-inputs");
        assert!(inputs.contains("τ_u [N]") && inputs.contains("τ_r [N·m]"));
        let vel = labels("fig14-case2-velocities");
        for want in ["u [m/s]", "v [m/s]", "r [rad/s]"] {
            assert!(vel.contains(want), "{want} missing");
        }
    }

    #[test]
    fn short_empty_and_non_finite_runs_still_render() {
        let dir = tempfile::tempdir().unwrap();
        let mut ordcl = synthetic_trace("ft-ordcl", 1e-3, 2001);
        // Poison some samples: NaN and infinities must be skipped, not drawn.
        for (c, name) in COLUMNS.iter().enumerate() {
            let column = ordcl.get_mut(name).unwrap();
            column[500] = f64::NAN;
            if c > 0 {
                column[900] = f64::INFINITY;
            }
        }
        let empty = Trace::new("synthetic", "ft-nn", COLUMNS);
        let figs = render_case(1, &ordcl, &empty, dir.path(), 1, 13).unwrap();
        assert_eq!(figs.len(), 7);
        for fig in &figs {
            check_svg(&fig.svg_path, expected_size(&fig.stem));
            png_size(&fig.png_path);
        }
        // A run of one sample, and a run where everything is NaN.
        let mut one = Trace::new("synthetic", "ft-ordcl", COLUMNS);
        one.push_row([0.0; 25]);
        let mut nan = Trace::new("synthetic", "ft-nn", COLUMNS);
        nan.push_row([f64::NAN; 25]);
        nan.push_row([f64::NAN; 25]);
        let figs = render_case(2, &one, &nan, dir.path(), 7, 14).unwrap();
        assert_eq!(figs.len(), 7);
    }

    #[test]
    fn finite_segments_cut_at_non_finite_values() {
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, f64::NAN, 7.0];
        let ys = [0.0, f64::NAN, 2.0, 3.0, f64::INFINITY, 5.0, 6.0, 7.0];
        let segs = finite_segments(&xs, &ys);
        assert_eq!(
            segs,
            vec![
                vec![(0.0, 0.0)],
                vec![(2.0, 2.0), (3.0, 3.0)],
                vec![(5.0, 5.0)],
                vec![(7.0, 7.0)]
            ]
        );
    }

    #[test]
    fn min_max_decimation_keeps_extremes_and_order() {
        let pts: Vec<(f64, f64)> = (0..30001)
            .map(|k| {
                let t = k as f64 * 0.01;
                (t, (10.0 * t).sin() + if k == 12345 { 5.0 } else { 0.0 })
            })
            .collect();
        let out = decimate_min_max(&pts, 0.0, 300.0, 1000);
        assert!(out.len() <= 4000 && out.len() >= 2000, "{}", out.len());
        assert!(out.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
        assert!(out.contains(&pts[12345]), "spike kept");
        assert_eq!(out.first(), pts.first());
        assert_eq!(out.last(), pts.last());
        let max = out.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(max, pts[12345].1);
        // Window: only points inside.
        let w = decimate_min_max(&pts, 200.0, 300.0, 500);
        assert!(w.iter().all(|p| p.0 >= 200.0));
        let d = decimate_distance(&pts, 0.5);
        assert!(d.len() < pts.len() && d.last() == pts.last());
    }

    #[test]
    fn ticks_are_nice_and_labels_readable() {
        assert_eq!(nice_step(300.0, 6.0), 50.0);
        assert_eq!(nice_step(100.0, 6.0), 20.0);
        assert_eq!(nice_step(1.2, 6.0), 0.2);
        let a = Axis::linear(0.0, 300.0, 6.0, "t [s]");
        assert_eq!(a.ticks, vec![0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0]);
        assert_eq!(a.format(150.0), "150");
        let b = Axis::linear(-0.35, 0.42, 6.0, "θ_e [rad]");
        assert_eq!(b.format(-0.2), "−0.2");
        assert_eq!(b.format(0.0), "0");
        let c = Axis::linear(0.0, 2.0e6, 5.0, "τ_r [N·m]");
        assert_eq!(c.format(1.5e6), "1.5×10⁶");
        let c = Axis::linear(-1.2e5, 0.0, 5.0, "τ_u [N]");
        assert_eq!(c.format(-1.0e5), "−100000");
        // A nearly constant signal is not magnified.
        let flat = Axis::padded(-0.0200001, -0.0199999, "r [rad/s]");
        assert!(flat.hi - flat.lo >= 0.0004 && flat.format(flat.ticks[0]).chars().count() <= 8);
        let d = Axis::log(-4, -1, "|z_e| [m]");
        assert_eq!(d.ticks, vec![-4.0, -3.0, -2.0, -1.0]);
        assert_eq!(d.format(-3.0), "10⁻³");
        assert_eq!(format_tick(0.004, 0.002, 0.01), "0.004");
        assert_eq!(format_tick(3.0e-5, 1.0e-5, 5e-5), "3×10⁻⁵");
    }

    #[test]
    fn equal_aspect_makes_units_equally_long() {
        let x = Axis::linear(-200.0, 200.0, 6.0, "x [m]");
        let y = Axis::linear(-150.0, 250.0, 6.0, "y [m]");
        let (ex, ey) = equalize(&x, &y, (1000, 500));
        let sx = (ex.hi - ex.lo) / 1000.0;
        let sy = (ey.hi - ey.lo) / 500.0;
        assert!((sx - sy).abs() < 1e-9);
        assert!(ex.lo <= -200.0 && ex.hi >= 200.0 && ey.lo <= -150.0 && ey.hi >= 250.0);
    }

    #[test]
    fn the_embedded_font_has_every_character_used() {
        let used = "Fig. 0123456789 ·–— Case: desired and actual paths x–y plane tracking errors \
                    z_e θ_e [m] [rad] |z_e| t [s] D_u D_r N·m τ_u τ_r ‖Ŵ_u‖ ‖Ŵ_r‖ u v r m/s rad/s \
                    −×⁰¹²³⁴⁵⁶⁷⁸⁹⁻ () FT-ORDCL FT-NN vessel outline desired point true log scale \
                    estimation error lumped surge yaw uncertainty whole run last body-frame";
        let f = font();
        for c in used.chars() {
            assert_ne!(f.glyph_id(c).0, 0, "no glyph for {c:?}");
        }
    }

    #[test]
    fn text_is_centred_on_its_anchor() {
        // DejaVu Sans: capitals 1493 units high.
        assert_eq!(cap_height(), 1493.0);
        let style = text_style(20).pos(Pos::new(HPos::Center, VPos::Center));
        let glyphs = layout_glyphs("HH", &style);
        let scale = font().as_scaled(20.0).v_scale_factor();
        let cap = 1493.0 * scale;
        // Capitals from baseline − cap to baseline, centred on the anchor's y = 0.
        assert!((glyphs[0].position.y - cap / 2.0).abs() < 1e-4);
        // Horizontally centred: the pen runs from −w/2 to +w/2.
        let advance = font().as_scaled(20.0).h_advance(font().glyph_id('H'));
        assert!((glyphs[0].position.x + advance).abs() < 1e-3);
        assert!((glyphs[1].position.x).abs() < 1e-3);
    }

    #[test]
    fn ship_outline_points_along_phi() {
        let pts = ship_outline(10.0, 20.0, std::f64::consts::FRAC_PI_2, 14.0);
        // Bow at +y from the centre.
        assert!((pts[0].0 - 10.0).abs() < 1e-9 && (pts[0].1 - 27.0).abs() < 1e-9);
    }
}

//! A figure described as data (title, legend, a grid of panels with their series and marks)
//! and its drawing into an SVG [`Scene`]: the layout of the title, the legend rows and the
//! panels, then per panel the grid lines, the series clipped to the plotting area, the marks,
//! the frame, the tick labels and the axis labels.
//!
//! **Every width lays out** (`--figure-width` from 2 to 20 in): the text keeps its size while
//! the panels shrink, so the layout makes room instead. Side-by-side panels are stacked into one
//! column when a column would be narrower than [`MIN_COLUMN`]; an axis keeps only the ticks its
//! labels have room for; titles, captions, axis labels and notes shrink a little, then wrap,
//! then are shortened (`fit.rs`); point labels are placed clear of the curves and of each other
//! (`place.rs`). The text boxes of every figure are checked against their panels at paper widths
//! (`layout_tests.rs`).

use super::axes::{Axis, equalize, quantity as axes_quantity, split_unit};
use super::fit::{Fitted, fit, shorten, thin_ticks};
use super::font::cap_height;
use super::place::{COVERS, Obstacles, place};
use super::scene::{Anchor, Markup, Rgb, Scene, Stroke, TextStyle, text_box, text_width};

/// The colour of text, axes and reference curves.
pub(crate) const INK: Rgb = Rgb::hex(0x111111);
const MUTED: Rgb = Rgb::hex(0x666666);
const GRID_BOLD: Rgb = Rgb::hex(0xDDDDDD);
const GRID_LIGHT: Rgb = Rgb::hex(0xF1F1F1);

const TITLE_FONT: f64 = 26.0;
const LEGEND_FONT: f64 = 18.0;
const CAPTION_FONT: f64 = 19.0;
const TICK_FONT: f64 = 15.0;
const DESC_FONT: f64 = 17.0;
const NOTE_FONT: f64 = 14.0;

const OUTER_MARGIN: f64 = 8.0;
const TITLE_HEIGHT: f64 = 40.0;
const LEGEND_ROW: f64 = 30.0;
const CAPTION_HEIGHT: f64 = 30.0;
const X_LABEL_AREA: f64 = 50.0;
const PLOT_MARGIN_RIGHT: f64 = 20.0;
const PLOT_MARGIN_TOP: f64 = 6.0;
const PLOT_MARGIN_BOTTOM: f64 = 6.0;
/// The narrowest column (drawing units: 220 px, 2.3 in) of side-by-side panels; a figure
/// whose columns would be narrower stacks its panels into one column.
const MIN_COLUMN: f64 = 330.0;
/// The lowest plotting area (drawing units: 127 px, 1.3 in) a figure's height allows for.
const MIN_PLOT_HEIGHT: f64 = 190.0;
/// The room kept between a text and the edge of its panel or figure.
const TEXT_MARGIN: f64 = 6.0;
/// The gap kept between neighbouring tick labels along an axis.
const TICK_GAP: f64 = 10.0;
/// The narrowest room left of a plotting area for its tick labels and axis label.
const Y_LABEL_MIN: f64 = 60.0;
/// The room usually left of a plotting area (for the decimation, before the layout).
const Y_LABEL_TYPICAL: f64 = 96.0;
/// The legend's line samples: four whole dashes of the longest pattern.
const LEGEND_SAMPLE: f64 = 47.0;
const LEGEND_GAP: f64 = 8.0;
const LEGEND_SPACING: f64 = 30.0;

/// A figure: title, legend, and a grid of panels.
pub(crate) struct Figure {
    pub stem: String,
    pub title: String,
    pub caption: String,
    /// The title as drawn (e.g. with the figure's number).
    pub heading: String,
    /// In drawing units.
    pub size: (u32, u32),
    /// In CSS pixels: the document's, the PNG's and (at 96 to the inch) the PDF page's size.
    pub px: (u32, u32),
    pub legend: Vec<LegendEntry>,
    pub rows: usize,
    /// Width of each column as a fraction of the figure.
    pub col_fracs: Vec<f64>,
    /// Row-major.
    pub panels: Vec<Panel>,
}

/// What a legend entry shows beside its label.
pub(crate) enum Symbol {
    Line(Stroke),
    Ship(Rgb),
    Dot,
}

/// One entry of the legend.
pub(crate) struct LegendEntry {
    pub label: String,
    /// [`Markup::Plain`] for a run's label as given, [`Markup::Math`] for the figure's own.
    pub markup: Markup,
    pub symbol: Symbol,
}

/// The class of a run's series in the SVG (a reference curve has [`REFERENCE`]).
pub(crate) const RUN: &str = "series";
/// The class of a reference curve (desired path, true value) in the SVG.
pub(crate) const REFERENCE: &str = "reference";

/// A curve: pieces of (x, y) in data units, one style.
pub(crate) struct Series {
    pub segments: Vec<Vec<(f64, f64)>>,
    pub stroke: Stroke,
    /// [`RUN`] or [`REFERENCE`].
    pub class: &'static str,
}

/// A decoration in data units.
pub(crate) enum Mark {
    Ship {
        x: f64,
        y: f64,
        phi: f64,
        length: f64,
        color: Rgb,
    },
    Dot {
        x: f64,
        y: f64,
    },
    /// Where a failed run failed: a cross in its colour on its last point (kept inside the
    /// plot when that point is off scale).
    Cross {
        x: f64,
        y: f64,
        color: Rgb,
    },
    /// A label for the point (x, y), drawn beside it where it touches nothing else.
    Label {
        x: f64,
        y: f64,
        text: String,
    },
}

/// Where a run leaves a clipped y axis (see `axes::robust_limits`): the point (data units) of
/// its furthest excursion beyond the top or the bottom, marked on that edge in its colour.
pub(crate) struct Overflow {
    /// Beyond the top (or the bottom).
    pub above: bool,
    pub x: f64,
    pub y: f64,
    pub color: Rgb,
}

/// One plot of a figure.
pub(crate) struct Panel {
    pub caption: String,
    pub x: Axis,
    pub y: Axis,
    /// The runs' excursions beyond a clipped y axis.
    pub overflow: Vec<Overflow>,
    /// In drawing order (the last on top).
    pub series: Vec<Series>,
    pub marks: Vec<Mark>,
    pub equal_aspect: bool,
    /// The labels of the runs left out for want of the panel's signals.
    pub missing: Vec<String>,
}

impl Panel {
    /// Whether any run is drawn in it.
    pub(crate) fn has_runs(&self) -> bool {
        self.series.iter().any(|s| s.class == RUN)
    }
}

/// The approximate pixel width of the plotting area of a panel in a column of `frac` of
/// `width`: the number of columns the time series are decimated to.
pub(crate) fn plot_columns(width: u32, frac: f64) -> usize {
    ((f64::from(width) * frac - Y_LABEL_TYPICAL - PLOT_MARGIN_RIGHT) as usize).max(50)
}

/// The outline of a ship-shaped polygon (pointed bow) of length `length`, centred at (x, y) and
/// pointing along `phi` (radians, counter-clockwise from +x), in the same units as x and y.
pub(crate) fn ship_outline(x: f64, y: f64, phi: f64, length: f64) -> Vec<(f64, f64)> {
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

/// A vessel outline: filled nearly white with a tint of its colour, so that it stands out from
/// the path it lies on, and outlined in the colour.
fn draw_ship(scene: &mut Scene, points: &[(f64, f64)], color: Rgb) {
    scene.polygon(
        points,
        Some(color.tint(0.75)),
        Some(&Stroke::solid(color, 2.0)),
    );
}

/// The middle of a 1-px line near `v`, so that it covers one pixel column or row exactly.
fn crisp(v: f64) -> f64 {
    v.floor() + 0.5
}

fn style(size: f64) -> TextStyle {
    TextStyle::new(size, INK)
}

/// The columns (fractions of the width) a figure `width` units wide lays its panels out in:
/// `col_fracs`, or one column if a column would be narrower than [`MIN_COLUMN`].
pub(crate) fn layout_columns(width: f64, col_fracs: &[f64]) -> Vec<f64> {
    let narrowest = col_fracs.iter().copied().fold(f64::INFINITY, f64::min);
    if col_fracs.len() > 1 && narrowest * width < MIN_COLUMN {
        vec![1.0]
    } else {
        col_fracs.to_vec()
    }
}

/// The figure as an SVG document.
pub(crate) fn draw(fig: &Figure) -> String {
    draw_scene(fig).finish(&fig.heading, &fig.caption)
}

/// The figure drawn into a scene (which knows where every text went).
pub(crate) fn draw_scene(fig: &Figure) -> Scene {
    let (w, h) = (f64::from(fig.size.0), f64::from(fig.size.1));
    let mut scene = Scene::scaled(fig.size.0, fig.size.1, fig.px, &fig.stem);
    // The title shrinks, then wraps, where the figure is too narrow for it.
    let room = w - 2.0 * (OUTER_MARGIN + TEXT_MARGIN);
    let title = fit(
        &fig.heading,
        &style(TITLE_FONT).anchor(Anchor::Middle),
        room,
        2,
        0.6,
    );
    let first = OUTER_MARGIN + 6.0 + cap_height(title.style.size);
    for (i, line) in title.lines.iter().enumerate() {
        scene.text(
            w / 2.0,
            first + i as f64 * title.line_height(),
            line,
            &title.style,
        );
    }
    let extra = (title.lines.len() - 1) as f64 * title.line_height();
    let legend_top = OUTER_MARGIN + TITLE_HEIGHT + extra;
    let rows = draw_legend(&mut scene, &fig.legend, legend_top, w);
    let grid_top = legend_top + rows as f64 * LEGEND_ROW + 4.0;
    let (grid_left, grid_right, grid_bottom) = (OUTER_MARGIN, w - OUTER_MARGIN, h - OUTER_MARGIN);
    let grid_w = grid_right - grid_left;
    let fracs = layout_columns(w, &fig.col_fracs);
    let cols = fracs.len().max(1);
    let grid_rows = if cols < fig.col_fracs.len() {
        fig.panels.len()
    } else {
        fig.rows
    };
    let row_h = (grid_bottom - grid_top) / grid_rows.max(1) as f64;
    let mut edges = vec![grid_left];
    let mut acc = 0.0;
    for (c, frac) in fracs.iter().enumerate() {
        acc += frac;
        edges.push(if c + 1 == cols {
            grid_right
        } else {
            (grid_left + grid_w * acc).round()
        });
    }
    // One room for the y labels per column, so that the plots of a column line up.
    let mut y_areas = vec![Y_LABEL_MIN; cols];
    for (i, panel) in fig.panels.iter().enumerate() {
        let c = i % cols;
        y_areas[c] = y_areas[c].max(y_label_room(&panel.y));
    }
    for (i, panel) in fig.panels.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        let cell = Rect {
            left: edges[c],
            right: edges[c + 1],
            top: grid_top + row_h * r as f64,
            bottom: grid_top + row_h * (r + 1) as f64,
        };
        scene.begin_region((cell.left, cell.top, cell.right, cell.bottom));
        draw_panel(&mut scene, panel, &cell, y_areas[c]);
        scene.end_region();
    }
    scene
}

/// The room a y axis needs left of the plotting area: its widest tick label, the axis label
/// (rotated) and gaps.
fn y_label_room(axis: &Axis) -> f64 {
    let tick = style(TICK_FONT).markup(Markup::Plain);
    let widest = axis
        .ticks
        .iter()
        .map(|&v| text_width(&axis.format(v), &tick))
        .fold(0.0, f64::max);
    widest + 40.0
}

/// The legend's rows (indices of entries of the widths `widths`) in a figure `width` wide:
/// entries fill a row from left to right while they fit.
fn legend_layout(widths: &[f64], width: f64) -> Vec<Vec<usize>> {
    let available = width - 2.0 * OUTER_MARGIN;
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0.0;
    for (i, &ew) in widths.iter().enumerate() {
        match rows.last_mut() {
            Some(row) if used + LEGEND_SPACING + ew <= available => {
                row.push(i);
                used += LEGEND_SPACING + ew;
            }
            _ => {
                rows.push(vec![i]);
                used = ew;
            }
        }
    }
    rows
}

/// The height (drawing units) of a figure `width` units wide whose legend shows `labels`
/// (math markup), with `rows` rows of panels in the columns `col_fracs` (stacked into one
/// where [`layout_columns`] says), each with a caption if `captions`, whose plotting areas are
/// `plot_ratio × width` high (at least [`MIN_PLOT_HEIGHT`]).
pub(crate) fn figure_height(
    width: f64,
    labels: &[&str],
    (rows, col_fracs): (usize, &[f64]),
    captions: bool,
    plot_ratio: f64,
) -> f64 {
    let rows = if layout_columns(width, col_fracs).len() < col_fracs.len() {
        rows * col_fracs.len()
    } else {
        rows
    };
    let label_style = style(LEGEND_FONT);
    let widths: Vec<f64> = labels
        .iter()
        .map(|l| LEGEND_SAMPLE + LEGEND_GAP + text_width(l, &label_style))
        .collect();
    let legend_rows = legend_layout(&widths, width).len() as f64;
    let caption = if captions { CAPTION_HEIGHT } else { 0.0 };
    let plot = (plot_ratio * width).max(MIN_PLOT_HEIGHT);
    let row = X_LABEL_AREA + PLOT_MARGIN_TOP + PLOT_MARGIN_BOTTOM + caption + plot;
    2.0 * OUTER_MARGIN + TITLE_HEIGHT + LEGEND_ROW * legend_rows + 4.0 + rows as f64 * row
}

/// Lays the legend out in rows centred under the title (as many as its entries need) and draws
/// it; returns the number of rows.
fn draw_legend(scene: &mut Scene, entries: &[LegendEntry], top: f64, width: f64) -> usize {
    let label_style = style(LEGEND_FONT);
    // A label too long for a row of its own is shortened.
    let room = width - 2.0 * OUTER_MARGIN - LEGEND_SAMPLE - LEGEND_GAP;
    let labels: Vec<String> = entries
        .iter()
        .map(|e| shorten(&e.label, &label_style.markup(e.markup), room))
        .collect();
    let widths: Vec<f64> = entries
        .iter()
        .zip(&labels)
        .map(|(e, l)| LEGEND_SAMPLE + LEGEND_GAP + text_width(l, &label_style.markup(e.markup)))
        .collect();
    let rows = legend_layout(&widths, width);
    for (r, row) in rows.iter().enumerate() {
        let total: f64 =
            row.iter().map(|&i| widths[i]).sum::<f64>() + LEGEND_SPACING * (row.len() as f64 - 1.0);
        let cy = top + LEGEND_ROW * (r as f64 + 0.5);
        let mut x = ((width - total) / 2.0).round();
        for &i in row {
            let entry = &entries[i];
            scene.begin_group("legend-entry");
            let mid = x + LEGEND_SAMPLE / 2.0;
            match &entry.symbol {
                Symbol::Line(stroke) => scene.line(x, cy, x + LEGEND_SAMPLE, cy, stroke),
                Symbol::Ship(color) => {
                    let outline = ship_outline(mid, cy, 0.0, LEGEND_SAMPLE * 0.7);
                    draw_ship(scene, &outline, *color);
                }
                Symbol::Dot => scene.circle(mid, cy, 4.0, INK),
            }
            scene.text(
                x + LEGEND_SAMPLE + LEGEND_GAP,
                cy + cap_height(LEGEND_FONT) / 2.0,
                &labels[i],
                &label_style.markup(entry.markup),
            );
            scene.end_group();
            x += widths[i] + LEGEND_SPACING;
        }
    }
    rows.len()
}

/// A rectangle in pixels.
struct Rect {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
}

/// The mapping from data units to the pixels of a plotting area.
struct Frame<'a> {
    plot: Rect,
    x: &'a Axis,
    y: &'a Axis,
}

impl Frame<'_> {
    fn px(&self, x: f64) -> f64 {
        let f = self.x.fraction(x).clamp(-1.0, 2.0);
        self.plot.left + f * (self.plot.right - self.plot.left)
    }

    fn py(&self, y: f64) -> f64 {
        let f = self.y.fraction(y).clamp(-1.0, 2.0);
        self.plot.bottom - f * (self.plot.bottom - self.plot.top)
    }

    fn point(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (self.px(x), self.py(y))
    }
}

fn draw_panel(scene: &mut Scene, panel: &Panel, cell: &Rect, y_area: f64) {
    let mut plot = Rect {
        left: cell.left + y_area,
        right: cell.right - PLOT_MARGIN_RIGHT,
        top: cell.top + PLOT_MARGIN_TOP,
        bottom: cell.bottom - X_LABEL_AREA - PLOT_MARGIN_BOTTOM,
    };
    if !panel.caption.is_empty() {
        // A panel's title ends where its plot does, clear of the figure's right edge.
        let caption = fit(
            &panel.caption,
            &style(CAPTION_FONT).anchor(Anchor::Middle),
            plot.right - cell.left - TEXT_MARGIN,
            2,
            0.7,
        );
        let half = widest(&caption) / 2.0;
        let centre = ((plot.left + plot.right) / 2.0)
            .min(plot.right - half)
            .max(cell.left + TEXT_MARGIN + half);
        let first = cell.top + 6.0 + cap_height(caption.style.size);
        for (i, line) in caption.lines.iter().enumerate() {
            let y = first + i as f64 * caption.line_height();
            scene.text(centre, y, line, &caption.style);
        }
        plot.top += CAPTION_HEIGHT + (caption.lines.len() - 1) as f64 * caption.line_height();
    }
    let size = (plot.right - plot.left, plot.bottom - plot.top);
    let (xa, ya) = if panel.equal_aspect {
        equalize(&panel.x, &panel.y, size)
    } else {
        (panel.x.clone(), panel.y.clone())
    };
    // Only the ticks whose labels have room.
    let tick = style(TICK_FONT).markup(Markup::Plain);
    let xa = thin_ticks(&xa, size.0, |s| text_width(s, &tick), TICK_GAP);
    let ya = thin_ticks(
        &ya,
        size.1,
        |s| {
            let b = text_box(0.0, 0.0, s, &tick);
            b.bottom - b.top
        },
        TICK_GAP / 2.0,
    );
    let frame = Frame {
        plot,
        x: &xa,
        y: &ya,
    };
    let plot = &frame.plot;
    let (left, right, top, bottom) = (
        crisp(plot.left),
        crisp(plot.right),
        crisp(plot.top),
        crisp(plot.bottom),
    );

    // Grid: light lines at the minor ticks, bold ones at the major ticks.
    for (values_x, values_y, color) in [
        (&xa.minor, &ya.minor, GRID_LIGHT),
        (&xa.ticks, &ya.ticks, GRID_BOLD),
    ] {
        let grid = Stroke::solid(color, 1.0);
        for &v in values_x {
            let x = crisp(frame.px(v));
            if x > left && x < right {
                scene.line(x, top, x, bottom, &grid);
            }
        }
        for &v in values_y {
            let y = crisp(frame.py(v));
            if y > top && y < bottom {
                scene.line(left, y, right, y, &grid);
            }
        }
    }

    // Series and marks, clipped to the plotting area; what point labels must keep clear of.
    let mut obstacles = Obstacles::default();
    scene.begin_clip(
        plot.left,
        plot.top,
        plot.right - plot.left,
        plot.bottom - plot.top,
    );
    for series in &panel.series {
        scene.begin_group(series.class);
        for segment in &series.segments {
            let points: Vec<(f64, f64)> = segment.iter().map(|&p| frame.point(p)).collect();
            scene.polyline(&points, &series.stroke);
            obstacles.add_curve(&points);
        }
        scene.end_group();
    }
    for mark in &panel.marks {
        match mark {
            Mark::Ship {
                x,
                y,
                phi,
                length,
                color,
            } => {
                let outline: Vec<(f64, f64)> = ship_outline(*x, *y, *phi, *length)
                    .into_iter()
                    .map(|p| frame.point(p))
                    .collect();
                draw_ship(scene, &outline, *color);
                obstacles.boxes.push(bounding_box(&outline));
            }
            Mark::Dot { x, y } => {
                let (px, py) = frame.point((*x, *y));
                scene.circle(px, py, 4.0, INK);
                obstacles
                    .boxes
                    .push((px - 4.0, py - 4.0, px + 4.0, py + 4.0));
            }
            Mark::Cross { x, y, color } => {
                let r = 6.0;
                let (px, py) = frame.point((*x, *y));
                let px = px.clamp(plot.left + r, plot.right - r);
                let py = py.clamp(plot.top + r, plot.bottom - r);
                let stroke = Stroke::solid(*color, 3.0);
                scene.line(px - r, py - r, px + r, py + r, &stroke);
                scene.line(px - r, py + r, px + r, py - r, &stroke);
                obstacles.boxes.push((px - r, py - r, px + r, py + r));
            }
            Mark::Label { .. } => {}
        }
    }
    scene.end_group();
    draw_point_labels(scene, panel, &frame, &mut obstacles);
    let note = style(NOTE_FONT).markup(Markup::Plain);
    let note_room = plot.right - plot.left - 16.0;
    if !panel.has_runs() {
        let muted = TextStyle {
            color: MUTED,
            ..note.anchor(Anchor::Middle)
        };
        scene.text(
            (plot.left + plot.right) / 2.0,
            (plot.top + plot.bottom) / 2.0,
            &shorten("no run recorded these signals", &muted, note_room),
            &muted,
        );
    } else if !panel.missing.is_empty() {
        let muted = TextStyle {
            color: MUTED,
            ..note.anchor(Anchor::End)
        };
        scene.text(
            plot.right - 8.0,
            plot.top + 8.0 + cap_height(NOTE_FONT),
            &shorten(
                &format!("not recorded by {}", panel.missing.join(", ")),
                &muted,
                note_room,
            ),
            &muted,
        );
    }

    // Frame, tick marks, tick labels, axis labels.
    let ink = Stroke::solid(INK, 1.0);
    scene.rect(left, top, right - left, bottom - top, None, Some(&ink));
    for &v in &xa.ticks {
        let x = crisp(frame.px(v));
        scene.line(x, bottom, x, bottom + 5.0, &ink);
        scene.text(
            x,
            plot.bottom + 8.0 + cap_height(TICK_FONT),
            &xa.format(v),
            &tick.anchor(Anchor::Middle),
        );
    }
    for &v in &ya.ticks {
        let y = crisp(frame.py(v));
        scene.line(left - 5.0, y, left, y, &ink);
        scene.text(
            plot.left - 8.0,
            y + cap_height(TICK_FONT) / 2.0,
            &ya.format(v),
            &tick.anchor(Anchor::End),
        );
    }
    draw_overflow(scene, panel, &frame, &xa, &ya);
    let desc = style(DESC_FONT).anchor(Anchor::Middle);
    let x_title = fit(&xa.title(), &desc, plot.right - plot.left, 1, 0.7);
    scene.text(
        (plot.left + plot.right) / 2.0,
        plot.bottom + 46.0,
        &x_title.lines[0],
        &x_title.style,
    );
    let y_title = fit(&ya.title(), &desc, plot.bottom - plot.top, 1, 0.7);
    scene.text(
        cell.left + 4.0 + 0.76 * y_title.style.size,
        (plot.top + plot.bottom) / 2.0,
        &y_title.lines[0],
        &y_title.style.rotate(-90.0),
    );
}

/// The widest line of a fitted text.
fn widest(f: &Fitted) -> f64 {
    f.lines
        .iter()
        .map(|l| text_width(l, &f.style))
        .fold(0.0, f64::max)
}

/// The box (left, top, right, bottom) of some points.
fn bounding_box(points: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    points.iter().fold(
        (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ),
        |(l, t, r, b), &(x, y)| (l.min(x), t.min(y), r.max(x), b.max(y)),
    )
}

/// The panel's point labels, each beside its point (away from the plot's centre if there is
/// room), clear of the curves, the marks and the labels placed before it.
fn draw_point_labels(
    scene: &mut Scene,
    panel: &Panel,
    frame: &Frame<'_>,
    obstacles: &mut Obstacles,
) {
    let plot = &frame.plot;
    let label = style(TICK_FONT).anchor(Anchor::Middle);
    let centre = (
        (plot.left + plot.right) / 2.0,
        (plot.top + plot.bottom) / 2.0,
    );
    for mark in &panel.marks {
        let Mark::Label { x, y, text } = mark else {
            continue;
        };
        let (px, py) = frame.point((*x, *y));
        let away = (px - centre.0, py - centre.1);
        let preferred = if away.0.hypot(away.1) > 1.0 {
            away
        } else {
            (0.0, -1.0)
        };
        let bounds = (
            plot.left + 2.0,
            plot.top + 2.0,
            plot.right - 2.0,
            plot.bottom - 2.0,
        );
        // At full size, else smaller; a label that would cover another (or a mark) even then
        // is left out (the caption lists the instants).
        for scale in [1.0, 0.8] {
            let label = TextStyle {
                size: TICK_FONT * scale,
                ..label
            };
            let b = text_box(0.0, 0.0, text, &label);
            let (w, h) = (b.right - b.left, b.bottom - b.top);
            let Some(((cx, cy), hits)) = place((px, py), (w, h), preferred, bounds, obstacles, 2.5)
            else {
                continue;
            };
            if hits >= COVERS {
                continue;
            }
            // The baseline that puts the ink's box centre at cy.
            scene.text(cx, cy - (b.bottom + b.top) / 2.0, text, &label);
            obstacles
                .boxes
                .push((cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0));
            break;
        }
    }
}

/// The marks of a clipped axis: on the edge a run leaves, a triangle in its colour pointing out
/// at the time of its furthest excursion, and beside the furthest of them a note with its value
/// and time (e.g. "off scale: −134 kN at t = 0.06 s").
fn draw_overflow(scene: &mut Scene, panel: &Panel, frame: &Frame<'_>, xa: &Axis, ya: &Axis) {
    let plot = &frame.plot;
    let (size, note) = (9.0, style(NOTE_FONT).markup(Markup::Math));
    for above in [true, false] {
        let marks: Vec<&Overflow> = panel.overflow.iter().filter(|o| o.above == above).collect();
        let Some(furthest) = marks.iter().max_by(|a, b| {
            let key = |o: &Overflow| if above { o.y } else { -o.y };
            key(a).total_cmp(&key(b))
        }) else {
            continue;
        };
        let edge = if above { plot.top } else { plot.bottom };
        let out = if above { -1.0 } else { 1.0 };
        scene.begin_group("overflow");
        for o in &marks {
            let x = frame.px(o.x).clamp(plot.left + size, plot.right - size);
            scene.polygon(
                &[
                    (x - size / 2.0, edge - out * size),
                    (x + size / 2.0, edge - out * size),
                    (x, edge),
                ],
                Some(o.color),
                None,
            );
        }
        let (_, unit) = split_unit(&ya.label);
        let (time, time_unit) = split_unit(&xa.label);
        let value = format!("off scale: {}", axes_quantity(furthest.y, unit));
        let full = format!("{value} at {time} = {} {time_unit}", short(furthest.x));
        let room = plot.right - plot.left - 8.0;
        // Without its time where the panel is too narrow for it.
        let text = if text_width(&full, &note) <= room {
            full
        } else {
            shorten(&value, &note, room)
        };
        let width = text_width(&text, &note);
        let x = (frame.px(furthest.x) + size)
            .min(plot.right - 4.0 - width)
            .max(plot.left + 4.0);
        let y = if above {
            plot.top + size + 4.0 + cap_height(NOTE_FONT)
        } else {
            plot.bottom - size - 6.0
        };
        scene.rect_with_opacity(
            x - 2.0,
            y - cap_height(NOTE_FONT) - 3.0,
            width + 4.0,
            cap_height(NOTE_FONT) + 6.0,
            Some(super::scene::WHITE),
            0.85,
            None,
        );
        scene.text(x, y, &text, &note);
        scene.end_group();
    }
}

/// A time or other abscissa for a note: at most three decimals, no trailing zeros.
fn short(v: f64) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.replace('-', "−")
}

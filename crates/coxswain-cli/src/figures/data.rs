//! The runs a figure compares, and their data made ready for drawing: finite pieces, time
//! windows, and decimation.
//!
//! Long series (30,001 rows per run) are reduced before drawing: time series keep, per pixel
//! column, the first, last, smallest and largest sample (which draws the same picture as all of
//! them); paths keep the points at least about a pixel apart. Non-finite samples are never drawn:
//! a series is cut into separate pieces around them.

use super::scene::{Rgb, Stroke};
use coxswain_studies::trace::Trace;

/// One labelled run to draw.
#[derive(Debug, Clone, Copy)]
pub struct FigureRun<'a> {
    /// The name the legend gives it (e.g. `FT-ORDCL`).
    pub label: &'a str,
    /// Its logged signals.
    pub trace: &'a Trace,
}

/// The run colours: the Okabe–Ito palette (distinguishable with the common colour-vision
/// deficiencies) without its black, kept for reference curves, and its yellow, too pale on white.
pub(crate) const PALETTE: [Rgb; 6] = [
    Rgb::hex(0x0072B2),
    Rgb::hex(0xD55E00),
    Rgb::hex(0x009E73),
    Rgb::hex(0xCC79A7),
    Rgb::hex(0xE69F00),
    Rgb::hex(0x56B4E9),
];

/// The runs' dash patterns (px; empty: solid), so that runs differ in more than colour.
const DASHES: [&[f64]; 8] = [
    &[],
    &[10.0, 4.0],
    &[3.0, 3.0],
    &[10.0, 3.0, 3.0, 3.0],
    &[6.0, 6.0],
    &[14.0, 3.0, 3.0, 3.0, 3.0, 3.0],
    &[2.0, 5.0],
    &[18.0, 5.0],
];

/// The stroke of run `index`: its own colour and dash pattern; each run wider than the one
/// drawn over it (the first, on top, 2 px; then 3, 4, 5, at most 6), so that a run whose curve
/// another covers still shows along both its sides (a dotted PID under FT-ORDCL).
pub(crate) fn run_stroke(index: usize) -> Stroke {
    let color = PALETTE[index % PALETTE.len()];
    let width = if index == 0 {
        2.0
    } else {
        (2.0 + index as f64).min(6.0)
    };
    Stroke::dashed(color, width, DASHES[index % DASHES.len()])
}

/// A run with its drawing style.
pub(crate) struct Run<'a> {
    pub label: &'a str,
    pub trace: &'a Trace,
    pub stroke: Stroke,
}

impl Run<'_> {
    /// The column `name` of the run, if its trace has it.
    pub(crate) fn get(&self, name: &str) -> Option<&[f64]> {
        self.trace.get(name)
    }
}

/// The runs of a figure, in label order, and the time range they cover.
pub(crate) struct Runs<'a> {
    pub runs: Vec<Run<'a>>,
    pub t0: f64,
    pub t1: f64,
    /// Whether a run reached the steady-state window (otherwise the figures leave out their
    /// panels of the last part of the run).
    pub steady: bool,
}

/// The length of the zoomed window at the end of the run (s).
const ZOOM_WINDOW: f64 = 100.0;

impl<'a> Runs<'a> {
    pub(crate) fn new(runs: &[FigureRun<'a>]) -> Self {
        let runs: Vec<Run<'a>> = runs
            .iter()
            .enumerate()
            .map(|(i, r)| Run {
                label: r.label,
                trace: r.trace,
                stroke: run_stroke(i),
            })
            .collect();
        let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
        for &t in runs.iter().filter_map(|r| r.get("t")).flatten() {
            if t.is_finite() {
                t0 = t0.min(t);
                t1 = t1.max(t);
            }
        }
        if !(t0.is_finite() && t1.is_finite()) {
            (t0, t1) = (0.0, 1.0);
        } else if t1 <= t0 {
            t1 = t0 + 1.0;
        }
        Self {
            runs,
            t0,
            t1,
            steady: true,
        }
    }

    /// The runs in drawing order: the last first, so that the first lies on top.
    pub(crate) fn drawing_order(&self) -> impl Iterator<Item = &Run<'a>> {
        self.runs.iter().rev()
    }

    /// The labels, in order.
    pub(crate) fn labels(&self) -> Vec<&'a str> {
        self.runs.iter().map(|r| r.label).collect()
    }

    /// The last [`ZOOM_WINDOW`] seconds.
    pub(crate) fn zoom_window(&self) -> (f64, f64) {
        ((self.t1 - ZOOM_WINDOW).max(self.t0), self.t1)
    }

    /// The whole time range.
    pub(crate) fn full_window(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }
}

/// Splits (x, y) samples into runs of finite points.
pub(crate) fn finite_segments(xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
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
pub(crate) fn decimate_min_max(
    points: &[(f64, f64)],
    x0: f64,
    x1: f64,
    columns: usize,
) -> Vec<(f64, f64)> {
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
pub(crate) fn decimate_distance(points: &[(f64, f64)], tolerance: f64) -> Vec<(f64, f64)> {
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
pub(crate) fn windowed(
    t: &[f64],
    y: &[f64],
    window: (f64, f64),
    map: impl Fn(f64) -> f64,
) -> Vec<Vec<(f64, f64)>> {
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

/// The index of the sample of `ts` closest to `t`, if `t` lies within them.
pub(crate) fn index_at(ts: &[f64], t: f64) -> Option<usize> {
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

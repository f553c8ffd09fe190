//! The panels the figures are made of: a signal against time (linear or log scale, whole run
//! or the last 100 s), a lumped uncertainty with its estimates, and the paths in the plane.
//!
//! Every panel draws the runs that have its signals and names the others as missing; the first
//! run lies on top.

use super::axes::{Axis, robust_limits};
use super::data::{
    Run, Runs, decimate_distance, decimate_min_max, finite_segments, index_at, windowed,
};
use super::draw::{INK, Mark, Overflow, Panel, REFERENCE, RUN, Series};
use super::scene::Stroke;

/// The times (s) at which the path panel draws the vessel outlines.
pub(crate) const OUTLINE_TIMES: [f64; 6] = [0.0, 25.0, 50.0, 100.0, 200.0, 300.0];

/// The dash pattern of reference curves (desired path, true values).
const REFERENCE_DASH: [f64; 2] = [10.0, 7.0];

/// A thin dashed black line: the style of reference curves.
pub(crate) fn reference_stroke() -> Stroke {
    Stroke::dashed(INK, 1.0, &REFERENCE_DASH)
}

/// Pieces of (x, y) samples.
type Pieces = Vec<Vec<(f64, f64)>>;

/// The time series `column` of a run over `window`: its finite pieces as logged, and decimated
/// to `columns` pixel columns; `None` if the run does not have it.
fn time_series(
    run: &Run<'_>,
    column: &str,
    window: (f64, f64),
    columns: usize,
) -> Option<(Pieces, Series)> {
    let (t, y) = (run.get("t")?, run.get(column)?);
    let raw = windowed(t, y, window, |v| v);
    let series = Series {
        segments: raw
            .iter()
            .map(|s| decimate_min_max(s, window.0, window.1, columns))
            .collect(),
        stroke: run.stroke.clone(),
        class: RUN,
    };
    Some((raw, series))
}

/// A linear y axis for samples `raw` (every piece of every curve of a panel, as logged), robust
/// to brief transients ([`robust_limits`]), with a 5 % margin.
fn robust_axis<'b>(raw: impl IntoIterator<Item = &'b Vec<(f64, f64)>>, label: &str) -> Axis {
    let mut values: Vec<f64> = raw.into_iter().flatten().map(|&(_, y)| y).collect();
    match robust_limits(&mut values) {
        Some(l) => Axis::padded(l.lo, l.hi, label),
        None => Axis::padded(0.0, 1.0, label),
    }
}

/// Where each series leaves `axis` furthest, above its top or below its bottom.
fn overflows(series: &[Series], axis: &Axis) -> Vec<Overflow> {
    let mut out = Vec::new();
    for s in series {
        let points = || s.segments.iter().flatten();
        let below = points().min_by(|a, b| a.1.total_cmp(&b.1));
        let above = points().max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some(&(x, y)) = below.filter(|p| p.1 < axis.lo) {
            out.push(Overflow {
                above: false,
                x,
                y,
                color: s.stroke.color,
            });
        }
        if let Some(&(x, y)) = above.filter(|p| p.1 > axis.hi) {
            out.push(Overflow {
                above: true,
                x,
                y,
                color: s.stroke.color,
            });
        }
    }
    out
}

/// How many times the span of the runs that completed a failed run's range may be before the
/// axis leaves the failed run out: four, so that a diverging run never squeezes the others
/// into less than a quarter of the panel (its excursions are marked off scale instead).
const DIVERGING: f64 = 4.0;

/// The y axis of a panel: from every sample (`done`: of the runs that completed, `failed`: of
/// those that failed), or from the completed runs' alone when the failed ones' would make
/// the range more than [`DIVERGING`] times as wide.
fn axis_of(done: &[Vec<(f64, f64)>], failed: &[Vec<(f64, f64)>], label: &str) -> Axis {
    let all = robust_axis(done.iter().chain(failed), label);
    if done.is_empty() || failed.is_empty() {
        return all;
    }
    let kept = robust_axis(done, label);
    if all.hi - all.lo > DIVERGING * (kept.hi - kept.lo) {
        kept
    } else {
        all
    }
}

/// The mark of where a failed run failed: its last sample in `pieces` (within the window),
/// if the window holds the time of its last good step.
fn failure_mark(run: &Run<'_>, pieces: &[Vec<(f64, f64)>], window: (f64, f64)) -> Option<Mark> {
    let t = run.trace.failed_at()?;
    if t < window.0 || t > window.1 {
        return None;
    }
    let &(x, y) = pieces.last()?.last()?;
    Some(Mark::Cross {
        x,
        y,
        color: run.stroke.color,
    })
}

/// A panel of one column against time over `window`, every run that has it, linear scale; a
/// failed run is marked where it failed and does not set the axis when it diverged
/// ([`DIVERGING`]).
pub(crate) fn time_panel(
    runs: &Runs<'_>,
    column: &str,
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> Panel {
    let (mut done, mut failed) = (Vec::new(), Vec::new());
    let mut series = Vec::new();
    let mut missing = Vec::new();
    let mut marks = Vec::new();
    for run in runs.drawing_order() {
        match time_series(run, column, window, columns) {
            Some((r, s)) => {
                if run.trace.failed_at().is_some() {
                    marks.extend(failure_mark(run, &r, window));
                    failed.extend(r);
                } else {
                    done.extend(r);
                }
                series.push(s);
            }
            None => missing.insert(0, run.label.to_owned()),
        }
    }
    let y = axis_of(&done, &failed, y_label);
    Panel {
        caption,
        x: Axis::linear(window.0, window.1, 6.0, "t [s]"),
        overflow: overflows(&series, &y),
        y,
        series,
        marks,
        equal_aspect: false,
        missing,
    }
}

/// [`time_panel`] of a commanded input (`command`), with the input the actuator applied
/// (`applied`, WORLD §3) of every run that has it as a thin light curve of the run's colour
/// beneath, and the actuator's limits `limits` (`Trace::input_limits`, 0: τ_u, 1: τ_r) that
/// lie on the axis as dashed lines.
pub(crate) fn input_panel(
    runs: &Runs<'_>,
    (command, applied, limits): (&str, &str, usize),
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> Panel {
    let mut panel = time_panel(runs, command, window, columns, caption, y_label);
    let mut under = Vec::new();
    let mut inner = Vec::new();
    for run in runs.drawing_order() {
        if let Some((raw, mut s)) = time_series(run, applied, window, columns) {
            s.stroke = Stroke::solid(run.stroke.color.tint(0.4), 1.5);
            under.push(s);
            inner.extend(raw);
        }
    }
    if under.is_empty() {
        return panel;
    }
    let bounds = runs
        .runs
        .iter()
        .find_map(|r| r.trace.input_limits())
        .map(|l| l[limits]);
    // A command that ran away far beyond what the actuator can apply (every run diverging
    // with its inputs saturated) does not set the axis either: the applied inputs and the
    // limits do, the command's excursions marked off scale.
    if let Some((lo, hi)) = bounds {
        inner.push(
            [lo, hi]
                .into_iter()
                .filter(|v| v.is_finite())
                .map(|v| (window.0, v))
                .collect(),
        );
    }
    let applied_axis = robust_axis(&inner, y_label);
    if panel.y.hi - panel.y.lo > DIVERGING * (applied_axis.hi - applied_axis.lo) {
        panel.y = applied_axis;
    }
    if let Some((lo, hi)) = bounds {
        for v in [lo, hi] {
            if v.is_finite() && v >= panel.y.lo && v <= panel.y.hi {
                under.push(Series {
                    segments: vec![vec![(window.0, v), (window.1, v)]],
                    stroke: reference_stroke(),
                    class: REFERENCE,
                });
            }
        }
    }
    under.append(&mut panel.series);
    panel.series = under;
    panel.overflow = overflows(&panel.series, &panel.y);
    panel
}

/// A panel of log10 |values| against time over `window`. `values(run)` gives the quantity per
/// sample, `None` for a run without it. The lower end is the 2nd percentile of the values (at
/// most 10⁶ below the top); smaller values (e.g. zero crossings) are drawn on the lower edge.
pub(crate) fn log_panel(
    runs: &Runs<'_>,
    values: impl Fn(&Run<'_>) -> Option<Vec<f64>>,
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> Panel {
    let mut raw = Vec::new();
    let mut missing = Vec::new();
    for run in runs.drawing_order() {
        match (run.get("t"), values(run)) {
            (Some(t), Some(v)) => raw.push((run, windowed(t, &v, window, f64::abs))),
            _ => missing.insert(0, run.label.to_owned()),
        }
    }
    let mut positive: Vec<f64> = raw
        .iter()
        .flat_map(|(_, segments)| segments.iter().flatten())
        .map(|&(_, y)| y)
        .filter(|&y| y > 0.0)
        .collect();
    positive.sort_unstable_by(f64::total_cmp);
    let (lo_exp, hi_exp) = match positive.last() {
        Some(&top) => {
            let p2 = positive[positive.len() / 50];
            let hi_exp = top.log10().ceil() as i32;
            let lo_exp = (p2.log10().floor() as i32).max(hi_exp - 6).min(hi_exp - 1);
            (lo_exp, hi_exp)
        }
        None => (-3, 0),
    };
    let floor = f64::from(lo_exp);
    let series = raw
        .into_iter()
        .map(|(run, segments)| Series {
            segments: segments
                .iter()
                .map(|seg| {
                    let logged: Vec<(f64, f64)> = seg
                        .iter()
                        .map(|&(t, y)| {
                            let l = if y > 0.0 { y.log10() } else { floor };
                            (t, l.clamp(floor, f64::from(hi_exp)))
                        })
                        .collect();
                    decimate_min_max(&logged, window.0, window.1, columns)
                })
                .collect(),
            stroke: run.stroke.clone(),
            class: RUN,
        })
        .collect();
    Panel {
        caption,
        x: Axis::linear(window.0, window.1, 6.0, "t [s]"),
        y: Axis::log(lo_exp, hi_exp, y_label),
        overflow: Vec::new(),
        series,
        marks: Vec::new(),
        equal_aspect: false,
        missing,
    }
}

/// The caption of a panel of the last part of the run.
pub(crate) fn zoom_caption(letter: char, what: &str, window: (f64, f64)) -> String {
    format!(
        "({letter}) {what}, last {:.0} s (t = {:.0}–{:.0} s)",
        window.1 - window.0,
        window.0,
        window.1
    )
}

/// The estimates `estimate` of every run over `window`, with the true value `truth` of the
/// first run that has it dashed black on top; the label of that run, if any.
pub(crate) fn estimate_panel(
    runs: &Runs<'_>,
    (truth, estimate): (&str, &str),
    window: (f64, f64),
    columns: usize,
    caption: String,
    y_label: &str,
) -> (Panel, Option<String>) {
    let mut panel = time_panel(runs, estimate, window, columns, caption, y_label);
    let source = runs
        .runs
        .iter()
        .find_map(|run| Some((run, run.get("t")?, run.get(truth)?)));
    let Some((run, t, d)) = source else {
        return (panel, None);
    };
    let truth_raw = windowed(t, d, window, |v| v);
    let segments: Vec<Vec<(f64, f64)>> = truth_raw
        .iter()
        .map(|s| decimate_min_max(s, window.0, window.1, columns))
        .collect();
    // The axis of the estimates and the true value together, from every logged sample (a
    // diverging failed run's left out, as in `time_panel`).
    let (mut done, mut failed) = (Vec::new(), Vec::new());
    let bucket = |r: &Run<'_>| r.trace.failed_at().is_some();
    if bucket(run) {
        failed.extend(truth_raw);
    } else {
        done.extend(truth_raw);
    }
    for run in runs.drawing_order() {
        if let (Some(t), Some(y)) = (run.get("t"), run.get(estimate)) {
            let pieces = windowed(t, y, window, |v| v);
            if bucket(run) {
                failed.extend(pieces);
            } else {
                done.extend(pieces);
            }
        }
    }
    panel.y = axis_of(&done, &failed, y_label);
    panel.series.push(Series {
        segments,
        stroke: reference_stroke(),
        class: REFERENCE,
    });
    panel.overflow = overflows(&panel.series, &panel.y);
    (panel, Some(run.label.to_owned()))
}

/// The path panel: the desired path (of the run that logged it longest, the first of those
/// that logged it as long: a run that failed early does not cut it short), every run's path,
/// its vessel outlines at [`OUTLINE_TIMES`] and the desired points then; and the drawn vessel
/// length (m).
pub(crate) fn paths_panel(runs: &Runs<'_>) -> (Panel, f64) {
    let reference = runs
        .runs
        .iter()
        .filter_map(|run| Some((run.get("t")?, run.get("x_d")?, run.get("y_d")?)))
        .fold(
            None,
            |longest: Option<(&[f64], &[f64], &[f64])>, r| match longest {
                Some(l) if l.0.len() >= r.0.len() => Some(l),
                _ => Some(r),
            },
        );
    let reference_segments = reference.map_or_else(Vec::new, |(_, x, y)| finite_segments(x, y));
    let mut missing = Vec::new();
    let mut paths = Vec::new();
    for run in runs.drawing_order() {
        match (run.get("x"), run.get("y")) {
            (Some(x), Some(y)) => paths.push((run, finite_segments(x, y))),
            _ => missing.insert(0, run.label.to_owned()),
        }
    }
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let all = reference_segments
        .iter()
        .chain(paths.iter().flat_map(|(_, s)| s));
    for &(x, y) in all.flatten() {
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

    let mut series: Vec<Series> = paths
        .iter()
        .map(|(run, segments)| Series {
            segments: segments
                .iter()
                .map(|s| decimate_distance(s, tolerance))
                .collect(),
            stroke: run.stroke.clone(),
            class: RUN,
        })
        .collect();
    // The reference last, thin, so that it stays visible where the paths lie on it.
    series.push(Series {
        segments: reference_segments
            .iter()
            .map(|s| decimate_distance(s, tolerance))
            .collect(),
        stroke: reference_stroke(),
        class: REFERENCE,
    });

    let mut marks = Vec::new();
    for &t in &OUTLINE_TIMES {
        for run in runs.drawing_order() {
            let (Some(ts), Some(xs), Some(ys), Some(phis)) =
                (run.get("t"), run.get("x"), run.get("y"), run.get("phi"))
            else {
                continue;
            };
            if let Some(i) = index_at(ts, t) {
                let (x, y, phi) = (xs[i], ys[i], phis[i]);
                if x.is_finite() && y.is_finite() && phi.is_finite() {
                    marks.push(Mark::Ship {
                        x,
                        y,
                        phi,
                        length: ship_length,
                        color: run.stroke.color,
                    });
                }
            }
        }
        let Some((ts, xs, ys)) = reference else {
            continue;
        };
        if let Some(i) = index_at(ts, t) {
            let (x, y) = (xs[i], ys[i]);
            if x.is_finite() && y.is_finite() {
                marks.push(Mark::Dot { x, y });
                // Placed beside the dot when drawn, clear of the paths and the other labels.
                marks.push(Mark::Label {
                    x,
                    y,
                    text: format!("t = {t:.0} s"),
                });
            }
        }
    }
    for (run, segments) in &paths {
        if run.trace.failed_at().is_some()
            && let Some(&(x, y)) = segments.last().and_then(|s| s.last())
        {
            marks.push(Mark::Cross {
                x,
                y,
                color: run.stroke.color,
            });
        }
    }
    // Room for the labels outside the curves.
    let pad = span * 0.14;
    let panel = Panel {
        caption: String::new(),
        x: Axis::linear(x0 - pad, x1 + pad, 6.0, "x [m]"),
        y: Axis::linear(y0 - pad, y1 + pad, 6.0, "y [m]"),
        overflow: Vec::new(),
        series,
        marks,
        equal_aspect: true,
        missing,
    };
    (panel, ship_length)
}

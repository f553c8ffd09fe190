//! The figures of path following and of thrusters (BOATS §2, §4), for runs that have them: the
//! route and the track on a north-east map (x north, up; y east, right, as MSS draws its
//! Otter's), the cross-track error `y_e` with the heading ψ against the LOS observer's ψ_d, and
//! each thruster's shaft speed `n_NAME` between its limits `n_min`, `n_max`. The columns are
//! named by the log's declarations (`coxswain::log`), the route and the limits read from each
//! run's trace; a set of runs with no route (no thrusters) gets no such figure.

use coxswain::log::{PSI_D_COLUMN, THRUSTER_COLUMNS, Y_E_COLUMN};

use super::axes::Axis;
use super::data::{Run, decimate_distance, finite_segments};
use super::draw::{LegendEntry, Mark, Panel, REFERENCE, RUN, Series, Symbol};
use super::numbers::{peak, per_run, rms};
use super::panels::{reference_stroke, time_panel};
use super::scene::{Markup, Stroke};
use super::setting::{Body, Setting};

/// The route of the first run that followed one.
fn route<'a>(s: &Setting<'_, 'a>) -> Option<&'a [[f64; 2]]> {
    s.runs
        .runs
        .iter()
        .map(|r| r.trace.route())
        .find(|w| w.len() >= 2)
}

/// The map: the route's legs (dashed) through its waypoints (dots), and every run's track, on
/// axes of equal scale, east to the right and north up; `None` if no run followed a route.
pub(crate) fn route_map(s: &Setting<'_, '_>) -> Option<Body> {
    let waypoints = route(s)?;
    // (east, north) = (y, x).
    let legs: Vec<(f64, f64)> = waypoints.iter().map(|w| (w[1], w[0])).collect();
    let mut missing = Vec::new();
    let mut tracks = Vec::new();
    for run in s.runs.drawing_order() {
        match (run.get("x"), run.get("y")) {
            (Some(x), Some(y)) => tracks.push((run, finite_segments(y, x))),
            _ => missing.insert(0, run.label.to_owned()),
        }
    }
    let points = legs
        .iter()
        .chain(tracks.iter().flat_map(|(_, p)| p.iter().flatten()));
    let (mut e0, mut e1, mut n0, mut n1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(e, n) in points {
        e0 = e0.min(e);
        e1 = e1.max(e);
        n0 = n0.min(n);
        n1 = n1.max(n);
    }
    let span = (e1 - e0).max(n1 - n0).max(1e-6);
    let tolerance = span / 1500.0;
    let mut series: Vec<Series> = tracks
        .iter()
        .map(|(run, pieces)| Series {
            segments: pieces
                .iter()
                .map(|p| decimate_distance(p, tolerance))
                .collect(),
            stroke: run.stroke.clone(),
            class: RUN,
        })
        .collect();
    // The route last and thin, so that it stays visible where a track lies on it.
    series.push(Series {
        segments: vec![legs.clone()],
        stroke: reference_stroke(),
        class: REFERENCE,
    });
    let mut marks: Vec<Mark> = legs.iter().map(|&(x, y)| Mark::Dot { x, y }).collect();
    for (run, pieces) in &tracks {
        if run.trace.failed_at().is_some()
            && let Some(&(x, y)) = pieces.last().and_then(|p| p.last())
        {
            marks.push(Mark::Cross {
                x,
                y,
                color: run.stroke.color,
            });
        }
    }
    let pad = span * 0.06;
    let panel = Panel {
        caption: String::new(),
        x: Axis::linear(e0 - pad, e1 + pad, 6.0, "y (east) [m]"),
        y: Axis::linear(n0 - pad, n1 + pad, 6.0, "x (north) [m]"),
        overflow: Vec::new(),
        series,
        marks,
        equal_aspect: true,
        missing,
    };
    let mut caption = format!(
        "The route (dashed: its {} waypoints as given, the dots, joined by its legs; the \
         guidance follows them densified, on the same lines) and the track of {} in the \
         north-east plane, on axes of equal scale: north x up, east y to the right.",
        waypoints.len(),
        s.all,
    );
    let reached = |r: &Run<'_>| {
        let w = r.get("waypoint")?;
        w.iter().rev().find(|v| v.is_finite()).map(|v| v - 1.0)
    };
    let counts: Vec<String> = s
        .runs
        .runs
        .iter()
        .filter_map(|r| Some(format!("{} {:.0}", r.label, reached(r)?)))
        .collect();
    if !counts.is_empty() {
        caption.push_str(&format!(
            " Waypoints reached (switches of the active waypoint on the densified route): {}.",
            counts.join(", ")
        ));
    }
    let extras = vec![
        LegendEntry {
            label: "route".to_owned(),
            markup: Markup::Plain,
            symbol: Symbol::Line(reference_stroke()),
        },
        LegendEntry {
            label: "waypoint".to_owned(),
            markup: Markup::Plain,
            symbol: Symbol::Dot,
        },
    ];
    Some(Body {
        caption,
        rows: 1,
        col_fracs: vec![1.0],
        panels: vec![panel],
        extras,
    })
}

/// A thin solid line of a run's colour: the style of its desired heading ψ_d beside its ψ.
fn desired_stroke(run: &Run<'_>) -> Stroke {
    Stroke::dashed(run.stroke.color, 1.0, &[4.0, 3.0])
}

/// The route's errors: the cross-track error `y_e` over the whole run, and the heading ψ with
/// the LOS observer's ψ_d; `None` if no run followed a route.
pub(crate) fn route_errors(s: &Setting<'_, '_>) -> Option<Body> {
    let (runs, full, wide) = (s.runs, s.full, s.wide);
    let (y_e, psi_d) = (Y_E_COLUMN.name, PSI_D_COLUMN.name);
    if !runs.runs.iter().any(|r| r.get(y_e).is_some()) {
        return None;
    }
    let y_panel = time_panel(
        runs,
        y_e,
        full,
        wide,
        "(a) cross-track error y_e, whole run".into(),
        "y_e [m]",
    );
    let mut heading = time_panel(
        runs,
        "phi",
        full,
        wide,
        "(b) heading ψ (solid) and the desired heading ψ_d (thin, dashed)".into(),
        "ψ [rad]",
    );
    // Each run's ψ_d under the runs' ψ, in its colour; the axis then spans both.
    let (mut lo, mut hi) = (heading.y.lo, heading.y.hi);
    for run in runs.drawing_order() {
        let (Some(t), Some(d)) = (run.get("t"), run.get(psi_d)) else {
            continue;
        };
        let pieces = super::data::windowed(t, d, full, |v| v);
        for &(_, v) in pieces.iter().flatten() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        heading.series.insert(
            0,
            Series {
                segments: pieces
                    .iter()
                    .map(|p| super::data::decimate_min_max(p, full.0, full.1, wide))
                    .collect(),
                stroke: desired_stroke(run),
                class: REFERENCE,
            },
        );
    }
    if lo < heading.y.lo || hi > heading.y.hi {
        heading.y = Axis::padded(lo, hi, "ψ [rad]");
        heading.overflow.clear();
    }
    let mut caption = format!(
        "(a) The cross-track error y_e (column {y_e}) of the leg followed at each step: positive \
         to the leg's left; it jumps where the active waypoint switches. (b) The heading ψ \
         (column phi, unwrapped) and the desired heading ψ_d the LOS observer gives the \
         autopilot (column {psi_d}), whole run."
    );
    if let Some(r) = per_run(runs, "m", |r| rms(r, y_e, full)) {
        caption.push_str(&format!(" RMS y_e over the whole run: {r}."));
    }
    if let Some(p) = per_run(runs, "m", |r| peak(r, y_e, full).map(|p| p.0)) {
        caption.push_str(&format!(" max |y_e|: {p}."));
    }
    Some(Body {
        caption,
        rows: 2,
        col_fracs: vec![1.0],
        panels: vec![y_panel, heading],
        extras: Vec::new(),
    })
}

/// The thrusters' shaft speeds: one panel per thruster of the first run that has thrusters,
/// `n_NAME` of every run with its limits `n_min`, `n_max` dashed; `None` without thrusters.
pub(crate) fn thrusters(s: &Setting<'_, '_>) -> Option<Body> {
    let (runs, full, wide) = (s.runs, s.full, s.wide);
    let limits = runs
        .runs
        .iter()
        .map(|r| r.trace.thruster_limits())
        .find(|l| !l.is_empty())?;
    let pattern = THRUSTER_COLUMNS[1].0;
    let mut panels = Vec::new();
    let mut caption = format!(
        "Each thruster's shaft speed (column {pattern}, held over the period from t_k, BOATS §2) \
         over the whole run, between its limits n_min and n_max (dashed), which allocation's \
         commands are clipped to."
    );
    for (i, &(name, n_min, n_max)) in limits.iter().enumerate() {
        let column = pattern.replace("NAME", name);
        let letter = char::from(b'a' + (i % 26) as u8);
        let mut panel = time_panel(
            runs,
            &column,
            full,
            wide,
            format!("({letter}) shaft speed of {name}, limits dashed"),
            &format!("n_{name} [rad/s]"),
        );
        let (lo, hi) = (panel.y.lo.min(n_min), panel.y.hi.max(n_max));
        if lo < panel.y.lo || hi > panel.y.hi {
            panel.y = Axis::padded(lo, hi, &format!("n_{name} [rad/s]"));
            panel.overflow.clear();
        }
        for bound in [n_min, n_max] {
            panel.series.insert(
                0,
                Series {
                    segments: vec![vec![(full.0, bound), (full.1, bound)]],
                    stroke: reference_stroke(),
                    class: REFERENCE,
                },
            );
        }
        caption.push_str(&format!(
            " {name}: n_min = {n_min} rad/s, n_max = {n_max} rad/s."
        ));
        panels.push(panel);
    }
    Some(Body {
        caption,
        rows: panels.len(),
        col_fracs: vec![1.0],
        panels,
        extras: vec![LegendEntry {
            label: "n_min, n_max".to_owned(),
            markup: Markup::Plain,
            symbol: Symbol::Line(reference_stroke()),
        }],
    })
}

//! A figure of a set of runs, built in two steps: the body of its kind (caption, grid, panels,
//! legend entries beyond the runs', by `bodies`, `nis` and `sea`), then what every figure
//! shares (the runs it cannot show, the failed runs, the legend of the runs, the panels of the
//! steady-state window left out when no run reached it, title, heading and size).

use super::bodies::{declared, errors, estimates, inputs, paths, velocities};
use super::data::Runs;
use super::draw::{Figure, LegendEntry, Panel, Symbol};
use super::kinds::{self, Kind, Naming};
use super::nis::nis;
use super::route::{route_errors, route_map, thrusters};
use super::scene::Markup;
use super::sea::sea_panels;
use super::setting::{Body, Setting, join_labels};
use super::size::FigureWidth;

/// Keeps the panels of the whole run of a figure laid out in `rows` rows of `columns`: the
/// left column of a figure of two, the top panel of one of a column (D_u, D_r), lettered
/// again (a), (b), …; the figure's rows and columns after.
fn whole_run_only(panels: &mut Vec<Panel>, rows: usize, columns: usize) -> (usize, Vec<f64>) {
    let kept: Vec<Panel> = std::mem::take(panels)
        .into_iter()
        .step_by(columns.max(1))
        .take(if columns == 1 { 1 } else { rows })
        .collect();
    *panels = kept;
    for (panel, letter) in panels.iter_mut().zip('a'..='z') {
        if panel.caption.starts_with('(') && panel.caption[1..].chars().nth(1) == Some(')') {
            let rest = &panel.caption[panel.caption.char_indices().nth(3).map_or(0, |(i, _)| i)..];
            panel.caption = format!("({letter}){rest}");
        }
    }
    (panels.len(), vec![1.0])
}

/// Builds the figure of `kind`, or `None` if no run has any of its signals. The tracking
/// task's figures (`paths`, `errors`) are not drawn for a set of runs that all follow a
/// route: their desired point is not what such a run steers toward (BOATS §4), and the
/// `route` and `route-errors` figures show what it does.
pub(crate) fn build(
    kind: Kind,
    runs: &Runs<'_>,
    naming: &Naming,
    width: Option<FigureWidth>,
) -> Option<Figure> {
    if matches!(kind, Kind::Paths | Kind::Errors) && all_follow_routes(runs) {
        return None;
    }
    let (size, px) = kind.size(width);
    let s = Setting::new(kind, runs, naming, size.0);
    let body = match kind {
        Kind::Paths => paths(&s),
        Kind::Errors => errors(&s),
        Kind::Du | Kind::Dr => estimates(&s, kind == Kind::Du),
        Kind::Declared(i) => declared(&s, kinds::declared(i)),
        Kind::Inputs => inputs(&s),
        Kind::Velocities => velocities(&s),
        Kind::Nis => nis(&s)?,
        Kind::Route => route_map(&s)?,
        Kind::RouteErrors => route_errors(&s)?,
        Kind::Thrusters => thrusters(&s)?,
        Kind::Sea => {
            let (caption, panels, extras) = sea_panels(runs, (s.full, s.zoom), (s.left, s.right))?;
            Body {
                caption,
                rows: 5,
                col_fracs: s.two_cols.clone(),
                panels,
                extras,
            }
        }
    };
    finish(kind, &s, naming, (size, px), body)
}

/// Whether every run of the set follows a route (its trace holds two waypoints or more).
fn all_follow_routes(runs: &Runs<'_>) -> bool {
    !runs.runs.is_empty() && runs.runs.iter().all(|r| r.trace.route().len() >= 2)
}

/// The figure of `kind` with `body`: the runs none of its panels shows named in the caption
/// and the legend, the failed runs' marks explained, the legend of the runs, the panels of the
/// steady-state window left out if no run reached it; `None` if no panel shows a run.
fn finish(
    kind: Kind,
    s: &Setting<'_, '_>,
    naming: &Naming,
    (size, px): ((u32, u32), (u32, u32)),
    body: Body,
) -> Option<Figure> {
    let Body {
        mut caption,
        rows,
        col_fracs,
        mut panels,
        extras,
    } = body;
    if !panels.iter().any(Panel::has_runs) {
        return None;
    }
    let runs = s.runs;
    let labels = runs.labels();
    // The runs left out of every panel, for want of the figure's signals.
    let absent: Vec<&str> = labels
        .iter()
        .copied()
        .filter(|label| panels.iter().all(|p| p.missing.iter().any(|m| m == label)))
        .collect();
    for panel in &mut panels {
        panel.missing.retain(|m| !absent.contains(&m.as_str()));
    }
    if !absent.is_empty() {
        caption.push_str(&format!(
            " Not shown: {} (the run does not record these signals).",
            join_labels(&absent)
        ));
    }
    let failed: Vec<String> = runs
        .runs
        .iter()
        .filter_map(|r| {
            let t = r.trace.failed_at()?;
            Some(format!("{} failed after t = {t:.3} s", r.label))
        })
        .collect();
    if !failed.is_empty() {
        caption.push_str(&format!(
            " ×: where {} (its last good step); a run that diverged does not set the axes, \
             its values beyond them are marked off scale.",
            join_labels(&failed.iter().map(String::as_str).collect::<Vec<_>>())
        ));
    }
    let mut legend: Vec<LegendEntry> = runs
        .runs
        .iter()
        .map(|run| LegendEntry {
            label: if absent.contains(&run.label) {
                format!("{} (not recorded)", run.label)
            } else {
                run.label.to_owned()
            },
            markup: Markup::Plain,
            symbol: Symbol::Line(run.stroke.clone()),
        })
        .collect();
    legend.extend(extras);
    debug_assert_eq!(
        col_fracs,
        kind.columns(),
        "Kind::columns lists {kind:?}'s columns"
    );
    let (mut rows, mut col_fracs) = (rows, col_fracs);
    if !runs.steady && kind.plots_steady_window() {
        (rows, col_fracs) = whole_run_only(&mut panels, rows, col_fracs.len());
        caption.push_str(&format!(
            " Without the panels of the last {}: every run failed before the steady-state \
             window began.",
            s.zoom_len
        ));
    }
    let title = naming.title(kind);
    Some(Figure {
        stem: naming.stem(kind),
        heading: naming.heading(kind, &title),
        title,
        caption,
        size,
        px,
        legend,
        rows,
        col_fracs,
        panels,
    })
}

//! What the body of every kind of figure is drawn against ([`Setting`]: the runs, the time
//! windows, the pixel columns) and what it gives back ([`Body`]).

use super::data::Runs;
use super::draw::{LegendEntry, Panel, layout_columns, plot_columns};
use super::kinds::{Kind, Naming};

/// What the body of a figure is drawn against: the runs, the time windows and the pixel
/// columns the series are decimated to, and how the captions name the runs.
pub(crate) struct Setting<'r, 'a> {
    pub runs: &'r Runs<'a>,
    /// Whether the figure is one of the paper's (the captions add what to look for).
    pub paper: bool,
    /// The whole run.
    pub full: (f64, f64),
    /// The last part of the run, the steady-state window.
    pub zoom: (f64, f64),
    /// The length of `zoom` as captions quote it ("100 s").
    pub zoom_len: String,
    /// The pixel columns of a panel the figure's full width.
    pub wide: usize,
    /// The pixel columns of a panel of the left and of the right column, as laid out.
    pub left: usize,
    pub right: usize,
    /// The figure's columns, as fractions of its width.
    pub two_cols: Vec<f64>,
    /// The runs' labels, "A, B and C".
    pub all: String,
    /// The first run's label.
    pub first: &'a str,
}

impl<'r, 'a> Setting<'r, 'a> {
    pub(crate) fn new(kind: Kind, runs: &'r Runs<'a>, naming: &Naming, width: u32) -> Self {
        let zoom = runs.zoom_window();
        let two_cols = kind.columns().to_vec();
        // The decimation follows the columns as laid out (one, if stacked).
        let laid_out = layout_columns(f64::from(width), &two_cols);
        let labels = runs.labels();
        Self {
            runs,
            paper: naming.is_paper(),
            full: runs.full_window(),
            zoom,
            zoom_len: format!("{:.0} s", zoom.1 - zoom.0),
            wide: plot_columns(width, 1.0),
            left: plot_columns(width, laid_out[0]),
            right: plot_columns(width, laid_out[laid_out.len() - 1]),
            two_cols,
            all: join_labels(&labels),
            first: labels.first().copied().unwrap_or(""),
        }
    }
}

/// The part of a figure its kind decides.
pub(crate) struct Body {
    /// The caption so far.
    pub caption: String,
    /// The rows of panels.
    pub rows: usize,
    /// The columns of panels, as fractions of the width ([`Kind::columns`]).
    pub col_fracs: Vec<f64>,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Legend entries after the runs' (reference curves, marks).
    pub extras: Vec<LegendEntry>,
}

/// "A", "A and B", "A, B and C".
pub(crate) fn join_labels(labels: &[&str]) -> String {
    match labels {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

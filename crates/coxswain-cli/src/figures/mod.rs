//! Figures of labelled runs: paths, tracking errors, D_u, D_r, the figures a controller
//! declares of its own channels (FT-ORDCL's weight norms), control inputs (the paper's six,
//! SPEC §10) and body velocities, every run on the same axes.
//!
//! Each figure is described once as data (panels, series already decimated, legend), drawn once
//! as an SVG document with real text in the embedded DejaVu Sans, and that document is the
//! source of the other two files: the PNG is rendered from it by resvg and the PDF converted
//! from it by svg2pdf, both with a font database that holds the embedded font only. So the three
//! files show the same picture, on any machine.
//!
//! The modules, each using only those before it: `font` (the embedded font and its metrics),
//! `scene` (the SVG writer), `axes` (ranges, ticks, labels), `data` (the runs and their
//! samples), `draw` (the layout of a figure into a scene), `kinds` (the kinds of figure, their
//! sizes and naming), `panels` (the panels the figures are made of), `setting` (what a kind's
//! figure is drawn against), `bodies`, `nis` and `sea` (each kind's caption and panels; `sea_spectrum` the sea figure's spectral numbers), `build` (a figure: its kind's body and what every figure
//! shares), `render` (SVG → PNG and PDF), and this one, which draws a set of runs' figures in parallel. `size` (the
//! printed width, `--figure-width`) stands apart, used by `kinds` and by the sweep's plots.

pub(crate) mod axes;
mod bodies;
mod build;
pub(crate) mod data;
mod draw;
pub(crate) mod embed;
pub(crate) mod fit;
pub(crate) mod font;
mod kinds;
mod nis;
mod numbers;
mod panels;
mod pdf_order;
mod place;
pub(crate) mod render;
mod route;
pub(crate) mod scene;
mod sea;
mod sea_spectrum;
mod setting;
pub mod size;

#[cfg(test)]
pub(crate) mod layout_tests;
#[cfg(test)]
mod run_state_tests;
#[cfg(test)]
pub(crate) mod synthetic;
#[cfg(test)]
pub(crate) mod tests;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use rayon::prelude::*;

pub use data::FigureRun;
pub use kinds::Naming;
pub use render::{PNG_SCALE, Rgba, rasterize};
pub use size::{FigureArgs, FigureWidth};

use coxswain_studies::trace::Trace;

/// One figure written by [`render_runs`] or [`render_case`].
#[derive(Debug, Clone, PartialEq)]
pub struct FigureInfo {
    /// The figure's number (with [`Naming::Paper`] 1–12 as in the paper, 13 and 14 for the
    /// body velocities; with [`Naming::Plain`] 1–7 in the order of the kinds).
    pub number: u32,
    /// The file stem, e.g. `fig01-case1-paths`; the files are `<stem>.svg`, `<stem>.png` and
    /// `<stem>.pdf`.
    pub stem: String,
    /// A one-line title (with [`Naming::Paper`], the image shows it after `Fig. <number>`).
    pub title: String,
    /// What the figure shows and what to look for in it.
    pub caption: String,
    /// The SVG file.
    pub svg_path: PathBuf,
    /// The PNG file, rendered from the SVG.
    pub png_path: PathBuf,
    /// The PDF file (one page), converted from the SVG.
    pub pdf_path: PathBuf,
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

/// The size (width, height) in CSS pixels of the figure with file stem `stem` (a paper stem
/// such as `fig01-case1-paths` or a plain one such as `paths`) at its default width: the SVG's
/// `width` and `height`, and the PDF page at 96 pixels to the inch. The PNG has
/// [`PNG_SCALE`] times as many pixels each way ([`png_size`]).
pub fn figure_size(stem: &str) -> Option<(u32, u32)> {
    figure_size_at(stem, None)
}

/// The PNG's pixel size of a figure of CSS size `size` (see [`figure_size`]).
pub fn png_size(size: (u32, u32)) -> (u32, u32) {
    (size.0 * PNG_SCALE, size.1 * PNG_SCALE)
}

/// The CSS pixel size of the figure `stem` drawn `width` wide (`None`: its default width).
pub fn figure_size_at(stem: &str, width: Option<FigureWidth>) -> Option<(u32, u32)> {
    kinds::kinds()
        .iter()
        .find(|k| stem == k.slug() || stem.ends_with(&format!("-{}", k.slug())))
        .map(|k| k.size(width).1)
}

/// Draws the figures of `runs` (at least one; the first is drawn on top, each in its own colour
/// and dash pattern) into `dir` (created if missing), named as `naming` says: paths, errors,
/// D_u, D_r, the figures the registered controllers declare of their channels (FT-ORDCL's
/// weight norms), inputs and velocities, in that order, each as `<stem>.svg`, `<stem>.png`
/// and `<stem>.pdf`, every file written atomically. A run without a panel's signals is left out
/// of that panel; a figure none of whose runs has its signals is not written and not listed.
/// The figures are drawn in parallel.
pub fn render_runs(runs: &[FigureRun<'_>], dir: &Path, naming: &Naming) -> Result<Vec<FigureInfo>> {
    render_runs_at(runs, dir, naming, None)
}

/// [`render_runs`] with every figure `width` wide (`None`: each its default width, 3.5 or
/// 7 in; see [`size`]).
pub fn render_runs_at(
    runs: &[FigureRun<'_>],
    dir: &Path,
    naming: &Naming,
    width: Option<FigureWidth>,
) -> Result<Vec<FigureInfo>> {
    render_runs_steady(runs, dir, naming, width, true, &|| {})
}

/// How many figure kinds [`render_runs`] considers (each calls the `done` of
/// [`render_runs_steady`] once, drawn or not).
pub fn figure_kinds() -> usize {
    kinds::kinds().len()
}

/// The stems of the figures with panels of the steady-state window (the last part of the run:
/// errors, D_u, D_r, inputs, velocities), as `naming` names them, in order.
pub fn steady_window_stems(naming: &Naming) -> Vec<String> {
    kinds::kinds()
        .iter()
        .filter(|k| k.plots_steady_window())
        .map(|&k| naming.stem(k))
        .collect()
}

/// [`render_runs_at`], the figures of [`steady_window_stems`] drawn without their panels of
/// the steady-state window unless `steady_window_reached`: the runs of a comparison that all
/// failed before the steady-state window began have no steady state to show, and a panel of
/// their last seconds titled as one would mislead. Those figures keep their whole-run panels
/// (the inputs of a saturated run that failed, its errors), in one column. `done` is called
/// once per figure kind ([`figure_kinds`]) when it is written or found empty (for progress).
pub fn render_runs_steady(
    runs: &[FigureRun<'_>],
    dir: &Path,
    naming: &Naming,
    width: Option<FigureWidth>,
    steady_window_reached: bool,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<FigureInfo>> {
    if runs.is_empty() {
        bail!("no runs to draw figures of");
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating the figures folder {}", dir.display()))?;
    let mut data = data::Runs::new(runs);
    data.steady = steady_window_reached;
    let written: Vec<Option<FigureInfo>> = kinds::kinds()
        .par_iter()
        .map(|&kind| {
            let Some(figure) = build::build(kind, &data, naming, width) else {
                done();
                return Ok(None);
            };
            let svg = draw::draw(&figure);
            let files = render::write_svg_png_pdf(&svg, &dir.join(&figure.stem), &figure.heading)?;
            done();
            Ok(Some(FigureInfo {
                number: naming.number(kind),
                stem: figure.stem,
                title: figure.title,
                caption: figure.caption,
                svg_path: files.svg,
                png_path: files.png,
                pdf_path: files.pdf,
            }))
        })
        .collect::<Result<_>>()?;
    Ok(written.into_iter().flatten().collect())
}

/// Renders the figures of one case of `coxswain reproduce`: the paper's six (`first_number` to
/// `first_number + 5`: paths, errors, D_u, D_r, weights, inputs) plus the body-velocity figure
/// (number `velocity_number`), FT-ORDCL (`ordcl`) and FT-NN (`nn`) on the same axes, with the
/// stems `fig{NN}-case{case}-{paths,errors,D_u,D_r,weights,inputs,velocities}` in
/// `figures_dir` (created if missing). The result lists them in that order. See
/// [`render_runs`].
pub fn render_case(
    case: u32,
    ordcl: &Trace,
    nn: &Trace,
    figures_dir: &Path,
    first_number: u32,
    velocity_number: u32,
) -> Result<Vec<FigureInfo>> {
    render_case_at(
        case,
        ordcl,
        nn,
        figures_dir,
        (first_number, velocity_number),
        None,
    )
}

/// [`render_case`] with every figure `width` wide (`None`: each its default width);
/// `numbers` is (`first_number`, `velocity_number`).
pub fn render_case_at(
    case: u32,
    ordcl: &Trace,
    nn: &Trace,
    figures_dir: &Path,
    (first_number, velocity_number): (u32, u32),
    width: Option<FigureWidth>,
) -> Result<Vec<FigureInfo>> {
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: ordcl,
        },
        FigureRun {
            label: "FT-NN",
            trace: nn,
        },
    ];
    let naming = Naming::Paper {
        case,
        first_number,
        velocity_number,
    };
    render_runs_at(&runs, figures_dir, &naming, width)
}

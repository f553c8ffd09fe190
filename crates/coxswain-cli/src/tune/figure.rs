//! The convergence figure: every evaluation's objective (dots) and the best so far (a step
//! line) against the evaluation index, drawn as the sweep plots are (one SVG scene, rendered
//! to PNG and converted to PDF with the embedded font). The objective axis is logarithmic when
//! every finite value is positive and they span more than a factor of 30.

use std::path::Path;

use anyhow::Result;

use super::journal::Evaluation;
use crate::figures::FigureWidth;
use crate::figures::axes::{Axis, superscript};
use crate::figures::data::PALETTE;
use crate::figures::fit::fit;
use crate::figures::font::cap_height;
use crate::figures::render::write_svg_png_pdf;
use crate::figures::scene::{Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX};

const INK: Rgb = Rgb::hex(0x282828);
const GRID: Rgb = Rgb::hex(0xE1E1E1);
const H: f64 = 460.0;

/// Draws the figure of `history` into `base`.svg/.png/.pdf, `width` wide; returns (title,
/// caption, SVG).
pub fn convergence(
    history: &[Evaluation],
    objective: &str,
    base: &Path,
    width: Option<FigureWidth>,
) -> Result<(String, String, String)> {
    let (title, caption, scene) = convergence_scene(history, objective, width);
    let svg = scene.finish(&title, &caption);
    write_svg_png_pdf(&svg, base, &title)?;
    Ok((title, caption, svg))
}

/// The figure of `history` as a scene, `width` wide, with its title and caption.
fn convergence_scene(
    history: &[Evaluation],
    objective: &str,
    width: Option<FigureWidth>,
) -> (String, String, Scene) {
    let width = width.unwrap_or(FigureWidth::DOUBLE_COLUMN);
    let finite: Vec<(usize, f64)> = history
        .iter()
        .filter(|e| e.objective.is_finite())
        .map(|e| (e.index, e.objective))
        .collect();
    let mut best = Vec::new();
    let mut so_far = f64::INFINITY;
    for e in history {
        if e.objective < so_far {
            so_far = e.objective;
        }
        if so_far.is_finite() {
            best.push((e.index, so_far));
        }
    }
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(_, v)| {
            (a.min(v), b.max(v))
        });
    let log = !finite.is_empty() && lo > 0.0 && hi / lo > 30.0;
    let label = format!("objective {objective}");
    let yaxis = if finite.is_empty() {
        Axis::padded(0.0, 1.0, &label)
    } else if log {
        Axis::log(lo.log10().floor() as i32, hi.log10().ceil() as i32, &label)
    } else {
        Axis::padded(lo, hi, &label)
    };
    let ty = |v: f64| if log { v.log10() } else { v };
    let xaxis = Axis::padded(
        0.0,
        history.len().saturating_sub(1).max(1) as f64,
        "evaluation",
    );
    let title = "Objective by evaluation".to_string();
    let failed = history.len() - finite.len();
    let caption = format!(
        "{} evaluations over the training draws: dots, each candidate's objective; line, the \
         best so far{}{}.",
        history.len(),
        if failed > 0 {
            format!(" ({failed} with no completed run are not drawn)")
        } else {
            String::new()
        },
        if log { "; logarithmic axis" } else { "" }
    );
    let px = (width.px(), 2 * (H / UNITS_PER_PX / 2.0).round() as u32);
    let (w, h) = (
        (f64::from(px.0) * UNITS_PER_PX).round(),
        (f64::from(px.1) * UNITS_PER_PX).round(),
    );
    let (left, right, top, bottom) = (96.0, 24.0, 48.0, 64.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let x = |i: f64| left + pw * xaxis.fraction(i);
    let y = |v: f64| top + ph * (1.0 - yaxis.fraction(ty(v)));
    let crisp = |v: f64| v.floor() + 0.5;
    let mut scene = Scene::scaled(w as u32, h as u32, px, "convergence-");
    let heading = TextStyle::new(22.0, INK).anchor(Anchor::Middle);
    let heading = fit(&title, &heading, w - 24.0, 1, 0.7);
    scene.text(
        w / 2.0,
        14.0 + cap_height(22.0),
        &heading.lines[0],
        &heading.style,
    );
    let tick = TextStyle::new(15.0, INK).markup(Markup::Plain);
    let grid = Stroke::solid(GRID, 1.0);
    let ink = Stroke::solid(INK, 1.0);
    for &t in &yaxis.ticks {
        let yy = crisp(top + ph * (1.0 - yaxis.fraction(t)));
        scene.line(left, yy, left + pw, yy, &grid);
        let text = if log {
            format!("10{}", superscript(&(t as i32).to_string()))
        } else {
            yaxis.format(t)
        };
        scene.text(
            left - 8.0,
            yy + cap_height(15.0) / 2.0,
            &text,
            &tick.anchor(Anchor::End),
        );
    }
    for &t in &xaxis.ticks {
        let xx = crisp(x(t));
        scene.line(xx, top + ph, xx, top + ph + 5.0, &ink);
        scene.text(
            xx,
            top + ph + 22.0,
            &xaxis.format(t),
            &tick.anchor(Anchor::Middle),
        );
    }
    let ytitle = if log {
        format!("{label}, log scale")
    } else {
        yaxis.title()
    };
    // A long objective's title is shrunk, then shortened with an ellipsis, to the plot's
    // height, so that it neither leaves the figure nor reaches the title.
    let ytitle = fit(
        &ytitle,
        &TextStyle::new(17.0, INK)
            .anchor(Anchor::Middle)
            .rotate(-90.0)
            .markup(Markup::Plain),
        ph,
        1,
        0.7,
    );
    scene.text(
        6.0 + 0.76 * 17.0,
        top + ph / 2.0,
        &ytitle.lines[0],
        &ytitle.style,
    );
    scene.text(
        left + pw / 2.0,
        h - 10.0,
        &xaxis.title(),
        &TextStyle::new(17.0, INK).anchor(Anchor::Middle),
    );
    scene.line(crisp(left), top, crisp(left), top + ph, &ink);
    scene.line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);
    scene.begin_clip(left, top, pw, ph);
    scene.begin_group("evaluations");
    for &(i, v) in &finite {
        scene.circle(x(i as f64), y(v), 2.5, PALETTE[1 % PALETTE.len()]);
    }
    scene.end_group();
    let mut line = Vec::new();
    for (k, &(i, v)) in best.iter().enumerate() {
        if k > 0 {
            line.push((x(i as f64), y(best[k - 1].1)));
        }
        line.push((x(i as f64), y(v)));
    }
    if line.len() > 1 {
        scene.polyline(&line, &Stroke::solid(PALETTE[0], 2.5));
    }
    scene.end_group();
    (title, caption, scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history of `n` evaluations whose objective falls from `start` by `factor` each
    /// generation of eight, with every `failed`-th one without a completed run (`inf`).
    fn history(n: usize, start: f64, factor: f64, failed: usize) -> Vec<Evaluation> {
        (0..n)
            .map(|index| {
                let generation = index / 8;
                let spread = 1.0 + 0.3 * ((index % 8) as f64 / 7.0);
                let objective = if failed > 0 && index % failed == failed - 1 {
                    f64::INFINITY
                } else {
                    start * factor.powi(generation as i32) * spread
                };
                Evaluation {
                    index,
                    generation,
                    values: vec![1.0],
                    objective,
                    failures: usize::from(objective.is_infinite()),
                }
            })
            .collect()
    }

    #[test]
    fn the_convergence_figure_lays_out_at_every_paper_width() {
        // A short linear search, a long one over four decades (log axis, with failures), one
        // evaluation, none completed, and a long objective expression.
        let cases = [
            (history(16, 1.3e3, 0.9, 0), "mean(iae_z_e)"),
            (history(200, 1.3e3, 0.7, 9), "mean(iae_z_e)"),
            (history(1, 4.2e2, 1.0, 0), "mean(iae_z_e)"),
            (history(8, 1.0, 1.0, 1), "mean(iae_z_e)"),
            (
                history(40, 2.0e5, 0.95, 0),
                "mean(iae_z_e) + 10 * p95(ss_max_abs_z_e) + mean(max_abs_tau_u) / 1e5",
            ),
        ];
        for (h, objective) in &cases {
            for width in crate::figures::layout_tests::widths() {
                let (title, caption, scene) = convergence_scene(h, objective, width);
                assert!(!title.is_empty() && caption.contains(&h.len().to_string()));
                crate::figures::layout_tests::check_scene(
                    &scene,
                    &format!("{} evaluations of {objective} at {width:?}", h.len()),
                );
            }
        }
    }
}

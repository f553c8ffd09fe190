//! The convergence figure, three panels over the evaluation index, drawn as the sweep plots
//! are (one SVG scene, rendered to PNG and converted to PDF with the embedded font):
//!
//! - (a) the objective's metric part, `objective − failure_penalty · failures` (the
//!   aggregates over the completed training runs): a dot per candidate and the best candidate
//!   so far (the lowest objective, penalties included) as a step line. Its axis is logarithmic
//!   when every value is positive and they span more than a factor of 30;
//! - (b) each candidate's failed training runs (each adds `failure_penalty` to its objective)
//!   and the best candidate's, so that the penalty is not read as the metric;
//! - (c) the best candidate's parameters, each from its minimum (0) to its maximum (1) as the
//!   optimizer sees it (log-scaled parameters in log), and the optimizer's step size σ in the
//!   same units, by generation.
//!
//! Each panel has a legend above its plot.

use std::path::Path;

use anyhow::Result;

use crate::figures::FigureWidth;
use crate::figures::axes::{Axis, superscript};
use crate::figures::data::PALETTE;
use crate::figures::fit::fit;
use crate::figures::font::cap_height;
use crate::figures::render::write_svg_png_pdf;
use crate::figures::scene::{
    Anchor, Markup, Rgb, Scene, Stroke, TextStyle, UNITS_PER_PX, text_width,
};
use coxswain_studies::tune::journal::Evaluation;
use coxswain_studies::tune::outputs::Study;

const INK: Rgb = Rgb::hex(0x282828);
const GRID: Rgb = Rgb::hex(0xE1E1E1);

/// Draws the figure of `history` into `base`.svg/.png/.pdf, `width` wide; returns (title,
/// caption, SVG).
pub fn convergence(
    history: &[Evaluation],
    study: &Study<'_>,
    base: &Path,
    width: Option<FigureWidth>,
) -> Result<(String, String, String)> {
    let (title, caption, scene) = convergence_scene(history, study, width);
    let svg = scene.finish(&title, &caption);
    write_svg_png_pdf(&svg, base, &title)?;
    Ok((title, caption, svg))
}

/// One series of a panel: a step line or dots, and its legend entry.
struct Series {
    label: String,
    color: Rgb,
    dashed: bool,
    dots: bool,
    points: Vec<(f64, f64)>,
}

/// One panel: its title, y axis and series.
struct Panel {
    title: String,
    axis: Axis,
    log: bool,
    series: Vec<Series>,
    /// The plot's height (drawing units).
    height: f64,
}

/// The metric part of an evaluation's objective (`None` when no training run completed).
fn metric(e: &Evaluation, penalty: f64) -> Option<f64> {
    let m = e.objective - penalty * e.failures as f64;
    (e.objective.is_finite() && m.is_finite()).then_some(m)
}

/// The best evaluation so far at each evaluation (its index in `history`).
fn best_so_far(history: &[Evaluation]) -> Vec<Option<usize>> {
    let mut best: Option<usize> = None;
    history
        .iter()
        .enumerate()
        .map(|(i, e)| {
            if e.objective.is_finite() && best.is_none_or(|b| e.objective < history[b].objective) {
                best = Some(i);
            }
            best
        })
        .collect()
}

fn panels(history: &[Evaluation], study: &Study<'_>) -> Vec<Panel> {
    let best = best_so_far(history);
    let x = |e: &Evaluation| e.index as f64;
    // (a) the metric.
    let dots: Vec<(f64, f64)> = history
        .iter()
        .filter_map(|e| metric(e, study.penalty).map(|m| (x(e), m)))
        .collect();
    let best_metric: Vec<(f64, f64)> = history
        .iter()
        .zip(&best)
        .filter_map(|(e, b)| b.and_then(|b| metric(&history[b], study.penalty).map(|m| (x(e), m))))
        .collect();
    let (lo, hi) = dots
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(_, v)| {
            (a.min(v), b.max(v))
        });
    let log = !dots.is_empty() && lo > 0.0 && hi / lo > 30.0;
    let label = format!("metric {}", study.objective);
    let axis = if dots.is_empty() {
        Axis::padded(0.0, 1.0, &label)
    } else if log {
        Axis::log(lo.log10().floor() as i32, hi.log10().ceil() as i32, &label)
    } else {
        Axis::padded(lo, hi, &label)
    };
    let metric_panel = Panel {
        title: format!(
            "(a) {}, over the completed training runs{}",
            study.objective,
            if log { ", log scale" } else { "" }
        ),
        axis,
        log,
        series: vec![
            Series {
                label: "each candidate".into(),
                color: PALETTE[1],
                dashed: false,
                dots: true,
                points: dots,
            },
            Series {
                label: "best candidate so far".into(),
                color: PALETTE[0],
                dashed: false,
                dots: false,
                points: best_metric,
            },
        ],
        height: 200.0,
    };
    // (b) the failures.
    let failures: Vec<(f64, f64)> = history.iter().map(|e| (x(e), e.failures as f64)).collect();
    let best_failures: Vec<(f64, f64)> = history
        .iter()
        .zip(&best)
        .filter_map(|(e, b)| b.map(|b| (x(e), history[b].failures as f64)))
        .collect();
    let failure_panel = Panel {
        title: format!(
            "(b) failed training runs, of {} (each adds {} to the objective)",
            study.train_runs,
            coxswain_studies::sweep::stats::fmt_num(Some(study.penalty))
        ),
        axis: Axis::linear(0.0, study.train_runs.max(1) as f64, 3.0, "failed runs"),
        log: false,
        series: vec![
            Series {
                label: "each candidate".into(),
                color: PALETTE[1],
                dashed: false,
                dots: true,
                points: failures,
            },
            Series {
                label: "best candidate so far".into(),
                color: PALETTE[0],
                dashed: false,
                dots: false,
                points: best_failures,
            },
        ],
        height: 110.0,
    };
    // (c) the parameters and σ.
    let mut series: Vec<Series> = study
        .names
        .iter()
        .enumerate()
        .map(|(k, name)| Series {
            label: name.clone(),
            color: PALETTE[(k + 2) % PALETTE.len()],
            dashed: false,
            dots: false,
            points: history
                .iter()
                .zip(&best)
                .filter_map(|(e, b)| b.and_then(|b| study.units.get(b)?.get(k).map(|&u| (x(e), u))))
                .collect(),
        })
        .collect();
    // σ of a generation, from its first evaluation to its last.
    let mut sigma = Vec::new();
    for e in history {
        if let Some(&s) = study.sigmas.get(e.generation) {
            sigma.push((x(e), s));
        }
    }
    let top = sigma.iter().fold(1.0f64, |m, &(_, s)| m.max(s));
    series.push(Series {
        label: "σ (step size)".into(),
        color: INK,
        dashed: true,
        dots: false,
        points: sigma,
    });
    let parameter_panel = Panel {
        title: "(c) best candidate's parameters, 0 = minimum, 1 = maximum; σ".into(),
        axis: Axis::linear(0.0, top, 4.0, "in range"),
        log: false,
        series,
        height: 160.0,
    };
    vec![metric_panel, failure_panel, parameter_panel]
}

/// Legend entries flowed into lines `width` wide: each entry's (x offset, line) and the
/// number of lines.
fn flow(labels: &[&str], style: &TextStyle, width: f64) -> (Vec<(f64, usize)>, usize) {
    const SWATCH: f64 = 26.0;
    const GAP: f64 = 18.0;
    let mut at = Vec::new();
    let (mut x, mut line) = (0.0, 0);
    for l in labels {
        let w = SWATCH + text_width(l, style);
        if x > 0.0 && x + w > width {
            x = 0.0;
            line += 1;
        }
        at.push((x, line));
        x += w + GAP;
    }
    (at, line + 1)
}

/// The figure of `history` as a scene, `width` wide, with its title and caption.
fn convergence_scene(
    history: &[Evaluation],
    study: &Study<'_>,
    width: Option<FigureWidth>,
) -> (String, String, Scene) {
    let width = width.unwrap_or(FigureWidth::DOUBLE_COLUMN);
    let panels = panels(history, study);
    let title = "Objective by evaluation".to_string();
    let failed = history.iter().filter(|e| !e.objective.is_finite()).count();
    let caption = format!(
        "{} evaluations over the training draws. (a) The objective's metric part (the objective \
         less {} per failed training run): dots, each candidate; line, the best candidate so \
         far{}. (b) Failed training runs. (c) The best candidate's parameters in the \
         optimizer's units and its step size σ.",
        history.len(),
        coxswain_studies::sweep::stats::fmt_num(Some(study.penalty)),
        if failed > 0 {
            format!(" ({failed} with no completed run have no metric)")
        } else {
            String::new()
        },
    );
    let w = (f64::from(width.px()) * UNITS_PER_PX).round();
    let (left, right) = (96.0, 24.0);
    let pw = w - left - right;
    let legend_style = TextStyle::new(14.0, INK).markup(Markup::Plain);
    let line_h = 22.0;
    // The heights: the title, then per panel its title, legend lines and plot, the x axis.
    let layouts: Vec<(Vec<(f64, usize)>, usize)> = panels
        .iter()
        .map(|p| {
            let labels: Vec<&str> = p.series.iter().map(|s| s.label.as_str()).collect();
            flow(&labels, &legend_style, pw)
        })
        .collect();
    let mut h = 48.0;
    for (p, (_, lines)) in panels.iter().zip(&layouts) {
        h += 26.0 + *lines as f64 * line_h + p.height + 14.0;
    }
    h += 52.0;
    let px = (width.px(), 2 * (h / UNITS_PER_PX / 2.0).ceil() as u32);
    let h = (f64::from(px.1) * UNITS_PER_PX).round();
    let mut scene = Scene::scaled(w as u32, h as u32, px, "convergence-");
    let heading = TextStyle::new(22.0, INK).anchor(Anchor::Middle);
    let heading = fit(&title, &heading, w - 24.0, 1, 0.7);
    scene.text(
        w / 2.0,
        14.0 + cap_height(22.0),
        &heading.lines[0],
        &heading.style,
    );
    let xaxis = Axis::padded(
        0.0,
        history.len().saturating_sub(1).max(1) as f64,
        "evaluation",
    );
    let x = |i: f64| left + pw * xaxis.fraction(i);
    let crisp = |v: f64| v.floor() + 0.5;
    let tick = TextStyle::new(15.0, INK).markup(Markup::Plain);
    let grid = Stroke::solid(GRID, 1.0);
    let ink = Stroke::solid(INK, 1.0);
    let mut top = 48.0;
    for (p, (at, lines)) in panels.iter().zip(&layouts) {
        let panel_title = fit(&p.title, &tick, pw, 1, 0.7);
        scene.text(
            left,
            top + cap_height(15.0),
            &panel_title.lines[0],
            &panel_title.style,
        );
        top += 26.0;
        for (s, &(dx, line)) in p.series.iter().zip(at) {
            let (lx, ly) = (left + dx, top + line as f64 * line_h + 8.0);
            scene.begin_group("legend-entry");
            if s.dots {
                scene.circle(lx + 10.0, ly, 3.0, s.color);
            } else if s.dashed {
                scene.line(
                    lx,
                    ly,
                    lx + 20.0,
                    ly,
                    &Stroke::dashed(s.color, 2.0, &[6.0, 3.0]),
                );
            } else {
                scene.line(lx, ly, lx + 20.0, ly, &Stroke::solid(s.color, 2.5));
            }
            scene.text(
                lx + 26.0,
                ly + cap_height(14.0) / 2.0,
                &s.label,
                &legend_style,
            );
            scene.end_group();
        }
        top += *lines as f64 * line_h;
        let ph = p.height;
        let ty = |v: f64| if p.log { v.log10() } else { v };
        let y = |v: f64| top + ph * (1.0 - p.axis.fraction(ty(v)));
        let mut last_label = f64::NEG_INFINITY;
        for &t in &p.axis.ticks {
            let yy = crisp(top + ph * (1.0 - p.axis.fraction(t)));
            scene.line(left, yy, left + pw, yy, &grid);
            let text = if p.log {
                format!("10{}", superscript(&(t as i32).to_string()))
            } else {
                p.axis.format(t)
            };
            // Tick labels at least a line apart (a short panel has few).
            if (yy - last_label).abs() >= 18.0 {
                scene.text(
                    left - 8.0,
                    yy + cap_height(15.0) / 2.0,
                    &text,
                    &tick.anchor(Anchor::End),
                );
                last_label = yy;
            }
        }
        scene.line(crisp(left), top, crisp(left), top + ph, &ink);
        scene.line(left, crisp(top + ph), left + pw, crisp(top + ph), &ink);
        scene.begin_clip(left, top, pw, ph);
        for s in &p.series {
            scene.begin_group("series");
            if s.dots {
                for &(i, v) in &s.points {
                    scene.circle(x(i), y(v), 2.5, s.color);
                }
            } else {
                let mut line = Vec::new();
                for (k, &(i, v)) in s.points.iter().enumerate() {
                    if k > 0 {
                        line.push((x(i), y(s.points[k - 1].1)));
                    }
                    line.push((x(i), y(v)));
                }
                if line.len() > 1 {
                    let stroke = if s.dashed {
                        Stroke::dashed(s.color, 2.0, &[6.0, 3.0])
                    } else {
                        Stroke::solid(s.color, 2.5)
                    };
                    scene.polyline(&line, &stroke);
                }
            }
            scene.end_group();
        }
        scene.end_group();
        top += ph + 14.0;
    }
    // The shared x axis under the last panel.
    let axis_y = top - 14.0;
    for &t in &xaxis.ticks {
        let xx = crisp(x(t));
        scene.line(xx, axis_y, xx, axis_y + 5.0, &ink);
        scene.text(
            xx,
            axis_y + 22.0,
            &xaxis.format(t),
            &tick.anchor(Anchor::Middle),
        );
    }
    scene.text(
        left + pw / 2.0,
        h - 10.0,
        &xaxis.title(),
        &TextStyle::new(17.0, INK).anchor(Anchor::Middle),
    );
    (title, caption, scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history of `n` evaluations whose objective falls from `start` by `factor` each
    /// generation of eight, with every `failed`-th one without a completed run (`inf`) and
    /// every `partly`-th one with one failed run of three (penalty 1e3 added).
    fn history(n: usize, start: f64, factor: f64, failed: usize) -> Vec<Evaluation> {
        (0..n)
            .map(|index| {
                let generation = index / 8;
                let spread = 1.0 + 0.3 * ((index % 8) as f64 / 7.0);
                let metric = start * factor.powi(generation as i32) * spread;
                let (objective, failures) = if failed > 0 && index % failed == failed - 1 {
                    (f64::INFINITY, 3)
                } else if index % 5 == 4 {
                    (metric + 1e3, 1)
                } else {
                    (metric, 0)
                };
                Evaluation {
                    index,
                    generation,
                    values: vec![1.0, 2.0],
                    objective,
                    failures,
                }
            })
            .collect()
    }

    fn study<'a>(h: &[Evaluation], objective: &'a str) -> Study<'a> {
        Study {
            objective,
            penalty: 1e3,
            train_runs: 3,
            names: vec!["controller.k_z1".into(), "controller.gamma_u".into()],
            units: h
                .iter()
                .map(|e| vec![0.5 + 0.01 * e.generation as f64, 0.2])
                .collect(),
            sigmas: (0..=h.len() / 8)
                .map(|g| 0.3 * 0.9f64.powi(g as i32))
                .collect(),
        }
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
            let s = study(h, objective);
            for width in crate::figures::layout_tests::widths() {
                let (title, caption, scene) = convergence_scene(h, &s, width);
                assert!(!title.is_empty() && caption.contains(&h.len().to_string()));
                crate::figures::layout_tests::check_scene(
                    &scene,
                    &format!("{} evaluations of {objective} at {width:?}", h.len()),
                );
            }
        }
    }

    /// The metric panel shows the objective less the penalties: a candidate with one failed
    /// run of metric m and objective m + 1000 is drawn at m, and the failures panel at 1.
    #[test]
    fn the_metric_and_the_failures_are_drawn_apart_with_a_legend() {
        let h = history(16, 1.3e2, 0.9, 0);
        let s = study(&h, "mean(iae_z_e)");
        let p = panels(&h, &s);
        assert_eq!(p.len(), 3);
        let e = &h[4];
        assert_eq!(e.failures, 1);
        let drawn = p[0].series[0]
            .points
            .iter()
            .find(|(i, _)| *i == 4.0)
            .unwrap()
            .1;
        assert!((drawn - (e.objective - 1e3)).abs() < 1e-9, "{drawn}");
        // Every metric dot lies within the metric's own range, far below the penalty.
        assert!(p[0].series[0].points.iter().all(|&(_, v)| v < 2e2));
        assert_eq!(p[1].series[0].points[4], (4.0, 1.0));
        // The legend names the parameters and σ.
        let labels: Vec<&str> = p[2].series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(
            labels,
            ["controller.k_z1", "controller.gamma_u", "σ (step size)"]
        );
        let (_, _, scene) = convergence_scene(&h, &s, None);
        let texts: Vec<&str> = scene.text_boxes().iter().map(|b| b.text.as_str()).collect();
        for l in ["each candidate", "best candidate so far", "σ (step size)"] {
            assert!(texts.contains(&l), "{l} not in {texts:?}");
        }
    }
}

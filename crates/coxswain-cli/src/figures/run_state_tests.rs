//! Tests of how the figures draw saturated and failed runs: the applied input beside the
//! command with the actuator's limits, a cross where a run failed, and a diverging run that
//! does not set the axes.

use super::build::build;
use super::data::Runs;
use super::draw::{Mark, REFERENCE, RUN};
use super::kinds::{Kind, Naming};
use super::synthetic::synthetic_trace;
use super::*;

/// `trace`'s first `rows` rows with the extra columns `extra(name, t, row)` after its own and
/// every value of column `scaled` multiplied by `factor(t)`.
fn reshaped(
    trace: &Trace,
    rows: usize,
    extra: &[&'static str],
    scaled: &str,
    factor: impl Fn(f64) -> f64,
    value: impl Fn(&str, &Trace, usize) -> f64,
) -> Trace {
    let names: Vec<&'static str> = trace
        .names()
        .iter()
        .copied()
        .chain(extra.iter().copied())
        .collect();
    let mut out = Trace::new(
        trace.scenario.clone(),
        trace.controller.clone(),
        names.clone(),
    );
    for k in 0..rows {
        let t = trace.col("t")[k];
        out.push_row(names.iter().map(|n| match trace.get(n) {
            Some(c) if *n == scaled => c[k] * factor(t),
            Some(c) => c[k],
            None => value(n, trace, k),
        }));
    }
    out
}

#[test]
fn a_diverging_failed_run_is_marked_and_does_not_set_the_axes() {
    let good = synthetic_trace("ft-ordcl", 1e-3, 3001);
    // Half the run (t = 0–150 s), its surge force growing e-fold every 5 s from t = 100 s: ten
    // e-folds, about 2e4 times the completed run's forces by the end.
    let mut bad = reshaped(
        &synthetic_trace("ft-nn", 1e-1, 3001),
        1501,
        &[],
        "tau_u",
        |t| ((t - 100.0).max(0.0) / 5.0).exp(),
        |_, _, _| 0.0,
    );
    bad.set_failed_at(150.0);
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: &good,
        },
        FigureRun {
            label: "FT-NN",
            trace: &bad,
        },
    ];
    let data = Runs::new(&runs);
    let figure = build(Kind::Inputs, &data, &Naming::Plain { subject: None }, None).unwrap();
    let whole = &figure.panels[0];
    let peak = good
        .col("tau_u")
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    // The axis is the completed run's (its padded range), not the diverging run's ~1e9 N.
    assert!(
        whole.y.hi < 2.0 * peak && whole.y.lo > -2.0 * peak,
        "{:?}",
        (whole.y.lo, whole.y.hi)
    );
    assert!(
        !whole.overflow.is_empty(),
        "the excursion is marked off scale"
    );
    let crosses: Vec<(f64, f64)> = whole
        .marks
        .iter()
        .filter_map(|m| match m {
            Mark::Cross { x, y, .. } => Some((*x, *y)),
            _ => None,
        })
        .collect();
    assert_eq!(
        crosses,
        [(bad.col("t")[1500], bad.col("tau_u")[1500])],
        "a cross on its last sample"
    );
    assert!(
        figure
            .caption
            .contains("×: where FT-NN failed after t = 150.000 s"),
        "{}",
        figure.caption
    );
    // Its last 100 s window (t = 200–300 s) holds no sample of the failed run: no cross there.
    assert!(figure.panels[1].marks.is_empty());
    // The paths figure marks it too.
    let paths = build(Kind::Paths, &data, &Naming::Plain { subject: None }, None).unwrap();
    assert!(
        paths.panels[0]
            .marks
            .iter()
            .any(|m| matches!(m, Mark::Cross { .. }))
    );
    // A failed run that stays within four times the others' range still sets the axis.
    let mut mild = reshaped(
        &synthetic_trace("ft-nn", 1e-1, 3001),
        1501,
        &[],
        "tau_u",
        |_| 1.0,
        |_, _, _| 0.0,
    );
    mild.set_failed_at(150.0);
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: &good,
        },
        FigureRun {
            label: "FT-NN",
            trace: &mild,
        },
    ];
    let figure = build(
        Kind::Inputs,
        &Runs::new(&runs),
        &Naming::Plain { subject: None },
        None,
    )
    .unwrap();
    assert!(figure.panels[0].overflow.is_empty());
}

#[test]
fn the_applied_input_is_drawn_beside_the_command_with_the_limits() {
    let good = synthetic_trace("ft-ordcl", 1e-3, 3001);
    // Limits at 60 % of the peak command, so that the command saturates.
    let peak = |c: &str| good.col(c).iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let (lu, lr) = (0.6 * peak("tau_u"), 0.6 * peak("tau_r"));
    let mut saturated = reshaped(
        &good,
        3001,
        &["tau_u_applied", "tau_r_applied"],
        "",
        |_| 1.0,
        |name, t, k| match name {
            "tau_u_applied" => t.col("tau_u")[k].clamp(-lu, lu),
            _ => t.col("tau_r")[k].clamp(-lr, lr),
        },
    );
    saturated.set_input_limits([(-lu, lu), (-lr, lr)]);
    let runs = [FigureRun {
        label: "PID",
        trace: &saturated,
    }];
    let figure = build(
        Kind::Inputs,
        &Runs::new(&runs),
        &Naming::Plain { subject: None },
        None,
    )
    .unwrap();
    let whole = &figure.panels[0];
    let limits: Vec<f64> = whole
        .series
        .iter()
        .filter(|s| s.class == REFERENCE)
        .map(|s| s.segments[0][0].1)
        .collect();
    // The synthetic surge force is negative throughout (τ_u ≈ −D̂_u, D_u ≈ 86 kN): the lower
    // limit lies on the axis, the upper one, far above every sample, is not drawn.
    assert!(whole.y.hi < lu);
    assert_eq!(limits, [-lu], "the limit on the axis");
    let runs_drawn: Vec<&super::draw::Series> =
        whole.series.iter().filter(|s| s.class == RUN).collect();
    assert_eq!(runs_drawn.len(), 2, "the applied input and the command");
    // The applied input beneath (first), thin; the command last, on top.
    assert!(runs_drawn[0].stroke.width < runs_drawn[1].stroke.width);
    let applied_max = runs_drawn[0]
        .segments
        .iter()
        .flatten()
        .fold(0.0_f64, |m, p| m.max(p.1.abs()));
    assert_eq!(
        applied_max, lu,
        "the applied input stays within the limits and reaches them"
    );
    assert!(figure.caption.contains("the input the actuator applied"));
    assert!(figure.legend.iter().any(|e| e.label == "applied (light)"));
    // Commands that ran away a thousandfold beyond the limits: the axis is the applied
    // input's and the limits', the commands marked off scale.
    let mut runaway = reshaped(&saturated, 3001, &[], "tau_u", |_| 1e3, |_, _, _| 0.0);
    runaway.set_input_limits([(-lu, lu), (-lr, lr)]);
    let runs = [FigureRun {
        label: "PID",
        trace: &runaway,
    }];
    let figure = build(
        Kind::Inputs,
        &Runs::new(&runs),
        &Naming::Plain { subject: None },
        None,
    )
    .unwrap();
    let whole = &figure.panels[0];
    assert!(
        whole.y.lo < -lu && whole.y.lo > -2.0 * lu,
        "{:?}",
        (whole.y.lo, whole.y.hi)
    );
    assert!(!whole.overflow.is_empty());
    // Without the applied columns (no actuator) the panel is the command alone.
    let runs = [FigureRun {
        label: "PID",
        trace: &good,
    }];
    let figure = build(
        Kind::Inputs,
        &Runs::new(&runs),
        &Naming::Plain { subject: None },
        None,
    )
    .unwrap();
    assert_eq!(figure.panels[0].series.len(), 1);
    assert!(!figure.caption.contains("applied"));
}

#[test]
fn the_desired_path_is_drawn_from_the_run_that_logged_it_longest() {
    // FT-ORDCL (first, drawn on top) fails at 150 s; FT-NN completes the 300 s.
    let mut short = reshaped(
        &synthetic_trace("ft-ordcl", 1e-3, 3001),
        1501,
        &[],
        "tau_u",
        |_| 1.0,
        |_, _, _| 0.0,
    );
    short.set_failed_at(150.0);
    let full = synthetic_trace("ft-nn", 1e-1, 3001);
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: &short,
        },
        FigureRun {
            label: "FT-NN",
            trace: &full,
        },
    ];
    let figure = build(
        Kind::Paths,
        &Runs::new(&runs),
        &Naming::Plain { subject: None },
        None,
    )
    .expect("the paths figure");
    let points: usize = figure.panels[0]
        .series
        .iter()
        .filter(|s| s.class == REFERENCE)
        .flat_map(|s| &s.segments)
        .map(Vec::len)
        .sum();
    // The desired path of the completed run: every one of its 3,001 samples, not the failed
    // run's 1,501.
    assert_eq!(points, 3001);
}

//! The layout at every width a paper asks for: each text's ink box inside its panel (or, for
//! the title and the legend, inside the figure), and no two texts of a panel (or of the
//! figure's own) overlapping, so no tick label runs into another and no caption is cut. Checked
//! for reproduce's fourteen figures, compare's figures of three runs (one without estimates,
//! with a long subject), the same at sea (with the sea's figure), and (in `sweep/plot.rs`) the sweep's box plots, at 3.5 in, 89 mm,
//! 7 in, each figure's default and the extremes `--figure-width` accepts (2 and 20 in).

use super::build::build;
use super::data::{FigureRun, Runs};
use super::draw::{Mark, draw_scene};
use super::kinds::{Kind, Naming, kinds};
use super::place::segment_hits_box;
use super::scene::Scene;
use super::size::FigureWidth;
use super::synthetic::{at_sea, synthetic_trace, without_estimates};

/// The widths checked: the default (`None`), a column (3.5 in and its 89 mm), the text width
/// (7 in), and the narrowest and widest accepted.
pub(crate) fn widths() -> Vec<Option<FigureWidth>> {
    let mut out = vec![None];
    for w in ["3.5in", "89mm", "7in", "2in", "20in"] {
        out.push(Some(w.parse().unwrap()));
    }
    out
}

/// Every problem of the texts of `scene`, one line each: a text that leaves its region (the
/// figure for texts outside any), and two texts whose ink boxes overlap (by more than half a
/// unit, the precision of the width estimate), wherever they are drawn: tick labels, axis
/// titles, panel titles, legend entries, the figure's title and every label placed beside a
/// point (the paths' "t = 25 s"). `what` names the picture.
pub(crate) fn scene_problems(scene: &Scene, what: &str) -> Vec<String> {
    let (w, h) = scene.size();
    let regions = scene.regions();
    let boxes: Vec<_> = scene
        .text_boxes()
        .iter()
        .filter(|b| b.right - b.left > 0.0 && b.bottom - b.top > 0.0)
        .collect();
    let mut problems = Vec::new();
    if boxes.is_empty() {
        problems.push(format!("{what}: no text"));
    }
    const SLACK: f64 = 0.5;
    for b in &boxes {
        let (l, t, r, bottom) = b.region.map_or((0.0, 0.0, w, h), |i| regions[i]);
        if !(b.left >= l - SLACK
            && b.right <= r + SLACK
            && b.top >= t - SLACK
            && b.bottom <= bottom + SLACK)
        {
            problems.push(format!(
                "{what}: {:?} [{:.1}, {:.1}] × [{:.1}, {:.1}] leaves its {} [{l:.1}, {r:.1}] × [{t:.1}, {bottom:.1}]",
                b.text,
                b.left,
                b.right,
                b.top,
                b.bottom,
                if b.region.is_some() { "panel" } else { "figure" },
            ));
        }
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if a.overlaps(b, SLACK) {
                problems.push(format!(
                    "{what}: {:?} at [{:.1}, {:.1}] × [{:.1}, {:.1}] overlaps {:?} at [{:.1}, {:.1}] × [{:.1}, {:.1}]",
                    a.text, a.left, a.right, a.top, a.bottom, b.text, b.left, b.right, b.top, b.bottom
                ));
            }
        }
    }
    problems
}

/// Fails on any of [`scene_problems`].
pub(crate) fn check_scene(scene: &Scene, what: &str) {
    let problems = scene_problems(scene, what);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The time labels of a path figure ("t = 25 s") touch no drawn path; at a column's width
/// (3.5 in) and wider every one of the `all` desired points marked has its label (six for
/// runs over the whole path; fewer when the run that logged the desired path failed early);
/// narrower, one that would cover another is left out.
fn check_time_labels_clear_the_paths(scene: &Scene, what: &str, all: Option<usize>) {
    let labels: Vec<_> = scene
        .text_boxes()
        .iter()
        .filter(|b| b.text.starts_with("t = "))
        .collect();
    if let Some(all) = all {
        assert_eq!(
            labels.len(),
            all,
            "{what}: a time label for each desired point"
        );
    }
    for b in labels {
        for (class, points) in scene.curves() {
            for s in points.windows(2) {
                assert!(
                    !segment_hits_box((s[0], s[1]), (b.left, b.top, b.right, b.bottom)),
                    "{what}: {:?} lies on a {class} curve at {:?}",
                    b.text,
                    s[0]
                );
            }
        }
    }
}

/// Every panel title ("(b) |z_e|, log scale, …") ends by the right edge of its plot, which
/// lies 20 units inside its panel (PLOT_MARGIN_RIGHT), so that no title touches the figure's
/// right edge.
fn check_panel_titles_end_with_their_plots(scene: &Scene, what: &str) {
    let regions = scene.regions();
    for b in scene.text_boxes() {
        let t: Vec<char> = b.text.chars().take(3).collect();
        let titled = matches!(t[..], ['(', c, ')'] if c.is_ascii_lowercase());
        let Some(i) = b.region.filter(|_| titled) else {
            continue;
        };
        let plot_right = regions[i].2 - 20.0;
        assert!(
            b.right <= plot_right + 0.5,
            "{what}: {:?} ends at {:.1}, past its plot's right edge {plot_right:.1}",
            b.text,
            b.right
        );
    }
}

/// Checks every figure of `runs` named by `naming` at every width ([`widths`]): its texts
/// ([`check_scene`]), its panel titles, and the paths' time labels.
pub(crate) fn check_all(runs: &[FigureRun<'_>], naming: &Naming, name: &str) {
    let data = Runs::new(runs);
    for width in widths() {
        for &kind in kinds() {
            let Some(fig) = build(kind, &data, naming, width) else {
                continue;
            };
            let what = format!("{name} {} at {width:?}", fig.stem);
            let scene = draw_scene(&fig);
            check_scene(&scene, &what);
            check_panel_titles_end_with_their_plots(&scene, &what);
            if kind == Kind::Paths {
                let wide = width.is_none_or(|w| w.inches() >= 3.5);
                let dots = fig.panels[0]
                    .marks
                    .iter()
                    .filter(|m| matches!(m, Mark::Dot { .. }))
                    .count();
                let failed = runs.iter().any(|r| r.trace.failed_at().is_some());
                // Runs over the whole path mark the desired point at all six times.
                assert!(failed || dots == 6, "{what}: {dots} desired points");
                check_time_labels_clear_the_paths(&scene, &what, wide.then_some(dots));
            }
        }
    }
}

#[test]
fn reproduce_figures_lay_out_at_every_paper_width() {
    let ordcl = synthetic_trace("ft-ordcl", 1e-3, 3001);
    let nn = synthetic_trace("ft-nn", 1e-1, 3001);
    let runs = [
        FigureRun {
            label: "FT-ORDCL",
            trace: &ordcl,
        },
        FigureRun {
            label: "FT-NN",
            trace: &nn,
        },
    ];
    for (case, first, velocities) in [(1, 1, 13), (2, 7, 14)] {
        let naming = Naming::Paper {
            case,
            first_number: first,
            velocity_number: velocities,
        };
        check_all(&runs, &naming, &format!("case {case}"));
    }
}

#[test]
fn compare_figures_lay_out_at_every_paper_width() {
    let ordcl = synthetic_trace("ft-ordcl", 1e-3, 3001);
    let nn = synthetic_trace("ft-nn", 1e-1, 3001);
    let pid = without_estimates(synthetic_trace("pid", 3e-2, 3001));
    let runs = [
        FigureRun {
            label: "ft-ordcl",
            trace: &ordcl,
        },
        FigureRun {
            label: "ft-nn",
            trace: &nn,
        },
        FigureRun {
            label: "pid",
            trace: &pid,
        },
    ];
    let naming = Naming::Plain {
        subject: Some("case1-with-a-long-scenario-name".into()),
    };
    check_all(&runs, &naming, "compare");
    check_all(&runs[..1], &Naming::Plain { subject: None }, "one run");
}

#[test]
fn sea_figure_lays_out_at_every_paper_width() {
    let ordcl = at_sea(&synthetic_trace("ft-ordcl", 1e-3, 3001));
    let nn = at_sea(&synthetic_trace("ft-nn", 1e-1, 3001));
    let pid = at_sea(&without_estimates(synthetic_trace("pid", 3e-2, 3001)));
    let calm = synthetic_trace("calm", 1e-2, 3001);
    let runs = [
        FigureRun {
            label: "ft-ordcl",
            trace: &ordcl,
        },
        FigureRun {
            label: "ft-nn",
            trace: &nn,
        },
        FigureRun {
            label: "pid",
            trace: &pid,
        },
        FigureRun {
            label: "calm",
            trace: &calm,
        },
    ];
    let naming = Naming::Plain {
        subject: Some("case1-sea4-with-a-long-scenario-name".into()),
    };
    // The figure is there to be checked: built for runs at sea, at every width.
    for width in widths() {
        let fig = build(Kind::Sea, &Runs::new(&runs), &naming, width).expect("the sea figure");
        assert_eq!(fig.panels.len(), 10);
        assert!(fig.panels.iter().all(|p| p.has_runs()));
        assert!(fig.legend.iter().any(|e| e.label == "target spectrum"));
    }
    check_all(&runs, &naming, "at sea");
    check_all(
        &runs[..1],
        &Naming::Plain { subject: None },
        "one run at sea",
    );
    // Not for runs without the sea's columns.
    let calm_only = Runs::new(&runs[3..]);
    assert!(build(Kind::Sea, &calm_only, &naming, None).is_none());
}

/// The sea figure's spectrum panel (i): the target under the runs, and each run's realised
/// curve, whose area is its record's variance of ζ within 1 %: the synthetic elevation's two
/// lines (0.7 and 1.1 rad/s, 33 and 53 bins of 2π/300 s) leak about 1/(π² d) of their power
/// past a bin d away, so some 0.3 % below the first bin and 0.1 % past the panel's upper end
/// 4 ω_p = 2.79 rad/s; bands of 3 bins leave at most two bins out at the top. The sway panel
/// (j) draws v. The caption states the target H_s and a 300-s record's standard error.
#[test]
fn the_sea_figure_s_spectrum_holds_the_record_s_variance() {
    use super::draw::{REFERENCE, RUN};
    let ordcl = at_sea(&synthetic_trace("ft-ordcl", 1e-3, 3001));
    let nn = at_sea(&synthetic_trace("ft-nn", 1e-1, 3001));
    let runs = [
        FigureRun {
            label: "ft-ordcl",
            trace: &ordcl,
        },
        FigureRun {
            label: "ft-nn",
            trace: &nn,
        },
    ];
    let naming = Naming::Plain { subject: None };
    let fig = build(Kind::Sea, &Runs::new(&runs), &naming, None).unwrap();
    let spectrum = &fig.panels[8];
    assert!(spectrum.caption.starts_with("(i) spectrum of ζ"));
    assert_eq!(spectrum.x.label, "ω [rad/s]");
    assert_eq!(spectrum.series[0].class, REFERENCE);
    let zeta = ordcl.col("wave_zeta");
    let mean = zeta.iter().sum::<f64>() / zeta.len() as f64;
    let variance = zeta.iter().map(|z| (z - mean).powi(2)).sum::<f64>() / zeta.len() as f64;
    let realised: Vec<_> = spectrum.series.iter().filter(|s| s.class == RUN).collect();
    assert_eq!(realised.len(), 2);
    for s in realised {
        let steps = &s.segments[0];
        let area: f64 = steps.chunks(2).map(|p| (p[1].0 - p[0].0) * p[0].1).sum();
        assert!(
            (area / variance - 1.0).abs() < 0.01,
            "{area} against {variance}"
        );
    }
    assert_eq!(fig.panels[9].caption, "(j) sway velocity v, whole run");
    assert!(
        fig.caption.contains("The target H_s = 1.875 m"),
        "{}",
        fig.caption
    );
    assert!(
        fig.caption
            .contains("A record T = 300 s long estimates H_s with a standard error of"),
        "{}",
        fig.caption
    );
}

#[test]
fn each_run_is_wider_than_the_run_drawn_over_it() {
    // The first run lies on top; a run under it is wider, so that it shows along both sides of
    // a curve that covers it, up to 6 units (the fifth run on).
    use super::data::run_stroke;
    for i in 0..8 {
        let (over, under) = (run_stroke(i).width, run_stroke(i + 1).width);
        assert!(
            under > over || under == 6.0,
            "run {i}: {over}, run {}: {under}",
            i + 1
        );
    }
    assert_eq!((run_stroke(0).width, run_stroke(1).width), (2.0, 3.0));
}

#[test]
fn overlapping_labels_are_reported_wherever_they_are_drawn() {
    use super::font::cap_height;
    use super::scene::{Rgb, TextStyle};
    let style = TextStyle::new(15.0, Rgb::hex(0x282828));
    // Two time labels of a path figure one above the other, a line of 15-unit text apart:
    // clear of each other.
    let line = 1.3 * 15.0;
    let mut clear = Scene::scaled(600, 400, (400, 266), "clear-");
    clear.text(100.0, 100.0, "t = 0 s", &style);
    clear.text(100.0, 100.0 + line, "t = 25 s", &style);
    assert_eq!(scene_problems(&clear, "clear"), Vec::<String>::new());
    // "t = 0 s" drawn over "t = 25 s", half a cap height lower: reported.
    let mut over = Scene::scaled(600, 400, (400, 266), "over-");
    over.text(100.0, 100.0, "t = 25 s", &style);
    over.text(104.0, 100.0 + cap_height(15.0) / 2.0, "t = 0 s", &style);
    let problems = scene_problems(&over, "over");
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0].contains("\"t = 25 s\"") && problems[0].contains("overlaps \"t = 0 s\""),
        "{problems:?}"
    );
    // A legend entry (drawn outside any panel) over a panel's tick label: reported too.
    let mut across = Scene::scaled(600, 400, (400, 266), "across-");
    across.begin_region((0.0, 0.0, 300.0, 400.0));
    across.text(
        280.0,
        50.0,
        "1000",
        &style.anchor(super::scene::Anchor::End),
    );
    across.end_region();
    across.text(250.0, 50.0, "FT-ORDCL", &style);
    assert_eq!(scene_problems(&across, "across").len(), 1);
    // Side by side on one line with room between them: clear.
    let mut apart = Scene::scaled(600, 400, (400, 266), "apart-");
    apart.text(100.0, 100.0, "t = 0 s", &style);
    apart.text(300.0, 100.0, "t = 25 s", &style);
    assert!(scene_problems(&apart, "apart").is_empty());
}

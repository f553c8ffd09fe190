//! The layout at every width a paper asks for: each text's ink box inside its panel (or, for
//! the title and the legend, inside the figure), and no two texts of a panel (or of the
//! figure's own) overlapping, so no tick label runs into another and no caption is cut. Checked
//! for reproduce's fourteen figures, compare's figures of three runs (one without estimates,
//! with a long subject), the same at sea (with the sea's figure), and (in `sweep/plot.rs`) the sweep's box plots, at 3.5 in, 89 mm,
//! 7 in, each figure's default and the extremes `--figure-width` accepts (2 and 20 in).

use super::build::build;
use super::data::{FigureRun, Runs};
use super::draw::draw_scene;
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

/// Checks that every text of `scene` lies inside its region (the figure for texts outside
/// any) and that no two texts of a region overlap (by more than half a unit, the precision of
/// the width estimate); `what` names the picture in a failure.
pub(crate) fn check_scene(scene: &Scene, what: &str) {
    let (w, h) = scene.size();
    let regions = scene.regions();
    let boxes: Vec<_> = scene
        .text_boxes()
        .iter()
        .filter(|b| b.right - b.left > 0.0 && b.bottom - b.top > 0.0)
        .collect();
    assert!(!boxes.is_empty(), "{what}: no text");
    const SLACK: f64 = 0.5;
    for b in &boxes {
        let (l, t, r, bottom) = b.region.map_or((0.0, 0.0, w, h), |i| regions[i]);
        assert!(
            b.left >= l - SLACK
                && b.right <= r + SLACK
                && b.top >= t - SLACK
                && b.bottom <= bottom + SLACK,
            "{what}: {:?} [{:.1}, {:.1}] × [{:.1}, {:.1}] leaves its {} [{l:.1}, {r:.1}] × [{t:.1}, {bottom:.1}]",
            b.text,
            b.left,
            b.right,
            b.top,
            b.bottom,
            if b.region.is_some() {
                "panel"
            } else {
                "figure"
            },
        );
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            assert!(
                a.region != b.region || !a.overlaps(b, SLACK),
                "{what}: {:?} at [{:.1}, {:.1}] × [{:.1}, {:.1}] overlaps {:?} at [{:.1}, {:.1}] × [{:.1}, {:.1}]",
                a.text,
                a.left,
                a.right,
                a.top,
                a.bottom,
                b.text,
                b.left,
                b.right,
                b.top,
                b.bottom
            );
        }
    }
}

/// The time labels of a path figure ("t = 25 s") touch no drawn path; all six are drawn at a
/// column's width (3.5 in) and wider (narrower, one that would cover another is left out).
fn check_time_labels_clear_the_paths(scene: &Scene, what: &str, all: bool) {
    let labels: Vec<_> = scene
        .text_boxes()
        .iter()
        .filter(|b| b.text.starts_with("t = "))
        .collect();
    if all {
        assert_eq!(labels.len(), 6, "{what}: the six time labels");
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

fn check_all(runs: &[FigureRun<'_>], naming: &Naming, name: &str) {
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
                check_time_labels_clear_the_paths(&scene, &what, wide);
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
        assert_eq!(fig.panels.len(), 8);
        assert!(fig.panels.iter().all(|p| p.has_runs()));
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

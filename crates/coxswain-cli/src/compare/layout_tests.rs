//! The figures `compare` draws of real runs lay out at every width a paper asks for: no text
//! leaves its panel or the figure and no two texts overlap (tick labels, axis and panel
//! titles, legend entries, the paths' time labels, which also touch no path). Checked on the
//! comparisons the guide shows: the paper's case with the two schemes and the
//! PID, the saturated case (two runs fail), the noisy case with a navigation filter (the NIS
//! figure), the sea (the sea's figure) and the Otter's route (the route's and the
//! thrusters' figures).

use std::path::Path;

use coxswain_studies::compare::{CompareOptions, Entry};

use super::{DrawOptions, compare_drawn};
use crate::figures::layout_tests::check_all;
use crate::figures::{FigureRun, Naming};

/// Runs `scenario` (a file of `scenarios/`) under `schemes` into a temporary folder and checks
/// the figures of its runs at every width; returns the stems compare wrote.
fn check_comparison(scenario: &str, schemes: &[&str]) -> Vec<String> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(scenario);
    let checked = coxswain_studies::scenario::load(&file).unwrap();
    let name = file.display().to_string();
    let entries = schemes
        .iter()
        .map(|s| Entry::parse(s, &checked, &name).unwrap())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let (comparison, drawn) = compare_drawn(
        &checked,
        entries,
        dir.path(),
        &CompareOptions::default(),
        &DrawOptions::default(),
    )
    .unwrap();
    let runs: Vec<FigureRun<'_>> = comparison
        .runs
        .iter()
        .map(|r| FigureRun {
            label: &r.label,
            trace: &r.trace,
        })
        .collect();
    let naming = Naming::Plain {
        subject: Some(checked.name.clone()),
    };
    check_all(&runs, &naming, scenario);
    drawn.figures.iter().map(|f| f.stem.clone()).collect()
}

#[test]
fn compare_figures_of_real_runs_lay_out_at_every_paper_width() {
    let stems = check_comparison("case1.toml", &["ft-ordcl", "ft-nn", "pid"]);
    assert!(stems.iter().any(|s| s == "weights"), "{stems:?}");
    check_comparison("case1-saturated.toml", &["ft-ordcl", "pid", "mpc"]);
    let stems = check_comparison("case1-noisy-10hz-ekf.toml", &["ft-nn", "pid"]);
    assert!(stems.iter().any(|s| s == "nis"), "{stems:?}");
    let stems = check_comparison("case1-sea4.toml", &["ft-ordcl", "mpc"]);
    assert!(stems.iter().any(|s| s == "sea"), "{stems:?}");
    // The Otter on its route, through its two propellers (BOATS §2, §4): the route's map,
    // its errors and the shaft speeds; the tracking task's runs above have none of them.
    let stems = check_comparison("otter-alos.toml", &["heading-autopilot"]);
    for stem in ["route", "route-errors", "thrusters"] {
        assert!(stems.iter().any(|s| s == stem), "{stem}: {stems:?}");
    }
}

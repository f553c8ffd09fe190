//! The vessel's world through the `coxswain` binary and the scenario reader: vessel models and
//! files, the current, the new paths and the open-loop scheme; bad input exits with code 2,
//! names every problem (key, value, rule) and writes nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use common::has_line as has;

use coxswain::vessel::VesselSpec;
use coxswain_studies::scenario;

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `text` as a scenario in a fresh directory (with `files` beside it); asserts exit 2 and
/// that nothing was written, and returns the problem lines.
fn rejected(text: &str, files: &[(&str, &str)]) -> Vec<String> {
    common::rejected_run(BIN, text, files)
}

#[test]
fn a_mass_matrix_that_is_not_positive_definite_or_not_symmetric_is_refused() {
    let lines = rejected(
        "[vessel]\nmodel = \"custom\"\nmass = [[25.8, 0, 0], [0, 33.8, 20], [0, 20, 2.76]]\nlinear_damping = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
        &[],
    );
    // Pivot 3 of LDLᵀ: 2.76 − 20² / 33.8 < 0.
    has(
        &lines,
        &[
            "key `vessel.mass` = [[25.8, 0, 0], [0, 33.8, 20], [0, 20, 2.76]]",
            "positive definite",
            "pivot 3",
        ],
    );
    let lines = rejected(
        "[vessel]\nmodel = \"custom\"\nmass = [[25.8, 0.5, 0], [0, 33.8, 1.0948], [0, 2, 2.76]]\nlinear_damping = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n",
        &[],
    );
    has(
        &lines,
        &["key `vessel.mass`", "m21 = 0: must equal m12 = 0.5"],
    );
    has(
        &lines,
        &["key `vessel.mass`", "m32 = 2: must equal m23 = 1.0948"],
    );
    // Every problem at once: the matrix shape, a missing matrix, a conflict.
    let lines = rejected(
        "[vessel]\nmodel = \"custom\"\nmass = [[1, 0, 0], [0, 1, 0]]\nm11 = 3\n",
        &[],
    );
    has(&lines, &["key `vessel.mass` = 2 rows", "exactly 3 rows"]);
    has(
        &lines,
        &[
            "key `vessel.linear_damping`",
            "required with model = \"custom\"",
        ],
    );
    has(
        &lines,
        &["key `vessel.m11` = 3", "conflicts with vessel.mass"],
    );
    let lines = rejected("[vessel]\nmodel = \"yacht\"\n", &[]);
    has(
        &lines,
        &[
            "key `vessel.model` = \"yacht\"",
            "\"supply\", \"cybership2\", \"custom\"",
        ],
    );
}

/// A wrong-shaped matrix is one problem: the diagonal keys it would have set and the "required"
/// rule of the matrix the file did write are not reported after it.
#[test]
fn a_wrong_shaped_matrix_or_a_nan_diagonal_key_is_one_problem() {
    let identity = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]";
    for (text, key, value) in [
        (
            format!(
                "[vessel]\nmodel = \"custom\"\nmass = [[1, 0], [0, 1]]\nlinear_damping = {identity}\n"
            ),
            "vessel.mass",
            "[[1, 0], [0, 1]]",
        ),
        (
            format!("[vessel]\nmodel = \"custom\"\nmass = \"big\"\nlinear_damping = {identity}\n"),
            "vessel.mass",
            "\"big\"",
        ),
        (
            format!(
                "[vessel]\nmodel = \"custom\"\nmass = [[1, 0, 0], [0, 1, 0]]\nlinear_damping = {identity}\n"
            ),
            "vessel.mass",
            "2 rows",
        ),
        (
            format!(
                "[vessel]\nmodel = \"custom\"\nmass = {identity}\nlinear_damping = [[1, 0, 0], [0, 1, \"x\"], [0, 0, 1]]\n"
            ),
            "vessel.linear_damping",
            "[[1, 0, 0], [0, 1, \"x\"], [0, 0, 1]]",
        ),
        ("[vessel]\nm22 = nan\n".to_owned(), "vessel.m22", "nan"),
        (
            "vessel = \"v.toml\"\n".to_owned(),
            "vessel.mass",
            "[[1, 0], [0, 1]]",
        ),
    ] {
        let vessel_file =
            format!("model = \"custom\"\nmass = [[1, 0], [0, 1]]\nlinear_damping = {identity}\n");
        let lines = rejected(&text, &[("v.toml", &vessel_file)]);
        assert_eq!(lines.len(), 1, "{text}: {lines:#?}");
        has(&lines, &[&format!("key `{key}` = {value}: ")]);
    }
}

#[test]
fn a_waypoint_route_of_one_point_or_with_repeated_points_is_refused() {
    let lines = rejected(
        "[reference]\nkind = \"waypoints\"\npoints = [[1, 2]]\nspeed = 0\n",
        &[],
    );
    has(
        &lines,
        &["key `reference.points` = 1", "at least 2 waypoints"],
    );
    has(
        &lines,
        &["key `reference.speed` = 0", "must be finite and > 0"],
    );
    let lines = rejected(
        "[reference]\nkind = \"waypoints\"\npoints = [[0, 0], [5, 0], [5, 0], [9, 9], [9, 9]]\n",
        &[],
    );
    has(
        &lines,
        &[
            "key `reference.points` = 3",
            "waypoint 3 repeats waypoint 2",
        ],
    );
    has(
        &lines,
        &[
            "key `reference.points` = 5",
            "waypoint 5 repeats waypoint 4",
        ],
    );
    let lines = rejected(
        "[reference]\nkind = \"waypoints\"\npoints = [[0, 0], [5]]\n",
        &[],
    );
    has(&lines, &["key `reference.points`", "rows of 2 numbers"]);
}

#[test]
fn a_bad_schedule_a_missing_vessel_file_and_a_bad_current_are_refused() {
    let lines = rejected(
        "[controller]\nscheme = \"open-loop\"\nschedule = [[1, 2, 0], [1, 2, 0.1]]\n[current]\nspeed = -1\n",
        &[],
    );
    has(
        &lines,
        &[
            "key `controller.schedule` = 1",
            "first row's time must be 0",
        ],
    );
    has(
        &lines,
        &["key `controller.schedule` = 1", "row 2 must exceed row 1's"],
    );
    has(
        &lines,
        &["key `current.speed` = -1", "must be finite and >= 0"],
    );
    let lines = rejected("vessel = \"vessels/none.toml\"\n", &[]);
    assert_eq!(lines.len(), 1, "{lines:#?}");
    has(
        &lines,
        &[
            "key `vessel` = \"vessels/none.toml\"",
            "cannot read the vessel file",
        ],
    );
    // A problem inside a vessel file names the file.
    let lines = rejected(
        "vessel = \"boat.toml\"\n",
        &[(
            "boat.toml",
            "model = \"custom\"\nmass = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\nlinear_damping = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\nd44 = 1\n",
        )],
    );
    has(&lines, &["key `vessel.d44`", "unknown key", "boat.toml"]);
}

/// The shipped vessel files give exactly the library's built-in data, and a scenario names a
/// vessel file relative to its own directory.
#[test]
fn the_shipped_vessel_files_are_the_built_in_vessels() {
    for (file, want) in [
        ("vessels/supply.toml", VesselSpec::supply()),
        ("vessels/cybership2.toml", VesselSpec::cybership2()),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        let vessel = repo().join(file);
        std::fs::write(
            &path,
            format!("vessel = {:?}\n", vessel.display().to_string()),
        )
        .unwrap();
        let s = scenario::load(&path).unwrap();
        assert_eq!(s.vessel.spec, want, "{file}");
        let named = scenario::from_str(
            &format!(
                "[vessel]\nmodel = {:?}\n",
                if file.contains("supply") {
                    "supply"
                } else {
                    "cybership2"
                }
            ),
            "x.toml",
            "x",
        )
        .unwrap();
        assert_eq!(named.vessel.spec, want);
    }
    // The shipped CyberShip II scenarios check.
    for name in ["cs2-step", "cs2-zigzag", "cs2-circle", "cs2-waypoints"] {
        scenario::load(&repo().join(format!("scenarios/{name}.toml")))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// A supply-vessel scenario given through the vessel file runs exactly as the built-in one.
#[test]
fn the_supply_vessel_file_runs_bit_for_bit_as_the_default() {
    let dir = tempfile::tempdir().unwrap();
    let base = "duration = 5.0\n";
    let a = dir.path().join("a.toml");
    let b = dir.path().join("b.toml");
    std::fs::write(&a, base).unwrap();
    let vessel = repo().join("vessels/supply.toml");
    std::fs::write(
        &b,
        format!(
            "{base}vessel = {:?}\n[current]\nspeed = 0\ndirection = 1\n",
            vessel.display().to_string()
        ),
    )
    .unwrap();
    let run = |f: &Path, out: &str| {
        let out = dir.path().join(out);
        let o = Command::new(BIN)
            .arg("run")
            .arg(f)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read(out.join("timeseries.csv")).unwrap()
    };
    assert!(run(&a, "a") == run(&b, "b"));
}

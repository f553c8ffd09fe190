//! `[wind]`, `[waves]` and `[sea]` end to end through the `coxswain` binary: bad values exit
//! with code 2, every problem named on its own line, nothing written; the sea's columns are
//! written when it is on; the same seeds write the same bytes; the shipped sea scenarios check.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{BIN, stderr};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The paper's Case 1 for `duration` seconds, with `extra` TOML appended.
fn scenario(duration: f64, extra: &str) -> String {
    common::shipped_scenario("case1", duration, extra)
}

/// `coxswain run` of `text` (written to `DIR/sea.toml`): its output and `--out`.
fn run(dir: &Path, text: &str) -> (Output, PathBuf) {
    common::run_text(dir, "sea.toml", text)
}

#[test]
fn bad_sea_values_are_all_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        5.0,
        "[sea]\nstate = 12\n\n[waves]\nhs = -1.0\ntp = 0.0\ngamma = 9.0\ncomponents = 0\n\n\
         [wind]\nspeed = 5.0\ngust = \"norsok\"\n",
    );
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists(), "--out must not be created on bad input");
    let err = stderr(&o);
    for (key, rule) in [
        ("sea.state", "must be an integer from 0 to 9"),
        ("waves.hs", "must be finite and >= 0"),
        ("waves.tp", "must be finite and > 0"),
        ("waves.gamma", "must be in [1, 7]"),
        ("waves.components", "must be an integer from 1 to 4096"),
    ] {
        assert!(
            err.lines().any(|l| l.contains(key) && l.contains(rule)),
            "no line for {key} ({rule}):\n{err}"
        );
    }
}

#[test]
fn wind_without_geometry_and_unknown_type_are_named() {
    let dir = tempfile::tempdir().unwrap();
    // A custom vessel without a [wind] table, in wind.
    let vessel = dir.path().join("boat.toml");
    std::fs::write(
        &vessel,
        "model = \"custom\"\nmass = [[120e3, 0, 0], [0, 177.9e3, 0], [0, 0, 636e5]]\n\
         linear_damping = [[215e2, 0, 0], [0, 147e3, 0], [0, 0, 802e4]]\n",
    )
    .unwrap();
    let text = scenario(5.0, "[wind]\nspeed = 5.0\n").replace(
        "[vessel]             # supply vessel (SPEC §1)\nm11 = 120e3\nm22 = 177.9e3\nm33 = 636e5\nd11 = 215e2\nd22 = 147e3\nd33 = 802e4\n",
        "",
    );
    let text = format!("vessel = \"boat.toml\"\n{text}");
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
    assert!(stderr(&o).contains("vessel.wind"), "{}", stderr(&o));
    // An unknown vessel type in the vessel file's [wind] table.
    std::fs::write(
        &vessel,
        "model = \"custom\"\nmass = [[120e3, 0, 0], [0, 177.9e3, 0], [0, 0, 636e5]]\n\
         linear_damping = [[215e2, 0, 0], [0, 147e3, 0], [0, 0, 802e4]]\n\n\
         [wind]\ntype = \"pirate ship\"\nA_F = 38.0\nA_L = 110.0\nL_oa = 32.0\ns_L = 3.2\n",
    )
    .unwrap();
    let (o, out) = run(dir.path(), &text);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
    let err = stderr(&o);
    assert!(
        err.contains("vessel.wind.type")
            && err.contains("pirate ship")
            && err.contains("offshore supply vessel"),
        "{err}"
    );
}

#[test]
fn sea_columns_are_written_and_seeded() {
    let dir = tempfile::tempdir().unwrap();
    let sea = "[sea]\nstate = 4\nbeaufort = 5\n\n[wind]\ngust = \"norsok\"\nseed = 3\n\n\
               [waves]\ncomponents = 32\nseed = 3\n";
    let (o, out) = run(dir.path(), &scenario(5.0, sea));
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with("V_rw,gamma_rw,wind_X,wind_Y,wind_N,wave_zeta,wave_X,wave_Y,wave_N"),
        "{header}"
    );
    // The same seeds: the same bytes.
    let dir2 = tempfile::tempdir().unwrap();
    let (o, out2) = run(dir2.path(), &scenario(5.0, sea));
    assert!(o.status.success());
    assert_eq!(
        csv,
        std::fs::read_to_string(out2.join("timeseries.csv")).unwrap()
    );
    // Another wave seed: another record.
    let dir3 = tempfile::tempdir().unwrap();
    let (o, out3) = run(
        dir3.path(),
        &scenario(5.0, &sea.replace("seed = 3\n", "seed = 4\n")),
    );
    assert!(o.status.success());
    assert_ne!(
        csv,
        std::fs::read_to_string(out3.join("timeseries.csv")).unwrap()
    );
    // Without the sea: none of its columns.
    let dir4 = tempfile::tempdir().unwrap();
    let (o, out4) = run(dir4.path(), &scenario(5.0, ""));
    assert!(o.status.success());
    let calm = std::fs::read_to_string(out4.join("timeseries.csv")).unwrap();
    assert!(!calm.lines().next().unwrap().contains("wave_"));
}

/// An explicit key overrides its preset.
#[test]
fn explicit_keys_override_presets() {
    let dir = tempfile::tempdir().unwrap();
    let text = scenario(
        1.0,
        "[sea]\nstate = 4\nbeaufort = 5\n\n[waves]\nhs = 0.5\n\n[wind]\nspeed = 2.0\n",
    );
    let file = dir.path().join("p.toml");
    std::fs::write(&file, &text).unwrap();
    let s = coxswain_cli::scenario::load(&file).unwrap();
    let w = s.waves.unwrap();
    assert_eq!((w.hs, w.tp), (0.5, 8.8));
    assert_eq!(s.wind.unwrap().speed, 2.0);
}

#[test]
fn shipped_sea_scenarios_check() {
    for name in ["case1-sea4.toml", "cs2-circle-sea.toml"] {
        let o = Command::new(BIN)
            .arg("check")
            .arg(root().join("scenarios").join(name))
            .output()
            .unwrap();
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
}

/// `coxswain compare` of the shipped scenario `name` cut to 30 s, for FT-ORDCL and the PID:
/// the figures written (checked: SVG, PNG and PDF at the figure's size) and the report.
fn compare_figures(dir: &Path, name: &str) -> (Vec<String>, String) {
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, common::shipped_scenario(name, 30.0, "")).unwrap();
    let out = dir.join(name);
    let o = Command::new(BIN)
        .arg("compare")
        .arg(&file)
        .args(["--controllers", "ft-ordcl,pid", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
    let stems = common::check_figures(&out.join("figures"));
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    (stems, report)
}

#[test]
fn the_sea_figure_is_drawn_at_sea_and_only_there() {
    let dir = tempfile::tempdir().unwrap();
    let (stems, report) = compare_figures(dir.path(), "case1-sea4");
    assert!(stems.iter().any(|s| s == "sea"), "{stems:?}");
    let start = report
        .find("<figure id=\"sea\"")
        .expect("the report shows the sea figure");
    let figure = &report[start..start + report[start..].find("</figure>").unwrap()];
    assert!(
        figure.contains("figures/sea.svg")
            && figure.contains("wave elevation ζ and the wind and wave loads X, Y, N"),
        "{figure}"
    );
    // Both runs logged the sea: neither is named as left out.
    assert!(!figure.contains("Not shown"), "{figure}");
    let (calm, report) = compare_figures(dir.path(), "case1");
    assert!(!calm.iter().any(|s| s == "sea"), "{calm:?}");
    assert!(!report.contains("sea.svg") && !report.contains("wave elevation"));
    // The sea adds its figure and changes no other stem.
    let without: Vec<&String> = stems.iter().filter(|s| *s != "sea").collect();
    assert_eq!(without, calm.iter().collect::<Vec<_>>());
}

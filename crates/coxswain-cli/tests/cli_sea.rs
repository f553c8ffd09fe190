//! `[wind]`, `[waves]` and `[sea]` end to end through the `coxswain` binary: bad values exit
//! with code 2, every problem named on its own line, nothing written; the sea's columns are
//! written when it is on; the same seeds write the same bytes; the shipped sea scenarios check.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{BIN, stderr, sweep_text};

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
        ("waves.hs", "must be from 0 to 20 ("),
        ("waves.tp", "must be from 0.1 to 30 ("),
        ("waves.gamma", "must be in [1, 7]"),
        ("waves.components", "must be an integer from 1 to 4096"),
    ] {
        assert!(
            err.lines().any(|l| l.contains(key) && l.contains(rule)),
            "no line for {key} ({rule}):\n{err}"
        );
    }
}

/// Finite but absurd values: each key refused by its physical range, named with the value and
/// where the range comes from (exit 2, nothing written), before anything runs.
#[test]
fn absurd_finite_sea_values_are_named_by_their_ranges() {
    for (table, key, value, rule) in [
        (
            "waves",
            "hs",
            "1e300",
            "must be from 0 to 20 (the largest significant wave height recorded",
        ),
        ("waves", "hs", "20.5", "must be from 0 to 20 ("),
        ("waves", "tp", "1e300", "must be from 0.1 to 30 ("),
        ("waves", "tp", "0.05", "must be from 0.1 to 30 ("),
        (
            "wind",
            "speed",
            "1e300",
            "must be from 0 to 100 (the strongest sustained wind measured",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(
            dir.path(),
            &scenario(5.0, &format!("[{table}]\n{key} = {value}\n")),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{table}.{key} = {value}: {err}");
        assert!(!out.exists(), "--out must not be created on bad input");
        assert!(
            err.lines()
                .any(|l| l.contains(&format!("`{table}.{key}` = {value}: {rule}"))),
            "no line for {table}.{key} = {value} ({rule}):\n{err}"
        );
    }
}

/// A sea's size is bounded before it runs: 4096 frequencies in 64 directions (each within its
/// own key's range) would hold 262,144 components of 11,680 B, 2.9 GiB; the refusal names
/// both keys and says what the sea would take.
#[test]
fn a_sea_too_large_to_hold_is_refused_with_its_cost() {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(
        dir.path(),
        &scenario(
            5.0,
            "[waves]\nhs = 1.0\ncomponents = 4096\nspreading = 64\n",
        ),
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!out.exists(), "--out must not be created on bad input");
    // 262,144 × 11,680 B = 2920 MiB; the limit 16,384 × 11,680 B = 183 MiB (rounded).
    assert!(
        err.lines().any(|l| l.contains("`waves.components` = 4096")
            && l.contains("waves.spreading = 64 is 262144 wave components")
            && l.contains("2920 MiB")
            && l.contains("at most 16384 (183 MiB)")),
        "{err}"
    );
    // At the limit it runs: 4096 × 4.
    let dir = tempfile::tempdir().unwrap();
    let (o, _) = run(
        dir.path(),
        &scenario(
            0.05,
            "[waves]\nhs = 1.0\ncomponents = 4096\nspreading = 4\n",
        ),
    );
    assert!(o.status.success(), "{}", stderr(&o));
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
    let s = coxswain_studies::scenario::load(&file).unwrap();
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
            && figure.contains(
                "wave elevation ζ, the wind and wave loads X, Y, N, the spectrum of ζ and the sway v"
            ),
        "{figure}"
    );
    // The caption relates 4·std(ζ) to the target: the target H_s (sea state 4: 1.875 m), and
    // the record's standard error in a Gaussian sea of that spectrum, 4√m₀ √(τ_c / (2T)) for
    // this 30-s record (to the rounding of the numbers shown); then each run's realised
    // spectrum, whose area is its record's variance below the panel's upper end: at most all
    // of it (Parseval), and within 1 % of it (the vessel's speed moves the rest of the
    // elevation's variance to encounter frequencies above 4 ω_p).
    let number_after = |before: &str, after: &str| -> f64 {
        figure
            .split(before)
            .nth(1)
            .and_then(|s| s.split(after).next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("the caption states {before:?}: {figure}"))
    };
    assert!(figure.contains("The target H_s = 1.875 m"), "{figure}");
    assert_eq!(number_after("A record T = ", " s long"), 30.0);
    let se = number_after("standard error of ", " m (");
    let band_hs = number_after("4√m₀ = ", " m in the band");
    let tau_c = number_after("m₀² = ", " s (T/τ_c");
    let expected = band_hs * (tau_c / 60.0).sqrt();
    assert!(
        (se / expected - 1.0).abs() < 2e-3,
        "{se} against {expected}"
    );
    let held = figure
        .split("variance below ω = ")
        .nth(1)
        .and_then(|s| s.split(" of each record").next())
        .expect("the caption states the realised curves' areas");
    let shares: Vec<f64> = held
        .replace(" and ", ",")
        .split([',', ':'])
        .filter_map(|s| s.trim().strip_suffix(" %"))
        .filter_map(|s| s.rsplit(' ').next()?.parse().ok())
        .collect();
    assert_eq!(shares.len(), 2, "{held}");
    assert!(
        shares.iter().all(|s| (99.0..=100.0).contains(s)),
        "{held} {figure}"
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

/// The supply vessel as a vessel file (vessels/supply.toml's data) with `extra` appended.
fn supply_file(extra: &str) -> String {
    format!(
        "model = \"custom\"\nmass = [[120e3, 0, 0], [0, 177.9e3, 0], [0, 0, 636e5]]\n\
         linear_damping = [[215e2, 0, 0], [0, 147e3, 0], [0, 0, 802e4]]\n\n\
         [wind]\ntype = \"offshore supply vessel\"\nA_F = 38.0\nA_L = 110.0\nL_oa = 32.0\ns_L = 3.2\n\n\
         [hull]\nL = 32.0\nB = 7.0\nT = 1.1\n\n{extra}"
    )
}

/// case1-sea4 cut to `duration`, on the vessel file `boat.toml` instead of its `[vessel]`.
fn sea4_on_file(duration: f64) -> String {
    let text = common::shipped_scenario("case1-sea4", duration, "");
    let start = text.find("[vessel]").unwrap();
    let end = start + text[start..].find("[disturbance]").unwrap();
    format!("vessel = \"boat.toml\"\n{}{}", &text[..start], &text[end..])
}

/// The supply hull's box values (WORLD §8, vessels/supply.toml's `[hull]`) as a `[force_rao]`
/// table at `frequencies` and the waves' 72 heading bins, amplitudes × `amp`, drift × `drift`
/// (no drift grids with `None`).
fn box_force_rao(frequencies: &[f64], amp: f64, drift: Option<f64>) -> String {
    use coxswain::environment::rao::{HEADING_BINS, HullDimensions, bin_heading};
    let hull = HullDimensions {
        length: 32.0,
        beam: 7.0,
        draft: 1.1,
    };
    let headings: Vec<f64> = (0..HEADING_BINS).map(bin_heading).collect();
    let list = |v: &[f64]| {
        format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let grid = |f: &dyn Fn(f64, f64) -> f64| {
        let rows: Vec<String> = frequencies
            .iter()
            .map(|&w| list(&headings.iter().map(|&b| f(w, b)).collect::<Vec<_>>()))
            .collect();
        format!("[{}]", rows.join(",\n  "))
    };
    let mut out = format!(
        "[force_rao]\nfrequencies = {}\nheadings = {}\n",
        list(frequencies),
        list(&headings)
    );
    for (i, dof) in ["surge", "sway", "yaw"].iter().enumerate() {
        let rao = move |w: f64, b: f64| hull.froude_krylov(w, b)[i];
        out += &format!(
            "{dof}_amp = {}\n",
            grid(&|w, b| amp * rao(w, b).0.hypot(rao(w, b).1))
        );
        out += &format!(
            "{dof}_phase = {}\n",
            grid(&|w, b| rao(w, b).1.atan2(rao(w, b).0))
        );
    }
    if let Some(d) = drift {
        for (i, dof) in ["surge", "sway"].iter().enumerate() {
            out += &format!("{dof}_drift = {}\n", grid(&|w, b| d * hull.drift(w, b)[i]));
        }
    }
    out
}

/// The components' frequencies of case1-sea4's waves (strictly increasing: one per bin).
fn sea4_frequencies() -> (coxswain::environment::WaveSpec, Vec<f64>) {
    let s = coxswain_studies::scenario::load(&root().join("scenarios/case1-sea4.toml")).unwrap();
    let spec = s.waves.unwrap().spec();
    let f = coxswain::environment::waves::realise(&spec)
        .iter()
        .map(|c| c.omega)
        .collect();
    (spec, f)
}

#[test]
fn a_force_rao_table_of_the_box_values_reproduces_the_box_run() {
    let (_, freqs) = sea4_frequencies();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("boat.toml"),
        supply_file(&box_force_rao(&freqs, 1.0, Some(1.0))),
    )
    .unwrap();
    let (o, out) = run(dir.path(), &sea4_on_file(20.0));
    assert!(o.status.success(), "{}", stderr(&o));
    let with_table = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let boxed = tempfile::tempdir().unwrap();
    std::fs::write(boxed.path().join("boat.toml"), supply_file("")).unwrap();
    let (o, out) = run(boxed.path(), &sea4_on_file(20.0));
    assert!(o.status.success(), "{}", stderr(&o));
    let with_box = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let ((names, a), (_, b)) = (
        common::csv_columns(&with_table),
        common::csv_columns(&with_box),
    );
    assert_eq!(a.len(), 2001);
    // The table holds the box's values at the components' own frequencies and the waves' own
    // heading bins: nothing is interpolated, and amplitude and phase back to re and im cost a
    // few ulp (1e-15 of a load). The closed loop carries such rounding along over 2000 steps
    // without growing it by more than a few orders (a contracting tracking loop): 1e-9 of each
    // column's scale is far above that and far below any modelling difference.
    for (j, name) in names.iter().enumerate() {
        let scale = b.iter().map(|r| r[j].abs()).fold(1e-12, f64::max);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x[j] - y[j]).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 1e-9 * scale, "{name}: {worst} against {scale}");
    }
}

#[test]
fn the_waves_use_the_vessel_file_table() {
    // Amplitudes doubled and drift quadrupled: the first-order loads double and the drift
    // (A² T) quadruples. At t = 0 both runs are at the initial state, where the box's loads
    // are the library's direct sums.
    use coxswain::environment::Waves;
    use coxswain::environment::rao::HullDimensions;
    let (spec, freqs) = sea4_frequencies();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("boat.toml"),
        supply_file(&box_force_rao(&freqs, 2.0, Some(4.0))),
    )
    .unwrap();
    let (o, out) = run(dir.path(), &sea4_on_file(1.0));
    assert!(o.status.success(), "{}", stderr(&o));
    let (names, rows) =
        common::csv_columns(&std::fs::read_to_string(out.join("timeseries.csv")).unwrap());
    let hull = HullDimensions {
        length: 32.0,
        beam: 7.0,
        draft: 1.1,
    };
    let waves = Waves::new(&spec, &hull);
    let (first, drift) = waves.direct_loads(0.0, 20.0, 190.0, -0.02 * std::f64::consts::PI);
    for (i, name) in ["wave_X", "wave_Y", "wave_N"].iter().enumerate() {
        let j = names.iter().position(|n| n == name).unwrap();
        let want = 2.0 * first[i] + 4.0 * drift[i];
        // The step's sums start from sin_cos anchors at t = 0: rounding only.
        assert!(
            (rows[0][j] - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{name}: {} against {want}",
            rows[0][j]
        );
    }
}

#[test]
fn bad_force_rao_tables_are_named_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let table = "[force_rao]\nfrequencies = [0.5, 0.4, 0.9]\nheadings = [0.0, 1.0, 7.0]\n\
                 surge_amp = [[1, 1, 1], [1, 1], [1, 1, 1]]\nsurge_phase = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]\n\
                 sway_amp = [[1, 1, -1], [1, 1, 1], [1, 1, 1]]\nsway_phase = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]\n\
                 yaw_amp = [[1, 1, 1], [1, 1, 1]]\nyaw_phase = [[0, 0, 0], [0, 0, 0], [0, \"x\", 0]]\n\
                 surge_drift = [[0, 0, 0], [0, 0, 0], [0, 0, 0]]\n";
    std::fs::write(dir.path().join("boat.toml"), supply_file(table)).unwrap();
    let (o, out) = run(dir.path(), &sea4_on_file(5.0));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists(), "--out must not be created on bad input");
    let err = stderr(&o);
    for (key, rule) in [
        (
            "vessel.force_rao.yaw_phase",
            "must be an array of rows of numbers",
        ),
        (
            "vessel.force_rao.frequencies",
            "must be strictly increasing",
        ),
        ("vessel.force_rao.headings", "must be in [0, 2π) rad"),
        (
            "vessel.force_rao.surge_amp",
            "must have 3 values (one per heading) in every row",
        ),
        ("vessel.force_rao.sway_amp", "must be >= 0"),
        (
            "vessel.force_rao.yaw_amp",
            "must have 3 rows (one per frequency)",
        ),
        ("vessel.force_rao.sway_drift", "both or neither"),
    ] {
        assert!(
            err.lines().any(|l| l.contains(key) && l.contains(rule)),
            "no line for {key} ({rule}):\n{err}"
        );
    }
    // Without [hull] and without drift grids the drift has no source.
    let without_hull = |drift| {
        let file = supply_file(&box_force_rao(&[0.5, 1.0], 1.0, drift));
        let (cut, table) = (
            file.find("[hull]").unwrap(),
            file.find("[force_rao]").unwrap(),
        );
        format!("{}{}", &file[..cut], &file[table..])
    };
    let (no_drift, no_hull) = (without_hull(None), without_hull(Some(1.0)));
    std::fs::write(dir.path().join("boat.toml"), &no_drift).unwrap();
    let (o, out) = run(dir.path(), &sea4_on_file(5.0));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!out.exists());
    assert!(stderr(&o).contains("vessel.hull"), "{}", stderr(&o));
    // With its drift grids the table needs no [hull].
    std::fs::write(dir.path().join("boat.toml"), &no_hull).unwrap();
    let (o, _) = run(dir.path(), &sea4_on_file(1.0));
    assert!(o.status.success(), "{}", stderr(&o));
}

/// The shipped `sweeps/sea.toml` (docs/world.md's study), cut to 2 runs of 20 s: it reads, runs
/// the three controllers on the same draws, and draws each varied key within its range.
#[test]
fn the_sea_sweep_runs_with_few_draws() {
    let text = std::fs::read_to_string(root().join("sweeps/sea.toml")).unwrap();
    assert!(text.contains("runs = 60"));
    let base = root().join("scenarios/case1-physical.toml");
    let text = text
        .replace("runs = 60", "runs = 2")
        .replace(
            "\nsea = { state = 4",
            "\nduration = 20.0\nsea = { state = 4",
        )
        .replace(
            "\"../scenarios/case1-physical.toml\"",
            &format!("{:?}", base.display().to_string()),
        );
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = sweep_text(dir.path(), "sea.toml", &text);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let names = ["ft-ordcl", "ft-nn", "pid"];
    let variants: Vec<&str> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(variants, [names, names].concat());
    let tau = std::f64::consts::TAU;
    for (key, lo, hi) in [
        ("wave_hs", 0.0, 3.25),
        ("wave_tp", 6.0, 12.0),
        ("wave_direction", 0.0, tau),
        ("wind_speed", 0.0, 13.8),
        ("wind_direction", 0.0, tau),
    ] {
        let i = header.iter().position(|h| *h == key).unwrap();
        for row in &rows {
            let v: f64 = row[i].parse().unwrap();
            assert!((lo..=hi).contains(&v), "{key} = {v}");
        }
        assert!(rows[0][i] == rows[1][i] && rows[1][i] == rows[2][i]);
    }
}

//! The inputs a new user gets wrong, end to end through the binary: files past their size
//! limit (a device without end among them), a scenario file with no keys, and the messages of
//! a tune objective, a vessel file given as a controller file, a sweep's bad override and the
//! MPC's surge limits. Each exits with code 2, one line per problem naming the file, and
//! writes nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use coxswain_studies::bounded::{TOML_LIMIT, VESSEL_LIMIT};

const BIN: &str = env!("CARGO_BIN_EXE_coxswain");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn coxswain(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// `coxswain ARGS --out DIR` (nothing for `check`): exit code 2, `--out` not created, and the
/// error lines.
fn refused(args: &[&str], out: Option<&Path>) -> Vec<String> {
    let mut all: Vec<&str> = args.to_vec();
    let o = out.map(|p| p.to_str().unwrap().to_owned());
    if let Some(o) = &o {
        all.extend(["--out", o]);
    }
    let output = coxswain(&all);
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {err}");
    if let Some(out) = out {
        assert!(!out.exists(), "{args:?} created {}", out.display());
    }
    err.lines().map(str::to_owned).collect()
}

/// `/dev/zero` has no size and no end: each command reads at most the limit and one byte
/// (16 MiB, well under a second), then refuses it naming the file and the limit, instead of
/// filling memory.
#[test]
fn a_file_without_end_is_refused_at_its_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (cmd, what) in [
        ("check", ""),
        ("run", " the scenario file"),
        ("tune", " the tune file"),
        ("sweep", " the sweep file"),
    ] {
        let args: Vec<&str> = vec![cmd, "/dev/zero"];
        let lines = refused(&args, (cmd != "check").then_some(out.as_path()));
        let want = format!(
            "/dev/zero: cannot read{what}: more than {TOML_LIMIT} bytes, past the limit of 16 MiB"
        );
        assert!(
            lines.iter().any(|l| l.contains(&want)),
            "{cmd}: {want:?} not in {lines:?}"
        );
        assert_eq!(lines.len(), 1, "{cmd}: {lines:?}");
    }
}

/// A regular file past the limit is refused by its size, before it is read.
#[test]
fn a_regular_file_past_its_limit_is_refused_with_its_size() {
    let dir = tempfile::tempdir().unwrap();
    // A sparse file: its size is one byte over the limit, none of it written.
    let big = dir.path().join("big.toml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(TOML_LIMIT + 1)
        .unwrap();
    let out = dir.path().join("out");
    let lines = refused(&["run", big.to_str().unwrap()], Some(&out));
    assert!(
        lines[0].contains(&format!(
            "{} bytes, past the limit of 16 MiB",
            TOML_LIMIT + 1
        )),
        "{lines:?}"
    );
    // A vessel file has its own, larger limit (it may hold a force-RAO table).
    let vessel = dir.path().join("boat.toml");
    std::fs::File::create(&vessel)
        .unwrap()
        .set_len(VESSEL_LIMIT + 1)
        .unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(&scenario, "vessel = \"boat.toml\"\n").unwrap();
    let lines = refused(&["run", scenario.to_str().unwrap()], Some(&out));
    assert!(
        lines.iter().any(|l| l.contains("key `vessel`")
            && l.contains(&format!(
                "{} bytes, past the limit of 64 MiB",
                VESSEL_LIMIT + 1
            ))),
        "{lines:?}"
    );
}

/// An empty file, or one of comments only, is refused naming the file; so is an empty base
/// scenario of a sweep. A file with one key runs as before.
#[test]
fn a_scenario_file_with_no_keys_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (name, text) in [("empty.toml", ""), ("comments.toml", "# nothing yet\n\n")] {
        let file = dir.path().join(name);
        std::fs::write(&file, text).unwrap();
        let shown = file.to_str().unwrap();
        for cmd in ["run", "check"] {
            let lines = refused(&[cmd, shown], (cmd == "run").then_some(out.as_path()));
            assert_eq!(lines.len(), 1, "{lines:?}");
            assert!(
                lines[0].starts_with(&format!("error: {shown}: the file has no keys")),
                "{lines:?}"
            );
        }
    }
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(&sweep, "base = \"empty.toml\"\nruns = 2\n").unwrap();
    let lines = refused(&["sweep", sweep.to_str().unwrap()], Some(&out));
    let empty = dir.path().join("empty.toml");
    assert!(
        lines
            .iter()
            .any(|l| l.contains(&format!("{}: the file has no keys", empty.display()))),
        "{lines:?}"
    );
    let one = dir.path().join("one.toml");
    std::fs::write(&one, "duration = 1.0\n").unwrap();
    let o = coxswain(&["check", one.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A weight too large for a number says so, not "expected a number".
#[test]
fn an_objective_weight_out_of_range_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let tune = dir.path().join("t.toml");
    let base = root().join("scenarios/case1.toml");
    std::fs::write(
        &tune,
        format!(
            "base = {:?}\ntrain_runs = 2\nvalidate_runs = 2\nbudget = 4\npopulation = 4\n\
             objective = \"1e400 * mean(iae_z_e)\"\n[params]\n\"controller.k_z1\" = {{ min = 0.1, max = 1.0 }}\n",
            base.display()
        ),
    )
    .unwrap();
    let lines = refused(&["check", tune.to_str().unwrap()], None);
    let all = lines.join("\n");
    assert!(
        all.contains("`1e400` is out of range") && !all.contains("expected a number"),
        "{all}"
    );
}

/// A vessel file given as a controller file is named as what it is.
#[test]
fn a_vessel_file_as_a_controller_file_is_named_a_vessel_file() {
    let dir = tempfile::tempdir().unwrap();
    let vessel = root().join("vessels/supply.toml");
    let spec = format!("boat={}", vessel.display());
    let lines = refused(
        &[
            "compare",
            root().join("scenarios/case1.toml").to_str().unwrap(),
            "--controllers",
            &spec,
        ],
        Some(&dir.path().join("out")),
    );
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].contains(&format!(
            "{}: a vessel file (it has the key `",
            vessel.display()
        )) && lines[0].contains("not a controller file")
            && !lines[0].contains(".hull"),
        "{lines:?}"
    );
}

/// A bad `[base_overrides]` key of a sweep is reported once.
#[test]
fn a_bad_override_of_a_sweep_is_reported_once() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\nruns = 2\n[base_overrides]\nsea.state = 12\n",
            root().join("scenarios/case1.toml").display()
        ),
    )
    .unwrap();
    let lines = refused(&["check", sweep.to_str().unwrap()], None);
    let state: Vec<&String> = lines.iter().filter(|l| l.contains("state")).collect();
    assert_eq!(state.len(), 1, "{lines:?}");
}

/// Surge limits in the wrong order name both keys: the upper one's range, and the rule between
/// them under the lower one.
#[test]
fn mpc_surge_limits_in_the_wrong_order_name_both_keys() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mpc.toml");
    std::fs::write(
        &file,
        "[controller]\nscheme = \"mpc\"\ntau_u_min = 3e5\ntau_u_max = -3e5\n",
    )
    .unwrap();
    let lines = refused(&["check", file.to_str().unwrap()], None);
    let all = lines.join("\n");
    assert!(
        all.contains("key `controller.tau_u_max` = -300000"),
        "{all}"
    );
    assert!(
        all.contains("key `controller.tau_u_min` = 300000")
            && all.contains("must be below tau_u_max = -300000"),
        "{all}"
    );
}

//! The outputs are pinned: the FNV-1a hash of `timeseries.csv` of a few shipped scenarios'
//! runs (every logged value of every step, as written) is kept in `tests/pinned/outputs.txt`,
//! so that a change of numerics cannot pass unnoticed. A deliberate change (CHANGELOG.md says
//! why) regenerates the file with `COXSWAIN_BLESS=1 cargo test -p coxswain-cli --test
//! pinned_outputs` and commits it in the same commit.
//!
//! The runs: the paper's reference configuration (Case 1 and 2, FT-ORDCL; FT-NN's Case 1),
//! and runs through every other path of the step: actuator limits with anti-windup and the
//! navigation filter on a 10-Hz noisy sensor, the sea, the MPC, the PID (Case 2), FT-ORDCL on
//! CyberShip II's waypoints and its open-loop zig-zag. The same scenario gives the same bytes on any x86-64 machine (the stepper's
//! AVX2 copy gives the baseline's bits, `crates/coxswain/tests/dispatch.rs`), with the same
//! C library: the exponentials and sines are the platform's `libm`.

mod common;

use std::path::Path;

use common::BIN;

/// The scenarios run, each with the `--controller` that overrides its scheme, if any.
const RUNS: &[(&str, Option<&str>)] = &[
    ("case1", None),
    ("case1", Some("ft-nn")),
    ("case2", None),
    ("case1-saturated-noisy-10hz-aw-ekf", None),
    ("case1-sea4", None),
    ("case1-mpc", None),
    ("case2", Some("pid")),
    ("cs2-waypoints", None),
    ("cs2-zigzag", None),
];

/// FNV-1a, 64 bits: a stable hash of bytes (no dependency, the same on every platform).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The line of `outputs.txt` for one run: `scenario controller hash` (`-`: the scenario's).
fn pinned_line(dir: &Path, scenario: &str, controller: Option<&str>) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let label = controller.unwrap_or("-");
    let out = dir.join(format!("{scenario}-{label}"));
    let mut cmd = std::process::Command::new(BIN);
    cmd.arg("run")
        .arg(root.join(format!("scenarios/{scenario}.toml")))
        .arg("--out")
        .arg(&out);
    if let Some(c) = controller {
        cmd.arg("--controller").arg(c);
    }
    let o = cmd.output().unwrap();
    assert!(
        o.status.success(),
        "{scenario} {label}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read(out.join("timeseries.csv")).unwrap();
    format!("{scenario} {label} {:016x}", fnv1a(&csv))
}

#[test]
fn fnv1a_is_the_published_function() {
    // The FNV-1a 64-bit test vectors of the function's authors: "" and "a".
    assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
}

#[test]
fn shipped_runs_write_their_pinned_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let actual: String = RUNS
        .iter()
        .map(|&(scenario, controller)| pinned_line(dir.path(), scenario, controller) + "\n")
        .collect();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pinned/outputs.txt");
    if std::env::var_os("COXSWAIN_BLESS").is_some() {
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, &actual).unwrap();
    }
    let expected = std::fs::read_to_string(&file).unwrap_or_default();
    assert_eq!(
        actual, expected,
        "timeseries.csv of a pinned run changed: if the change of numerics is deliberate, \
         record why in CHANGELOG.md and run `COXSWAIN_BLESS=1 cargo test -p coxswain-cli \
         --test pinned_outputs`"
    );
}

//! What the user reads when an input is bad: numbers in their shortest form (never hundreds of
//! digits), non-finite values spelt one way (`nan`, `inf`, as TOML writes them), a sweep's
//! distribution as written in the file (never a Rust debug form), and only keys that exist.

use std::process::{Command, Output};

fn coxswain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .output()
        .expect("the coxswain binary runs")
}

/// `coxswain check` of a scenario file holding `text`: its exit code and stderr lines.
fn check(text: &str) -> (Option<i32>, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    let o = coxswain(&["check", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    (o.status.code(), err.lines().map(str::to_owned).collect())
}

#[test]
fn a_huge_step_is_shown_in_exponent_form() {
    let (code, lines) = check("step = 1e300\n");
    assert_eq!(code, Some(2));
    let step = lines.iter().find(|l| l.contains("key `step`")).unwrap();
    assert!(
        step.ends_with("key `step` = 1e300: must not exceed duration = 300 s"),
        "{step}"
    );
    // No digit string anywhere as long as the 301 digits of 1e300 written out.
    for line in &lines {
        let longest = line
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(longest < 20, "{line}");
    }
}

#[test]
fn non_finite_values_are_spelt_as_toml_spells_them() {
    let (code, lines) = check("duration = nan\n[controller]\nk_z1 = -inf\n");
    assert_eq!(code, Some(2));
    let text = lines.join("\n");
    assert!(
        text.contains("key `duration` = nan: must be finite"),
        "{text}"
    );
    assert!(
        text.contains("key `controller.k_z1` = -inf: must be finite"),
        "{text}"
    );
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn a_distribution_is_shown_as_written() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/case1.toml")
        .canonicalize()
        .unwrap();
    // The initial surge speed is 0 in Case 1: a relative distribution of it is meaningless.
    let sweep = dir.path().join("s.toml");
    std::fs::write(
        &sweep,
        format!(
            "base = {:?}\nruns = 2\nseed = 1\n[vary]\ninitial.u = {{ relative_normal = 0.1 }}\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = coxswain(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("key `vary.initial.u` = { relative_normal = 0.1 }: a relative distribution"),
        "{err}"
    );
    assert!(!err.contains("RelativeNormal"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_bad_input_scale_names_the_key_of_the_file() {
    let (code, lines) = check("[controller.rbf]\ninput_scale = [0.0, 0.5, 0.1]\n");
    assert_eq!(code, Some(2));
    let text = lines.join("\n");
    assert!(text.contains("key `controller.rbf.input_scale`"), "{text}");
    assert!(!text.contains("input_scale_u"), "{text}");
}

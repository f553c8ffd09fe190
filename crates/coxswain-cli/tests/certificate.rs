//! Theorem 1's certificate on the command line: `compare --certificate` for FT-ORDCL and
//! FT-NN, its refusal for a controller without one, and `reproduce --bands`' bad values (exit
//! 2, one line naming the flag, nothing written).

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn coxswain(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coxswain"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scenario() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios/case1.toml")
        .display()
        .to_string()
}

#[test]
fn a_certificate_of_a_controller_without_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let s = scenario();
    let o = coxswain(
        &[
            "compare",
            &s,
            "--controllers",
            "ft-ordcl,pid",
            "--certificate",
        ],
        &out,
    );
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let lines: Vec<String> = stderr(&o).lines().map(str::to_owned).collect();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        lines[0].contains("--certificate") && lines[0].contains("\"pid\""),
        "{lines:?}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn empty_or_non_positive_bands_are_refused() {
    for (bands, what) in [
        ("", "empty"),
        ("0.5,0", "0"),
        ("0.1,-2", "-2"),
        ("0.1,x", "\"x\""),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let o = coxswain(&["reproduce", "--bands", bands], &out);
        assert_eq!(o.status.code(), Some(2), "{bands:?}: {o:?}");
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(e.contains("--bands") && e.contains(what), "{bands:?}: {e}");
        assert!(!out.exists(), "{bands:?}: nothing written");
    }
}

#[test]
fn compare_prints_and_writes_the_certificate_of_each_entry() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let s = scenario();
    let o = coxswain(
        &[
            "compare",
            &s,
            "--controllers",
            "ft-ordcl,ft-nn",
            "--certificate",
        ],
        &out,
    );
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("## Certificate (Theorem 1)"), "{stdout}");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("certificate.json")).unwrap())
            .unwrap();
    for label in ["ft-ordcl", "ft-nn"] {
        let c = &json[label];
        // The reference basis reaches ‖Φ‖ far above √(ϑ/4) = 0.005 (ϑ = 10⁻⁴), so the
        // weight and observer premises fail and nothing is certified.
        assert!(c["bounds"]["phi_max"][0].as_f64().unwrap() > 0.005, "{c}");
        assert_eq!(c["holds"], false, "{c}");
        assert!(c["settling_time"].is_null());
        assert!(stdout.contains(&format!("- {label}: a = ")), "{stdout}");
        assert!(stdout.contains("premise fails"), "{stdout}");
        // V(0) = ½(z_e(0)² + θ_e(0)² + …): at least the tracking part of z_e(0) = √500 − 10 m.
        let z0 = 500f64.sqrt() - 10.0;
        assert!(c["bounds"]["v0"].as_f64().unwrap() >= 0.5 * z0 * z0);
    }
    // The report has the section: each entry's verdict and its premises' table, linked from
    // the page's contents.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<section id=\"certificate\">"),
        "no certificate section"
    );
    assert!(
        html.contains("<a href=\"#certificate\">"),
        "no link to the section"
    );
    for label in ["ft-ordcl", "ft-nn"] {
        assert!(
            html.contains(&format!(
                "<p class=\"certificate\" data-run=\"{label}\"><b>{label}</b>: a premise fails."
            )),
            "{label}'s verdict not in the report"
        );
    }
    assert_eq!(html.matches("<table class=\"premises\">").count(), 2);
    // Without the flag, no section and no certificate.json.
    let plain = dir.path().join("plain");
    let o = coxswain(&["compare", &s, "--controllers", "ft-ordcl"], &plain);
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let html = std::fs::read_to_string(plain.join("report.html")).unwrap();
    assert!(!html.contains("id=\"certificate\""));
    assert!(!plain.join("certificate.json").exists());
    // compare hands the certificate its run's final weights; made here from scratch (the run
    // made twice), the certificate is the same to the bit.
    let scenario = coxswain_studies::scenario::load(Path::new(&s)).unwrap();
    let run = coxswain_studies::theory::certificate::certify(&scenario, None)
        .unwrap()
        .expect("case1.toml runs FT-ORDCL");
    assert_eq!(
        coxswain_cli::theory::section::certificate_json(&run),
        json["ft-ordcl"]
    );
}

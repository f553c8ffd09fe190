//! The anti-windup keys of `[controller]` (CONTROL §1) end to end through the `coxswain`
//! binary: bad values exit with code 2, the key named, nothing written; the controller's limits
//! come from `[actuator]` when the file leaves them unset; `xi_u`, `xi_r` are columns only when
//! anti-windup is on.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;

use common::stderr;

/// The paper's Case 1 for 5 s with a `[controller]` table of `z0 = 10` and the `controller`
/// TOML lines (the scheme's defaults otherwise), and `extra` TOML appended.
fn scenario(controller: &str, extra: &str) -> String {
    let case1 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case1.toml");
    let text = std::fs::read_to_string(case1).unwrap();
    let text = text.replace("duration = 300.0", "duration = 5.0");
    let before = &text[..text.find("[controller]").unwrap()];
    format!("{before}[controller]\nz0 = 10.0\n{controller}\n\n{extra}\n")
}

/// `coxswain run` of `text` (written to `DIR/aw.toml`): its output and `--out`.
fn run(dir: &Path, text: &str) -> (Output, PathBuf) {
    common::run_text(dir, "aw.toml", text)
}

/// The header of the run's time series.
fn header(out: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let first = text.lines().next().unwrap().to_owned();
    first.split(',').map(str::to_owned).collect()
}

fn assert_refused(controller: &str, extra: &str, key: &str, rule: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (o, out) = run(dir.path(), &scenario(controller, extra));
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!out.exists(), "--out must not be created on bad input");
    assert!(
        err.lines().any(|l| l.contains(key) && l.contains(rule)),
        "no line naming {key} with {rule:?} in:\n{err}"
    );
}

#[test]
fn anti_windup_without_limits_to_know_is_refused_naming_the_key() {
    for scheme in ["ft-ordcl", "ft-nn", "pid"] {
        assert_refused(
            &format!("scheme = {scheme:?}\nanti_windup = true"),
            "",
            "controller.anti_windup",
            "needs the limits the controller believes in",
        );
    }
}

#[test]
fn crossed_limits_and_non_positive_gains_are_refused_naming_the_key() {
    assert_refused(
        "anti_windup = true\ntau_u_min = 2e5\ntau_u_max = 1e5",
        "",
        "controller.tau_u_min",
        "must not exceed tau_u_max",
    );
    assert_refused(
        "anti_windup = true\ntau_r_max = 0",
        "",
        "controller.tau_r_max",
        "must be > 0",
    );
    for key in ["k_xi_u", "k_xi_r"] {
        for value in ["0", "-1"] {
            assert_refused(
                &format!("anti_windup = true\ntau_u_max = 1e5\n{key} = {value}"),
                "",
                &format!("controller.{key}"),
                "must be finite and > 0",
            );
        }
    }
}

#[test]
fn the_xi_columns_appear_only_with_anti_windup_on_and_limits_come_from_the_actuator() {
    let actuator = "[actuator]\ntau_u_min = -1.5e5\ntau_u_max = 1.5e5\ntau_r_max = 3e6\n";
    for scheme in ["ft-ordcl", "pid"] {
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(
            dir.path(),
            &scenario(&format!("scheme = {scheme:?}"), actuator),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let off = header(&out);
        assert!(!off.iter().any(|c| c == "xi_u" || c == "xi_r"));

        // On, with the limits from [actuator] (none given in [controller]).
        let dir = tempfile::tempdir().unwrap();
        let (o, out) = run(
            dir.path(),
            &scenario(
                &format!("scheme = {scheme:?}\nanti_windup = true"),
                actuator,
            ),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let on = header(&out);
        assert_eq!(on.len(), off.len() + 2);
        assert_eq!(&on[on.len() - 2..], ["xi_u", "xi_r"]);
        // The first step's surge command passes 1.5e5 N (FT-ORDCL's peak is 2.8e5 N, the
        // PID's 3.4e5 N), so the controller knew the limit: ξ_u leaves 0.
        let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        let xi_u = on.len() - 2;
        assert!(
            text.lines().skip(1).any(|l| l
                .split(',')
                .nth(xi_u)
                .is_some_and(|v| v.parse::<f64>().unwrap() != 0.0)),
            "{scheme}: xi_u stayed 0"
        );
    }
}

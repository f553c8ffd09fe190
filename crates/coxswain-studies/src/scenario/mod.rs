//! Scenario files: raw TOML → [`Scenario`] → [`Scenario::check`] → [`CheckedScenario`].
//!
//! Reading happens in two passes, as in linfa's parameter guards: [`parse`] turns the TOML
//! text into a [`Scenario`] with every default filled in, checking that each key is known and
//! of the right type; [`Scenario::check`] then checks every range and cross-field rule and is
//! the only way to make the [`CheckedScenario`] that runs. Both passes collect every problem,
//! so a file's errors are reported all at once, one line each:
//! `FILE: key `controller.k_z1` = -1: must be finite and >= 0`.
//!
//! Every key is defined once: the core keys in [`registry`], each controller's in its library
//! parameter list (registered in [`controllers`]), each path's likewise ([`paths`]);
//! [`docs`] generates `docs/scenario.md` from them.

pub mod actuator;
mod built;
mod check;
pub mod controllers;
pub mod crossflow;
pub mod docs;
pub mod erased;
mod first_pass;
pub mod key_kind;
mod model;
pub mod observer;
pub mod path_config;
pub mod path_following;
pub mod paths;
pub mod problem;
pub mod registry;
pub mod sea;
pub mod sea_config;
pub mod sea_rao;
pub mod sensor;
pub mod table_reader;
pub mod thrusters;
pub mod vessel;
pub mod world_settings;

pub use coxswain::control::ftordcl::{MAX_RBF_NODES, MAX_WINDOW_VALUES};
pub use first_pass::{parse, parse_in, parse_table};
pub use model::{CheckedScenario, DisturbanceSpec, MAX_PLANT_SUBSTEPS, Scenario};
pub use problem::{Problem, ScenarioError};
pub use table_reader::Reader;

/// Reads, parses and checks the scenario file at `path`.
pub fn load(path: &std::path::Path) -> Result<CheckedScenario, ScenarioError> {
    let file = path.display().to_string();
    let text = crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "scenario file")
        .map_err(|e| ScenarioError {
            file: file.clone(),
            problems: vec![Problem {
                key: String::new(),
                value: String::new(),
                rule: format!("cannot read the scenario file: {e}"),
            }],
        })?;
    if let Some(p) = no_keys(&text) {
        return Err(ScenarioError {
            file,
            problems: vec![p],
        });
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    from_str(&text, &file, &stem)
}

/// The problem of a scenario file with no keys at all (empty, or comments only): it is
/// refused rather than run as the default scenario, which is rarely what an empty or
/// truncated file meant. Text that is not TOML is left to the reader, which names the
/// syntax error. (Scenario text from Python, or the `{}` dict, may be empty: there the
/// defaults are asked for.)
pub fn no_keys(text: &str) -> Option<Problem> {
    let table = text.parse::<toml::Table>().ok()?;
    table.is_empty().then(|| Problem {
        key: String::new(),
        value: String::new(),
        rule: "the file has no keys: a scenario file sets at least one (e.g. `duration`); \
               every key at its default is docs/scenario.md's Case 1"
            .into(),
    })
}

/// Parses and checks scenario text; `file` names it in errors, `default_name` is the name
/// used when the file has no `name` key.
pub fn from_str(
    text: &str,
    file: &str,
    default_name: &str,
) -> Result<CheckedScenario, ScenarioError> {
    let fail = |problems| ScenarioError {
        file: file.into(),
        problems,
    };
    let table = parse_table(text).map_err(fail)?;
    // A vessel file is relative to the scenario file's directory.
    let dir = std::path::Path::new(file)
        .parent()
        .unwrap_or(std::path::Path::new(""));
    let (scenario, mut problems) = first_pass::parse_collecting(table, default_name, dir);
    // The range rules run even when some keys had type or name problems: those keys keep
    // their (valid) defaults, so every other broken rule of the file is reported at once.
    match scenario.check() {
        Ok(checked) if problems.is_empty() => Ok(checked),
        Ok(_) => Err(fail(problems)),
        Err(more) => {
            // A key the first pass refused kept its default: what the second pass says of it
            // (e.g. a custom vessel's `mass` "required" after a wrong-shaped one) follows
            // from that one problem.
            let refused: Vec<String> = problems.iter().map(|p| p.key.clone()).collect();
            problems.extend(more.into_iter().filter(|p| !refused.contains(&p.key)));
            Err(fail(problems))
        }
    }
}

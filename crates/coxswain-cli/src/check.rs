//! `coxswain check FILE...`: every kind of file the tool reads, told apart by its content and
//! validated as the command that reads it would, one `ok` line per good file naming its kind.
//!
//! The rule, by the file's top-level keys, first match wins:
//!
//! | key | kind | validated as |
//! |---|---|---|
//! | `train_runs` | tune file | `coxswain tune` reads it (its sweep and base scenario too) |
//! | `base` | sweep file | `coxswain sweep` reads it (its base scenario too) |
//! | `scheme` | controller file | `compare --controllers NAME=FILE` layers it, on the default scenario |
//! | `model`, `mass` or `linear_damping` | vessel file | a scenario's `vessel = "FILE"` reads it, in the default scenario |
//! | none of these | scenario | `coxswain run` reads it |

use std::path::Path;
use std::process::ExitCode;

use toml::Table;

use crate::compare::Entry;
use crate::failure::Failure;
use crate::say;
use crate::scenario::{self, ScenarioError};

/// The kinds of file `check` tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A scenario (`run`, `compare`, `reproduce`).
    Scenario,
    /// A sweep file (`sweep`).
    Sweep,
    /// A tune file (`tune`).
    Tune,
    /// A controller file (`compare --controllers NAME=FILE`).
    Controller,
    /// A vessel file (a scenario's `vessel = "FILE"`).
    Vessel,
}

/// The file's kind by its top-level keys (the rule of the module's table); a file that is not
/// TOML is read as a scenario, whose reader names the syntax error.
pub fn kind_of(text: &str) -> FileKind {
    let Ok(t) = text.parse::<Table>() else {
        return FileKind::Scenario;
    };
    if t.contains_key("train_runs") {
        FileKind::Tune
    } else if t.contains_key("base") {
        FileKind::Sweep
    } else if t.contains_key("scheme") {
        FileKind::Controller
    } else if ["model", "mass", "linear_damping"]
        .iter()
        .any(|k| t.contains_key(*k))
    {
        FileKind::Vessel
    } else {
        FileKind::Scenario
    }
}

/// The scenario a controller or vessel file is checked in: every key at its default (Case 1).
const DEFAULT_SCENARIO: &str = "<the default scenario>";

/// A file's problems, one line each, each naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct FileProblems(String);

/// Checks one file: its `ok` line, or its problem lines.
fn check_file(path: &Path) -> Result<String, FileProblems> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| FileProblems(format!("{shown}: cannot read: {e}")))?;
    check_text(path, &shown, &text)
}

/// [`check_file`] of the file's text.
fn check_text(path: &Path, shown: &str, text: &str) -> Result<String, FileProblems> {
    match kind_of(text) {
        FileKind::Tune => crate::tune::Tune::load(path)
            .map(|t| {
                format!(
                    "{shown}: ok (tune file {}, {} parameters, {} evaluations x {} training runs)",
                    t.name,
                    t.params.len(),
                    t.budget,
                    t.train_runs()
                )
            })
            .map_err(|e| FileProblems(e.to_string())),
        FileKind::Sweep => crate::sweep::Sweep::load(path)
            .map(|s| {
                format!(
                    "{shown}: ok (sweep file {}, {} runs{} x {} variants of {})",
                    s.name,
                    s.runs,
                    if s.seeds.len() > 1 {
                        format!(" on each of {} seeds", s.seeds.len())
                    } else {
                        String::new()
                    },
                    s.variants.len().max(1),
                    s.base_file.display()
                )
            })
            .map_err(|e| FileProblems(e.lines.join("\n"))),
        FileKind::Controller => {
            let base = scenario::from_str("", DEFAULT_SCENARIO, "default")
                .map_err(|e| FileProblems(e.to_string()))?;
            match Entry::controller_file(&base, "check", path, shown) {
                Ok(entry) => Ok(format!(
                    "{shown}: ok (controller file, scheme {}, checked on {DEFAULT_SCENARIO})",
                    entry.scheme_name().unwrap_or("?")
                )),
                Err(e) => Err(FileProblems(own_keys(e, shown).to_string())),
            }
        }
        FileKind::Vessel => {
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let scenario_text = format!("vessel = {name:?}\n");
            scenario::from_str(&scenario_text, shown, "vessel")
                .map(|s| {
                    let m = &s.vessel.spec.mass;
                    format!(
                        "{shown}: ok (vessel file, model {}, M11 = {} kg, M22 = {} kg, M33 = {} \
                         kg·m²)",
                        s.vessel.model, m[0][0], m[1][1], m[2][2]
                    )
                })
                .map_err(|e| FileProblems(vessel_keys(e, shown).to_string()))
        }
        FileKind::Scenario => scenario::load(path)
            .map(|s| format!("{shown}: ok ({}, {} steps)", s.name, s.sim_config().steps))
            .map_err(|e| FileProblems(e.to_string())),
    }
}

/// A controller file's problems under its own keys: `compare` names them `FILE.key` (the file
/// being one of several entries); alone, the file is named once, at the start of the line.
fn own_keys(mut e: ScenarioError, file: &str) -> ScenarioError {
    let prefix = format!("{file}.");
    for p in &mut e.problems {
        if let Some(key) = p.key.strip_prefix(&prefix) {
            p.key = key.to_owned();
        }
        if let Some(rule) = p.rule.strip_prefix(&format!("{file}: ")) {
            p.rule = rule.to_owned();
        }
    }
    e
}

/// A vessel file's problems under its own keys (`mass`, not the scenario's `vessel.mass`),
/// the file named once.
fn vessel_keys(mut e: ScenarioError, file: &str) -> ScenarioError {
    let suffix = format!(" (in the vessel file {file})");
    for p in &mut e.problems {
        if let Some(key) = p.key.strip_prefix("vessel.") {
            p.key = key.to_owned();
        }
        if let Some(rule) = p.rule.strip_suffix(&suffix) {
            p.rule = rule.to_owned();
        }
    }
    e
}

/// `coxswain check FILE...`: an `ok` line per good file on stdout, every problem of the others
/// (exit code 2).
pub fn check_command(files: &[std::path::PathBuf]) -> Result<ExitCode, Failure> {
    let mut problems = Vec::new();
    for path in files {
        match check_file(path) {
            Ok(line) => say!("{line}"),
            Err(lines) => problems.push(lines.0),
        }
    }
    if problems.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        Err(Failure::input(problems.join("\n")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kind_follows_the_first_marker_key() {
        assert_eq!(kind_of("train_runs = 3\nbase = \"x\"\n"), FileKind::Tune);
        assert_eq!(kind_of("base = \"x\"\nruns = 3\n"), FileKind::Sweep);
        assert_eq!(
            kind_of("scheme = \"pid\"\nk_pu = 1\n"),
            FileKind::Controller
        );
        assert_eq!(kind_of("model = \"custom\"\n"), FileKind::Vessel);
        assert_eq!(kind_of("mass = [[1, 0, 0]]\n"), FileKind::Vessel);
        assert_eq!(
            kind_of("duration = 3\n[vessel]\nmodel = \"custom\"\n"),
            FileKind::Scenario
        );
        assert_eq!(kind_of("not toml ["), FileKind::Scenario);
    }
}

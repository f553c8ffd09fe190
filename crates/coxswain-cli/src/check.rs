//! `coxswain check FILE...`: every kind of file the tool reads, told apart by its content and
//! validated as the command that reads it would, one `ok` line per good file naming its kind.
//!
//! The kind is the first marker key's among the file's top-level keys ([`coxswain_studies::file_kind`]).

use std::path::Path;
use std::process::ExitCode;

use coxswain_studies::compare::Entry;
use coxswain_studies::failure::Failure;
use coxswain_studies::file_kind::{FileKind, kind_of};
use coxswain_studies::say;
use coxswain_studies::scenario::{self, ScenarioError};

/// The scenario a controller or vessel file is checked in: every key at its default (Case 1).
const DEFAULT_SCENARIO: &str = "<the default scenario>";

/// A file's problems, one line each, each naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct FileProblems(String);

/// Checks one file: its `ok` line, or its problem lines.
fn check_file(path: &Path) -> Result<String, FileProblems> {
    let shown = path.display().to_string();
    let text =
        coxswain_studies::bounded::read_text(path, coxswain_studies::bounded::TOML_LIMIT, "file")
            .map_err(|e| FileProblems(format!("{shown}: cannot read: {e}")))?;
    check_text(path, &shown, &text)
}

/// [`check_file`] of the file's text.
fn check_text(path: &Path, shown: &str, text: &str) -> Result<String, FileProblems> {
    match kind_of(text) {
        FileKind::Tune => coxswain_studies::tune::Tune::load(path)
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
        FileKind::Envelope => coxswain_studies::envelope::Envelope::load(path)
            .map(|e| {
                format!(
                    "{shown}: ok (envelope file {}, {} levels of {} x {} draws x {} of {})",
                    e.name,
                    e.levels.len(),
                    e.key.name(),
                    e.draws,
                    variants(e.variants.len()),
                    e.sweep.file
                )
            })
            .map_err(|e| FileProblems(e.lines.join("\n"))),
        FileKind::Sweep => coxswain_studies::sweep::Sweep::load(path)
            .map(|s| {
                format!(
                    "{shown}: ok (sweep file {}, {} runs{} x {} of {})",
                    s.name,
                    s.runs,
                    if s.seeds.len() > 1 {
                        format!(" on each of {} seeds", s.seeds.len())
                    } else {
                        String::new()
                    },
                    variants(s.variants.len().max(1)),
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
                    let crossflow = s.vessel.spec.crossflow.map_or(String::new(), |c| {
                        format!(", cross-flow drag C_d = {}", c.drag_coefficient())
                    });
                    format!(
                        "{shown}: ok (vessel file, model {}, M11 = {} kg, M22 = {} kg, M33 = {} \
                         kg·m²{crossflow})",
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

/// `n` variants, in words: "1 variant", "3 variants".
fn variants(n: usize) -> String {
    if n == 1 {
        "1 variant".to_owned()
    } else {
        format!("{n} variants")
    }
}

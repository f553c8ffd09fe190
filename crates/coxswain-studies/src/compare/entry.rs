//! The controllers of a comparison: a registered scheme, a controller file layered on the
//! scenario's `[controller]`, or any controller a caller builds; and the rules of their labels.

use std::path::Path;

use coxswain::control::Controller;

use crate::failure::Failure;
use crate::rundir::with_scheme;
use crate::scenario::{self, CheckedScenario, Problem, Reader, ScenarioError, controllers};

/// Builds a controller for the compared scenario (read its step with
/// `scenario.sim_config().step`).
pub type ControllerFactory = Box<
    dyn FnOnce(&CheckedScenario) -> anyhow::Result<Box<dyn Controller + Send>> + Send + 'static,
>;

/// What an entry runs.
pub(super) enum Source {
    /// The scenario with the entry's `[controller]`: run as `coxswain run` runs it.
    Scenario(Box<CheckedScenario>),
    /// A controller from the caller, on the compared scenario.
    Custom {
        build: ControllerFactory,
        parameters: Option<String>,
    },
}

/// One controller of a comparison, with its label (the name of its column, its folder and
/// its legend entry).
pub struct Entry {
    pub(super) label: String,
    pub(super) source: Source,
}

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match &self.source {
            Source::Scenario(s) => s.controller.kind().scheme,
            Source::Custom { .. } => "custom",
        };
        f.debug_struct("Entry")
            .field("label", &self.label)
            .field("controller", &kind)
            .finish()
    }
}

/// Names that a label may not take: the comparison's own files.
const RESERVED: [&str; 6] = [
    "figures",
    "certificate.json",
    "metrics.md",
    "metrics.tex",
    "metrics.json",
    "report.html",
];

/// How the command line names the list of controllers in errors.
pub const CLI_CONTROLLERS: &str = "--controllers";

/// The longest label.
const MAX_LABEL: usize = 64;

impl Entry {
    /// The registered scheme `name` (`ft-ordcl`, `ft-nn`, `pid`, …) on `scenario`, as
    /// `coxswain run --controller NAME` runs it, labelled `name`; `file` names the scenario
    /// in errors.
    pub fn scheme(scenario: &CheckedScenario, name: &str, file: &str) -> Result<Self, Failure> {
        Self::scheme_named(scenario, name, file, CLI_CONTROLLERS)
    }

    /// [`Entry::scheme`] with the list of controllers named `arg` in errors (`--controllers`
    /// on the command line, `controllers` from Python).
    pub fn scheme_named(
        scenario: &CheckedScenario,
        name: &str,
        file: &str,
        arg: &str,
    ) -> Result<Self, Failure> {
        if controllers::kind(name).is_none() {
            return Err(Failure::input(format!(
                "{arg} {name:?}: {} (a registered scheme), or LABEL=FILE.toml (a \
                 controller file)",
                controllers::scheme_rule()
            )));
        }
        let s = with_scheme(scenario.clone(), name, file)?;
        Ok(Self::with_scenario(name, s))
    }

    /// The registered scheme the entry runs (`None` for a caller's controller).
    pub fn scheme_name(&self) -> Option<&'static str> {
        match &self.source {
            Source::Scenario(s) => Some(s.controller.kind().scheme),
            Source::Custom { .. } => None,
        }
    }

    /// Whether the entry's controller has Theorem 1's certificate (FT-ORDCL and FT-NN, by
    /// their parameters; a caller's controller has none).
    pub fn has_certificate(&self) -> bool {
        match &self.source {
            Source::Scenario(s) => crate::theory::certificate::ftordcl_params(s).is_some(),
            Source::Custom { .. } => false,
        }
    }

    /// `scenario` run with its own controller, labelled `label` (for a scenario whose
    /// `[controller]` the caller changed and checked).
    pub fn with_scenario(label: impl Into<String>, scenario: CheckedScenario) -> Self {
        Self {
            label: label.into(),
            source: Source::Scenario(Box::new(scenario)),
        }
    }

    /// The controller file `path` applied on top of `scenario`'s controller, labelled
    /// `label`. The file holds a `[controller]` table's keys at its top level (`scheme`, the
    /// scheme's gains, `z0`); they are applied as a scenario's `[controller]` is, with the
    /// file's path as the keys' prefix, then the whole scenario is checked again. Every
    /// problem names the file and the key; `scenario_file` names the scenario.
    pub fn controller_file(
        scenario: &CheckedScenario,
        label: &str,
        path: &Path,
        scenario_file: &str,
    ) -> Result<Self, ScenarioError> {
        let prefix = path.display().to_string();
        let fail = |problems| ScenarioError {
            file: scenario_file.to_owned(),
            problems,
        };
        let text = crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "controller file")
            .map_err(|e| {
            fail(vec![Problem {
                key: String::new(),
                value: String::new(),
                rule: format!("cannot read the controller file {prefix}: {e}"),
            }])
        })?;
        let table = scenario::parse_table(&text).map_err(|problems| {
            fail(
                problems
                    .into_iter()
                    .map(|p| Problem {
                        rule: format!("{prefix}: {}", p.rule),
                        ..p
                    })
                    .collect(),
            )
        })?;
        // A file of another kind (a vessel, sweep or tune file) would only give an unknown
        // key per line: say what it is instead.
        if let Some((key, kind)) = crate::file_kind::marker(&table)
            .filter(|(_, kind)| *kind != crate::file_kind::FileKind::Controller)
        {
            return Err(fail(vec![Problem {
                key: String::new(),
                value: String::new(),
                rule: format!(
                    "{prefix}: {} (it has the key `{key}`), not a controller file (the keys \
                     of a [controller] table at its top level, e.g. `scheme`)",
                    kind.described()
                ),
            }]));
        }
        let mut s = scenario.clone().into_inner();
        let mut reader = Reader::default();
        s.apply_controller(&mut reader, table, &prefix);
        let mut problems = reader.problems;
        match s.check() {
            Ok(checked) if problems.is_empty() => Ok(Self::with_scenario(label, checked)),
            Ok(_) => Err(fail(problems)),
            Err(more) => {
                // The rules of the layered controller: its keys are the file's to change.
                problems.extend(more.into_iter().map(
                    |p| match p.key.strip_prefix("controller.") {
                        Some(key) => Problem {
                            key: format!("{prefix}.{key}"),
                            ..p
                        },
                        None => p,
                    },
                ));
                Err(fail(problems))
            }
        }
    }

    /// Any controller, built by `build` for the compared scenario, labelled `label`. Its time
    /// series has the simulator's columns and the controller's own ([`Controller::channels`],
    /// [`Controller::estimates_unknowns`]); `summary.json` names it `label`.
    pub fn custom(
        label: impl Into<String>,
        build: impl FnOnce(&CheckedScenario) -> anyhow::Result<Box<dyn Controller + Send>>
        + Send
        + 'static,
    ) -> Self {
        Self {
            label: label.into(),
            source: Source::Custom {
                build: Box::new(build),
                parameters: None,
            },
        }
    }

    /// A custom entry's parameters, as the report shows them (TOML or prose); no effect on a
    /// scheme's or controller file's entry, whose parameters are resolved from the scenario.
    pub fn describe(mut self, parameters: impl Into<String>) -> Self {
        if let Source::Custom { parameters: p, .. } = &mut self.source {
            *p = Some(parameters.into());
        }
        self
    }

    /// One `--controllers` item: a registered scheme, or `LABEL=FILE.toml`.
    pub fn parse(
        spec: &str,
        scenario: &CheckedScenario,
        scenario_file: &str,
    ) -> Result<Self, Failure> {
        Self::parse_named(spec, scenario, scenario_file, CLI_CONTROLLERS)
    }

    /// [`Entry::parse`] with the list of controllers named `arg` in errors.
    pub fn parse_named(
        spec: &str,
        scenario: &CheckedScenario,
        scenario_file: &str,
        arg: &str,
    ) -> Result<Self, Failure> {
        let spec = spec.trim();
        if spec.is_empty() {
            return Err(Failure::input(format!(
                "{arg}: an empty item (expected SCHEME or LABEL=FILE.toml, comma-separated)"
            )));
        }
        match spec.split_once('=') {
            Some((label, file)) => Self::controller_file(
                scenario,
                label.trim(),
                Path::new(file.trim()),
                scenario_file,
            )
            .map_err(Failure::input),
            None => Self::scheme_named(scenario, spec, scenario_file, arg),
        }
    }

    /// The label.
    pub fn label(&self) -> &str {
        &self.label
    }
}

/// Every problem of a list of labels: each must be 1 to 64 letters, digits, `_`, `-` or `.`,
/// not start with `.` or `-`, not be one of the comparison's file names, and be given once.
pub fn label_problems<'a>(labels: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    label_problems_named(labels, CLI_CONTROLLERS)
}

/// [`label_problems`] with the list of controllers named `arg`.
pub fn label_problems_named<'a>(
    labels: impl IntoIterator<Item = &'a str>,
    arg: &str,
) -> Vec<String> {
    let mut seen: Vec<&str> = Vec::new();
    let mut problems = Vec::new();
    for label in labels {
        let charset = label
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
        if label.is_empty() || label.len() > MAX_LABEL || !charset || label.starts_with(['.', '-'])
        {
            problems.push(format!(
                "{arg}: label {label:?}: must be 1 to {MAX_LABEL} letters, digits, '_', \
                 '-' or '.', not starting with '.' or '-' (it names the run's folder)"
            ));
        } else if RESERVED.contains(&label) {
            problems.push(format!(
                "{arg}: label {label:?}: is one of the comparison's own files ({}); \
                 choose another",
                RESERVED.join(", ")
            ));
        } else if seen.contains(&label) {
            problems.push(format!(
                "{arg}: label {label:?} is given twice: every controller needs its own \
                 label (LABEL=FILE.toml names a controller file)"
            ));
        }
        seen.push(label);
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_folder_names_given_once() {
        assert!(label_problems(["ft-ordcl", "tuned_2", "a.b"]).is_empty());
        let p = label_problems(["a", "a", "", "x/y", ".h", "figures"]);
        assert_eq!(p.len(), 5, "{p:?}");
        assert!(p[0].contains("\"a\" is given twice"));
        assert!(p[4].contains("comparison's own files"));
    }
}

//! Scenarios from Python: a path, TOML text or a dict, read by the CLI's own reader
//! (`coxswain_studies::scenario`), so every problem is the same line `coxswain check` prints.

use coxswain_studies::scenario::{
    self, CheckedScenario, Problem, Reader, ScenarioError as CliScenarioError, controllers,
};
use pyo3::exceptions::{PyFileNotFoundError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

pyo3::create_exception!(
    coxswain,
    ScenarioError,
    PyValueError,
    "A scenario broke its rules: `problems` lists every problem, one line each, as `coxswain check` prints them (`FILE: key `k` = v: rule`); `file` names the scenario (`<string>`, `<dict>` or the path)."
);

/// The Python exception for `e`: its message is every problem, one line each.
pub fn scenario_error(py: Python<'_>, e: &CliScenarioError) -> PyErr {
    let lines: Vec<String> = e.to_string().lines().map(str::to_owned).collect();
    let err = ScenarioError::new_err(lines.join("\n"));
    let value = err.value(py);
    // Attributes of a fresh exception instance: setting them cannot fail but for memory.
    let _ = value.setattr("problems", lines);
    let _ = value.setattr("file", e.file.clone());
    err
}

/// A Python value as a TOML value; `key` (dotted) names it in problems.
fn toml_value(v: &Bound<'_, PyAny>, key: &str, problems: &mut Vec<Problem>) -> Option<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return v.extract::<bool>().ok().map(toml::Value::Boolean);
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Some(toml::Value::Integer(i)),
            Err(_) => {
                problems.push(Problem::new(
                    key,
                    repr(v),
                    "an integer beyond the 64-bit range",
                ));
                None
            }
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return v.extract::<f64>().ok().map(toml::Value::Float);
    }
    if v.is_instance_of::<PyString>() {
        return v.extract::<String>().ok().map(toml::Value::String);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Some(toml::Value::Table(toml_table(d, key, problems)));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        if let Ok(iter) = v.try_iter() {
            for (i, item) in iter.enumerate() {
                let Ok(item) = item else { continue };
                if let Some(x) = toml_value(&item, &format!("{key}[{i}]"), problems) {
                    items.push(x);
                }
            }
        }
        return Some(toml::Value::Array(items.into_iter().collect()));
    }
    // numpy integers and other integers: anything with __index__ (a numpy float has none).
    if let Ok(i) = v.call_method0("__index__") {
        return match i.extract::<i64>() {
            Ok(i) => Some(toml::Value::Integer(i)),
            Err(_) => {
                problems.push(Problem::new(
                    key,
                    repr(v),
                    "an integer beyond the 64-bit range",
                ));
                None
            }
        };
    }
    // numpy floats and other numbers: anything with __float__.
    if let Ok(x) = v.extract::<f64>() {
        return Some(toml::Value::Float(x));
    }
    problems.push(Problem::new(
        key,
        repr(v),
        "not a TOML value (expected a bool, int, float, str, list or dict)",
    ));
    None
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A dict of scenario keys as a TOML table (`prefix`: the dotted path of the dict).
pub fn toml_table(d: &Bound<'_, PyDict>, prefix: &str, problems: &mut Vec<Problem>) -> toml::Table {
    let mut table = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(name) = k.extract::<String>() else {
            problems.push(Problem::new(prefix, repr(&k), "a key must be a str"));
            continue;
        };
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        if let Some(value) = toml_value(&v, &key, problems) {
            table.insert(name, value);
        }
    }
    table
}

/// Where a scenario came from.
pub struct Source {
    /// How errors name it: the path, `<string>` or `<dict>`.
    pub file: String,
}

/// What a Python argument that names a TOML document holds.
pub enum Given {
    /// A file: an `os.PathLike`, or a `str` that [`looks_like_path`].
    File(std::path::PathBuf),
    /// TOML text (any other `str`).
    Text(String),
    /// A dict's keys, as a TOML table.
    Table(toml::Table),
}

/// Whether the `str` `text` names a file rather than holding TOML: one line that ends in
/// `.toml`, or that has a path separator and no `=` (TOML text of one line sets a key with
/// `=`; a path rarely holds one).
pub fn looks_like_path(text: &str) -> bool {
    !text.contains('\n')
        && (text.ends_with(".toml")
            || ((text.contains('/') || text.contains(std::path::MAIN_SEPARATOR))
                && !text.contains('=')))
}

/// Reads the Python argument `arg` (`obj`): a path (`os.PathLike` or a path-like `str`, which
/// must name an existing file: `FileNotFoundError` otherwise), TOML text, or a dict (its
/// values as TOML: a `ScenarioError` naming `<dict>` lists those that are not). `what` is
/// what the argument holds, for the `TypeError`.
pub fn given(py: Python<'_>, obj: &Bound<'_, PyAny>, arg: &str, what: &str) -> PyResult<Given> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut problems = Vec::new();
        let table = toml_table(d, "", &mut problems);
        if !problems.is_empty() {
            return Err(scenario_error(
                py,
                &CliScenarioError {
                    file: "<dict>".into(),
                    problems,
                },
            ));
        }
        return Ok(Given::Table(table));
    }
    let is_path_like = !obj.is_instance_of::<PyString>() && obj.hasattr("__fspath__")?;
    let text: String = if is_path_like {
        obj.call_method0("__fspath__")?.extract()?
    } else {
        obj.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "{arg}: expected a path (os.PathLike, or a str ending in .toml), TOML text or a dict of {what}"
            ))
        })?
    };
    if is_path_like || looks_like_path(&text) {
        let path = std::path::PathBuf::from(&text);
        if !path.exists() {
            return Err(PyFileNotFoundError::new_err((
                2,
                format!("{arg}: no such file"),
                text,
            )));
        }
        return Ok(Given::File(path));
    }
    Ok(Given::Text(text))
}

/// Reads the scenario `obj` (the Python argument `scenario`): a path, TOML text or a dict
/// of the same keys ([`given`]).
pub fn scenario(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<(CheckedScenario, Source)> {
    let (read, file) = match given(py, obj, "scenario", "scenario keys")? {
        Given::File(path) => {
            let file = path.display().to_string();
            (scenario::load(&path), file)
        }
        Given::Text(text) => {
            let file = "<string>".to_owned();
            (scenario::from_str(&text, &file, "scenario"), file)
        }
        Given::Table(table) => {
            let file = "<dict>".to_owned();
            (
                scenario::from_str(&table.to_string(), &file, "scenario"),
                file,
            )
        }
    };
    read.map(|s| (s, Source { file }))
        .map_err(|e| scenario_error(py, &e))
}

/// `scenario` with `controller` instead of its own: `None` keeps it; a scheme name switches to
/// it as `coxswain run --controller` does; a dict of `[controller]` keys is layered on the
/// scenario's `[controller]` as a controller file is (`coxswain compare LABEL=FILE.toml`).
pub fn with_controller(
    py: Python<'_>,
    scenario: CheckedScenario,
    controller: Option<&Bound<'_, PyAny>>,
    source: &Source,
) -> PyResult<CheckedScenario> {
    let Some(controller) = controller.filter(|c| !c.is_none()) else {
        return Ok(scenario);
    };
    let fail = |problems| {
        scenario_error(
            py,
            &CliScenarioError {
                file: source.file.clone(),
                problems,
            },
        )
    };
    let mut s = scenario.into_inner();
    if let Ok(name) = controller.extract::<String>() {
        let Some(kind) = controllers::kind(&name) else {
            return Err(fail(vec![Problem::new(
                "controller.scheme",
                format!("{name:?}"),
                controllers::scheme_rule(),
            )]));
        };
        s.set_scheme(kind);
        return s.check().map_err(fail);
    }
    let Ok(d) = controller.cast::<PyDict>() else {
        return Err(PyTypeError::new_err(
            "controller: expected None, a scheme name (str) or a dict of [controller] keys",
        ));
    };
    let mut problems = Vec::new();
    let table = toml_table(d, "controller", &mut problems);
    let mut reader = Reader::default();
    s.apply_controller(&mut reader, table, "controller");
    problems.extend(reader.problems);
    match s.check() {
        Ok(checked) if problems.is_empty() => Ok(checked),
        Ok(_) => Err(fail(problems)),
        Err(more) => {
            problems.extend(more);
            Err(fail(problems))
        }
    }
}

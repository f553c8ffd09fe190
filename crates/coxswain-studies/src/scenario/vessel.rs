//! The plant's vessel (`[vessel]`, or `vessel = "FILE"`; WORLD §1): a named model, optionally
//! changed key by key, or a user-defined vessel (`model = "custom"`: full symmetric `M`,
//! linear `D_L` and any of the nonlinear coefficients of WORLD §1.2).
//!
//! The keys themselves are defined once, in the key registry (`registry::VESSEL`); this file holds
//! the models they start from, what they set, the vessel file and the vessel's rules.

use std::path::Path;

use coxswain::params::show_number;
use coxswain::vessel::{NonlinearDamping, VesselSpec};

use super::problem::Problem;

/// A vessel a scenario may name in `vessel.model`.
pub struct VesselModel {
    /// The name in files.
    pub name: &'static str,
    /// One sentence on what it is.
    pub doc: &'static str,
    /// Its data.
    pub spec: fn() -> VesselSpec,
}

fn no_vessel() -> VesselSpec {
    VesselSpec {
        mass: [[0.0; 3]; 3],
        linear_damping: [[0.0; 3]; 3],
        nonlinear: NonlinearDamping::default(),
        crossflow: None,
    }
}

/// Every named vessel, in documentation order (one line each).
#[rustfmt::skip]
pub static MODELS: &[VesselModel] = &[
    VesselModel { name: "supply", doc: "The paper's supply vessel (SPEC §1, WORLD §1.1): diagonal M and D.", spec: VesselSpec::supply },
    VesselModel { name: "cybership2", doc: "CyberShip II (WORLD §1.2), the 1:70 model supply ship: coupled sway–yaw inertia, nonlinear damping.", spec: VesselSpec::cybership2 },
    VesselModel { name: "custom", doc: "A vessel of your own (WORLD §1.3): `mass` and `linear_damping` required, nonlinear coefficients default 0.", spec: no_vessel },
];

/// The rule text of `vessel.model`.
pub fn model_rule() -> String {
    let names: Vec<String> = MODELS.iter().map(|m| format!("{:?}", m.name)).collect();
    format!("must be one of {}", names.join(", "))
}

/// The vessel of a scenario: the model it starts from, its data after the file's keys, and
/// what the file gave.
#[derive(Debug, Clone, PartialEq)]
pub struct VesselConfig {
    /// `vessel.model` as written.
    pub model: String,
    /// The Fossen-form data: the model's, with the keys applied.
    pub spec: VesselSpec,
    /// The keys the file set (for the rules between keys).
    given: Vec<&'static str>,
    /// The row counts of `mass` and `linear_damping` as written (3 is the rule).
    rows: [usize; 2],
    /// The vessel file, when the scenario names one (`vessel = "FILE"`), as resolved.
    pub file: Option<String>,
}

impl Default for VesselConfig {
    /// The supply vessel.
    fn default() -> Self {
        Self {
            model: MODELS[0].name.into(),
            spec: (MODELS[0].spec)(),
            given: Vec::new(),
            rows: [3, 3],
            file: None,
        }
    }
}

/// The diagonal keys `m11 m22 m33` of `M` and `d11 d22 d33` of `D_L`.
pub const DIAGONAL_KEYS: [[&str; 3]; 2] = [["m11", "m22", "m33"], ["d11", "d22", "d33"]];

impl VesselConfig {
    fn mark(&mut self, key: &'static str) {
        if !self.given.contains(&key) {
            self.given.push(key);
        }
    }

    /// Whether the file (or a sweep's draw) set the key `key` of `[vessel]`: only those have
    /// their range rules checked (the others hold the model's data, or for `model = "custom"`
    /// placeholders that [`VesselConfig::problems`] reports as missing).
    pub fn given(&self, key: &str) -> bool {
        self.given.contains(&key)
    }

    /// Sets `vessel.model`: the data become the model's (an unknown name is kept, for the
    /// rules to report); a `[crossflow]` table already read is the hull's and stays.
    pub fn set_model(&mut self, name: String) {
        if let Some(m) = MODELS.iter().find(|m| m.name == name) {
            let crossflow = self.spec.crossflow;
            self.spec = VesselSpec {
                crossflow,
                ..(m.spec)()
            };
        }
        self.model = name;
        self.mark("model");
    }

    /// The diagonal entry `i` of `M` (`matrix` 0) or `D_L` (1).
    pub fn diagonal(&self, matrix: usize, i: usize) -> f64 {
        self.matrix(matrix)[i][i]
    }

    /// Sets the diagonal entry `i` of `M` (`matrix` 0) or `D_L` (1), as key `m11`…`d33` does.
    pub fn set_diagonal(&mut self, matrix: usize, i: usize, v: f64) {
        self.matrix_mut(matrix)[i][i] = v;
        self.mark(DIAGONAL_KEYS[matrix][i]);
    }

    fn matrix(&self, matrix: usize) -> &[[f64; 3]; 3] {
        if matrix == 0 {
            &self.spec.mass
        } else {
            &self.spec.linear_damping
        }
    }

    fn matrix_mut(&mut self, matrix: usize) -> &mut [[f64; 3]; 3] {
        if matrix == 0 {
            &mut self.spec.mass
        } else {
            &mut self.spec.linear_damping
        }
    }

    /// `mass` (0) or `linear_damping` (1) as rows.
    pub fn rows(&self, matrix: usize) -> Vec<Vec<f64>> {
        self.matrix(matrix).iter().map(|r| r.to_vec()).collect()
    }

    /// Sets `mass` (0) or `linear_damping` (1) from rows of 3 (3 rows is the rule, reported by
    /// [`VesselConfig::problems`]).
    pub fn set_rows(&mut self, matrix: usize, rows: Vec<Vec<f64>>) {
        self.rows[matrix] = rows.len();
        if rows.len() == 3 {
            let m = self.matrix_mut(matrix);
            for (dst, src) in m.iter_mut().zip(&rows) {
                dst.copy_from_slice(&src[..3]);
            }
        }
        self.mark(["mass", "linear_damping"][matrix]);
    }

    /// Sets a nonlinear coefficient (its key marks it given).
    pub fn set_nonlinear(
        &mut self,
        key: &'static str,
        set: fn(&mut NonlinearDamping, f64),
        v: f64,
    ) {
        set(&mut self.spec.nonlinear, v);
        self.mark(key);
    }

    /// The plant's inertia `(M11, M33)`, which the controller's nominal values follow.
    pub fn inertia(&self) -> [f64; 2] {
        [self.spec.mass[0][0], self.spec.mass[2][2]]
    }

    /// Every rule between the keys and of the data (finite, `M` symmetric and positive
    /// definite, WORLD §1.3), each naming its key and value; `keys_ok` says whether every key
    /// passed its own range rule (the data rules run only then).
    pub fn problems(&self, keys_ok: bool) -> Vec<Problem> {
        let mut out = Vec::new();
        let place = |rule: String| match &self.file {
            Some(f) => format!("{rule} (in the vessel file {f})"),
            None => rule,
        };
        let known = MODELS.iter().find(|m| m.name == self.model);
        if known.is_none() {
            out.push(Problem {
                key: "vessel.model".into(),
                value: format!("{:?}", self.model),
                rule: place(model_rule()),
            });
            return out;
        }
        let names = ["mass", "linear_damping"];
        for (matrix, name) in names.iter().enumerate() {
            if self.rows[matrix] != 3 {
                out.push(Problem {
                    key: format!("vessel.{name}"),
                    value: format!("{} rows", self.rows[matrix]),
                    rule: place("must have exactly 3 rows of 3 numbers".into()),
                });
            }
            let given = self.given.contains(name);
            if self.model == "custom" && !given {
                out.push(Problem {
                    key: format!("vessel.{name}"),
                    value: String::new(),
                    rule: place(
                        "is required with model = \"custom\" (a 3×3 matrix, [[…], […], […]])"
                            .to_string(),
                    ),
                });
            }
            for (i, key) in DIAGONAL_KEYS[matrix].into_iter().enumerate() {
                if given && self.given.contains(&key) {
                    out.push(Problem {
                        key: format!("vessel.{key}"),
                        value: show_number(self.diagonal(matrix, i)),
                        rule: place(format!(
                            "conflicts with vessel.{name}: give the matrix or its diagonal keys, not both"
                        )),
                    });
                }
            }
        }
        // The data rules need 3×3 matrices and valid keys (a missing matrix or a conflict
        // does not hide them).
        if self.rows != [3, 3] || !keys_ok {
            return out;
        }
        // The cross-flow table's rules are its own (`Scenario::crossflow_violations`).
        for v in self
            .spec
            .violations()
            .into_iter()
            .filter(|v| !v.field.starts_with("crossflow."))
        {
            // `m32`, `d12`, … are entries; `mass` is M's definiteness.
            let (matrix, entry) = match v.field.as_bytes() {
                [b'm', i, j] if i.is_ascii_digit() && j.is_ascii_digit() => (Some(0), true),
                [b'd', i, j] if i.is_ascii_digit() && j.is_ascii_digit() => (Some(1), true),
                _ if v.field == "mass" => (Some(0), false),
                _ => (None, false),
            };
            let as_matrix = matrix.is_some_and(|m| self.given.contains(&names[m]) || !entry);
            let problem = match matrix {
                Some(m) if as_matrix => Problem {
                    key: format!("vessel.{}", names[m]),
                    value: show_rows(&self.rows(m)),
                    rule: place(if entry {
                        format!("{} = {}: {}", v.field, v.value, v.rule)
                    } else {
                        format!("{} (pivot = {})", v.rule, v.value)
                    }),
                },
                _ => Problem {
                    key: format!("vessel.{}", v.field),
                    value: v.value.to_string(),
                    rule: place(v.rule),
                },
            };
            out.push(problem);
        }
        out
    }
}

/// A matrix as a TOML file writes it.
fn show_rows(rows: &[Vec<f64>]) -> String {
    let rows: Vec<String> = rows
        .iter()
        .map(|r| {
            let items: Vec<String> = r.iter().map(|v| show_number(*v)).collect();
            format!("[{}]", items.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// Reads the vessel file `name` (relative to `dir`, the scenario file's directory): its path
/// as shown and its text, or the one problem (under the key `vessel`) why not.
pub fn read_file(dir: &Path, name: &str) -> Result<(String, String), Problem> {
    let path = dir.join(name);
    let shown = path.display().to_string();
    let text = crate::bounded::read_text(&path, crate::bounded::VESSEL_LIMIT, "vessel file").map_err(|e| Problem {
        key: "vessel".into(),
        value: format!("{name:?}"),
        rule: format!(
            "cannot read the vessel file {shown} (a path relative to the scenario file's directory): {e}"
        ),
    })?;
    Ok((shown, text))
}

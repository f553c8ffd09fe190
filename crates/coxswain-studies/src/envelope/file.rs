//! The envelope file (docs/envelope.md): [`Envelope::load`] reads and checks it and the sweep
//! file it names; [`Envelope::run`] runs one (level, draw) position with every chosen variant.
//!
//! Every key is listed once in [`ENVELOPE_KEYS`], from which docs/envelope.md's key table is
//! generated (and checked by tests/envelope.rs).

use std::path::Path;

use coxswain::sim::Discard;
use toml::{Table, Value};

use super::fit::Transform;
use crate::runner;
use crate::scenario::problem::number as shown;
use crate::scenario::{Problem, Reader, ScenarioError};
use crate::sweep::file::{Dist, InvalidDraw, Sweep, fnv1a};
use crate::sweep::table::{Manifest, Row};
use crate::sweep::vary::VaryKey;

/// One key of an envelope file: its name, type, default and meaning (docs/envelope.md's table).
#[derive(Debug, Clone, Copy)]
pub struct EnvelopeKey {
    /// The key.
    pub key: &'static str,
    /// The TOML type.
    pub type_name: &'static str,
    /// The default, or `required`.
    pub default: &'static str,
    /// What it means, and its rule.
    pub doc: &'static str,
}

/// The most draws per level.
pub const MAX_DRAWS: usize = 1_000_000;
/// The most levels.
pub const MAX_LEVELS: usize = 1_000;
/// The most bootstrap replicates.
pub const MAX_BOOTSTRAP: usize = 100_000;

/// Every key of an envelope file.
pub const ENVELOPE_KEYS: &[EnvelopeKey] = &[
    EnvelopeKey {
        key: "name",
        type_name: "string",
        default: "the file stem",
        doc: "The study's name (in the outputs).",
    },
    EnvelopeKey {
        key: "sweep",
        type_name: "string",
        default: "required",
        doc: "The sweep file whose base scenario, `[vary]` draws and variants the envelope uses, relative to the envelope file's directory (docs/sweeps.md).",
    },
    EnvelopeKey {
        key: "key",
        type_name: "string",
        default: "required",
        doc: "The key whose critical value is sought: a number key the sweep varies with `{ uniform = [a, b] }`.",
    },
    EnvelopeKey {
        key: "p_star",
        type_name: "number",
        default: "0.05",
        doc: "The failure probability p* that defines the critical value. Strictly between 0 and 1.",
    },
    EnvelopeKey {
        key: "draws",
        type_name: "integer",
        default: "200",
        doc: "Draws of every other `[vary]` key, the same at every level (the sweep's draws 0..draws). 1 to 1000000.",
    },
    EnvelopeKey {
        key: "levels",
        type_name: "integer",
        default: "12",
        doc: "Values of the key, evenly spaced over `range` (in ln of the key when the range is positive). 2 to 1000.",
    },
    EnvelopeKey {
        key: "range",
        type_name: "array",
        default: "the sweep's `[a, b]`",
        doc: "`[lo, hi]`: the values the levels span, finite, lo < hi, inside the sweep's uniform range.",
    },
    EnvelopeKey {
        key: "variants",
        type_name: "array",
        default: "every variant",
        doc: "The sweep's variants to run, by name, each once.",
    },
    EnvelopeKey {
        key: "seed",
        type_name: "integer",
        default: "the sweep's",
        doc: "The draws' seed (as a sweep's `seed`); the bootstrap's resamples are drawn from it too. >= 0.",
    },
    EnvelopeKey {
        key: "bootstrap",
        type_name: "integer",
        default: "1000",
        doc: "Bootstrap resamples of the draws behind each interval. 100 to 100000.",
    },
];

/// A checked envelope file.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// The envelope file, as named.
    pub file: String,
    /// The study's name.
    pub name: String,
    /// The sweep it uses (its `seed` replaced by the envelope's).
    pub sweep: Sweep,
    /// The key.
    pub key: VaryKey,
    /// The key's position in the sweep's draws.
    pub key_index: usize,
    /// The failure probability that defines the critical value.
    pub p_star: f64,
    /// Draws per level.
    pub draws: usize,
    /// The key's values, increasing.
    pub levels: Vec<f64>,
    /// The map from the key to the fit's variable.
    pub transform: Transform,
    /// The chosen variants: indices into the sweep's variants, in the envelope file's order.
    pub variants: Vec<usize>,
    /// Bootstrap resamples.
    pub bootstrap: usize,
    /// FNV-1a 64 of the coxswain version, the envelope file and the sweep's hash.
    pub hash: String,
}

/// Why an envelope file cannot be run: every problem, one line each, naming the file and key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .lines.join("\n"))]
pub struct EnvelopeFileError {
    /// The problems.
    pub lines: Vec<String>,
}

/// The top-level keys.
fn top_keys() -> Vec<&'static str> {
    ENVELOPE_KEYS.iter().map(|k| k.key).collect()
}

/// An optional integer in `lo..=hi`, `default` when absent.
fn count(r: &mut Reader, t: &mut Table, key: &str, lo: usize, hi: usize, default: usize) -> usize {
    match r.integer(t, "", key) {
        None => default,
        Some(n) if n >= lo as i64 && n <= hi as i64 => n as usize,
        Some(n) => {
            r.problem(key.into(), n.to_string(), format!("must be {lo} to {hi}"));
            default
        }
    }
}

/// The keys read from the file, before the sweep is known.
struct Raw {
    name: String,
    sweep: Option<String>,
    key: Option<String>,
    p_star: f64,
    draws: usize,
    levels: usize,
    range: Option<(f64, f64)>,
    variants: Option<Vec<String>>,
    seed: Option<u64>,
    bootstrap: usize,
}

impl Raw {
    fn read(mut t: Table, default_name: &str, r: &mut Reader) -> Self {
        let name = r
            .string(&mut t, "", "name")
            .unwrap_or_else(|| default_name.into());
        let required = |r: &mut Reader, t: &mut Table, key: &str, what: &str| {
            let v = r.string(t, "", key);
            if v.is_none() && !r.problems.iter().any(|p| p.key == key) {
                r.problem(key.into(), String::new(), format!("is required: {what}"));
            }
            v
        };
        let sweep = required(r, &mut t, "sweep", "the sweep file");
        let key = required(r, &mut t, "key", "the key whose critical value is sought");
        let p_star = match r.number(&mut t, "", "p_star") {
            None => 0.05,
            Some(p) if p > 0.0 && p < 1.0 => p,
            Some(p) => {
                r.problem(
                    "p_star".into(),
                    shown(p),
                    "must be strictly between 0 and 1",
                );
                0.05
            }
        };
        let draws = count(r, &mut t, "draws", 1, MAX_DRAWS, 200);
        let levels = count(r, &mut t, "levels", 2, MAX_LEVELS, 12);
        let bootstrap = count(r, &mut t, "bootstrap", 100, MAX_BOOTSTRAP, 1000);
        let range = match r.numbers(&mut t, "", "range") {
            None => None,
            Some(v) => match v[..] {
                [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => Some((lo, hi)),
                _ => {
                    r.problem(
                        "range".into(),
                        format!("{v:?}"),
                        "must be [lo, hi] with finite lo < hi",
                    );
                    None
                }
            },
        };
        let variants = match t.remove("variants") {
            None => None,
            Some(Value::Array(items)) if !items.is_empty() => {
                let names: Option<Vec<String>> =
                    items.iter().map(|v| v.as_str().map(String::from)).collect();
                if names.is_none() {
                    r.problem(
                        "variants".into(),
                        Value::Array(items).to_string(),
                        "must be an array of variant names (strings)",
                    );
                }
                names
            }
            Some(other) => {
                r.problem(
                    "variants".into(),
                    other.to_string(),
                    "must be a non-empty array of variant names",
                );
                None
            }
        };
        let seed = match r.integer(&mut t, "", "seed") {
            Some(n) if n >= 0 => Some(n as u64),
            Some(n) => {
                r.problem("seed".into(), n.to_string(), "must be >= 0");
                None
            }
            None => None,
        };
        r.unknown(t, "", &top_keys());
        Self {
            name,
            sweep,
            key,
            p_star,
            draws,
            levels,
            range,
            variants,
            seed,
            bootstrap,
        }
    }
}

/// The key `name` of `sweep` and its position in the draws, with its uniform range; or the
/// problem: not a number key, not varied, or not varied with a uniform range.
fn find_key(sweep: &Sweep, name: &str) -> Result<(usize, VaryKey, f64, f64), Problem> {
    let value = format!("{name:?}");
    for (i, (k, d)) in sweep.vary.iter().enumerate() {
        if k.name() != name {
            continue;
        }
        return match *d {
            Dist::Uniform(a, b) if a < b => Ok((i, k.clone(), a, b)),
            d => Err(Problem::new(
                "key",
                value,
                format!(
                    "is drawn from {d} in {}: the envelope needs a key varied monotonically, over a uniform range {{ uniform = [a, b] }} with a < b",
                    sweep.file
                ),
            )),
        };
    }
    if VaryKey::from_name(name, &sweep.base).is_some() {
        return Err(Problem::new(
            "key",
            value,
            format!(
                "is not varied in {}: add it to its [vary] with {{ uniform = [a, b] }}",
                sweep.file
            ),
        ));
    }
    let names: Vec<&str> = sweep.vary.iter().map(|(k, _)| k.name()).collect();
    Err(Problem::new(
        "key",
        value,
        format!(
            "is not a number key of the scenario (the keys {} varies: {})",
            sweep.file,
            if names.is_empty() {
                "none".into()
            } else {
                names.join(", ")
            }
        ),
    ))
}

impl Envelope {
    /// Reads and checks the envelope file at `path` and the sweep file it names.
    pub fn load(path: &Path) -> Result<Self, EnvelopeFileError> {
        let file = path.display().to_string();
        let text = crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "envelope file")
            .map_err(|e| EnvelopeFileError {
                lines: vec![format!("{file}: cannot read the envelope file: {e}")],
            })?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "envelope".into());
        let dir = path.parent().unwrap_or(Path::new(""));
        Self::from_str(&text, &file, &stem, dir)
    }

    /// Parses and checks envelope text; `file` names it in errors, `default_name` is the
    /// study's name without a `name` key, `dir` is the directory `sweep` is relative to.
    pub fn from_str(
        text: &str,
        file: &str,
        default_name: &str,
        dir: &Path,
    ) -> Result<Self, EnvelopeFileError> {
        let lines = |problems: Vec<Problem>| -> Vec<String> {
            ScenarioError {
                file: file.into(),
                problems,
            }
            .to_string()
            .split('\n')
            .map(String::from)
            .collect()
        };
        let t: Table = text.parse::<Table>().map_err(|e| EnvelopeFileError {
            lines: lines(vec![Problem::new(
                "",
                "",
                format!("invalid TOML: {}", e.message().replace('\n', " ").trim()),
            )]),
        })?;
        let mut r = Reader::default();
        let raw = Raw::read(t, default_name, &mut r);
        let mut problems = r.problems;
        let mut sweep = match &raw.sweep {
            None => None,
            Some(name) => {
                let p = dir.join(name);
                if !p.is_file() {
                    problems.push(Problem::new(
                        "sweep",
                        format!("{name:?}"),
                        format!(
                            "cannot read the sweep file {} (paths are relative to the envelope file's directory)",
                            p.display()
                        ),
                    ));
                    None
                } else {
                    match Sweep::load(&p) {
                        Ok(s) => Some(s),
                        Err(e) => {
                            let mut out = lines(problems);
                            out.extend(e.lines);
                            return Err(EnvelopeFileError { lines: out });
                        }
                    }
                }
            }
        };
        let mut found = None;
        let mut chosen = Vec::new();
        if let Some(s) = &sweep {
            if let Some(key) = &raw.key {
                match find_key(s, key) {
                    Ok(k) => found = Some(k),
                    Err(p) => problems.push(p),
                }
            }
            if let (Some((_, _, a, b)), Some((lo, hi))) = (&found, raw.range)
                && (lo < *a || hi > *b)
            {
                problems.push(Problem::new(
                    "range",
                    format!("[{}, {}]", shown(lo), shown(hi)),
                    format!(
                        "must lie inside the sweep's range [{}, {}] of the key",
                        shown(*a),
                        shown(*b)
                    ),
                ));
            }
            let names: Vec<&str> = s.variants.iter().map(|v| v.name.as_str()).collect();
            match &raw.variants {
                None => chosen = (0..names.len()).collect(),
                Some(wanted) => {
                    for (i, w) in wanted.iter().enumerate() {
                        match names.iter().position(|n| n == w) {
                            _ if wanted[..i].contains(w) => problems.push(Problem::new(
                                "variants",
                                format!("{w:?}"),
                                "is named twice",
                            )),
                            Some(j) => chosen.push(j),
                            None => problems.push(Problem::new(
                                "variants",
                                format!("{w:?}"),
                                format!(
                                    "is not a variant of {} (its variants: {})",
                                    s.file,
                                    names.join(", ")
                                ),
                            )),
                        }
                    }
                }
            }
        }
        if !problems.is_empty() {
            return Err(EnvelopeFileError {
                lines: lines(problems),
            });
        }
        let mut sweep = sweep.take().expect("no problem means the sweep was read");
        let (key_index, key, a, b) = found.expect("no problem means the key was found");
        if let Some(seed) = raw.seed {
            sweep.seed = seed;
        }
        let (lo, hi) = raw.range.unwrap_or((a, b));
        let transform = Transform::new(lo, hi);
        let hash = fnv1a(&[
            env!("CARGO_PKG_VERSION").as_bytes(),
            text.as_bytes(),
            sweep.hash.as_bytes(),
            &sweep.seed.to_le_bytes(),
        ]);
        Ok(Self {
            file: file.into(),
            name: raw.name,
            levels: transform.levels(lo, hi, raw.levels),
            transform,
            sweep,
            key,
            key_index,
            p_star: raw.p_star,
            draws: raw.draws,
            variants: chosen,
            bootstrap: raw.bootstrap,
            hash,
        })
    }

    /// The runs of each variant: every level times every draw.
    pub fn positions(&self) -> usize {
        self.levels.len() * self.draws
    }

    /// Position `p`'s level and draw: the levels in order, each with every draw.
    pub fn level_and_draw(&self, p: usize) -> (usize, usize) {
        (p / self.draws, p % self.draws)
    }

    /// The chosen variants' names.
    pub fn variant_names(&self) -> Vec<String> {
        self.variants
            .iter()
            .map(|&i| self.sweep.variants[i].name.clone())
            .collect()
    }

    /// What identifies the study in its progress log: `runs` are the positions, `vary` the
    /// sweep's draws (the key's column holds the level), `variants` the chosen ones.
    pub fn manifest(&self) -> Manifest {
        let mut m = self.sweep.manifest(0, 1);
        m.sweep = self.name.clone();
        m.sweep_file = self.file.clone();
        m.hash = self.hash.clone();
        m.runs = self.positions();
        m.variants = self.variant_names();
        m
    }

    /// Runs position `p` (its level's value in place of the key's draw, the other keys as the
    /// sweep's draw) with every chosen variant: one row per variant, `run` = `p`.
    pub fn run(&self, p: usize) -> Vec<Row> {
        let (level, draw) = self.level_and_draw(p);
        let mut values = self.sweep.draw(draw);
        values[self.key_index] = self.levels[level];
        self.variants
            .iter()
            .map(|&i| {
                let s = self.sweep.scenario(i, draw, &values);
                let name = self.sweep.variants[i].name.clone();
                match s.check() {
                    Err(problems) => {
                        let e = InvalidDraw { problems };
                        Row::invalid_draw(p, name, values.clone(), e.to_string(), &e.problems)
                    }
                    Ok(s) => match runner::execute(&s, Discard) {
                        Ok(o) => Row::from_outcome(p, name, values.clone(), &o),
                        Err(e) => Row::failed(p, name, values.clone(), e.to_string()),
                    },
                }
            })
            .collect()
    }
}

/// docs/envelope.md's key table, generated from [`ENVELOPE_KEYS`].
pub fn keys_markdown() -> String {
    let mut o = String::from("| key | type | default | meaning |\n|---|---|---|---|\n");
    for k in ENVELOPE_KEYS {
        o.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            k.key, k.type_name, k.default, k.doc
        ));
    }
    o
}

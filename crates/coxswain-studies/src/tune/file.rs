//! The tune file (docs/tune.md): [`Tune::load`] reads and checks it. Its `base`,
//! `[base_overrides]` and `[vary]` are a sweep file's and are read by the sweep file reader
//! ([`Sweep::from_str`]) with `runs = train_runs` and `seed = train_seed`; the rest is the
//! tuning: the parameters and their bounds, the objective, the optimizer, the budget.
//!
//! Every key is listed once in [`TUNE_KEYS`], from which docs/tune.md's key table is
//! generated (and checked by tests/tune.rs).

use std::path::Path;

use toml::{Table, Value};

use super::chance::{Chance, fewest_draws};
use super::designer::refusal;
use super::keys::{TUNE_KEYS, top_keys};
use super::margins::Margins;
use super::objective::Objective;
use super::optimizer::default_population;
use super::strata::Strata;
use crate::scenario::problem::number as shown;
use crate::scenario::{Problem, Reader, Scenario, ScenarioError};
use crate::sweep::file::{Sweep, fnv1a};
use crate::sweep::vary::VaryKey;

/// How a parameter is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Uniformly in the value.
    Linear,
    /// Uniformly in the value's logarithm.
    Log,
}

/// One tuned parameter.
#[derive(Debug, Clone)]
pub struct TuneParam {
    /// The key it sets (a `[vary]` name).
    pub key: VaryKey,
    /// The lower bound.
    pub min: f64,
    /// The upper bound.
    pub max: f64,
    /// How it is searched.
    pub scale: Scale,
    /// The base scenario's value (where the search starts, clamped to the bounds).
    pub default: f64,
}

impl TuneParam {
    /// The value at `u` ∈ [0, 1] of the search box.
    pub fn value(&self, u: f64) -> f64 {
        let x = match self.scale {
            Scale::Linear => self.min + u * (self.max - self.min),
            Scale::Log => (self.min.ln() + u * (self.max.ln() - self.min.ln())).exp(),
        };
        x.clamp(self.min, self.max)
    }

    /// The position of `x` in the search box, clamped to [0, 1].
    pub fn unit(&self, x: f64) -> f64 {
        let u = match self.scale {
            Scale::Linear => (x - self.min) / (self.max - self.min),
            Scale::Log => (x.ln() - self.min.ln()) / (self.max.ln() - self.min.ln()),
        };
        if u.is_nan() { 0.5 } else { u.clamp(0.0, 1.0) }
    }
}

/// A checked tune file.
#[derive(Debug, Clone)]
pub struct Tune {
    /// The tune file, as named.
    pub file: String,
    /// The study's name.
    pub name: String,
    /// The training sweep: the base scenario (one variant, `base`), `[vary]`,
    /// `runs = train_runs`, `seed = train_seed`.
    pub sweep: Sweep,
    /// The validation draws.
    pub validate_runs: usize,
    /// The validation seed.
    pub validate_seed: u64,
    /// The parameters, in file order.
    pub params: Vec<TuneParam>,
    /// The objective.
    pub objective: Objective,
    /// Added per failed training run.
    pub failure_penalty: f64,
    /// Evaluations.
    pub budget: usize,
    /// The optimizer's seed.
    pub seed: u64,
    /// Candidates per generation.
    pub population: usize,
    /// The initial step size in the unit box.
    pub sigma0: f64,
    /// Independent optimizer runs sharing the budget (`restarts`, 1 for one run).
    pub restarts: usize,
    /// Whether the actuator's keys may be tuned (`co_design`).
    pub co_design: bool,
    /// The chance constraint and its certification (`epsilon`), if any.
    pub chance: Option<Chance>,
    /// The margins (`[margins]`; none by default).
    pub margins: Margins,
    /// The training draws' stratification (`[strata]`; none by default).
    pub strata: Option<Strata>,
    /// FNV-1a 64 of the coxswain version, the tune file and the training sweep's hash.
    pub hash: String,
}

/// Why a tune file cannot be run: every problem, one line each, naming the file and key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .lines.join("\n"))]
pub struct TuneFileError {
    /// The problems.
    pub lines: Vec<String>,
}

/// The parameter keys in the order they appear in the file (the `toml` tables sort keys).
fn tune_order(text: &str) -> Vec<String> {
    let Ok(doc) = toml::de::DeTable::parse(text) else {
        return Vec::new();
    };
    let mut names: Vec<(usize, String)> = Vec::new();
    fn walk(t: &toml::de::DeTable<'_>, prefix: &str, out: &mut Vec<(usize, String)>) {
        for (k, v) in t.iter() {
            let name = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            if let toml::de::DeValue::Table(sub) = v.get_ref() {
                if sub
                    .iter()
                    .any(|(k, _)| ["min", "max", "scale"].contains(&k.get_ref().as_ref()))
                {
                    out.push((k.span().start, name));
                } else {
                    walk(sub, &name, out);
                }
            }
        }
    }
    for (k, v) in doc.get_ref().iter() {
        if k.get_ref() == "tune"
            && let toml::de::DeValue::Table(t) = v.get_ref()
        {
            walk(t, "", &mut names);
        }
    }
    names.sort();
    names.into_iter().map(|(_, n)| n).collect()
}

/// A required integer in `lo..=hi`.
fn count(r: &mut Reader, t: &mut Table, key: &str, lo: i64, hi: i64) -> Option<usize> {
    match r.integer(t, "", key) {
        Some(n) if (lo..=hi).contains(&n) => Some(n as usize),
        Some(n) => {
            r.problem(key.into(), n.to_string(), format!("must be {lo} to {hi}"));
            None
        }
        None => {
            if !r.problems.iter().any(|p| p.key == key) {
                r.problem(key.into(), String::new(), "is required");
            }
            None
        }
    }
}

/// A seed: an integer >= 0 (`required`: no default).
fn seed(r: &mut Reader, t: &mut Table, key: &str, required: bool) -> Option<u64> {
    match r.integer(t, "", key) {
        Some(n) if n >= 0 => Some(n as u64),
        Some(n) => {
            r.problem(key.into(), n.to_string(), "must be >= 0");
            None
        }
        None if required && !r.problems.iter().any(|p| p.key == key) => {
            r.problem(key.into(), String::new(), "is required");
            None
        }
        None => (!required).then_some(0),
    }
}

/// The chance constraint's keys (`epsilon`, `certify_*`): `None` without `epsilon` (then the
/// `certify_*` keys are problems).
fn read_chance(
    r: &mut Reader,
    t: &mut Table,
    train_seed: Option<u64>,
    validate_seed: Option<u64>,
) -> Option<Chance> {
    let epsilon = r.number(t, "", "epsilon");
    let runs = r.integer(t, "", "certify_runs");
    let seed = r.integer(t, "", "certify_seed");
    let candidates = r.integer(t, "", "certify_candidates");
    let Some(epsilon) = epsilon else {
        for (key, v) in [
            ("certify_runs", runs),
            ("certify_seed", seed),
            ("certify_candidates", candidates),
        ] {
            if let Some(v) = v {
                r.problem(
                    key.into(),
                    v.to_string(),
                    "needs `epsilon`, the chance constraint it certifies",
                );
            }
        }
        return None;
    };
    if !(epsilon > 0.0 && epsilon < 1.0) {
        r.problem(
            "epsilon".into(),
            shown(epsilon),
            "must be > 0 and < 1: the largest failure probability allowed",
        );
        return None;
    }
    let fewest = fewest_draws(epsilon);
    let runs = match runs {
        None => Some(fewest as usize),
        Some(n) if n as u64 >= fewest && n <= 1_000_000 => Some(n as usize),
        Some(n) => {
            r.problem(
                "certify_runs".into(),
                n.to_string(),
                format!(
                    "must be at least {fewest} (the fewest draws whose Clopper–Pearson one-sided 95 % bound with no failure is <= epsilon = {}) and at most 1000000",
                    shown(epsilon)
                ),
            );
            None
        }
    };
    let seed = match seed {
        None => {
            r.problem(
                "certify_seed".into(),
                String::new(),
                "is required with `epsilon`: the seed of the certification draws",
            );
            None
        }
        Some(s) if s < 0 => {
            r.problem("certify_seed".into(), s.to_string(), "must be >= 0");
            None
        }
        Some(s) if Some(s as u64) == train_seed || Some(s as u64) == validate_seed => {
            r.problem(
                "certify_seed".into(),
                s.to_string(),
                "must differ from train_seed and validate_seed: the winner is certified on draws the search and the validation never see",
            );
            None
        }
        Some(s) => Some(s as u64),
    };
    let candidates = match candidates {
        None => Some(5),
        Some(c) if (1..=1000).contains(&c) => Some(c as usize),
        Some(c) => {
            r.problem(
                "certify_candidates".into(),
                c.to_string(),
                "must be 1 to 1000",
            );
            None
        }
    };
    Some(Chance {
        epsilon,
        certify_runs: runs?,
        certify_seed: seed?,
        candidates: candidates?,
    })
}

struct RawParam {
    name: String,
    min: Option<f64>,
    max: Option<f64>,
    scale: Scale,
}

impl Tune {
    /// Reads and checks the tune file at `path`, its base scenario and its sweep part.
    pub fn load(path: &Path) -> Result<Self, TuneFileError> {
        let file = path.display().to_string();
        let text = crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "tune file")
            .map_err(|e| TuneFileError {
                lines: vec![format!("{file}: cannot read the tune file: {e}")],
            })?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "tune".into());
        Self::from_str(&text, &file, &stem, path.parent().unwrap_or(Path::new("")))
    }

    /// Parses and checks tune text; `file` names it in errors, `default_name` is the name
    /// without a `name` key, `dir` is the directory `base` is relative to.
    pub fn from_str(
        text: &str,
        file: &str,
        default_name: &str,
        dir: &Path,
    ) -> Result<Self, TuneFileError> {
        let lines = |problems: Vec<Problem>| TuneFileError {
            lines: ScenarioError {
                file: file.into(),
                problems,
            }
            .to_string()
            .split('\n')
            .map(String::from)
            .collect(),
        };
        let mut t: Table = text.parse::<Table>().map_err(|e| {
            lines(vec![Problem::new(
                "",
                "",
                format!("invalid TOML: {}", e.message().replace('\n', " ").trim()),
            )])
        })?;
        let mut r = Reader::default();
        let name = r
            .string(&mut t, "", "name")
            .unwrap_or_else(|| default_name.into());
        // The sweep part, read by the sweep reader.
        let mut sweep_table = Table::new();
        for key in ["base", "base_overrides", "vary"] {
            if let Some(v) = t.remove(key) {
                sweep_table.insert(key.into(), v);
            }
        }
        let train_runs = count(&mut r, &mut t, "train_runs", 1, 100_000);
        let train_seed = seed(&mut r, &mut t, "train_seed", true);
        let validate_runs = count(&mut r, &mut t, "validate_runs", 1, 1_000_000);
        let validate_seed = seed(&mut r, &mut t, "validate_seed", true);
        if let (Some(a), Some(b)) = (train_seed, validate_seed)
            && a == b
        {
            r.problem(
                "validate_seed".into(),
                b.to_string(),
                "must differ from train_seed: the validation draws must not be the training draws",
            );
        }
        let budget = count(&mut r, &mut t, "budget", 1, 1_000_000);
        let opt_seed = seed(&mut r, &mut t, "seed", false);
        let population = match r.integer(&mut t, "", "population") {
            Some(n) if n >= 2 => Some(n as usize),
            Some(n) => {
                r.problem("population".into(), n.to_string(), "must be >= 2");
                None
            }
            None => None,
        };
        let restarts = match r.integer(&mut t, "", "restarts") {
            None => Some(1),
            Some(n) if (1..=100).contains(&n) => Some(n as usize),
            Some(n) => {
                r.problem(
                    "restarts".into(),
                    n.to_string(),
                    "must be 1 to 100: the optimizer runs (1 is a single run, no restart)",
                );
                None
            }
        };
        let sigma0 = match r.number(&mut t, "", "sigma0") {
            Some(s) if s > 0.0 && s <= 1.0 => s,
            Some(s) => {
                r.problem("sigma0".into(), shown(s), "must be > 0 and <= 1");
                0.3
            }
            None => 0.3,
        };
        match r.string(&mut t, "", "optimizer") {
            None => {}
            Some(o) if o == "cmaes" => {}
            Some(o) => r.problem(
                "optimizer".into(),
                format!("{o:?}"),
                "must be \"cmaes\" (the only optimizer)",
            ),
        }
        let failure_penalty = match r.number(&mut t, "", "failure_penalty") {
            Some(p) if p.is_finite() && p >= 0.0 => p,
            Some(p) => {
                r.problem(
                    "failure_penalty".into(),
                    shown(p),
                    "must be finite and >= 0",
                );
                0.0
            }
            None => {
                if !r.problems.iter().any(|p| p.key == "failure_penalty") {
                    r.problem(
                        "failure_penalty".into(),
                        String::new(),
                        "is required: what a failed training run adds to the objective",
                    );
                }
                0.0
            }
        };
        let objective = match r.string(&mut t, "", "objective") {
            Some(o) => match Objective::parse(&o) {
                Ok(o) => Some(o),
                Err(e) => {
                    r.problem("objective".into(), format!("{o:?}"), e.to_string());
                    None
                }
            },
            None => {
                if !r.problems.iter().any(|p| p.key == "objective") {
                    r.problem(
                        "objective".into(),
                        String::new(),
                        "is required, e.g. \"mean(iae_z_e)\"",
                    );
                }
                None
            }
        };
        let co_design = match t.remove("co_design") {
            None => false,
            Some(Value::Boolean(b)) => b,
            Some(other) => {
                r.problem(
                    "co_design".into(),
                    other.to_string(),
                    "must be true or false",
                );
                false
            }
        };
        let chance = read_chance(&mut r, &mut t, train_seed, validate_seed);
        let margins_table = r.table(&mut t, "", "margins");
        let strata_table = r.table(&mut t, "", "strata");
        let tune_table = r.table(&mut t, "", "tune");
        let raw = read_params(&mut r, tune_table, text);
        if raw.is_empty() && !r.problems.iter().any(|p| p.key.starts_with("tune")) {
            r.problem(
                "tune".into(),
                String::new(),
                "is required: at least one parameter, e.g. controller.k_pu = { min = 1e4, max = 1e7, scale = \"log\" }",
            );
        }
        r.unknown(t, "", &top_keys());

        // The sweep part: the base scenario, its overrides and the draws.
        sweep_table.insert(
            "runs".into(),
            Value::Integer(train_runs.unwrap_or(1) as i64),
        );
        sweep_table.insert(
            "seed".into(),
            Value::Integer(train_seed.unwrap_or(0) as i64),
        );
        sweep_table.insert("name".into(), Value::String(name.clone()));
        let sweep = Sweep::from_str(&sweep_table.to_string(), file, &name, dir);
        let mut problems = r.problems;
        let sweep = match sweep {
            Ok(s) => s,
            Err(e) => {
                // The tune file's own problems first, then the sweep part's.
                let mut all = if problems.is_empty() {
                    Vec::new()
                } else {
                    lines(std::mem::take(&mut problems)).lines
                };
                all.extend(e.lines);
                return Err(TuneFileError { lines: all });
            }
        };
        let base: &Scenario = &sweep.variants[0].scenario;
        let margins = Margins::read(margins_table, base, &mut problems);
        let strata = Strata::read(strata_table, &sweep, train_runs.unwrap_or(1), &mut problems);
        let offered = VaryKey::all(base);
        let mut params = Vec::new();
        for p in raw {
            let key = format!("tune.{}", p.name);
            let Some(k) = offered.iter().find(|k| k.name() == p.name) else {
                let names: Vec<&str> = offered
                    .iter()
                    .filter(|k| k.replaces() && refusal(k, co_design).is_none())
                    .map(VaryKey::name)
                    .collect();
                problems.push(Problem::new(
                    &key,
                    String::new(),
                    format!("unknown parameter (expected one of: {})", names.join(", ")),
                ));
                continue;
            };
            if let Some(why) = refusal(k, co_design) {
                problems.push(Problem::new(&key, String::new(), why));
                continue;
            }
            if !k.replaces() {
                problems.push(Problem::new(
                    &key,
                    String::new(),
                    "is a scale or shift of the plant, a condition, not a design choice",
                ));
                continue;
            }
            if sweep.vary.iter().any(|(v, _)| v.name() == p.name) {
                problems.push(Problem::new(
                    &key,
                    String::new(),
                    "is also drawn in [vary]: a parameter is either tuned or drawn",
                ));
                continue;
            }
            let (Some(min), Some(max)) = (p.min, p.max) else {
                continue;
            };
            if min >= max {
                problems.push(Problem::new(
                    &format!("{key}.min"),
                    shown(min),
                    format!("must be below {key}.max = {}", shown(max)),
                ));
                continue;
            }
            if p.scale == Scale::Log && min <= 0.0 {
                problems.push(Problem::new(
                    &format!("{key}.min"),
                    shown(min),
                    "must be > 0 with scale = \"log\" (the range is searched in the logarithm)",
                ));
                continue;
            }
            // Each bound alone must make a scenario that passes the rules.
            for (which, x) in [("min", min), ("max", max)] {
                let mut s = base.clone();
                k.apply(&mut s, x);
                if let Err(ps) = s.check() {
                    for q in ps {
                        problems.push(Problem::new(
                            &format!("{key}.{which}"),
                            shown(x),
                            format!("the base scenario with it breaks a rule: {q}"),
                        ));
                    }
                }
            }
            let default = k.base_value(base);
            params.push(TuneParam {
                key: k.clone(),
                min,
                max,
                scale: p.scale,
                default,
            });
        }
        let population = population.unwrap_or_else(|| default_population(params.len()));
        if let Some(b) = budget
            && b < population
        {
            problems.push(Problem::new(
                "budget",
                b.to_string(),
                format!(
                    "must be at least the optimizer's population ({population}: one generation)"
                ),
            ));
        }
        if let (Some(b), Some(n)) = (budget, restarts)
            && b >= population
            && b / n < population
        {
            problems.push(Problem::new(
                "restarts",
                n.to_string(),
                format!(
                    "must leave each optimizer run at least one generation: budget {b} / {n} runs is below the population {population}"
                ),
            ));
        }
        if !problems.is_empty() {
            return Err(lines(problems));
        }
        let hash = fnv1a(&[
            env!("CARGO_PKG_VERSION").as_bytes(),
            text.as_bytes(),
            sweep.hash.as_bytes(),
        ]);
        Ok(Self {
            file: file.into(),
            name,
            sweep,
            validate_runs: validate_runs.expect("no problem"),
            validate_seed: validate_seed.expect("no problem"),
            params,
            objective: objective.expect("no problem"),
            failure_penalty,
            budget: budget.expect("no problem"),
            seed: opt_seed.expect("no problem"),
            population,
            sigma0,
            restarts: restarts.expect("no problem"),
            co_design,
            chance,
            margins,
            strata,
            hash,
        })
    }

    /// Where each optimizer run ends (cumulative evaluations): `restarts` runs of whole
    /// generations, `⌊budget / restarts / λ⌋ λ` evaluations each, the last taking the rest.
    pub fn restart_ends(&self) -> Vec<usize> {
        let r = self.restarts.max(1);
        let each = self.budget / r / self.population * self.population;
        let mut ends: Vec<usize> = (1..r).map(|i| i * each).collect();
        ends.push(self.budget);
        ends
    }

    /// The training runs per evaluation.
    pub fn train_runs(&self) -> usize {
        self.sweep.runs
    }

    /// The base scenario with the parameters set to `values` (one per [`Tune::params`]).
    pub fn with_values(&self, values: &[f64]) -> Scenario {
        let mut s = self.sweep.variants[0].scenario.clone();
        for (p, &x) in self.params.iter().zip(values) {
            p.key.apply(&mut s, x);
        }
        s
    }
}

/// The `[tune]` entries: `KEY = { min, max, scale }`, a table without those keys being a
/// table of keys (`controller = { k_pu = {…} }`, as `[vary]` is read).
fn read_params(r: &mut Reader, table: Table, text: &str) -> Vec<RawParam> {
    let mut flat = Vec::new();
    let mut stack: Vec<(String, Value)> = table.into_iter().collect();
    while let Some((key, v)) = stack.pop() {
        match v {
            Value::Table(sub)
                if !sub.is_empty()
                    && !sub
                        .keys()
                        .any(|k| ["min", "max", "scale"].contains(&k.as_str())) =>
            {
                stack.extend(sub.into_iter().map(|(k, v)| (format!("{key}.{k}"), v)));
            }
            other => flat.push((key, other)),
        }
    }
    let order = tune_order(text);
    flat.sort_by_key(|(k, _)| {
        (
            order.iter().position(|n| n == k).unwrap_or(usize::MAX),
            k.clone(),
        )
    });
    let mut out = Vec::new();
    for (name, v) in flat {
        let prefix = format!("tune.{name}");
        let Value::Table(mut t) = v else {
            r.problem(
                prefix,
                v.to_string(),
                "must be a table { min = a, max = b, scale = \"linear\" | \"log\" }",
            );
            continue;
        };
        let bound = |r: &mut Reader, t: &mut Table, which: &str| match r.number(t, &prefix, which) {
            Some(x) if x.is_finite() => Some(x),
            Some(x) => {
                r.problem(format!("{prefix}.{which}"), shown(x), "must be finite");
                None
            }
            None => {
                if !r
                    .problems
                    .iter()
                    .any(|p| p.key == format!("{prefix}.{which}"))
                {
                    r.problem(format!("{prefix}.{which}"), String::new(), "is required");
                }
                None
            }
        };
        let min = bound(r, &mut t, "min");
        let max = bound(r, &mut t, "max");
        let scale = match r.string(&mut t, &prefix, "scale").as_deref() {
            None | Some("linear") => Scale::Linear,
            Some("log") => Scale::Log,
            Some(other) => {
                r.problem(
                    format!("{prefix}.scale"),
                    format!("{other:?}"),
                    "must be \"linear\" or \"log\"",
                );
                Scale::Linear
            }
        };
        r.unknown(t, &prefix, &["min", "max", "scale"]);
        out.push(RawParam {
            name,
            min,
            max,
            scale,
        });
    }
    out
}

/// Whether the file at `path` is a tune file (TOML with a top-level `train_runs`), for
/// `coxswain check`.
pub fn is_tune_file(path: &Path) -> bool {
    crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "tune file")
        .ok()
        .and_then(|t| t.parse::<Table>().ok())
        .is_some_and(|t| t.contains_key("train_runs"))
}

/// docs/tune.md's key table, generated from [`TUNE_KEYS`].
pub fn keys_markdown() -> String {
    let mut o = String::from("| key | type | default | meaning |\n|---|---|---|---|\n");
    for k in TUNE_KEYS {
        o.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            k.key, k.type_name, k.default, k.doc
        ));
    }
    o
}

//! The sweep file: [`Sweep::load`] reads and checks it and its base scenario (every problem
//! reported, one line each), [`Sweep::draw`] draws a run's values, [`Sweep::run`] runs one
//! index with every variant, [`Sweep::manifest`] names a shard of it.

use std::path::{Path, PathBuf};

use coxswain::sim::Discard;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use toml::{Table, Value};

use super::factors::read_bins;
use super::table::{Manifest, Row};
use super::vary::VaryKey;
use crate::runner;
use crate::scenario::{self, Problem, Reader, Scenario, ScenarioError};

/// A distribution of a varied quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// `{ uniform = [a, b] }`: `a + (b − a) U`, `U` uniform on `[0, 1)`.
    Uniform(f64, f64),
    /// `{ normal = [mean, std] }`: `mean + std N`, `N` standard normal.
    Normal(f64, f64),
    /// `{ relative_normal = σ }`: `base (1 + σ N)`.
    RelativeNormal(f64),
    /// `{ relative_uniform = w }`: `base (1 + w (2U − 1))`, i.e. uniform within `±w` relative.
    RelativeUniform(f64),
}

impl Dist {
    /// Draws one value; `base` is the key's base value. Uses exactly one `f64` (uniform) or one
    /// standard-normal sample of `rng`.
    pub fn draw(self, base: f64, rng: &mut ChaCha8Rng) -> f64 {
        match self {
            Self::Uniform(a, b) => a + (b - a) * rng.random::<f64>(),
            Self::Normal(m, s) => m + s * rng.sample::<f64, _>(StandardNormal),
            Self::RelativeNormal(s) => base * (1.0 + s * rng.sample::<f64, _>(StandardNormal)),
            Self::RelativeUniform(w) => base * (1.0 + w * (2.0 * rng.random::<f64>() - 1.0)),
        }
    }

    fn is_relative(self) -> bool {
        matches!(self, Self::RelativeNormal(_) | Self::RelativeUniform(_))
    }
}

impl std::fmt::Display for Dist {
    /// As written in a sweep file, e.g. `{ relative_normal = 0.1 }`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::scenario::problem::number as n;
        match *self {
            Self::Uniform(a, b) => write!(f, "{{ uniform = [{}, {}] }}", n(a), n(b)),
            Self::Normal(m, s) => write!(f, "{{ normal = [{}, {}] }}", n(m), n(s)),
            Self::RelativeNormal(s) => write!(f, "{{ relative_normal = {} }}", n(s)),
            Self::RelativeUniform(w) => write!(f, "{{ relative_uniform = {} }}", n(w)),
        }
    }
}

/// A named controller configuration every run is done with.
#[derive(Debug, Clone)]
pub struct Variant {
    /// The name (a `[variants]` key): letters, digits, `-` and `_`.
    pub name: String,
    /// The base scenario (with `[base_overrides]`) with this variant's controller keys applied.
    pub scenario: Scenario,
}

/// A checked sweep file.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file, as named on the command line.
    pub file: String,
    /// The sweep's name (`name`, default: the file stem).
    pub name: String,
    /// The base scenario file (resolved against the sweep file's directory).
    pub base_file: PathBuf,
    /// The base scenario with `[base_overrides]` applied.
    pub base: Scenario,
    /// Number of runs (`runs`).
    pub runs: usize,
    /// The seed (`seed`): the first of [`Sweep::seeds`].
    pub seed: u64,
    /// The seeds of the replicates: `seed, seed + 1, …` for `replicates = N`, or the
    /// command line's `--seeds` ([`Sweep::with_seeds`]); one for a sweep without them.
    pub seeds: Vec<u64>,
    /// The baseline variant's index (`baseline`, default the first variant).
    pub baseline: usize,
    /// Whether every pair of variants is compared (`pairs = "all"`, or `--all-pairs`), not
    /// only each against the baseline.
    pub all_pairs: bool,
    /// The quantile bins of each varied key's failure rate (`bins`, default 5).
    pub bins: usize,
    /// What varies, in drawing order ([`VaryKey::all`] order, whatever the file order).
    pub vary: Vec<(VaryKey, Dist)>,
    /// The variants, in file order.
    pub variants: Vec<Variant>,
    /// FNV-1a 64 of the coxswain version, the sweep file text and the base file text (hex).
    pub hash: String,
}

/// Why a sweep file cannot be run: every problem of it and of its base scenario, one line
/// each, prefixed with the file it is in. Displayed as those lines joined by `\n`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .lines.join("\n"))]
pub struct SweepFileError {
    /// The problems: the sweep file's (in file order), then the base scenario's.
    pub lines: Vec<String>,
}

/// A drawn scenario that breaks a rule of the scenario file (counted as a failed run).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid draw: {}", join_problems(.problems))]
pub struct InvalidDraw {
    /// The broken rules, at least one.
    pub problems: Vec<Problem>,
}

fn join_problems(problems: &[Problem]) -> String {
    let parts: Vec<String> = problems.iter().map(ToString::to_string).collect();
    parts.join("; ")
}

/// The lines of `e`'s message (split at `\n` only, so joining them gives it back).
fn lines_of(e: impl std::fmt::Display) -> Vec<String> {
    e.to_string().split('\n').map(String::from).collect()
}

const TOP_KEYS: [&str; 11] = [
    "name",
    "base",
    "runs",
    "seed",
    "replicates",
    "baseline",
    "pairs",
    "bins",
    "base_overrides",
    "vary",
    "variants",
];

/// FNV-1a, 64 bits, over several byte strings separated by a zero byte.
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in part.iter().chain(std::iter::once(&0u8)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// The variant names in the order their keys appear in the file (the `toml` tables sort keys).
fn variant_order(text: &str) -> Vec<String> {
    let Ok(doc) = toml::de::DeTable::parse(text) else {
        return Vec::new();
    };
    for (k, v) in doc.get_ref().iter() {
        if k.get_ref() == "variants"
            && let toml::de::DeValue::Table(t) = v.get_ref()
        {
            let mut names: Vec<(usize, String)> = t
                .iter()
                .map(|(k, _)| (k.span().start, k.get_ref().to_string()))
                .collect();
            names.sort();
            return names.into_iter().map(|(_, n)| n).collect();
        }
    }
    Vec::new()
}

/// The distribution names of a `[vary]` entry.
const DISTRIBUTIONS: [&str; 4] = ["uniform", "normal", "relative_normal", "relative_uniform"];

fn parse_dist(r: &mut Reader, key: &str, v: Value) -> Option<Dist> {
    let shown = v.to_string();
    let Value::Table(mut t) = v else {
        r.problem(
            key.into(),
            shown,
            "must be a table such as { uniform = [a, b] }",
        );
        return None;
    };
    if t.len() != 1 {
        r.problem(
            key.into(),
            shown,
            "must have exactly one of: uniform, normal, relative_normal, relative_uniform",
        );
        return None;
    }
    let finite = |x: f64| x.is_finite();
    if let Some(p) = r.numbers(&mut t, key, "uniform") {
        return match p[..] {
            [a, b] if finite(a) && finite(b) && a <= b => Some(Dist::Uniform(a, b)),
            _ => {
                r.problem(
                    format!("{key}.uniform"),
                    format!("{p:?}"),
                    "must be [a, b] with finite a <= b",
                );
                None
            }
        };
    }
    if let Some(p) = r.numbers(&mut t, key, "normal") {
        return match p[..] {
            [m, s] if finite(m) && finite(s) && s >= 0.0 => Some(Dist::Normal(m, s)),
            _ => {
                r.problem(
                    format!("{key}.normal"),
                    format!("{p:?}"),
                    "must be [mean, std] with finite mean and finite std >= 0",
                );
                None
            }
        };
    }
    for (name, make) in [
        ("relative_normal", Dist::RelativeNormal as fn(f64) -> Dist),
        ("relative_uniform", Dist::RelativeUniform),
    ] {
        if t.contains_key(name) {
            let x = r.number(&mut t, key, name)?;
            if !(x.is_finite() && x >= 0.0) {
                r.problem(
                    format!("{key}.{name}"),
                    crate::scenario::problem::number(x),
                    "must be finite and >= 0",
                );
                return None;
            }
            return Some(make(x));
        }
    }
    r.unknown(
        t,
        key,
        &["uniform", "normal", "relative_normal", "relative_uniform"],
    );
    None
}

impl Sweep {
    /// Reads and checks the sweep file at `path` and its base scenario. The error holds every
    /// problem, one line each, prefixed with the file it is in.
    pub fn load(path: &Path) -> Result<Self, SweepFileError> {
        let file = path.display().to_string();
        let text = crate::bounded::read_text(path, crate::bounded::TOML_LIMIT, "sweep file")
            .map_err(|e| SweepFileError {
                lines: vec![format!("{file}: cannot read the sweep file: {e}")],
            })?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        let dir = path.parent().unwrap_or(Path::new(""));
        Self::from_str(&text, &file, &stem, dir)
    }

    /// Parses and checks sweep text; `file` names it in errors, `default_name` is the sweep's
    /// name without a `name` key, `dir` is the directory `base` is relative to.
    pub fn from_str(
        text: &str,
        file: &str,
        default_name: &str,
        dir: &Path,
    ) -> Result<Self, SweepFileError> {
        let fail = |problems: Vec<Problem>| {
            lines_of(ScenarioError {
                file: file.into(),
                problems,
            })
        };
        let t: Table = text.parse::<Table>().map_err(|e| SweepFileError {
            lines: fail(vec![Problem::new(
                "",
                "",
                format!("invalid TOML: {}", e.message().replace('\n', " ").trim()),
            )]),
        })?;
        let mut r = Reader::default();
        let top = Top::read(t, text, default_name, &mut r);
        let mut problems = r.problems;
        let mut other_files = Vec::new();
        let (base, base_file, base_text) = read_base(
            dir,
            top.base_name.as_deref(),
            &mut problems,
            &mut other_files,
        );
        let (base, vary, variants) = match base {
            Some(b) => {
                let (b, vary, variants) = resolve(
                    b,
                    top.overrides,
                    top.vary_dists,
                    top.variant_tables,
                    &mut problems,
                );
                (Some(b), vary, variants)
            }
            None => (None, Vec::new(), Vec::new()),
        };
        let (name, runs, seed) = (top.name, top.runs, top.seed);
        let baseline = match &top.baseline {
            None => 0,
            Some(b) => match variants.iter().position(|v: &Variant| v.name == *b) {
                Some(i) => i,
                None => {
                    if base.is_some() {
                        let names: Vec<&str> = variants.iter().map(|v| v.name.as_str()).collect();
                        problems.push(Problem::new(
                            "baseline",
                            format!("{b:?}"),
                            format!("must be one of the variants: {}", names.join(", ")),
                        ));
                    }
                    0
                }
            },
        };
        if !problems.is_empty() || !other_files.is_empty() {
            let mut lines = Vec::new();
            if !problems.is_empty() {
                lines.extend(fail(problems));
            }
            lines.extend(other_files);
            return Err(SweepFileError { lines });
        }
        let base = base.expect("no problems means the base scenario was read");
        let hash = fnv1a(&[
            env!("CARGO_PKG_VERSION").as_bytes(),
            text.as_bytes(),
            base_text.as_bytes(),
        ]);
        Ok(Self {
            file: file.into(),
            name,
            base_file,
            base,
            runs,
            seed,
            seeds: (0..top.replicates).map(|r| seed.wrapping_add(r)).collect(),
            baseline,
            all_pairs: top.all_pairs,
            bins: top.bins,
            vary,
            variants,
            hash,
        })
    }

    /// The sweep on the seeds `seeds` instead of its own (`--seeds`; at least one, all
    /// different, else an error naming the flag); the hash covers them.
    pub fn with_seeds(mut self, seeds: &[u64]) -> Result<Self, SeedsError> {
        let shown = || {
            seeds
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(",")
        };
        if seeds.is_empty() {
            return Err(SeedsError(format!(
                "--seeds {}: give at least one seed",
                shown()
            )));
        }
        for (i, s) in seeds.iter().enumerate() {
            if seeds[..i].contains(s) {
                return Err(SeedsError(format!(
                    "--seeds {}: seed {s} is given twice: the replicates must have different seeds",
                    shown()
                )));
            }
        }
        let listed = format!("seeds {}", shown());
        self.hash = fnv1a(&[self.hash.as_bytes(), listed.as_bytes()]);
        self.seed = seeds[0];
        self.seeds = seeds.to_vec();
        Ok(self)
    }

    /// Every run of every seed: `runs × seeds` (run `k` is run `k % runs` of seed
    /// `seeds[k / runs]`).
    pub fn total_runs(&self) -> usize {
        self.runs * self.seeds.len()
    }

    /// Draws run `run`'s values, one per [`Sweep::vary`] entry, in that order, from
    /// `ChaCha8Rng::seed_from_u64(seed)` on stream `run` (for a replicated study: the seed
    /// `seeds[run / runs]` on stream `run % runs`, so that each replicate draws what a
    /// sweep with its seed alone draws).
    pub fn draw(&self, run: usize) -> Vec<f64> {
        let replicate = run / self.runs.max(1);
        let seed = self.seeds.get(replicate).copied().unwrap_or(self.seed);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream((run % self.runs.max(1)) as u64);
        self.vary
            .iter()
            .map(|(k, d)| d.draw(k.base_value(&self.base), &mut rng))
            .collect()
    }

    /// Variant `variant`'s scenario for run `run` with `draws` applied.
    pub fn scenario(&self, variant: usize, run: usize, draws: &[f64]) -> Scenario {
        let v = &self.variants[variant];
        let mut s = v.scenario.clone();
        s.name = format!("{}-run{run}-{}", self.name, v.name);
        for ((k, _), &x) in self.vary.iter().zip(draws) {
            k.apply(&mut s, x);
        }
        s
    }

    /// Runs index `run` with every variant (no time series kept); one row per variant.
    pub fn run(&self, run: usize) -> Vec<Row> {
        let draws = self.draw(run);
        (0..self.variants.len())
            .map(|i| {
                let s = self.scenario(i, run, &draws);
                let name = self.variants[i].name.clone();
                match checked_draw(s) {
                    Err(e) => {
                        Row::invalid_draw(run, name, draws.clone(), e.to_string(), &e.problems)
                    }
                    Ok(s) => match runner::execute(&s, Discard) {
                        Ok(o) => Row::from_outcome(run, name, draws.clone(), &o),
                        Err(e) => Row::failed(run, name, draws.clone(), e.to_string()),
                    },
                }
            })
            .collect()
    }

    /// The manifest of the shard `index`/`count` of this sweep.
    pub fn manifest(&self, index: usize, count: usize) -> Manifest {
        Manifest {
            sweep: self.name.clone(),
            sweep_file: self.file.clone(),
            base_file: self.base_file.display().to_string(),
            hash: self.hash.clone(),
            runs: self.total_runs(),
            seed: self.seed,
            vary: self
                .vary
                .iter()
                .map(|(k, _)| k.name().to_string())
                .collect(),
            variants: self.variants.iter().map(|v| v.name.clone()).collect(),
            shard_index: index,
            shard_count: count,
            baseline: self.variants[self.baseline].name.clone(),
            all_pairs: self.all_pairs,
            seeds: self.seeds.clone(),
            runs_per_seed: self.runs,
            bins: self.bins,
        }
    }
}

/// A `--seeds` list that cannot be used: empty, or a seed given twice.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct SeedsError(pub String);

/// A drawn scenario, checked; or why it breaks a rule.
pub fn checked_draw(s: Scenario) -> Result<scenario::CheckedScenario, InvalidDraw> {
    s.check().map_err(|problems| InvalidDraw { problems })
}

/// A sweep file's own keys, read (every problem in the reader): the name, the base
/// scenario's file, the runs and seed, `[base_overrides]`, the `[vary]` distributions
/// (flattened to dotted names) and the `[variants]` tables in the file's order.
struct Top {
    name: String,
    base_name: Option<String>,
    runs: usize,
    seed: u64,
    replicates: u64,
    baseline: Option<String>,
    all_pairs: bool,
    bins: usize,
    overrides: Table,
    vary_dists: Vec<(String, Dist)>,
    variant_tables: Vec<(String, Table)>,
}

impl Top {
    /// Reads the top-level keys of `t` (the parsed `text`); `default_name` is the sweep's
    /// name without a `name` key.
    fn read(mut t: Table, text: &str, default_name: &str, r: &mut Reader) -> Self {
        let name = r
            .string(&mut t, "", "name")
            .unwrap_or_else(|| default_name.into());
        let base_name = r.string(&mut t, "", "base");
        if base_name.is_none() && !r.problems.iter().any(|p| p.key == "base") {
            r.problem(
                "base".into(),
                String::new(),
                "is required: the base scenario file",
            );
        }
        let runs = match r.integer(&mut t, "", "runs") {
            Some(n) if n >= 1 => n as usize,
            Some(n) => {
                r.problem("runs".into(), n.to_string(), "must be >= 1");
                0
            }
            None => {
                if !r.problems.iter().any(|p| p.key == "runs") {
                    r.problem(
                        "runs".into(),
                        String::new(),
                        "is required: the number of runs",
                    );
                }
                0
            }
        };
        let seed = match r.integer(&mut t, "", "seed") {
            Some(n) if n >= 0 => n as u64,
            Some(n) => {
                r.problem("seed".into(), n.to_string(), "must be >= 0");
                0
            }
            None => 0,
        };
        let replicates = match r.integer(&mut t, "", "replicates") {
            Some(n) if n >= 1 => n as u64,
            Some(n) => {
                r.problem(
                    "replicates".into(),
                    n.to_string(),
                    "must be >= 1 (the number of seeds the study is run on)",
                );
                1
            }
            None => 1,
        };
        let baseline = r.string(&mut t, "", "baseline");
        let all_pairs = match r.string(&mut t, "", "pairs").as_deref() {
            None | Some("baseline") => false,
            Some("all") => true,
            Some(other) => {
                r.problem(
                    "pairs".into(),
                    format!("{other:?}"),
                    "must be \"baseline\" (each variant against the baseline) or \"all\"",
                );
                false
            }
        };
        let bins = read_bins(r, &mut t);
        let overrides = r.table(&mut t, "", "base_overrides");
        let vary_table = r.table(&mut t, "", "vary");
        let mut vary_table: Vec<(String, Value)> = vary_table.into_iter().collect();
        let variants_table = r.table(&mut t, "", "variants");
        r.unknown(t, "", &TOP_KEYS);

        // [vary]: a table that is not a distribution is a table of keys (`initial = { x = … }`,
        // `controller = { k_z1 = … }`): flatten it into dotted names (`initial.x`).
        let mut flat = Vec::new();
        while let Some((key, v)) = vary_table.pop() {
            match v {
                Value::Table(sub)
                    if !sub.is_empty()
                        && !sub.keys().any(|k| DISTRIBUTIONS.contains(&k.as_str())) =>
                {
                    vary_table.extend(sub.into_iter().map(|(k, v)| (format!("{key}.{k}"), v)));
                }
                other => flat.push((key, other)),
            }
        }
        flat.reverse();
        let vary_table = flat;
        let mut vary_dists = Vec::new();
        for (key, v) in vary_table {
            let full = format!("vary.{key}");
            if let Some(d) = parse_dist(r, &full, v) {
                vary_dists.push((key, d));
            }
        }

        let mut variant_tables: Vec<(String, Table)> = Vec::new();
        let order = variant_order(text);
        let mut entries: Vec<(String, Value)> = variants_table.into_iter().collect();
        entries.sort_by_key(|(k, _)| order.iter().position(|n| n == k).unwrap_or(usize::MAX));
        for (vname, v) in entries {
            let key = format!("variants.{vname}");
            if vname.is_empty()
                || !vname
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
            {
                r.problem(
                    key.clone(),
                    String::new(),
                    "a variant name must be letters, digits, - and _",
                );
            }
            match v {
                Value::Table(vt) => variant_tables.push((vname, vt)),
                other => r.problem(
                    key,
                    other.to_string(),
                    "must be a table of controller keys, e.g. { scheme = \"ft-nn\" }",
                ),
            }
        }
        Self {
            name,
            base_name,
            runs,
            seed,
            replicates,
            baseline,
            all_pairs,
            bins,
            overrides,
            vary_dists,
            variant_tables,
        }
    }
}

/// Reads the base scenario `base_name` (relative to `dir`): the scenario, its file and its
/// text; a problem reading it goes to `problems`, the scenario file's own problems to
/// `other_files`.
fn read_base(
    dir: &Path,
    base_name: Option<&str>,
    problems: &mut Vec<Problem>,
    other_files: &mut Vec<String>,
) -> (Option<Scenario>, PathBuf, String) {
    let mut base_file = PathBuf::new();
    let mut base_text = String::new();
    let mut base = None;
    if let Some(b) = base_name {
        base_file = dir.join(b);
        match crate::bounded::read_text(&base_file, crate::bounded::TOML_LIMIT, "scenario file") {
            Err(e) => problems.push(Problem::new(
                "base",
                format!("{b:?}"),
                format!(
                    "cannot read the base scenario {} (paths are relative to the sweep file's directory): {e}",
                    base_file.display()
                ),
            )),
            Ok(bt) => {
                let stem = base_file
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "scenario".into());
                let base_dir = base_file.parent().unwrap_or(Path::new(""));
                if let Some(p) = scenario::no_keys(&bt) {
                    other_files.extend(lines_of(ScenarioError {
                        file: base_file.display().to_string(),
                        problems: vec![p],
                    }));
                } else {
                    match scenario::parse_in(&bt, &stem, base_dir) {
                    Err(p) => other_files.extend(lines_of(ScenarioError {
                        file: base_file.display().to_string(),
                        problems: p,
                    })),
                        Ok(s) => base = Some(s),
                    }
                }
                base_text = bt;
            }
        }
    }
    (base, base_file, base_text)
}

/// The base scenario with `[base_overrides]` applied and checked, the `[vary]` keys it offers
/// (ranked), and each variant's scenario checked; every problem named under the sweep file's
/// keys goes to `problems`.
fn resolve(
    mut b: Scenario,
    overrides: Table,
    vary_dists: Vec<(String, Dist)>,
    mut variant_tables: Vec<(String, Table)>,
    problems: &mut Vec<Problem>,
) -> (Scenario, Vec<(VaryKey, Dist)>, Vec<Variant>) {
    let mut variants = Vec::new();
    let mut vary = Vec::new();
    let mut or = Reader::default();
    b.apply(&mut or, overrides);
    let offered = VaryKey::all(&b);
    for (key, d) in vary_dists {
        match offered.iter().find(|k| k.name() == key) {
            Some(k) => vary.push((k.clone(), d)),
            None => {
                let names: Vec<&str> = offered.iter().map(VaryKey::name).collect();
                problems.push(Problem::new(
                    &format!("vary.{key}"),
                    String::new(),
                    format!("unknown key (expected one of: {})", names.join(", ")),
                ));
            }
        }
    }
    vary.sort_by_key(|(k, _)| k.rank());
    let n = problems.len();
    // The keys the overrides got wrong, and what the base scenario with them breaks: a
    // variant breaks them too, and they are reported once, here.
    let override_keys: Vec<String> = or.problems.iter().map(|p| p.key.clone()).collect();
    let base_problems = b.clone().check().err().unwrap_or_default();
    problems.extend(or.problems.into_iter().map(|mut p| {
        p.key = format!("base_overrides.{}", p.key);
        p
    }));
    if problems.len() == n {
        for p in base_problems.iter().cloned() {
            problems.push(Problem::new(
                &format!("base_overrides.{}", p.key),
                p.value,
                format!("{} (in the base scenario with [base_overrides])", p.rule),
            ));
        }
    }
    for (k, d) in &vary {
        if d.is_relative() && k.base_value(&b) == 0.0 {
            problems.push(Problem::new(
                &format!("vary.{}", k.name()),
                d.to_string(),
                "a relative distribution needs a non-zero base value (use uniform or normal)",
            ));
        }
    }
    if variant_tables.is_empty() {
        variant_tables.push(("base".into(), Table::new()));
    }
    for (vname, mut vt) in variant_tables {
        let mut s = b.clone();
        s.name = format!("{}-{vname}", b.name);
        let mut vr = Reader::default();
        // A variant's `observer` table is the scenario's `[observer]` (the navigation
        // filter, CONTROL §2), applied as `[base_overrides]` are; a boolean `observer`
        // stays FT-ORDCL's controller key.
        if matches!(vt.get("observer"), Some(Value::Table(_))) {
            let mut world = Table::new();
            if let Some(o) = vt.remove("observer") {
                world.insert("observer".into(), o);
            }
            s.apply(&mut vr, world);
        }
        s.apply_controller(&mut vr, vt, "controller");
        let rename = |key: String| {
            format!(
                "variants.{vname}.{}",
                key.strip_prefix("controller.").unwrap_or(&key)
            )
        };
        if vr.problems.is_empty() {
            let inherited =
                |p: &Problem| override_keys.contains(&p.key) || base_problems.contains(p);
            for p in s.clone().check().err().unwrap_or_default() {
                if !inherited(&p) {
                    problems.push(Problem::new(&rename(p.key), p.value, p.rule));
                }
            }
        } else {
            problems.extend(vr.problems.into_iter().map(|mut p| {
                p.key = rename(p.key);
                p
            }));
        }
        variants.push(Variant {
            name: vname,
            scenario: s,
        });
    }
    (b, vary, variants)
}

//! Robustness sweeps (`coxswain sweep`, `coxswain merge`): many runs of one base scenario with
//! randomly drawn disturbances, uncertainties, plant-parameter errors and initial states, each
//! run done with every variant (controller configuration) on the same draws.
//!
//! The sweep file format, the outputs and the sharding scheme are documented in
//! `docs/sweeps.md`. In short:
//! - [`Sweep::load`] reads and checks a sweep file and its base scenario (every problem is
//!   reported, one line each; nothing is run or written when there is one);
//! - [`Sweep::draw`] draws run `k`'s values from `ChaCha8Rng` seeded with `seed` on stream `k`,
//!   so a run depends on `(seed, k)` alone, whatever the thread count or shard;
//! - [`Sweep::run`] runs one index with every variant and returns one [`Row`] per variant;
//! - [`table`] writes and reads `runs.csv` and `manifest.json` and computes the summaries;
//! - [`plot`] draws the box plots and the HTML report.

pub mod plot;
pub mod table;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::Ordering;

use anyhow::Context as _;
use coxswain::sim::Discard;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use toml::{Table, Value};

use crate::cli::{Failure, create_out_dir, run_to_dir};
use crate::runner::{self, INTERRUPTED};
use crate::scenario::{self, Problem, Reader, Scenario, ScenarioError};
use table::{Manifest, Row};

/// A quantity a sweep can vary, in the fixed order in which values are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum VaryKey {
    /// Factor on every `τ_e` amplitude (multiplies the base scenario's scales).
    DisturbanceScale,
    /// Added to the phase of every `τ_e` sinusoid (rad).
    DisturbancePhase,
    /// Factor on `f_u`, `f_v`, `f_r` (multiplies the base scenario's scales).
    UncertaintyScale,
    /// Plant `m11` (kg); the controller keeps its nominal value.
    M11,
    /// Plant `m22` (kg).
    M22,
    /// Plant `m33` (kg·m²); the controller keeps its nominal value.
    M33,
    /// Plant `d11` (kg/s).
    D11,
    /// Plant `d22` (kg/s).
    D22,
    /// Plant `d33` (kg·m²/s).
    D33,
    /// Initial `x` (m).
    InitialX,
    /// Initial `y` (m).
    InitialY,
    /// Initial heading `φ` (rad).
    InitialPhi,
    /// Initial surge velocity `u` (m/s).
    InitialU,
    /// Initial sway velocity `v` (m/s).
    InitialV,
    /// Initial yaw rate `r` (rad/s).
    InitialR,
}

impl VaryKey {
    /// Every key, in drawing order.
    pub const ALL: [Self; 15] = [
        Self::DisturbanceScale,
        Self::DisturbancePhase,
        Self::UncertaintyScale,
        Self::M11,
        Self::M22,
        Self::M33,
        Self::D11,
        Self::D22,
        Self::D33,
        Self::InitialX,
        Self::InitialY,
        Self::InitialPhi,
        Self::InitialU,
        Self::InitialV,
        Self::InitialR,
    ];

    /// The key as written in `[vary]` and as the `runs.csv` column name.
    pub fn name(self) -> &'static str {
        match self {
            Self::DisturbanceScale => "disturbance_scale",
            Self::DisturbancePhase => "disturbance_phase",
            Self::UncertaintyScale => "uncertainty_scale",
            Self::M11 => "m11",
            Self::M22 => "m22",
            Self::M33 => "m33",
            Self::D11 => "d11",
            Self::D22 => "d22",
            Self::D33 => "d33",
            Self::InitialX => "initial.x",
            Self::InitialY => "initial.y",
            Self::InitialPhi => "initial.phi",
            Self::InitialU => "initial.u",
            Self::InitialV => "initial.v",
            Self::InitialR => "initial.r",
        }
    }

    /// The key named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The base value the `relative_*` distributions multiply: 1 for the scales, 0 for the
    /// phase, the base scenario's value otherwise.
    pub fn base_value(self, s: &Scenario) -> f64 {
        let init = s.initial.to_array();
        match self {
            Self::DisturbanceScale | Self::UncertaintyScale => 1.0,
            Self::DisturbancePhase => 0.0,
            Self::M11 => s.vessel.m11,
            Self::M22 => s.vessel.m22,
            Self::M33 => s.vessel.m33,
            Self::D11 => s.vessel.d11,
            Self::D22 => s.vessel.d22,
            Self::D33 => s.vessel.d33,
            Self::InitialX => init[0],
            Self::InitialY => init[1],
            Self::InitialPhi => init[2],
            Self::InitialU => init[3],
            Self::InitialV => init[4],
            Self::InitialR => init[5],
        }
    }

    /// Applies the drawn `value` to `s`: plant parameters and initial state are replaced, the
    /// scales multiply the base scenario's, the phase is added to its phase shift. The
    /// controller's nominal `m11`, `m33` are left alone.
    pub fn apply(self, s: &mut Scenario, value: f64) {
        let mut init = s.initial.to_array();
        match self {
            Self::DisturbanceScale => {
                s.disturbance.disturbance_scale = s.disturbance.disturbance_scale.map(|x| x * value)
            }
            Self::UncertaintyScale => {
                s.disturbance.uncertainty_scale = s.disturbance.uncertainty_scale.map(|x| x * value)
            }
            Self::DisturbancePhase => s.disturbance.phase_shift += value,
            Self::M11 => s.vessel.m11 = value,
            Self::M22 => s.vessel.m22 = value,
            Self::M33 => s.vessel.m33 = value,
            Self::D11 => s.vessel.d11 = value,
            Self::D22 => s.vessel.d22 = value,
            Self::D33 => s.vessel.d33 = value,
            Self::InitialX => init[0] = value,
            Self::InitialY => init[1] = value,
            Self::InitialPhi => init[2] = value,
            Self::InitialU => init[3] = value,
            Self::InitialV => init[4] = value,
            Self::InitialR => init[5] = value,
        }
        s.initial = coxswain::vessel::VesselState::from_array(init);
    }
}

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
    /// The seed (`seed`).
    pub seed: u64,
    /// What varies, in drawing order ([`VaryKey::ALL`] order, whatever the file order).
    pub vary: Vec<(VaryKey, Dist)>,
    /// The variants, in file order.
    pub variants: Vec<Variant>,
    /// FNV-1a 64 of the coxswain version, the sweep file text and the base file text (hex).
    pub hash: String,
}

const TOP_KEYS: [&str; 7] = [
    "name",
    "base",
    "runs",
    "seed",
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

fn problem(key: &str, value: impl Into<String>, rule: impl Into<String>) -> Problem {
    Problem {
        key: key.into(),
        value: value.into(),
        rule: rule.into(),
    }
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
            let mut x = f64::NAN;
            let before = r.problems.len();
            r.number(&mut t, key, name, &mut x);
            if r.problems.len() > before {
                return None;
            }
            if !(x.is_finite() && x >= 0.0) {
                r.problem(
                    format!("{key}.{name}"),
                    x.to_string(),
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
    pub fn load(path: &Path) -> Result<Self, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{file}: cannot read the sweep file: {e}"))?;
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
    ) -> Result<Self, String> {
        let fail = |problems: Vec<Problem>| {
            ScenarioError {
                file: file.into(),
                problems,
            }
            .to_string()
        };
        let mut t: Table = text.parse::<Table>().map_err(|e| {
            fail(vec![problem(
                "",
                "",
                format!("invalid TOML: {}", e.message().replace('\n', " ").trim()),
            )])
        })?;
        let mut r = Reader::default();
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
        let overrides = r.table(&mut t, "", "base_overrides");
        let vary_table = r.table(&mut t, "", "vary");
        let mut vary_table: Vec<(String, Value)> = vary_table.into_iter().collect();
        let variants_table = r.table(&mut t, "", "variants");
        r.unknown(t, "", &TOP_KEYS);

        // [vary]: flatten `initial = { x = … }` into `initial.x`.
        if let Some(pos) = vary_table.iter().position(|(k, _)| k == "initial") {
            let (_, v) = vary_table.remove(pos);
            match v {
                Value::Table(sub) => {
                    for (k, v) in sub {
                        vary_table.push((format!("initial.{k}"), v));
                    }
                }
                other => vary_table.push(("initial".into(), other)),
            }
        }
        let mut vary = Vec::new();
        for (key, v) in vary_table {
            let full = format!("vary.{key}");
            match VaryKey::from_name(&key) {
                Some(k) => {
                    if let Some(d) = parse_dist(&mut r, &full, v) {
                        vary.push((k, d));
                    }
                }
                None => r.problem(
                    full,
                    v.to_string(),
                    format!(
                        "unknown key (expected one of: {})",
                        VaryKey::ALL.map(VaryKey::name).join(", ")
                    ),
                ),
            }
        }
        vary.sort_by_key(|(k, _)| *k);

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

        // The base scenario, then [base_overrides].
        let mut problems = r.problems;
        let mut other_files = Vec::new();
        let mut base_file = PathBuf::new();
        let mut base_text = String::new();
        let mut base = None;
        if let Some(b) = &base_name {
            base_file = dir.join(b);
            match std::fs::read_to_string(&base_file) {
                Err(e) => problems.push(problem(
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
                    match scenario::parse(&bt, &stem) {
                        Err(p) => other_files.push(
                            ScenarioError {
                                file: base_file.display().to_string(),
                                problems: p,
                            }
                            .to_string(),
                        ),
                        Ok(s) => base = Some(s),
                    }
                    base_text = bt;
                }
            }
        }
        let mut variants = Vec::new();
        if let Some(mut b) = base {
            let mut or = Reader::default();
            b.apply(&mut or, overrides);
            let n = problems.len();
            problems.extend(or.problems.into_iter().map(|mut p| {
                p.key = format!("base_overrides.{}", p.key);
                p
            }));
            if problems.len() == n {
                for p in b.violations() {
                    problems.push(problem(
                        &format!("base_overrides.{}", p.key),
                        p.value,
                        format!("{} (in the base scenario with [base_overrides])", p.rule),
                    ));
                }
            }
            for (k, d) in &vary {
                if d.is_relative() && k.base_value(&b) == 0.0 {
                    problems.push(problem(
                        &format!("vary.{}", k.name()),
                        format!("{d:?}"),
                        "a relative distribution needs a non-zero base value (use uniform or normal)",
                    ));
                }
            }
            if variant_tables.is_empty() {
                variant_tables.push(("base".into(), Table::new()));
            }
            for (vname, vt) in variant_tables {
                let mut s = b.clone();
                s.name = format!("{}-{vname}", b.name);
                let mut vr = Reader::default();
                let mut wrapper = Table::new();
                wrapper.insert("controller".into(), Value::Table(vt));
                s.apply(&mut vr, wrapper);
                let rename = |key: String| {
                    format!(
                        "variants.{vname}.{}",
                        key.strip_prefix("controller.").unwrap_or(&key)
                    )
                };
                if vr.problems.is_empty() {
                    for p in s.violations() {
                        problems.push(problem(&rename(p.key), p.value, p.rule));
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
            base = Some(b);
        }
        if !problems.is_empty() || !other_files.is_empty() {
            let mut lines = Vec::new();
            if !problems.is_empty() {
                lines.push(fail(problems));
            }
            lines.extend(other_files);
            return Err(lines.join("\n"));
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
            vary,
            variants,
            hash,
        })
    }

    /// Draws run `run`'s values, one per [`Sweep::vary`] entry, in that order, from
    /// `ChaCha8Rng::seed_from_u64(seed)` on stream `run`.
    pub fn draw(&self, run: usize) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(run as u64);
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
                match invalid_draw(&s) {
                    Some(e) => Row::failed(run, name, draws.clone(), e),
                    None => match runner::execute(&s, Discard) {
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
            runs: self.runs,
            seed: self.seed,
            vary: self
                .vary
                .iter()
                .map(|(k, _)| k.name().to_string())
                .collect(),
            variants: self.variants.iter().map(|v| v.name.clone()).collect(),
            shard_index: index,
            shard_count: count,
        }
    }
}

/// The error of a drawn scenario that breaks a rule, if it does.
fn invalid_draw(s: &Scenario) -> Option<String> {
    let v = s.violations();
    if v.is_empty() {
        None
    } else {
        let parts: Vec<String> = v.iter().map(ToString::to_string).collect();
        Some(format!("invalid draw: {}", parts.join("; ")))
    }
}

/// `coxswain sweep` arguments.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (TOML; see docs/sweeps.md).
    pub sweep: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub threads: Option<u64>,
    /// Run only the runs with index % N == I and write runs.csv + manifest.json for them
    /// (combine the shards with `coxswain merge`).
    #[arg(long, value_name = "I/N", conflicts_with = "rerun")]
    pub shard: Option<String>,
    /// Re-run run K alone with every variant, writing `DIR/run-K-<variant>/` time series.
    #[arg(long, value_name = "K")]
    pub rerun: Option<usize>,
}

/// `coxswain merge` arguments.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory (created if missing).
    #[arg(long)]
    pub out: PathBuf,
}

/// Parses `I/N` with `0 <= I < N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard {s}: must be I/N with integers 0 <= I < N");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Runs `indices` (in parallel on `threads` threads, default all cores) with a progress bar on
/// a terminal; rows sorted by run index then variant order.
pub fn run_indices(
    sweep: &Sweep,
    indices: &[usize],
    threads: Option<usize>,
) -> Result<Vec<Row>, Failure> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| Failure::runtime(anyhow::anyhow!("cannot start the worker threads: {e}")))?;
    let target = if std::io::stderr().is_terminal() {
        indicatif::ProgressDrawTarget::stderr()
    } else {
        indicatif::ProgressDrawTarget::hidden()
    };
    let bar = indicatif::ProgressBar::with_draw_target(Some(indices.len() as u64), target);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} runs  elapsed {elapsed_precise}  ETA {eta_precise}",
    ) {
        bar.set_style(style);
    }
    let rows: Vec<Vec<Row>> = pool.install(|| {
        indices
            .par_iter()
            .map(|&k| {
                let rows = if INTERRUPTED.load(Ordering::Relaxed) {
                    Vec::new()
                } else {
                    sweep.run(k)
                };
                bar.inc(1);
                rows
            })
            .collect()
    });
    bar.finish_and_clear();
    if INTERRUPTED.load(Ordering::Relaxed) {
        return Err(Failure::interrupted());
    }
    Ok(rows.into_iter().flatten().collect())
}

/// `coxswain sweep`.
pub fn sweep_command(args: &SweepArgs) -> Result<ExitCode, Failure> {
    let sweep = Sweep::load(&args.sweep).map_err(Failure::input)?;
    let shard = match &args.shard {
        Some(s) => Some(parse_shard(s).map_err(Failure::input)?),
        None => None,
    };
    let threads = args.threads.map(|n| n as usize);
    if let Some(k) = args.rerun {
        return rerun(&sweep, k, &args.out);
    }
    let (index, count) = shard.unwrap_or((0, 1));
    create_out_dir(&args.out)?;
    let indices: Vec<usize> = (0..sweep.runs).filter(|k| k % count == index).collect();
    let start = std::time::Instant::now();
    let rows = run_indices(&sweep, &indices, threads)?;
    let elapsed = start.elapsed().as_secs_f64();
    let manifest = sweep.manifest(index, count);
    if count == 1 {
        write_all(&args.out, &manifest, &rows).map_err(Failure::runtime)?;
    } else {
        table::write_shard(&args.out, &manifest, &rows).map_err(Failure::runtime)?;
    }
    let failed = rows.iter().filter(|r| !r.completed()).count();
    println!(
        "{}: {} runs x {} variants in {elapsed:.1} s ({failed} failed) -> {}",
        sweep.name,
        indices.len(),
        sweep.variants.len(),
        args.out.display()
    );
    if count == 1 {
        print!("{}", table::console_summary(&manifest, &rows));
    }
    Ok(ExitCode::SUCCESS)
}

fn rerun(sweep: &Sweep, k: usize, out: &Path) -> Result<ExitCode, Failure> {
    if k >= sweep.runs {
        return Err(Failure::input(format!(
            "--rerun {k}: the sweep has runs 0..{} only",
            sweep.runs
        )));
    }
    create_out_dir(out)?;
    let draws = sweep.draw(k);
    let mut rows = Vec::new();
    for (i, v) in sweep.variants.iter().enumerate() {
        let s = sweep.scenario(i, k, &draws);
        let row = match invalid_draw(&s) {
            Some(e) => Row::failed(k, v.name.clone(), draws.clone(), e),
            None => {
                let dir = out.join(format!("run-{k}-{}", v.name));
                create_out_dir(&dir)?;
                let o = run_to_dir(&s, &dir, 1, Discard)?;
                Row::from_outcome(k, v.name.clone(), draws.clone(), &o)
            }
        };
        println!(
            "run {k} {}: {}{}",
            v.name,
            row.status(),
            if row.error.is_empty() {
                String::new()
            } else {
                format!(": {}", row.error)
            }
        );
        rows.push(row);
    }
    let manifest = sweep.manifest(0, 1);
    let csv = table::runs_csv(&manifest, &rows);
    crate::output::write_atomic(&out.join(format!("run-{k}.csv")), csv.as_bytes())
        .map_err(Failure::runtime)?;
    for ((key, _), x) in sweep.vary.iter().zip(&draws) {
        println!("  {} = {x}", key.name());
    }
    if rows.iter().all(Row::completed) {
        Ok(ExitCode::SUCCESS)
    } else {
        Ok(ExitCode::from(1))
    }
}

/// `coxswain merge`.
pub fn merge_command(args: &MergeArgs) -> Result<ExitCode, Failure> {
    let (manifest, rows) = table::merge(&args.dirs).map_err(Failure::input)?;
    create_out_dir(&args.out)?;
    write_all(&args.out, &manifest, &rows).map_err(Failure::runtime)?;
    let failed = rows.iter().filter(|r| !r.completed()).count();
    println!(
        "{}: merged {} shard(s), {} runs x {} variants ({failed} failed) -> {}",
        manifest.sweep,
        args.dirs.len(),
        manifest.runs,
        manifest.variants.len(),
        args.out.display()
    );
    print!("{}", table::console_summary(&manifest, &rows));
    Ok(ExitCode::SUCCESS)
}

/// Writes every output of a whole sweep: `runs.csv`, `manifest.json`, `summary.json`,
/// `summary.md`, `plots/*.{svg,png,pdf}` and `report.html`.
fn write_all(dir: &Path, m: &Manifest, rows: &[Row]) -> anyhow::Result<()> {
    use crate::output::{to_pretty, write_atomic};
    let s = table::summarize(m, rows);
    let plots = plot::render_all(&dir.join("plots"), &s).context("drawing the sweep plots")?;
    write_atomic(
        &dir.join("summary.json"),
        &to_pretty(&table::summary_json(m, &s)),
    )?;
    write_atomic(&dir.join("summary.md"), table::summary_md(m, &s).as_bytes())?;
    write_atomic(
        &dir.join("report.html"),
        plot::report_html(m, &s, &plots).as_bytes(),
    )?;
    table::write_shard(dir, m, rows)
}

//! Scenario files: raw TOML → [`Scenario`] → [`Scenario::check`] → [`CheckedScenario`].
//!
//! Reading happens in two passes, as in linfa's parameter guards: [`parse`] turns the TOML
//! text into a [`Scenario`] with every default filled in, checking that each key is known and
//! of the right type; [`Scenario::check`] then checks every range and cross-field rule and is
//! the only way to make the [`CheckedScenario`] that runs. Both passes collect every problem,
//! so a file's errors are reported all at once, one line each:
//! `FILE: key `controller.k_z1` = -1: must be finite and >= 0`.
//!
//! Every key is defined once: the core keys in [`keys`], each controller's in its library
//! parameter list (registered in [`controllers`]), each path's likewise ([`paths`]);
//! [`docs`] generates `docs/scenario.md` from them.

pub mod controllers;
pub mod docs;
pub mod erased;
pub mod keys;
pub mod paths;
pub mod reader;

use std::f64::consts::FRAC_PI_2;
use std::fmt;

use coxswain::environment::{PaperCase, SinusoidalEnvironment};
use coxswain::guidance::{TrackingError, TrackingTask};
use coxswain::metrics::MetricsConfig;
use coxswain::params::Param;
use coxswain::reference::Reference;
use coxswain::sim::{DivergenceLimits, SimConfig};
use coxswain::vessel::{VesselParams, VesselSpec, VesselState};
use toml::{Table, Value};

pub use coxswain::control::ftordcl::{MAX_RBF_NODES, MAX_WINDOW_VALUES};
pub use reader::Reader;

use controllers::{ControllerConfig, ControllerKind};
use paths::PathConfig;

/// The largest number of RK4 steps per controller period.
pub const MAX_PLANT_SUBSTEPS: i64 = 1000;

/// The plant's uncertainty and disturbance: a paper case and per-term modifications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceSpec {
    /// The paper's case (SPEC §2).
    pub case: PaperCase,
    /// Factor on `f_u`, `f_v`, `f_r` (`uncertainty_scale`).
    pub uncertainty_scale: f64,
    /// Per-axis factors on `f_u`, `f_v`, `f_r` (`f_*_scale`).
    pub f_scale: [f64; 3],
    /// Factor on every coefficient of `τ_e` (`disturbance_scale`).
    pub disturbance_scale: f64,
    /// Per-axis factors on `τ_eu`, `τ_ev`, `τ_er` (`tau_e*_scale`).
    pub tau_scale: [f64; 3],
    /// Added to the phase of every disturbance sinusoid (rad).
    pub phase_shift: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            case: PaperCase::Case1,
            uncertainty_scale: 1.0,
            f_scale: [1.0; 3],
            disturbance_scale: 1.0,
            tau_scale: [1.0; 3],
            phase_shift: 0.0,
        }
    }
}

impl DisturbanceSpec {
    /// The environment for a plant with vessel data `plant`.
    pub fn environment(&self, plant: &VesselSpec) -> SinusoidalEnvironment {
        SinusoidalEnvironment::paper(self.case, plant)
            .with_uncertainty_scale(self.f_scale.map(|p| p * self.uncertainty_scale))
            .with_disturbance_scale(self.tau_scale.map(|p| p * self.disturbance_scale))
            .with_phase_shift(self.phase_shift)
    }
}

/// A scenario with every default filled in, well typed but not yet checked: call
/// [`Scenario::check`] (or use [`load`], [`from_str`]) to run it.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario's name (`name`; the file stem by default).
    pub name: String,
    /// Horizon `T` (s).
    pub duration: f64,
    /// Step `h` (s): controller period and RK4 step.
    pub step: f64,
    /// RK4 steps per controller period (`plant_substeps`, ≥ 1; SPEC §9: 1).
    pub plant_substeps: i64,
    /// The initial state (`[initial]`).
    pub initial: VesselState,
    /// The plant's vessel parameters (`[vessel]`).
    pub vessel: VesselParams,
    /// Uncertainty and disturbance (`[disturbance]`).
    pub disturbance: DisturbanceSpec,
    /// The desired trajectory (`[reference]`).
    pub reference: PathConfig,
    /// The tracking task (`controller.z0`).
    pub task: TrackingTask,
    /// The controller (`[controller]`).
    pub controller: ControllerConfig,
    /// Metric choices (`[metrics]`).
    pub metrics: MetricsConfig,
    /// Divergence bounds (`[limits]`).
    pub limits: DivergenceLimits,
}

impl Default for Scenario {
    /// SPEC §9's reference configuration, Case 1, FT-ORDCL.
    fn default() -> Self {
        let vessel = VesselParams::SUPPLY_VESSEL;
        Self {
            name: "scenario".into(),
            duration: 300.0,
            step: 0.01,
            plant_substeps: 1,
            initial: coxswain::PAPER_INITIAL_STATE,
            vessel,
            disturbance: DisturbanceSpec::default(),
            reference: PathConfig::new(&paths::PATHS[0]),
            task: TrackingTask::PAPER,
            controller: ControllerConfig::new(
                &controllers::CONTROLLERS[0],
                [vessel.m11, vessel.m33],
            ),
            metrics: MetricsConfig::default(),
            limits: DivergenceLimits::default(),
        }
    }
}

/// A scenario that passed every rule: the only kind that runs.
#[derive(Debug, Clone)]
pub struct CheckedScenario(Scenario);

impl std::ops::Deref for CheckedScenario {
    type Target = Scenario;

    fn deref(&self) -> &Scenario {
        &self.0
    }
}

impl CheckedScenario {
    /// The scenario, to change and check again.
    pub fn into_inner(self) -> Scenario {
        self.0
    }
}

/// One problem of a scenario: the key (dotted path), the value as written, and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted key path, e.g. `controller.k_z1`; empty for the whole file.
    pub key: String,
    /// The offending value, as written or computed.
    pub value: String,
    /// The rule broken.
    pub rule: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}", self.rule)
        } else if self.value.is_empty() {
            write!(f, "key `{}`: {}", self.key, self.rule)
        } else {
            write!(f, "key `{}` = {}: {}", self.key, self.value, self.rule)
        }
    }
}

/// Every problem of one scenario file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The file, as named on the command line.
    pub file: String,
    /// The problems, in file order, at least one.
    pub problems: Vec<Problem>,
}

impl fmt::Display for ScenarioError {
    /// One line per problem, each prefixed with the file.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{}: {p}", self.file)?;
        }
        Ok(())
    }
}

/// Reads, parses and checks the scenario file at `path`.
pub fn load(path: &std::path::Path) -> Result<CheckedScenario, ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: file.clone(),
        problems: vec![Problem {
            key: String::new(),
            value: String::new(),
            rule: format!("cannot read the scenario file: {e}"),
        }],
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into());
    from_str(&text, &file, &stem)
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
    let (scenario, mut problems) = parse_collecting(table, default_name);
    // The range rules run even when some keys had type or name problems: those keys keep
    // their (valid) defaults, so every other broken rule of the file is reported at once.
    match scenario.check() {
        Ok(checked) if problems.is_empty() => Ok(checked),
        Ok(_) => Err(fail(problems)),
        Err(more) => {
            problems.extend(more);
            Err(fail(problems))
        }
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// TOML syntax: the table, or the one problem.
pub fn parse_table(text: &str) -> Result<Table, Vec<Problem>> {
    text.parse::<Table>().map_err(|e| {
        let place = e
            .span()
            .map(|s| {
                let (l, c) = line_col(text, s.start);
                format!(" at line {l}, column {c}")
            })
            .unwrap_or_default();
        let message = e.message().replace('\n', " ");
        vec![Problem {
            key: String::new(),
            value: String::new(),
            rule: format!("invalid TOML{place}: {}", message.trim()),
        }]
    })
}

/// The first pass: TOML syntax, known keys and value types; defaults filled in.
pub fn parse(text: &str, default_name: &str) -> Result<Scenario, Vec<Problem>> {
    let table = parse_table(text)?;
    match parse_collecting(table, default_name) {
        (s, problems) if problems.is_empty() => Ok(s),
        (_, problems) => Err(problems),
    }
}

/// The first pass over a table, keeping going past key problems: the scenario (keys with
/// problems keep their defaults) and the problems found.
fn parse_collecting(table: Table, default_name: &str) -> (Scenario, Vec<Problem>) {
    let mut r = Reader::default();
    let mut s = Scenario {
        name: default_name.into(),
        ..Scenario::default()
    };
    s.apply(&mut r, table);
    (s, r.problems)
}

/// The params of a key list, for the reader.
fn params_of(keys: &'static [keys::Key]) -> Vec<&'static Param<Scenario>> {
    keys.iter().map(|k| &k.param).collect()
}

fn names_of(keys: &'static [keys::Key]) -> impl Iterator<Item = &'static str> {
    keys.iter().map(|k| k.param.key)
}

impl Scenario {
    /// The plant's inertia `(m11, m33)`, which the controller's nominal values follow.
    pub fn plant_inertia(&self) -> [f64; 2] {
        [self.vessel.m11, self.vessel.m33]
    }

    /// Applies the keys of a scenario table onto `self` (which holds the defaults).
    pub fn apply(&mut self, r: &mut Reader, mut t: Table) {
        let mut top_known: Vec<&str> = names_of(keys::TOP).collect();
        r.apply(&mut t, "", params_of(keys::TOP), self);
        for (section, _, list) in &keys::SECTIONS[1..] {
            top_known.push(section);
            let mut sub = r.table(&mut t, "", section);
            let mut known: Vec<&str> = names_of(list).collect();
            if *section == "disturbance" {
                known.insert(0, "case");
                self.apply_case(r, &mut sub);
            }
            r.apply(&mut sub, section, params_of(list), self);
            if *section == "vessel" {
                self.controller.inherit(self.plant_inertia());
            }
            r.unknown(sub, section, &known);
        }
        top_known.extend(["reference", "controller"]);
        let sub = r.table(&mut t, "", "reference");
        self.apply_reference(r, sub);
        let sub = r.table(&mut t, "", "controller");
        self.apply_controller(r, sub, "controller");
        r.unknown(t, "", &top_known);
    }

    fn apply_case(&mut self, r: &mut Reader, t: &mut Table) {
        if let Some(case) = t.remove("case") {
            match case.as_integer().and_then(PaperCase::from_number) {
                Some(c) => self.disturbance.case = c,
                None => r.problem(
                    "disturbance.case".into(),
                    reader::shown(&case),
                    "must be 0 (none), 1 or 2 (SPEC §2)",
                ),
            }
        }
    }

    fn apply_reference(&mut self, r: &mut Reader, mut t: Table) {
        const P: &str = "reference";
        if let Some(name) = r.string(&mut t, P, "kind") {
            match paths::kind(&name) {
                Some(k) if k.name != self.reference.kind().name => {
                    self.reference = PathConfig::new(k)
                }
                Some(_) => {}
                None => r.problem(
                    "reference.kind".into(),
                    format!("{name:?}"),
                    paths::kind_rule(),
                ),
            }
        }
        self.reference.params_mut().apply(r, &mut t, P);
        let mut known = vec!["kind"];
        known.extend(self.reference.params().names());
        r.unknown(t, P, &known);
    }

    /// Applies a `[controller]` table (of the file, a sweep variant or a controller file):
    /// `scheme`, the family's keys, `z0`; unknown keys are problems under `prefix`.
    pub fn apply_controller(&mut self, r: &mut Reader, mut t: Table, prefix: &str) {
        let inertia = self.plant_inertia();
        self.controller.apply_layer(r, &mut t, prefix, inertia);
        r.apply(&mut t, prefix, params_of(keys::CONTROLLER), self);
        let mut known = vec!["scheme"];
        known.extend(names_of(keys::CONTROLLER));
        known.extend(self.controller.params().names());
        r.unknown(t, prefix, &known);
    }

    /// Switches the controller to scheme `kind` (as `run --controller` does): within a family
    /// the file's keys are kept and the scheme's fixed keys take its values; another family
    /// starts from its defaults.
    pub fn set_scheme(&mut self, kind: &'static ControllerKind) {
        let inertia = self.plant_inertia();
        self.controller.switch(kind, inertia);
    }

    /// The simulator timing of this scenario.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            limits: self.limits,
            plant_substeps: self.plant_substeps.clamp(1, MAX_PLANT_SUBSTEPS) as usize,
            task: self.task,
            ..SimConfig::new(self.duration, self.step)
        }
    }

    /// The columns of this scenario's time series.
    pub fn log_schema(&self) -> coxswain::log::LogSchema {
        let p = self.controller.params();
        coxswain::log::LogSchema::new(p.channels(), p.estimates())
    }

    /// The plant's vessel data in Fossen's form.
    pub fn vessel_spec(&self) -> VesselSpec {
        VesselSpec::diagonal(&self.vessel)
    }

    /// The initial tracking error, for the start-up rules.
    pub fn initial_tracking(&self) -> TrackingError {
        TrackingError::new(&self.initial, &self.reference.sample(0.0), self.task.z0)
    }

    /// The second pass: every range and cross-field rule; the only way to a
    /// [`CheckedScenario`].
    pub fn check(self) -> Result<CheckedScenario, Vec<Problem>> {
        let problems = self.violations();
        if problems.is_empty() {
            Ok(CheckedScenario(self))
        } else {
            Err(problems)
        }
    }

    /// Every range and cross-field rule this scenario breaks.
    // `!(a > b)` is deliberate here: a NaN must break these rules, as it breaks `a > b`.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self) -> Vec<Problem> {
        let mut out = Vec::new();
        let num = |out: &mut Vec<Problem>, key: &str, v: f64, rule: &str| {
            out.push(Problem {
                key: key.into(),
                value: v.to_string(),
                rule: rule.into(),
            })
        };
        let push_all = |out: &mut Vec<Problem>, prefix: &str, vs: Vec<coxswain::Violation>| {
            for v in vs {
                out.push(Problem {
                    key: reader::join(prefix, &v.field),
                    value: v.value.to_string(),
                    rule: v.rule,
                });
            }
        };
        if self.name.is_empty() {
            out.push(Problem {
                key: "name".into(),
                value: "\"\"".into(),
                rule: "must not be empty".into(),
            });
        }
        for (section, _, list) in keys::SECTIONS {
            let mut vs = Vec::new();
            for key in *list {
                key.param.check(self, &mut vs);
            }
            push_all(&mut out, section, vs);
        }
        // The plant's Fossen-form data (positive definite inertia), once its keys are valid.
        if out.iter().all(|p| !p.key.starts_with("vessel.")) {
            push_all(&mut out, "vessel", self.vessel_spec().violations());
        }
        let step_ok = self.step.is_finite() && self.step > 0.0;
        if step_ok && self.duration.is_finite() && self.duration > 0.0 {
            if self.step > self.duration {
                num(
                    &mut out,
                    "step",
                    self.step,
                    &format!("must not exceed duration = {} s", self.duration),
                );
            } else if self.duration / self.step > 1e9 {
                num(
                    &mut out,
                    "duration",
                    self.duration,
                    &format!("must be at most 1e9 steps of {} s", self.step),
                );
            }
        }
        push_all(&mut out, "reference", self.reference.params().violations());
        let mut task = Vec::new();
        for key in keys::CONTROLLER {
            key.param.check(self, &mut task);
        }
        push_all(&mut out, "controller", task);
        let step = if step_ok { self.step } else { 0.0 };
        let controller_problems = self.controller.params().violations(step);
        let controller_ok = controller_problems.is_empty();
        // The nominal m11, m33 default to the vessel's: a broken value there is reported once,
        // under `vessel.*`.
        let inherited = |v: &coxswain::Violation| {
            controllers::INHERITED.contains(&v.field.as_str())
                && !self.controller.is_explicit(&v.field)
        };
        push_all(
            &mut out,
            "controller",
            controller_problems
                .into_iter()
                .filter(|v| !inherited(v))
                .collect(),
        );
        // Start-up rules: α_u (13) needs |θ_e| < π/2 and α_r (28) needs z_s > 0 at t = 0.
        if out.is_empty()
            && controller_ok
            && let Some(limits) = self.startup_limits()
        {
            let te = self.initial_tracking();
            if !(te.z_s > limits.1) {
                num(
                    &mut out,
                    "initial",
                    te.z_s,
                    "the initial distance z_s to the desired point must be > 0 (alpha_r of (28) is singular at z_s = 0); move the vessel or the reference",
                );
            } else if !(te.theta_e.abs() < FRAC_PI_2) {
                num(
                    &mut out,
                    "initial",
                    te.theta_e,
                    "the initial |theta_e| must be < pi/2 (alpha_u of (13) divides by cos theta_e): the desired point must start behind the vessel's beam line; change initial.phi or the position",
                );
            } else if !(te.cos_theta_e.abs() >= limits.0) {
                num(
                    &mut out,
                    "initial",
                    te.theta_e,
                    &format!(
                        "the initial |cos theta_e| = {} must be >= controller.min_cos_theta_e = {} (alpha_u of (13) divides by cos theta_e)",
                        te.cos_theta_e.abs(),
                        limits.0
                    ),
                );
            }
        }
        out
    }

    /// The singularity bounds `(min_cos_theta_e, min_z_s)` of a controller that uses the
    /// virtual controls (13), (28); `None` for one that does not.
    fn startup_limits(&self) -> Option<(f64, f64)> {
        let p = self.controller.params();
        Some((p.number("min_cos_theta_e")?, p.number("min_z_s")?))
    }

    /// The value of the TOML `table` keys as a scenario would be written (for reports).
    pub fn controller_toml(&self) -> String {
        format!(
            "scheme = {:?}\nz0 = {}\n{}",
            self.controller.kind().scheme,
            erased::shown_number(self.task.z0),
            self.controller.params().to_toml()
        )
    }
}

/// A value of a TOML table, for callers that build tables by hand.
pub fn value_of(v: f64) -> Value {
    Value::Float(v)
}

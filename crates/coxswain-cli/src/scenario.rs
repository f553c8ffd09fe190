//! Scenario files: raw TOML → a checked [`Scenario`].
//!
//! Reading happens in two passes, as in linfa's parameter guards: [`parse`] turns the TOML text
//! into a [`Scenario`] with every default filled in, checking that each key is known and of the
//! right type; [`Scenario::violations`] then checks every range and cross-field rule. Both
//! passes collect every problem, so a file's errors are reported all at once, one line each:
//! `FILE: key `controller.k_z1` = -1: must be finite and >= 0`.

use std::f64::consts::FRAC_PI_2;
use std::fmt;

use coxswain::control::{FtOrdclParams, Scheme};
use coxswain::environment::{PaperCase, SinusoidalEnvironment};
use coxswain::guidance::TrackingError;
use coxswain::metrics::MetricsConfig;
use coxswain::reference::{Circle, Reference, ReferenceSample, StraightLine};
use coxswain::sim::{DivergenceLimits, SimConfig};
use coxswain::vessel::{VesselParams, VesselState};
use toml::{Table, Value};

pub use coxswain::control::ftordcl::{MAX_RBF_NODES, MAX_WINDOW_VALUES};

/// The desired trajectory of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceSpec {
    /// SPEC §3's circle.
    Circle(Circle),
    /// A straight line at constant velocity.
    Line(StraightLine),
}

impl Reference for ReferenceSpec {
    fn sample(&self, t: f64) -> ReferenceSample {
        match self {
            Self::Circle(c) => c.sample(t),
            Self::Line(l) => l.sample(t),
        }
    }
}

/// The plant's uncertainty and disturbance: a paper case and per-term modifications.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisturbanceSpec {
    /// The paper's case (SPEC §2).
    pub case: PaperCase,
    /// Factors on `f_u`, `f_v`, `f_r` (the key `uncertainty_scale` multiplies all three).
    pub uncertainty_scale: [f64; 3],
    /// Factors on every coefficient of `τ_eu`, `τ_ev`, `τ_er` (`disturbance_scale`: all three).
    pub disturbance_scale: [f64; 3],
    /// Added to the phase of every disturbance sinusoid (rad).
    pub phase_shift: f64,
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        Self {
            case: PaperCase::Case1,
            uncertainty_scale: [1.0; 3],
            disturbance_scale: [1.0; 3],
            phase_shift: 0.0,
        }
    }
}

impl DisturbanceSpec {
    /// The environment for a plant with parameters `plant`.
    pub fn environment(&self, plant: &VesselParams) -> SinusoidalEnvironment {
        SinusoidalEnvironment::paper(self.case, plant)
            .with_uncertainty_scale(self.uncertainty_scale)
            .with_disturbance_scale(self.disturbance_scale)
            .with_phase_shift(self.phase_shift)
    }
}

/// A checked-to-be-well-typed scenario with every default filled in. Call
/// [`Scenario::violations`] (or use [`load`]) before running it.
#[derive(Debug, Clone, PartialEq)]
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
    pub reference: ReferenceSpec,
    /// The scheme (`controller.scheme`).
    pub scheme: Scheme,
    /// The controller (`[controller]`); FT-NN's `k_wu = k_wr = 0` is applied at run time.
    pub controller: FtOrdclParams,
    /// Metric choices (`[metrics]`).
    pub metrics: MetricsConfig,
    /// Divergence bounds (`[limits]`).
    pub limits: DivergenceLimits,
}

impl Default for Scenario {
    /// SPEC §9's reference configuration, Case 1, FT-ORDCL.
    fn default() -> Self {
        Self {
            name: "scenario".into(),
            duration: 300.0,
            step: 0.01,
            plant_substeps: 1,
            initial: coxswain::PAPER_INITIAL_STATE,
            vessel: VesselParams::SUPPLY_VESSEL,
            disturbance: DisturbanceSpec::default(),
            reference: ReferenceSpec::Circle(Circle::PAPER),
            scheme: Scheme::FtOrdcl,
            controller: FtOrdclParams::reference(Scheme::FtOrdcl),
            metrics: MetricsConfig::default(),
            limits: DivergenceLimits::default(),
        }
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
#[derive(Debug, Clone, PartialEq)]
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

impl std::error::Error for ScenarioError {}

/// Reads, parses and checks the scenario file at `path`.
pub fn load(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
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
pub fn from_str(text: &str, file: &str, default_name: &str) -> Result<Scenario, ScenarioError> {
    let fail = |problems| ScenarioError {
        file: file.into(),
        problems,
    };
    let (scenario, mut problems) = parse_collecting(text, default_name).map_err(fail)?;
    // The range rules run even when some keys had type or name problems: those keys keep
    // their (valid) defaults, so every other broken rule of the file is reported at once.
    problems.extend(scenario.violations());
    if problems.is_empty() {
        Ok(scenario)
    } else {
        Err(fail(problems))
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The first pass: TOML syntax, known keys and value types; defaults filled in.
pub fn parse(text: &str, default_name: &str) -> Result<Scenario, Vec<Problem>> {
    match parse_collecting(text, default_name)? {
        (s, problems) if problems.is_empty() => Ok(s),
        (_, problems) => Err(problems),
    }
}

/// The first pass, keeping going past key problems: the scenario (keys with problems keep
/// their defaults) and the problems found. Fails only on a TOML syntax error.
fn parse_collecting(
    text: &str,
    default_name: &str,
) -> Result<(Scenario, Vec<Problem>), Vec<Problem>> {
    let table: Table = match text.parse::<Table>() {
        Ok(t) => t,
        Err(e) => {
            let place = e
                .span()
                .map(|s| {
                    let (l, c) = line_col(text, s.start);
                    format!(" at line {l}, column {c}")
                })
                .unwrap_or_default();
            let message = e.message().replace('\n', " ");
            return Err(vec![Problem {
                key: String::new(),
                value: String::new(),
                rule: format!("invalid TOML{place}: {}", message.trim()),
            }]);
        }
    };
    let mut r = Reader::default();
    let mut s = Scenario {
        name: default_name.into(),
        ..Scenario::default()
    };
    s.apply(&mut r, table);
    Ok((s, r.problems))
}

/// Takes typed values out of TOML tables, collecting problems.
#[derive(Default)]
pub struct Reader {
    /// The problems found so far.
    pub problems: Vec<Problem>,
}

fn shown(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 {
        format!(
            "{}…",
            &s[..s.char_indices().nth(57).map_or(s.len(), |(i, _)| i)]
        )
    } else {
        s
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

impl Reader {
    /// Records a problem.
    pub fn problem(&mut self, key: String, value: String, rule: impl Into<String>) {
        self.problems.push(Problem {
            key,
            value,
            rule: rule.into(),
        });
    }

    /// Takes the number `key` out of `t` into `target` (integers are accepted).
    pub fn number(&mut self, t: &mut Table, prefix: &str, key: &str, target: &mut f64) {
        if let Some(v) = t.remove(key) {
            match v {
                Value::Float(f) => *target = f,
                Value::Integer(i) => *target = i as f64,
                other => self.problem(join(prefix, key), shown(&other), "must be a number"),
            }
        }
    }

    /// Takes the string `key` out of `t`.
    pub fn string(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<String> {
        match t.remove(key)? {
            Value::String(s) => Some(s),
            other => {
                self.problem(join(prefix, key), shown(&other), "must be a string");
                None
            }
        }
    }

    /// Takes the boolean `key` out of `t` into `target`.
    pub fn boolean(&mut self, t: &mut Table, prefix: &str, key: &str, target: &mut bool) {
        if let Some(v) = t.remove(key) {
            match v {
                Value::Boolean(b) => *target = b,
                other => self.problem(join(prefix, key), shown(&other), "must be true or false"),
            }
        }
    }

    /// Takes the integer `key` out of `t`.
    pub fn integer(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<i64> {
        match t.remove(key)? {
            Value::Integer(i) => Some(i),
            other => {
                self.problem(join(prefix, key), shown(&other), "must be an integer");
                None
            }
        }
    }

    /// Takes the array of numbers `key` out of `t`.
    pub fn numbers(&mut self, t: &mut Table, prefix: &str, key: &str) -> Option<Vec<f64>> {
        let v = t.remove(key)?;
        let Value::Array(items) = &v else {
            self.problem(join(prefix, key), shown(&v), "must be an array of numbers");
            return None;
        };
        let mut out = Vec::with_capacity(items.len());
        for item in items {
            match item {
                Value::Float(f) => out.push(*f),
                Value::Integer(i) => out.push(*i as f64),
                _ => {
                    self.problem(join(prefix, key), shown(&v), "must be an array of numbers");
                    return None;
                }
            }
        }
        Some(out)
    }

    /// Takes the sub-table `key` out of `t` (an empty table when absent).
    pub fn table(&mut self, t: &mut Table, prefix: &str, key: &str) -> Table {
        match t.remove(key) {
            None => Table::new(),
            Some(Value::Table(sub)) => sub,
            Some(other) => {
                self.problem(join(prefix, key), shown(&other), "must be a table");
                Table::new()
            }
        }
    }

    /// Reports every key left in `t` as unknown.
    pub fn unknown(&mut self, t: Table, prefix: &str, known: &[&str]) {
        for (key, value) in t {
            self.problem(
                join(prefix, &key),
                shown(&value),
                format!("unknown key (expected one of: {})", known.join(", ")),
            );
        }
    }
}

/// The largest number of RK4 steps per controller period.
pub const MAX_PLANT_SUBSTEPS: i64 = 1000;

const TOP_KEYS: [&str; 11] = [
    "name",
    "duration",
    "step",
    "plant_substeps",
    "initial",
    "vessel",
    "disturbance",
    "reference",
    "controller",
    "metrics",
    "limits",
];

impl Scenario {
    /// Applies the keys of a scenario table onto `self` (which holds the defaults).
    pub fn apply(&mut self, r: &mut Reader, mut t: Table) {
        if let Some(name) = r.string(&mut t, "", "name") {
            self.name = name;
        }
        r.number(&mut t, "", "duration", &mut self.duration);
        r.number(&mut t, "", "step", &mut self.step);
        if let Some(n) = r.integer(&mut t, "", "plant_substeps") {
            self.plant_substeps = n;
        }

        let mut sub = r.table(&mut t, "", "initial");
        let mut a = self.initial.to_array();
        const STATE: [&str; 6] = ["x", "y", "phi", "u", "v", "r"];
        for (key, value) in STATE.iter().zip(a.iter_mut()) {
            r.number(&mut sub, "initial", key, value);
        }
        self.initial = VesselState::from_array(a);
        r.unknown(sub, "initial", &STATE);

        let mut sub = r.table(&mut t, "", "vessel");
        let vessel_keys = self.vessel.fields().map(|(k, _)| k);
        let mut values = self.vessel.fields().map(|(_, v)| v);
        for (key, value) in vessel_keys.iter().zip(values.iter_mut()) {
            r.number(&mut sub, "vessel", key, value);
        }
        let [m11, m22, m33, d11, d22, d33] = values;
        let nominal_follows_vessel =
            (self.controller.m11, self.controller.m33) == (self.vessel.m11, self.vessel.m33);
        self.vessel = VesselParams {
            m11,
            m22,
            m33,
            d11,
            d22,
            d33,
        };
        if nominal_follows_vessel {
            // The controller's nominal inertia is the vessel's unless [controller] says otherwise.
            self.controller.m11 = m11;
            self.controller.m33 = m33;
        }
        r.unknown(sub, "vessel", &vessel_keys);

        let sub = r.table(&mut t, "", "disturbance");
        self.apply_disturbance(r, sub);
        let sub = r.table(&mut t, "", "reference");
        self.apply_reference(r, sub);
        let sub = r.table(&mut t, "", "controller");
        self.apply_controller(r, sub);

        let mut sub = r.table(&mut t, "", "metrics");
        let m = &mut self.metrics;
        r.number(&mut sub, "metrics", "steady_window", &mut m.steady_window);
        r.number(
            &mut sub,
            "metrics",
            "settle_band_z_e",
            &mut m.settle_band_z_e,
        );
        r.number(
            &mut sub,
            "metrics",
            "settle_band_theta_e",
            &mut m.settle_band_theta_e,
        );
        r.number(&mut sub, "metrics", "transient", &mut m.transient);
        r.unknown(
            sub,
            "metrics",
            &[
                "steady_window",
                "settle_band_z_e",
                "settle_band_theta_e",
                "transient",
            ],
        );

        let mut sub = r.table(&mut t, "", "limits");
        let l = &mut self.limits;
        r.number(&mut sub, "limits", "max_speed", &mut l.max_speed);
        r.number(&mut sub, "limits", "max_yaw_rate", &mut l.max_yaw_rate);
        r.number(&mut sub, "limits", "max_distance", &mut l.max_distance);
        r.number(&mut sub, "limits", "max_tau_u", &mut l.max_tau_u);
        r.number(&mut sub, "limits", "max_tau_r", &mut l.max_tau_r);
        r.unknown(
            sub,
            "limits",
            &[
                "max_speed",
                "max_yaw_rate",
                "max_distance",
                "max_tau_u",
                "max_tau_r",
            ],
        );

        r.unknown(t, "", &TOP_KEYS);
    }

    fn apply_disturbance(&mut self, r: &mut Reader, mut t: Table) {
        const P: &str = "disturbance";
        let d = &mut self.disturbance;
        if let Some(case) = t.get("case").cloned() {
            match case.as_integer().and_then(PaperCase::from_number) {
                Some(c) => {
                    d.case = c;
                    t.remove("case");
                }
                None => {
                    t.remove("case");
                    r.problem(
                        "disturbance.case".into(),
                        shown(&case),
                        "must be 0 (none), 1 or 2 (SPEC §2)",
                    );
                }
            }
        }
        let mut all = 1.0;
        r.number(&mut t, P, "uncertainty_scale", &mut all);
        let mut per = [1.0; 3];
        for (key, v) in ["f_u_scale", "f_v_scale", "f_r_scale"]
            .iter()
            .zip(per.iter_mut())
        {
            r.number(&mut t, P, key, v);
        }
        d.uncertainty_scale = per.map(|p| p * all);
        let mut all = 1.0;
        r.number(&mut t, P, "disturbance_scale", &mut all);
        let mut per = [1.0; 3];
        for (key, v) in ["tau_eu_scale", "tau_ev_scale", "tau_er_scale"]
            .iter()
            .zip(per.iter_mut())
        {
            r.number(&mut t, P, key, v);
        }
        d.disturbance_scale = per.map(|p| p * all);
        r.number(&mut t, P, "phase_shift", &mut d.phase_shift);
        r.unknown(
            t,
            P,
            &[
                "case",
                "uncertainty_scale",
                "f_u_scale",
                "f_v_scale",
                "f_r_scale",
                "disturbance_scale",
                "tau_eu_scale",
                "tau_ev_scale",
                "tau_er_scale",
                "phase_shift",
            ],
        );
    }

    fn apply_reference(&mut self, r: &mut Reader, mut t: Table) {
        const P: &str = "reference";
        let kind = r.string(&mut t, P, "kind");
        let kind = kind.as_deref().unwrap_or(match self.reference {
            ReferenceSpec::Circle(_) => "circle",
            ReferenceSpec::Line(_) => "line",
        });
        match kind {
            "circle" => {
                let mut c = match self.reference {
                    ReferenceSpec::Circle(c) => c,
                    ReferenceSpec::Line(_) => Circle::PAPER,
                };
                r.number(&mut t, P, "radius", &mut c.radius);
                r.number(&mut t, P, "angular_rate", &mut c.angular_rate);
                self.reference = ReferenceSpec::Circle(c);
                r.unknown(t, P, &["kind", "radius", "angular_rate"]);
            }
            "line" => {
                let mut l = match self.reference {
                    ReferenceSpec::Line(l) => l,
                    ReferenceSpec::Circle(_) => StraightLine {
                        start: [0.0, 0.0],
                        velocity: [4.0, 0.0],
                    },
                };
                r.number(&mut t, P, "x0", &mut l.start[0]);
                r.number(&mut t, P, "y0", &mut l.start[1]);
                r.number(&mut t, P, "vx", &mut l.velocity[0]);
                r.number(&mut t, P, "vy", &mut l.velocity[1]);
                self.reference = ReferenceSpec::Line(l);
                r.unknown(t, P, &["kind", "x0", "y0", "vx", "vy"]);
            }
            other => r.problem(
                "reference.kind".into(),
                format!("{other:?}"),
                "must be \"circle\" or \"line\"",
            ),
        }
    }

    fn apply_controller(&mut self, r: &mut Reader, mut t: Table) {
        const P: &str = "controller";
        if let Some(name) = r.string(&mut t, P, "scheme") {
            match Scheme::from_name(&name) {
                Some(s) => self.scheme = s,
                None => r.problem(
                    "controller.scheme".into(),
                    format!("{name:?}"),
                    "must be \"ft-ordcl\" or \"ft-nn\"",
                ),
            }
        }
        let mut known: Vec<&str> = vec![
            "scheme",
            "observer",
            "rbf",
            "initial_weights_u",
            "initial_weights_r",
        ];
        for (key, value) in self.controller.scalars_mut() {
            r.number(&mut t, P, key, value);
            known.push(key);
        }
        r.boolean(&mut t, P, "observer", &mut self.controller.observer);
        if let Some(w) = r.numbers(&mut t, P, "initial_weights_u") {
            self.controller.initial_weights_u = w;
        }
        if let Some(w) = r.numbers(&mut t, P, "initial_weights_r") {
            self.controller.initial_weights_r = w;
        }
        let mut rbf = r.table(&mut t, P, "rbf");
        const Q: &str = "controller.rbf";
        let b = &mut self.controller.rbf;
        if let Some(scale) = r.numbers(&mut rbf, Q, "input_scale") {
            match <[f64; 3]>::try_from(scale.as_slice()) {
                Ok(s) => b.input_scale = s,
                Err(_) => r.problem(
                    "controller.rbf.input_scale".into(),
                    format!("{scale:?}"),
                    "must have exactly 3 numbers (u, v, r)",
                ),
            }
        }
        for (key, centers) in ["centers_u", "centers_v", "centers_r"]
            .iter()
            .zip(b.centers.iter_mut())
        {
            if let Some(c) = r.numbers(&mut rbf, Q, key) {
                *centers = c;
            }
        }
        r.number(&mut rbf, Q, "width", &mut b.width);
        r.unknown(
            rbf,
            Q,
            &[
                "input_scale",
                "centers_u",
                "centers_v",
                "centers_r",
                "width",
            ],
        );
        r.unknown(t, P, &known);
    }

    /// The controller parameters actually run: the scheme applied (FT-NN: `k_wu = k_wr = 0`).
    pub fn controller_params(&self) -> FtOrdclParams {
        let mut p = self.controller.clone();
        p.apply_scheme(self.scheme);
        p
    }

    /// The simulator timing of this scenario.
    pub fn sim_config(&self) -> SimConfig {
        SimConfig {
            limits: self.limits,
            plant_substeps: self.plant_substeps.clamp(1, MAX_PLANT_SUBSTEPS) as usize,
            ..SimConfig::new(self.duration, self.step)
        }
    }

    /// The initial tracking error, for the start-up rules.
    pub fn initial_tracking(&self) -> TrackingError {
        TrackingError::new(
            &self.initial,
            &self.reference.sample(0.0),
            self.controller.z0,
        )
    }

    /// The second pass: every range and cross-field rule this scenario breaks.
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
        if self.name.is_empty() {
            out.push(Problem {
                key: "name".into(),
                value: "\"\"".into(),
                rule: "must not be empty".into(),
            });
        }
        let step_ok = self.step.is_finite() && self.step > 0.0;
        if !step_ok {
            num(&mut out, "step", self.step, "must be finite and > 0");
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            num(
                &mut out,
                "duration",
                self.duration,
                "must be finite and > 0",
            );
        } else if step_ok && self.step > self.duration {
            num(
                &mut out,
                "step",
                self.step,
                &format!("must not exceed duration = {} s", self.duration),
            );
        } else if step_ok && self.duration / self.step > 1e9 {
            num(
                &mut out,
                "duration",
                self.duration,
                &format!("must be at most 1e9 steps of {} s", self.step),
            );
        }
        if !(1..=MAX_PLANT_SUBSTEPS).contains(&self.plant_substeps) {
            out.push(Problem {
                key: "plant_substeps".into(),
                value: self.plant_substeps.to_string(),
                rule: format!("must be an integer from 1 to {MAX_PLANT_SUBSTEPS}"),
            });
        }
        for (key, v) in ["x", "y", "phi", "u", "v", "r"]
            .iter()
            .zip(self.initial.to_array())
        {
            if !v.is_finite() {
                num(&mut out, &format!("initial.{key}"), v, "must be finite");
            }
        }
        let push_all = |out: &mut Vec<Problem>, prefix: &str, vs: Vec<coxswain::Violation>| {
            for v in vs {
                out.push(Problem {
                    key: format!("{prefix}.{}", v.field),
                    value: v.value.to_string(),
                    rule: v.rule,
                });
            }
        };
        push_all(&mut out, "vessel", self.vessel.violations());
        let d = &self.disturbance;
        for (key, v) in ["f_u_scale", "f_v_scale", "f_r_scale"]
            .iter()
            .zip(d.uncertainty_scale)
        {
            if !v.is_finite() {
                num(&mut out, &format!("disturbance.{key}"), v, "must be finite");
            }
        }
        for (key, v) in ["tau_eu_scale", "tau_ev_scale", "tau_er_scale"]
            .iter()
            .zip(d.disturbance_scale)
        {
            if !v.is_finite() {
                num(&mut out, &format!("disturbance.{key}"), v, "must be finite");
            }
        }
        if !d.phase_shift.is_finite() {
            num(
                &mut out,
                "disturbance.phase_shift",
                d.phase_shift,
                "must be finite",
            );
        }
        match &self.reference {
            ReferenceSpec::Circle(c) => push_all(&mut out, "reference", c.violations()),
            ReferenceSpec::Line(l) => push_all(&mut out, "reference", l.violations()),
        }
        let step = if step_ok { self.step } else { 0.0 };
        let controller_problems = self.controller.violations(step);
        let controller_ok = controller_problems.is_empty();
        // The nominal m11, m33 default to the vessel's: a broken value there is reported once,
        // under `vessel.*`.
        let inherited = |v: &coxswain::Violation| match v.field.as_str() {
            "m11" => v.value.to_bits() == self.vessel.m11.to_bits(),
            "m33" => v.value.to_bits() == self.vessel.m33.to_bits(),
            _ => false,
        };
        push_all(
            &mut out,
            "controller",
            controller_problems
                .into_iter()
                .filter(|v| !inherited(v))
                .collect(),
        );
        push_all(&mut out, "metrics", self.metrics.violations());
        for (key, v) in [
            ("max_speed", self.limits.max_speed),
            ("max_yaw_rate", self.limits.max_yaw_rate),
            ("max_distance", self.limits.max_distance),
            ("max_tau_u", self.limits.max_tau_u),
            ("max_tau_r", self.limits.max_tau_r),
        ] {
            if !(v > 0.0) {
                num(
                    &mut out,
                    &format!("limits.{key}"),
                    v,
                    "must be > 0 (inf for no bound)",
                );
            }
        }
        // Start-up rules: α_u (13) needs |θ_e| < π/2 and α_r (28) needs z_s > 0 at t = 0.
        if out.is_empty() && controller_ok {
            let te = self.initial_tracking();
            if !(te.z_s > self.controller.min_z_s) {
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
            } else if !(te.cos_theta_e.abs() >= self.controller.min_cos_theta_e) {
                num(
                    &mut out,
                    "initial",
                    te.theta_e,
                    &format!(
                        "the initial |cos theta_e| = {} must be >= controller.min_cos_theta_e = {} (alpha_u of (13) divides by cos theta_e)",
                        te.cos_theta_e.abs(),
                        self.controller.min_cos_theta_e
                    ),
                );
            }
        }
        out
    }
}

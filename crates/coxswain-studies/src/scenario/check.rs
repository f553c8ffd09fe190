//! The second pass: every range and cross-field rule; the only way to a [`CheckedScenario`].

use std::f64::consts::FRAC_PI_2;

use super::controllers;
use super::model::{CheckedScenario, Scenario};
use super::problem::{Problem, number};
use super::registry;
use super::table_reader;
use super::{actuator, observer, path_following, sensor};

impl Scenario {
    /// The second pass: every range and cross-field rule; the only way to a
    /// [`CheckedScenario`].
    /// The world-following controller keys ([`Scenario::world_defaults`]) take the world's
    /// values first.
    pub fn check(mut self) -> Result<CheckedScenario, Vec<Problem>> {
        // Anti-windup's limits default to the actuator's (CONTROL §1; ControllerConfig).
        // With thrusters, from the box they span (BOATS §3).
        let limits = self.actuator.or_else(|| self.thruster_limits());
        self.controller.take_actuator_limits(limits.as_ref());
        let world = self.world_defaults();
        self.controller.follow(&world);
        let problems = self.violations();
        if problems.is_empty() {
            Ok(CheckedScenario(self))
        } else {
            Err(problems)
        }
    }

    /// The MPC's input limits default to the supply vessel's (±3e5 N, 5e6 N·m): on a nominal
    /// model whose inertia is not within a factor of 2 of the supply vessel's they must be
    /// given (by the file or an `[actuator]`), one line per limit missing. (On CyberShip II,
    /// 4650 times lighter, the supply vessel's limits ended the run at 0.4 s in a non-finite
    /// cost; limits scaled by the inertia ran without tracking: the tuning is the vessel's.)
    fn mpc_limit_problems(&self, out: &mut Vec<Problem>) {
        let Some(p) = self
            .controller
            .params_as::<coxswain::control::mpc::MpcParams>()
        else {
            return;
        };
        let supply = coxswain::vessel::VesselParams::SUPPLY_VESSEL;
        let near = |v: f64, reference: f64| (0.5..=2.0).contains(&(v / reference));
        if near(p.model.m11, supply.m11) && near(p.model.m33, supply.m33) {
            return;
        }
        let world = self.world_defaults();
        for (key, value) in [
            ("tau_u_min", p.tau_u_min),
            ("tau_u_max", p.tau_u_max),
            ("tau_r_max", p.tau_r_max),
        ] {
            let from_actuator = world.iter().any(|(k, v)| *k == key && v.is_finite());
            if !self.controller.is_explicit(key) && !from_actuator {
                out.push(Problem {
                    key: format!("controller.{key}"),
                    value: number(value),
                    rule: format!(
                        "is the supply vessel's default (m11 = 120e3 kg, m33 = 636e5 kg·m²) and \
                         the MPC's nominal model has m11 = {} kg, m33 = {} kg·m²: set \
                         controller.tau_u_min, tau_u_max and tau_r_max (or an [actuator]'s \
                         limits), and the weights r_u, r_r, s_u, s_r, for this vessel \
                         (docs/mpc.md)",
                        number(p.model.m11),
                        number(p.model.m33)
                    ),
                });
            }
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
                value: number(v),
                rule: rule.into(),
            })
        };
        let push_all = |out: &mut Vec<Problem>, prefix: &str, vs: Vec<coxswain::Violation>| {
            for v in vs {
                out.push(Problem {
                    key: table_reader::join(prefix, &v.field),
                    value: number(v.value),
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
        for (section, _, list) in registry::SECTIONS {
            let mut vs = Vec::new();
            for key in *list {
                // A vessel key never written holds the model's data (or a custom vessel's
                // placeholder): its rule is the vessel's, not the key's (VesselConfig::given).
                if *section == "vessel" && !self.vessel.given(key.param.key) {
                    continue;
                }
                key.param.check(self, &mut vs);
            }
            push_all(&mut out, section, vs);
        }
        // The vessel's rules between keys, and its Fossen-form data (symmetric, positive
        // definite inertia) once its keys are valid.
        let vessel_keys_ok = out.iter().all(|p| !p.key.starts_with("vessel."));
        if let Some(file) = &self.vessel.file {
            for p in out.iter_mut().filter(|p| p.key.starts_with("vessel.")) {
                p.rule = format!("{} (in the vessel file {file})", p.rule);
            }
        }
        out.extend(self.vessel.problems(vessel_keys_ok));
        self.crossflow_violations(&mut out);
        self.sea_violations(&mut out);
        let step_ok = self.step.is_finite() && self.step > 0.0;
        if step_ok && self.duration.is_finite() && self.duration > 0.0 {
            if self.step > self.duration {
                num(
                    &mut out,
                    "step",
                    self.step,
                    &format!("must not exceed duration = {} s", number(self.duration)),
                );
            } else if self.duration / self.step > 1e9 {
                num(
                    &mut out,
                    "duration",
                    self.duration,
                    &format!("must be at most 1e9 steps of {} s", number(self.step)),
                );
            }
        }
        self.thruster_violations(if step_ok { self.step } else { 0.0 }, &mut out);
        if step_ok {
            actuator::violations(self, self.integration_step(), &mut out);
            sensor::violations(self, self.step, &mut out);
        }
        observer::violations(self, &mut out);
        path_following::violations(self, &mut out);
        push_all(&mut out, "reference", self.reference.params().violations());
        let mut task = Vec::new();
        for key in registry::CONTROLLER {
            key.param.check(self, &mut task);
        }
        push_all(&mut out, "controller", task);
        let step = if step_ok { self.step } else { 0.0 };
        self.mpc_limit_problems(&mut out);
        let controller_problems = self.controller.params().violations(step);
        let controller_ok = controller_problems.is_empty();
        // The nominal m11, m33 default to the vessel's: a broken value there is reported once,
        // under `vessel.*`.
        // So are the keys that follow the world (`world_defaults`), under the world's table.
        let world = self.world_defaults();
        let inherited = |v: &coxswain::Violation| {
            (controllers::INHERITED.contains(&v.field.as_str())
                || world
                    .iter()
                    .any(|(k, value)| *k == v.field && value.is_finite()))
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
                        number(te.cos_theta_e.abs()),
                        number(limits.0)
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
}

//! Why a run failed: every [`SimError`] classified into a [`FailureKind`], with the quantity
//! at fault, its value and the time ([`RunFailure`], from [`SimError::failure`]).
//!
//! The classification is an exhaustive match over the simulator's, the controller's, the
//! guidance's and the navigation filter's error variants, so a new variant does not compile
//! until it is given a kind.

use super::config::Bound;
use super::record::SimError;
use crate::control::ControlError;
use crate::guidance::tracking::GuidanceError;
use crate::navigation::NavigationError;

/// What stopped a run, by mechanism. The names ([`FailureKind::name`]) are stable: they are
/// what sweeps write in `runs.csv`'s `failure_kind` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FailureKind {
    /// `|u|` passed its bound (`[limits] max_speed`).
    SurgeEscape,
    /// `|v|` passed its bound (`[limits] max_speed`).
    SwayEscape,
    /// `|r|` passed its bound (`[limits] max_yaw_rate`).
    YawEscape,
    /// The vessel got farther from the desired point than its bound (`[limits] max_distance`).
    Distance,
    /// `|τ_u|` or `|τ_r|` passed its bound (`[limits] max_tau_u`, `max_tau_r`).
    InputBlowUp,
    /// `|cos θ_e|` fell below its minimum: the surge virtual control (13) is singular.
    GuidanceSingularity,
    /// `z_s` fell below its minimum: the yaw virtual control (28) is singular.
    RangeSingularity,
    /// A weight update (24)/(39) of FT-ORDCL or FT-NN would diverge under forward Euler.
    UnstableUpdate,
    /// A value the controller computed or returned is not finite.
    ControllerFault,
    /// The navigation filter's innovation covariance lost positive definiteness, or one of
    /// its estimates or variances is not finite.
    NavigationFault,
    /// The plant's state is not finite.
    NonFiniteState,
    /// A plant quantity (the lumped unknowns `D_u`, `D_r` of (42)) is not finite.
    NonFinitePlant,
}

impl FailureKind {
    /// Every kind, in the order reports list them.
    pub const ALL: [Self; 12] = [
        Self::SurgeEscape,
        Self::SwayEscape,
        Self::YawEscape,
        Self::Distance,
        Self::InputBlowUp,
        Self::GuidanceSingularity,
        Self::RangeSingularity,
        Self::UnstableUpdate,
        Self::ControllerFault,
        Self::NavigationFault,
        Self::NonFiniteState,
        Self::NonFinitePlant,
    ];

    /// The stable snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Self::SurgeEscape => "surge_escape",
            Self::SwayEscape => "sway_escape",
            Self::YawEscape => "yaw_escape",
            Self::Distance => "distance",
            Self::InputBlowUp => "input_blow_up",
            Self::GuidanceSingularity => "guidance_singularity",
            Self::RangeSingularity => "range_singularity",
            Self::UnstableUpdate => "unstable_update",
            Self::ControllerFault => "controller_fault",
            Self::NavigationFault => "navigation_fault",
            Self::NonFiniteState => "non_finite_state",
            Self::NonFinitePlant => "non_finite_plant",
        }
    }

    /// The kind named `name` ([`FailureKind::name`]), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// What the kind means and which quantity and value a [`RunFailure`] of it names.
    pub fn doc(self) -> &'static str {
        match self {
            Self::SurgeEscape => "|u| passed `[limits] max_speed`; the value is |u| (m/s).",
            Self::SwayEscape => "|v| passed `[limits] max_speed`; the value is |v| (m/s).",
            Self::YawEscape => "|r| passed `[limits] max_yaw_rate`; the value is |r| (rad/s).",
            Self::Distance => {
                "the distance from the desired point passed `[limits] max_distance`; the value is the distance (m)."
            }
            Self::InputBlowUp => {
                "|tau_u| or |tau_r| passed `[limits] max_tau_u` or `max_tau_r`; the quantity is `tau_u` or `tau_r`, the value its magnitude (N, N·m)."
            }
            Self::GuidanceSingularity => {
                "|cos theta_e| fell below the controller's `min_cos_theta_e` (the surge virtual control (13) divides by it); the quantity is `cos_theta_e`."
            }
            Self::RangeSingularity => {
                "z_s fell below the controller's `min_z_s` (the yaw virtual control (28) divides by it); the quantity is `z_s` (m)."
            }
            Self::UnstableUpdate => {
                "a weight update (24)/(39) of FT-ORDCL or FT-NN would diverge under forward Euler; the quantity is the network (`W_u`, `W_r`), the value h·gamma·k_w·|p|^2."
            }
            Self::ControllerFault => {
                "a value the controller computed or returned is not finite (a command, an estimate, a diagnostic channel, the MPC's cost, a non-finite measured state); the quantity names it."
            }
            Self::NavigationFault => {
                "the navigation filter failed: its innovation covariance `S` lost positive definiteness (the value is the Cholesky pivot), or an estimate or variance is not finite (the quantity names it)."
            }
            Self::NonFiniteState => {
                "the plant's state is not finite; the quantity is its first non-finite component (x, y, phi, u, v, r)."
            }
            Self::NonFinitePlant => {
                "a plant quantity (the lumped unknowns `D_u`, `D_r` of (42)) is not finite; the quantity names it."
            }
        }
    }
}

impl std::fmt::Display for FailureKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A fault classified: its kind, the quantity that tripped it, that quantity's value (the
/// magnitude for a bound that was passed; `NaN` or infinite for a non-finite value) and the
/// time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunFailure {
    /// The mechanism.
    pub kind: FailureKind,
    /// The quantity at fault (`v`, `cos_theta_e`, `tau_r`, `W_u`, a channel's name, …).
    pub quantity: &'static str,
    /// Its value.
    pub value: f64,
    /// The time of the fault (s).
    pub t: f64,
}

impl SimError {
    /// The fault's kind, quantity, value and time.
    pub fn failure(&self) -> RunFailure {
        let at = |kind, quantity, value, t| RunFailure {
            kind,
            quantity,
            value,
            t,
        };
        match self {
            Self::Control(e) => control_failure(e),
            Self::Navigation(e) => navigation_failure(e),
            Self::Divergence {
                t, quantity, value, ..
            } => {
                let kind = match quantity {
                    Bound::Surge => FailureKind::SurgeEscape,
                    Bound::Sway => FailureKind::SwayEscape,
                    Bound::YawRate => FailureKind::YawEscape,
                    Bound::Distance => FailureKind::Distance,
                    Bound::TauU | Bound::TauR => FailureKind::InputBlowUp,
                };
                at(kind, quantity.name(), *value, *t)
            }
            Self::NonFiniteState { t, state } => {
                const NAMES: [&str; 6] = ["x", "y", "phi", "u", "v", "r"];
                let values = state.to_array();
                // The fault names a state with a non-finite component; a state that is all
                // finite (a caller's own error value) names the first component.
                let i = values.iter().position(|x| !x.is_finite()).unwrap_or(0);
                at(FailureKind::NonFiniteState, NAMES[i], values[i], *t)
            }
            Self::NonFinitePlant {
                t, quantity, value, ..
            } => at(FailureKind::NonFinitePlant, *quantity, *value, *t),
        }
    }
}

fn control_failure(e: &ControlError) -> RunFailure {
    match e {
        ControlError::Guidance(g) => guidance_failure(g),
        ControlError::NonFinite {
            t, quantity, value, ..
        } => RunFailure {
            kind: FailureKind::ControllerFault,
            quantity,
            value: *value,
            t: *t,
        },
        ControlError::UnstableUpdate {
            t, network, value, ..
        } => RunFailure {
            kind: FailureKind::UnstableUpdate,
            quantity: network,
            value: *value,
            t: *t,
        },
    }
}

fn guidance_failure(e: &GuidanceError) -> RunFailure {
    match e {
        GuidanceError::BearingSingularity { t, cos_theta_e, .. } => RunFailure {
            kind: FailureKind::GuidanceSingularity,
            quantity: "cos_theta_e",
            value: *cos_theta_e,
            t: *t,
        },
        GuidanceError::RangeSingularity { t, z_s, .. } => RunFailure {
            kind: FailureKind::RangeSingularity,
            quantity: "z_s",
            value: *z_s,
            t: *t,
        },
    }
}

fn navigation_failure(e: &NavigationError) -> RunFailure {
    match e {
        NavigationError::NotPositiveDefinite { t, value, .. } => RunFailure {
            kind: FailureKind::NavigationFault,
            quantity: "S",
            value: *value,
            t: *t,
        },
        NavigationError::NonFinite {
            t, quantity, value, ..
        } => RunFailure {
            kind: FailureKind::NavigationFault,
            quantity,
            value: *value,
            t: *t,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::open_loop::OpenLoopParams;
    use crate::control::{ControlInput, ControlOutput, Controller, FtOrdcl, FtOrdclParams, Scheme};
    use crate::environment::{AxisDisturbance, SinusoidalEnvironment};
    use crate::reference::{Circle, Reference};
    use crate::sim::{Discard, Plant, SimConfig, simulate};
    use crate::vessel::{Vessel, VesselState};

    /// A controller returning the same command every step, whatever it is (a NaN too).
    struct Fixed(f64, f64);

    impl Controller for Fixed {
        fn channels(&self) -> &[crate::control::Channel] {
            &[]
        }
        fn step(&mut self, _: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
            Ok(ControlOutput {
                tau_u: self.0,
                tau_r: self.1,
                estimate: None,
            })
        }
        fn reset(&mut self) {}
    }

    fn open_loop(tau_u: f64, tau_r: f64) -> impl Controller {
        OpenLoopParams::new(vec![[0.0, tau_u, tau_r]])
            .check()
            .expect("a valid schedule")
            .controller()
    }

    /// The failure of `controller` on the supply vessel in `environment` from `initial`.
    fn fail(
        environment: SinusoidalEnvironment,
        controller: &mut impl Controller,
        initial: VesselState,
        config: &SimConfig,
    ) -> RunFailure {
        let plant = Plant::new(Vessel::supply(), environment);
        simulate(&plant, &Circle::PAPER, controller, initial, config, Discard)
            .expect_err("the run must fail")
            .failure()
    }

    #[test]
    fn names_are_unique_and_read_back() {
        for (i, k) in FailureKind::ALL.iter().enumerate() {
            assert_eq!(FailureKind::from_name(k.name()), Some(*k));
            assert!(FailureKind::ALL[..i].iter().all(|o| o.name() != k.name()));
            assert!(!k.doc().is_empty());
        }
        assert_eq!(FailureKind::from_name("invalid_draw"), None);
    }

    #[test]
    fn the_papers_sway_term_escapes_in_finite_time() {
        // f_v = 0.2 d22 |v| v alone, no input, at rest but for v0 = 6 m/s: with u = r = 0 the
        // Coriolis terms vanish, so m22 v' = d22 (v^2 / 5 - v), whose solution reaches v in
        // t(v) = (m22 / d22) [ln((v - 5) / v)] from v0: past 100 m/s (the default bound) at
        // (m22 / d22) ln((95 / 100) / (1 / 6)) = (m22 / d22) ln 5.7.
        let vessel = Vessel::supply();
        let (m22, d22) = (vessel.spec().mass[1][1], vessel.spec().linear_damping[1][1]);
        let environment = SinusoidalEnvironment {
            drag: [0.0, 0.2 * d22, 0.0],
            disturbance: [AxisDisturbance::ZERO; 3],
        };
        let config = SimConfig::new(100.0, 0.01);
        let initial = VesselState {
            v: 6.0,
            ..VesselState::default()
        };
        let f = fail(environment, &mut open_loop(0.0, 0.0), initial, &config);
        assert_eq!((f.kind, f.quantity), (FailureKind::SwayEscape, "v"));
        assert!(f.value > 100.0, "{f:?}");
        // The bound is checked at t_k: the first step past the crossing, within one step
        // (RK4's error over the escape is far below a step of time).
        let crossing = m22 / d22 * 5.7f64.ln();
        assert!(
            f.t >= crossing - 1e-3 && f.t <= crossing + config.step + 1e-3,
            "{} vs {crossing}",
            f.t
        );
    }

    #[test]
    fn surge_and_yaw_escapes_and_input_blow_up() {
        let mut config = SimConfig::new(100.0, 0.1);
        config.limits.max_speed = 1.0;
        config.limits.max_yaw_rate = 0.01;
        config.limits.max_distance = f64::INFINITY;
        let rest = VesselState::default();
        let none = SinusoidalEnvironment::NONE;
        // A steady thrust accelerates the vessel from rest until |u| passes 1 m/s.
        let f = fail(none, &mut open_loop(1e6, 0.0), rest, &config);
        assert_eq!((f.kind, f.quantity), (FailureKind::SurgeEscape, "u"));
        assert!(f.value > 1.0 && f.t > 0.0, "{f:?}");
        // A steady yaw moment turns it until |r| passes 0.01 rad/s.
        let f = fail(none, &mut open_loop(0.0, -1e8), rest, &config);
        assert_eq!((f.kind, f.quantity), (FailureKind::YawEscape, "r"));
        assert!(f.value > 0.01 && f.t > 0.0, "{f:?}");
        // A command past max_tau_r (10^12 N·m by default) fails at the step it is given.
        let f = fail(none, &mut open_loop(0.0, -2e12), rest, &config);
        assert_eq!(f.kind, FailureKind::InputBlowUp);
        assert_eq!((f.quantity, f.value, f.t), ("tau_r", 2e12, 0.0));
        let f = fail(none, &mut open_loop(3e9, 0.0), rest, &config);
        assert_eq!(
            (f.kind, f.quantity, f.value),
            (FailureKind::InputBlowUp, "tau_u", 3e9)
        );
    }

    #[test]
    fn distance_from_the_desired_point() {
        let mut config = SimConfig::new(10.0, 0.1);
        config.limits.max_distance = 1.0;
        let start = VesselState {
            x: 30.0,
            y: -40.0,
            ..VesselState::default()
        };
        let d = Circle::PAPER.sample(0.0);
        let distance = (start.x - d.x_d).hypot(start.y - d.y_d);
        assert!(distance > 1.0);
        let f = fail(
            SinusoidalEnvironment::NONE,
            &mut open_loop(0.0, 0.0),
            start,
            &config,
        );
        assert_eq!(f.kind, FailureKind::Distance);
        assert_eq!((f.value, f.t), (distance, 0.0));
    }

    #[test]
    fn a_non_finite_command_is_the_controllers_fault() {
        let config = SimConfig::new(10.0, 0.1);
        let f = fail(
            SinusoidalEnvironment::NONE,
            &mut Fixed(0.0, f64::NAN),
            VesselState::default(),
            &config,
        );
        assert_eq!(
            (f.kind, f.quantity, f.t),
            (FailureKind::ControllerFault, "tau_r", 0.0)
        );
        assert!(f.value.is_nan());
    }

    #[test]
    fn a_non_finite_state_names_its_component() {
        let config = SimConfig::new(10.0, 0.1);
        let start = VesselState {
            v: f64::INFINITY,
            ..VesselState::default()
        };
        let f = fail(
            SinusoidalEnvironment::NONE,
            &mut open_loop(0.0, 0.0),
            start,
            &config,
        );
        assert_eq!(
            (f.kind, f.quantity, f.t),
            (FailureKind::NonFiniteState, "v", 0.0)
        );
        assert_eq!(f.value, f64::INFINITY);
    }

    #[test]
    fn overflowing_drag_is_a_non_finite_state() {
        // No bound but finiteness: a thrust of 10^300 N with the paper's surge term
        // 0.2 d11 |u| u overflows within the first RK4 step, so the state at t = h is not
        // finite (its first non-finite component named).
        let vessel = Vessel::supply();
        let mut config = SimConfig::new(10.0, 0.1);
        config.limits.max_speed = f64::INFINITY;
        config.limits.max_yaw_rate = f64::INFINITY;
        config.limits.max_distance = f64::INFINITY;
        config.limits.max_tau_u = f64::INFINITY;
        let environment = SinusoidalEnvironment {
            drag: [0.2 * vessel.spec().linear_damping[0][0], 0.0, 0.0],
            disturbance: [AxisDisturbance::ZERO; 3],
        };
        let f = fail(
            environment,
            &mut Fixed(1e300, 0.0),
            VesselState::default(),
            &config,
        );
        assert_eq!(f.kind, FailureKind::NonFiniteState, "{f:?}");
        assert!(!f.value.is_finite() && f.t == config.step);
    }

    #[test]
    fn guidance_singularities_from_the_initial_state() {
        let config = SimConfig::new(10.0, 0.01);
        let params = FtOrdclParams::reference(Scheme::FtOrdcl)
            .check(config.step)
            .expect("the reference parameters");
        let d = Circle::PAPER.sample(0.0);
        // Heading at right angles to the line of sight: x_e = 0 to rounding, cos θ_e ≈ 1e-16,
        // far below the reference minimum 1e-6.
        let abeam = VesselState {
            phi: (d.y_d).atan2(d.x_d) + std::f64::consts::FRAC_PI_2,
            ..VesselState::default()
        };
        let f = fail(
            SinusoidalEnvironment::NONE,
            &mut FtOrdcl::new(params.clone()),
            abeam,
            &config,
        );
        assert_eq!(
            (f.kind, f.quantity, f.t),
            (FailureKind::GuidanceSingularity, "cos_theta_e", 0.0)
        );
        assert!(f.value.abs() < 1e-6, "{f:?}");
        // On the desired point: z_s = 0, below the reference minimum 1e-6 m.
        let on_point = VesselState {
            x: d.x_d,
            y: d.y_d,
            ..VesselState::default()
        };
        let f = fail(
            SinusoidalEnvironment::NONE,
            &mut FtOrdcl::new(params),
            on_point,
            &config,
        );
        assert_eq!(
            (f.kind, f.quantity, f.value, f.t),
            (FailureKind::RangeSingularity, "z_s", 0.0, 0.0)
        );
    }

    #[test]
    fn every_other_variant_is_classified() {
        let state = VesselState::default();
        let unstable = SimError::from(ControlError::UnstableUpdate {
            t: 1.5,
            network: "W_r",
            value: 2.5,
            limit: 2.0,
            step: 0.01,
            gamma: 1.0,
            k_w: 1.0,
            tau_d: 1.0,
            state,
        });
        assert_eq!(
            unstable.failure(),
            RunFailure {
                kind: FailureKind::UnstableUpdate,
                quantity: "W_r",
                value: 2.5,
                t: 1.5
            }
        );
        let indefinite = SimError::from(NavigationError::NotPositiveDefinite {
            t: 2.0,
            pivot: 2,
            value: -1e-3,
            estimate: state,
        });
        assert_eq!(
            (
                indefinite.failure().kind,
                indefinite.failure().quantity,
                indefinite.failure().value
            ),
            (FailureKind::NavigationFault, "S", -1e-3)
        );
        let plant = SimError::NonFinitePlant {
            t: 4.0,
            quantity: "D_r",
            value: f64::INFINITY,
            state,
        };
        let f = plant.failure();
        assert_eq!(
            (f.kind, f.quantity, f.value),
            (FailureKind::NonFinitePlant, "D_r", f64::INFINITY)
        );
        let nan = SimError::from(NavigationError::NonFinite {
            t: 3.0,
            quantity: "x_hat",
            value: f64::NAN,
            estimate: state,
        });
        let f = nan.failure();
        assert_eq!(
            (f.kind, f.quantity, f.t),
            (FailureKind::NavigationFault, "x_hat", 3.0)
        );
        // Every classification keeps the error's own time.
        for e in [unstable, indefinite, plant, nan] {
            assert_eq!(e.failure().t, e.time());
        }
    }
}

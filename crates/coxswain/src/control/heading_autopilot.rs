//! The heading autopilot of MSS's SIMotter (BOATS §5): a PID on the heading error toward the
//! desired heading `ψ_d` and rate `r_d` of path-following guidance, with the Nomoto model's
//! feed-forward, and a surge force that is constant or a speed loop toward `u_d`.
//!
//! ```text
//! K_p = m33 ω_n²,  K_d = m33 (2ζω_n − 1/T),  T_d = K_d/K_p,  T_i = 10/ω_n,  K = T/m33
//! τ_r = (T/K) a_d + (1/K) r_d − K_p (ssa(ψ − ψ_d) + T_d (r − r_d) + z_ψ / T_i)
//! z_ψ ← z_ψ + h ssa(ψ − ψ_d)                         (after the step)
//! τ_u = tau_x + m11 k_u ((u_d − u) + (k_u/4) z_u),  z_u ← z_u + h (u_d − u)
//! ```
//!
//! `a_d = 0` under LOS guidance. With `k_u = 0` (the default) the surge force is the constant
//! `tau_x`, SIMotter's 100 N; with `k_u > 0` the speed loop's error obeys
//! `ë + k_u ė + (k_u²/4) e = 0` on the nominal inertia alone (a double pole at `−k_u/2`), and
//! `tau_x` is its feed-forward. The desired heading comes from the run's path-following
//! guidance ([`ControlInput::path`], the simulator's LOS observer); a run without a route
//! steers along the reference's velocity, `ψ_d = atan2(ẏ_d, ẋ_d)`, `r_d = 0`.

use crate::control::controller::{
    Channel, ChannelGroup, ControlError, ControlInput, ControlOutput, Controller, ControllerParams,
    InvalidParams, checked_for_period,
};
use crate::guidance::los::ssa;
use crate::params::{Param, Parameters, Rule, Violation};

/// Every number of the heading autopilot; the defaults are SIMotter's (BOATS §5), the
/// nominal inertia the Otter's (a scenario gives the plant's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingAutopilotParams {
    /// The closed loop's natural frequency `ω_n` (rad/s).
    pub omega_n: f64,
    /// The closed loop's relative damping `ζ` (1).
    pub zeta: f64,
    /// The Nomoto time constant `T` (s).
    pub t_nomoto: f64,
    /// The constant surge force, or the speed loop's feed-forward (N).
    pub tau_x: f64,
    /// The desired surge speed `u_d` of the speed loop (m/s).
    pub u_d: f64,
    /// The speed loop's gain `k_u` (1/s); 0: no speed loop.
    pub k_u: f64,
    /// The controller's nominal surge inertia `m11` (kg).
    pub m11: f64,
    /// The controller's nominal yaw inertia `m33` (kg·m²): SIMotter's `M(6,6)`.
    pub m33: f64,
}

impl Default for HeadingAutopilotParams {
    /// SIMotter's gains and constant 100 N of thrust, the Otter's inertia (BOATS §1.1).
    fn default() -> Self {
        Self {
            omega_n: 1.5,
            zeta: 1.0,
            t_nomoto: 1.0,
            tau_x: 100.0,
            u_d: 0.0,
            k_u: 0.0,
            m11: 85.2815210095764,
            m33: 40.044921875,
        }
    }
}

/// A number parameter of [`HeadingAutopilotParams`].
macro_rules! number {
    ($($arg:tt)*) => {
        crate::params::number_param!(HeadingAutopilotParams, $($arg)*)
    };
}

const PARAMS: &[Param<HeadingAutopilotParams>] = &[
    number!(
        omega_n,
        "rad/s",
        Rule::Positive,
        "Natural frequency ω_n of the heading loop (BOATS §5): K_p = m33 ω_n², T_i = 10/ω_n."
    ),
    number!(
        zeta,
        "1",
        Rule::NonNegative,
        "Relative damping ζ of the heading loop: K_d = m33 (2ζω_n − 1/T), which must be ≥ 0."
    ),
    number!(
        t_nomoto,
        "s",
        Rule::Positive,
        "Nomoto time constant T of the yaw model m33 ṙ + (m33/T) r = τ_r: the feed-forward (m33/T) r_d."
    ),
    number!(
        tau_x,
        "N",
        Rule::Finite,
        "The constant surge force (SIMotter: 100 N), or the speed loop's feed-forward when k_u > 0."
    ),
    number!(
        u_d,
        "m/s",
        Rule::Finite,
        "Desired surge speed u_d of the speed loop (used when k_u > 0)."
    ),
    number!(
        k_u,
        "1/s",
        Rule::NonNegative,
        "Gain k_u of the surge speed loop τ_u = tau_x + m11 k_u ((u_d − u) + (k_u/4) ∫(u_d − u) dt); 0: the constant force tau_x."
    ),
    number!(
        m11,
        "kg",
        Rule::Positive,
        "The controller's nominal m11, the speed loop's inertia."
    ),
    number!(
        m33,
        "kg·m²",
        Rule::Positive,
        "The controller's nominal m33 (SIMotter's M(6,6)), which the heading gains scale with."
    ),
];

impl Parameters for HeadingAutopilotParams {
    const GROUPS: &'static [&'static [Param<Self>]] = &[PARAMS];
}

impl HeadingAutopilotParams {
    /// Every rule broken: each key's range, and `K_d ≥ 0` (`2ζω_n ≥ 1/T`).
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = crate::control::front_end::key_violations(self);
        if out.is_empty() && 2.0 * self.zeta * self.omega_n < 1.0 / self.t_nomoto {
            out.push(Violation::new(
                "zeta",
                self.zeta,
                format!(
                    "must make K_d = m33 (2 zeta omega_n − 1/t_nomoto) ≥ 0: 2 zeta omega_n = {} < 1/t_nomoto = {}",
                    2.0 * self.zeta * self.omega_n,
                    1.0 / self.t_nomoto
                ),
            ));
        }
        out
    }
}

/// The autopilot's channels, in the order [`Controller::step`] writes them.
pub const CHANNELS: &[Channel] = &[
    Channel {
        name: "psi_tilde",
        unit: "rad",
        doc: "The heading error ssa(ψ − ψ_d) of the autopilot's law (BOATS §5).",
        group: ChannelGroup::Tracking,
        watch: None,
    },
    Channel {
        name: "z_psi",
        unit: "rad·s",
        doc: "The heading integrator z_ψ used by this step's τ_r (before the step's update).",
        group: ChannelGroup::Internal,
        watch: None,
    },
];

impl ControllerParams for HeadingAutopilotParams {
    type Controller = HeadingAutopilot;
    fn channels(&self) -> &'static [Channel] {
        CHANNELS
    }
    const ESTIMATES_UNKNOWNS: bool = false;

    fn violations(&self, _step: f64) -> Vec<Violation> {
        HeadingAutopilotParams::violations(self)
    }

    fn build(&self, step: f64) -> Result<HeadingAutopilot, InvalidParams> {
        checked_for_period(self.violations(), step, || {
            HeadingAutopilot::new(*self, step)
        })
    }
}

/// The heading autopilot of SIMotter (BOATS §5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingAutopilot {
    params: HeadingAutopilotParams,
    step: f64,
    /// `K_p`, `T_d`, `T_i`, `K`.
    k_p: f64,
    t_d: f64,
    t_i: f64,
    k: f64,
    z_psi: f64,
    z_u: f64,
}

impl HeadingAutopilot {
    fn new(params: HeadingAutopilotParams, step: f64) -> Self {
        let p = &params;
        let k_p = p.m33 * p.omega_n * p.omega_n;
        let k_d = p.m33 * (2.0 * p.zeta * p.omega_n - 1.0 / p.t_nomoto);
        Self {
            params,
            step,
            k_p,
            t_d: k_d / k_p,
            t_i: 10.0 / p.omega_n,
            k: p.t_nomoto / p.m33,
            z_psi: 0.0,
            z_u: 0.0,
        }
    }

    /// The gains `(K_p, K_d, T_i)` of BOATS §5.
    pub fn gains(&self) -> [f64; 3] {
        [self.k_p, self.k_p * self.t_d, self.t_i]
    }
}

impl Controller for HeadingAutopilot {
    fn channels(&self) -> &[Channel] {
        CHANNELS
    }

    fn step(
        &mut self,
        input: &ControlInput,
        diagnostics: &mut [f64],
    ) -> Result<ControlOutput, ControlError> {
        let s = input.state();
        ControlError::check_measured_state(input.t, s)?;
        let (psi_d, r_d) = match &input.path {
            Some(p) => (p.psi_d, p.r_d),
            None => {
                let r = &input.reference;
                (r.y_d_dot.atan2(r.x_d_dot), 0.0)
            }
        };
        let a_d = 0.0;
        let p = &self.params;
        let t = p.t_nomoto;
        let e = ssa(s.phi - psi_d);
        let tau_r = (t / self.k) * a_d + (1.0 / self.k) * r_d
            - self.k_p * (e + self.t_d * (s.r - r_d) + (1.0 / self.t_i) * self.z_psi);
        let speed_error = p.u_d - s.u;
        let tau_u = p.tau_x + p.m11 * p.k_u * (speed_error + 0.25 * p.k_u * self.z_u);
        diagnostics[0] = e;
        diagnostics[1] = self.z_psi;
        self.z_psi += self.step * e;
        if p.k_u > 0.0 {
            self.z_u += self.step * speed_error;
        }
        Ok(ControlOutput {
            tau_u,
            tau_r,
            estimate: None,
        })
    }

    fn reset(&mut self) {
        self.z_psi = 0.0;
        self.z_u = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::los::PathSample;
    use crate::guidance::tracking::TrackingError;
    use crate::reference::ReferenceSample;
    use crate::vessel::{Measurement, VesselState};

    fn input(t: f64, state: VesselState, psi_d: f64, r_d: f64) -> ControlInput {
        ControlInput {
            t,
            measurement: Measurement::new(state),
            reference: ReferenceSample::default(),
            tracking: TrackingError::default(),
            path: Some(PathSample {
                psi_d,
                r_d,
                ..PathSample::default()
            }),
        }
    }

    /// SIMotter's gains for M(6,6) = 40.044921875: K_p = m33·2.25, K_d = m33·(3 − 1),
    /// T_i = 10/1.5; the law and the integrator by hand over two steps.
    #[test]
    fn the_law_is_simotters() {
        let p = HeadingAutopilotParams::default();
        let mut c = p.build(0.05).unwrap();
        let m33 = 40.044921875;
        let [k_p, k_d, t_i] = c.gains();
        assert_eq!(k_p, m33 * 2.25);
        assert_eq!(k_d, m33 * 2.0);
        assert_eq!(t_i, 10.0 / 1.5);
        let state = VesselState {
            phi: 0.3,
            r: 0.02,
            u: 1.0,
            ..VesselState::default()
        };
        let mut d = [0.0; 2];
        let out = c.step(&input(0.0, state, 0.1, 0.01), &mut d).unwrap();
        // T/K = m33 and 1/K = m33/T = m33 (T = 1 s); z_ψ = 0 at the first step.
        // ssa rounds: (0.2 + π) − π is 0.2 to an ulp of π.
        let e = ssa(0.3 - 0.1);
        let want = m33 * 0.01 - k_p * (e + (k_d / k_p) * (0.02 - 0.01));
        assert!((out.tau_r - want).abs() <= 1e-12 * want.abs());
        assert_eq!(out.tau_u, 100.0);
        assert_eq!(d, [e, 0.0]);
        let out = c.step(&input(0.05, state, 0.1, 0.01), &mut d).unwrap();
        let want = want - k_p * (0.05 * e) / t_i;
        assert!((out.tau_r - want).abs() <= 1e-12 * want.abs());
        // Reset forgets the integrator.
        c.reset();
        let out = c.step(&input(0.0, state, 0.1, 0.01), &mut d).unwrap();
        assert_eq!(d[1], 0.0);
        assert!(out.tau_r.is_finite());
    }

    /// The heading error wraps: ψ = π − 0.1 against ψ_d = −π + 0.1 is an error of −0.2 rad.
    #[test]
    fn the_heading_error_takes_the_short_way() {
        let mut c = HeadingAutopilotParams::default().build(0.05).unwrap();
        let state = VesselState {
            phi: std::f64::consts::PI - 0.1,
            ..VesselState::default()
        };
        let mut d = [0.0; 2];
        c.step(&input(0.0, state, -std::f64::consts::PI + 0.1, 0.0), &mut d)
            .unwrap();
        assert!((d[0] + 0.2).abs() < 1e-12, "{}", d[0]);
    }

    /// With the speed loop the surge force pushes toward u_d and integrates the error.
    #[test]
    fn the_speed_loop_pushes_toward_u_d() {
        let p = HeadingAutopilotParams {
            tau_x: 50.0,
            u_d: 1.5,
            k_u: 0.8,
            ..HeadingAutopilotParams::default()
        };
        let mut c = p.build(0.1).unwrap();
        let state = VesselState {
            u: 1.0,
            ..VesselState::default()
        };
        let mut d = [0.0; 2];
        let first = c.step(&input(0.0, state, 0.0, 0.0), &mut d).unwrap();
        assert_eq!(first.tau_u, 50.0 + p.m11 * 0.8 * 0.5);
        let second = c.step(&input(0.1, state, 0.0, 0.0), &mut d).unwrap();
        // z_u = 0.1·0.5 after the first step.
        let want = 50.0 + p.m11 * 0.8 * (0.5 + 0.2 * 0.05);
        assert!((second.tau_u - want).abs() < 1e-12 * want);
    }

    #[test]
    fn bad_gains_are_named() {
        let p = HeadingAutopilotParams {
            zeta: 0.2,
            ..HeadingAutopilotParams::default()
        };
        let e = p.build(0.05).unwrap_err().to_string();
        assert!(e.contains("zeta = 0.2") && e.contains("K_d"), "{e}");
        let p = HeadingAutopilotParams {
            omega_n: 0.0,
            ..HeadingAutopilotParams::default()
        };
        assert!(
            p.build(0.05)
                .unwrap_err()
                .to_string()
                .contains("omega_n = 0")
        );
    }
}

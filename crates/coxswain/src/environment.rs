//! Uncertain dynamics `f(ν)` and external disturbances `τ_e(t)` (SPEC §2).
//!
//! Both live in the plant: a controller never sees them. The paper's two cases are instances of
//! [`SinusoidalEnvironment`]: quadratic uncertain drag and sums of sinusoids plus a bias.

use crate::Violation;
use crate::vessel::VesselParams;

/// What the plant adds to the vessel model that the controller does not know.
pub trait Environment {
    /// Uncertain dynamics `f = (f_u, f_v, f_r)` at body velocity `ν` (N, N, N·m).
    fn uncertain_dynamics(&self, nu: [f64; 3]) -> [f64; 3];

    /// External disturbance `τ_e = (τ_eu, τ_ev, τ_er)` at time `t` (N, N, N·m).
    fn disturbance(&self, t: f64) -> [f64; 3];

    /// `f(ν) + τ_e(t)`, the unknown body force.
    fn unknown_forces(&self, t: f64, nu: [f64; 3]) -> [f64; 3] {
        let f = self.uncertain_dynamics(nu);
        let d = self.disturbance(t);
        [f[0] + d[0], f[1] + d[1], f[2] + d[2]]
    }
}

/// The waveform of one disturbance term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wave {
    /// `a sin(ω t + ψ)`.
    Sin,
    /// `a cos(ω t + ψ)`.
    Cos,
}

/// One sinusoidal term `a sin(ω t + ψ)` or `a cos(ω t + ψ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    /// Sine or cosine.
    pub wave: Wave,
    /// Amplitude `a` (N or N·m).
    pub amplitude: f64,
    /// Angular frequency `ω` (rad/s).
    pub angular_frequency: f64,
    /// Phase `ψ` (rad).
    pub phase: f64,
}

impl Sinusoid {
    /// The term's value at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let arg = self.angular_frequency * t + self.phase;
        self.amplitude
            * match self.wave {
                Wave::Sin => arg.sin(),
                Wave::Cos => arg.cos(),
            }
    }
}

/// A disturbance on one axis: a sum of two sinusoids and a bias, the form of SPEC §2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisDisturbance {
    /// The two sinusoidal terms.
    pub terms: [Sinusoid; 2],
    /// The constant bias (N or N·m).
    pub bias: f64,
}

impl AxisDisturbance {
    /// The value at time `t`: first term + second term + bias, summed in that order.
    pub fn at(&self, t: f64) -> f64 {
        self.terms[0].at(t) + self.terms[1].at(t) + self.bias
    }

    /// Multiplies every coefficient (amplitudes and bias) by `factor`.
    pub fn scaled(mut self, factor: f64) -> Self {
        for term in &mut self.terms {
            term.amplitude *= factor;
        }
        self.bias *= factor;
        self
    }

    /// Adds `shift` to the phase of every sinusoid.
    pub fn phase_shifted(mut self, shift: f64) -> Self {
        for term in &mut self.terms {
            term.phase += shift;
        }
        self
    }

    /// No disturbance.
    pub const ZERO: Self = Self {
        terms: [Sinusoid {
            wave: Wave::Sin,
            amplitude: 0.0,
            angular_frequency: 0.0,
            phase: 0.0,
        }; 2],
        bias: 0.0,
    };
}

/// Which of the paper's cases (SPEC §2) a [`SinusoidalEnvironment`] starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperCase {
    /// No uncertainty and no disturbance.
    None,
    /// Case 1.
    Case1,
    /// Case 2: `f` × 1.1 and every `τ_e` coefficient × 1.2.
    Case2,
}

impl PaperCase {
    /// The case for the scenario-file number: 0, 1 or 2.
    pub fn from_number(n: i64) -> Option<Self> {
        match n {
            0 => Some(Self::None),
            1 => Some(Self::Case1),
            2 => Some(Self::Case2),
            _ => None,
        }
    }

    /// The scenario-file number of the case.
    pub fn number(self) -> i64 {
        match self {
            Self::None => 0,
            Self::Case1 => 1,
            Self::Case2 => 2,
        }
    }
}

/// Quadratic uncertain drag `f_i = c_i |ν_i| ν_i` and per-axis sinusoidal disturbances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SinusoidalEnvironment {
    /// The coefficients `(c_u, c_v, c_r)` of `f_u = c_u |u| u`, `f_v = c_v |v| v`, `f_r = c_r |r| r`.
    pub drag: [f64; 3],
    /// The disturbances on the surge, sway and yaw axes.
    pub disturbance: [AxisDisturbance; 3],
}

impl SinusoidalEnvironment {
    /// No uncertainty, no disturbance.
    pub const NONE: Self = Self {
        drag: [0.0; 3],
        disturbance: [AxisDisturbance::ZERO; 3],
    };

    /// SPEC §2 Case 1 for a plant with the given parameters:
    /// `f_u = 0.2 d11|u|u`, `f_v = 0.2 d22|v|v`, `f_r = 0.2|r|r` (as printed: no d33), and
    /// the three sinusoidal disturbances.
    pub fn case1(plant: &VesselParams) -> Self {
        use std::f64::consts::{FRAC_PI_4, FRAC_PI_6};
        let term = |wave, amplitude, angular_frequency, phase| Sinusoid {
            wave,
            amplitude,
            angular_frequency,
            phase,
        };
        Self {
            drag: [0.2 * plant.d11, 0.2 * plant.d22, 0.2],
            disturbance: [
                AxisDisturbance {
                    terms: [
                        term(Wave::Sin, 1e4, 0.3, -FRAC_PI_4),
                        term(Wave::Cos, 1e4, 0.2, FRAC_PI_4),
                    ],
                    bias: 2e4,
                },
                AxisDisturbance {
                    terms: [
                        term(Wave::Sin, 1e3, 0.2, -FRAC_PI_4),
                        term(Wave::Cos, 1e3, 0.3, -FRAC_PI_4),
                    ],
                    bias: 3e3,
                },
                AxisDisturbance {
                    terms: [
                        term(Wave::Sin, 1e5, 0.2, FRAC_PI_6),
                        term(Wave::Cos, 1e5, 0.5, -FRAC_PI_4),
                    ],
                    bias: -3e5,
                },
            ],
        }
    }

    /// The environment of one of the paper's cases.
    pub fn paper(case: PaperCase, plant: &VesselParams) -> Self {
        match case {
            PaperCase::None => Self::NONE,
            PaperCase::Case1 => Self::case1(plant),
            PaperCase::Case2 => Self::case1(plant)
                .with_uncertainty_scale([1.1; 3])
                .with_disturbance_scale([1.2; 3]),
        }
    }

    /// Multiplies each uncertainty term `f_u, f_v, f_r` by its factor.
    pub fn with_uncertainty_scale(mut self, factors: [f64; 3]) -> Self {
        for (c, k) in self.drag.iter_mut().zip(factors) {
            *c *= k;
        }
        self
    }

    /// Multiplies every coefficient of `τ_eu, τ_ev, τ_er` by its axis factor.
    pub fn with_disturbance_scale(mut self, factors: [f64; 3]) -> Self {
        for (d, k) in self.disturbance.iter_mut().zip(factors) {
            *d = d.scaled(k);
        }
        self
    }

    /// Adds `shift` (rad) to the phase of every disturbance sinusoid.
    pub fn with_phase_shift(mut self, shift: f64) -> Self {
        for d in &mut self.disturbance {
            *d = d.phase_shifted(shift);
        }
        self
    }

    /// Every rule broken: all coefficients must be finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (name, c) in ["c_u", "c_v", "c_r"].into_iter().zip(self.drag) {
            Violation::check_finite(&mut out, name, c);
        }
        out
    }
}

impl Environment for SinusoidalEnvironment {
    /// SPEC §2: `f_i = c_i |ν_i| ν_i`.
    fn uncertain_dynamics(&self, nu: [f64; 3]) -> [f64; 3] {
        [
            self.drag[0] * nu[0].abs() * nu[0],
            self.drag[1] * nu[1].abs() * nu[1],
            self.drag[2] * nu[2].abs() * nu[2],
        ]
    }

    fn disturbance(&self, t: f64) -> [f64; 3] {
        [
            self.disturbance[0].at(t),
            self.disturbance[1].at(t),
            self.disturbance[2].at(t),
        ]
    }
}

//! The paper's environment: uncertain dynamics `f(ν)` and external disturbances `τ_e(t)` (SPEC §2).
//!
//! Both live in the plant: a controller never sees them. The paper's two cases are instances of
//! [`SinusoidalEnvironment`]: quadratic uncertain drag and sums of sinusoids plus a bias.

use crate::integrate::{follows, rk4_distinct_times};
use crate::params::Violation;
use crate::vessel::VesselSpec;

/// What the plant adds to the vessel model that the controller does not know.
pub trait Environment {
    /// Uncertain dynamics `f = (f_u, f_v, f_r)` at body velocity `ν` (N, N, N·m).
    fn uncertain_dynamics(&self, nu: [f64; 3]) -> [f64; 3];

    /// External disturbance `τ_e = (τ_eu, τ_ev, τ_er)` at time `t` (N, N, N·m).
    fn disturbance(&self, t: f64) -> [f64; 3];

    /// `f(ν) + τ_e(t)`, the unknown body force.
    ///
    /// An implementation that overrides this must keep it equal to
    /// `unknown_forces_with_disturbance(ν, disturbance(t))`: the simulator uses that form.
    fn unknown_forces(&self, t: f64, nu: [f64; 3]) -> [f64; 3] {
        self.unknown_forces_with_disturbance(nu, self.disturbance(t))
    }

    /// `f(ν) + d` for a disturbance `d = τ_e(t)` already evaluated: [`Environment::unknown_forces`]
    /// without evaluating `τ_e` again. The simulator evaluates `τ_e` once per distinct stage
    /// time (see [`Environment::stage_disturbances`]) and passes it here.
    #[inline(always)]
    fn unknown_forces_with_disturbance(&self, nu: [f64; 3], disturbance: [f64; 3]) -> [f64; 3] {
        let f = self.uncertain_dynamics(nu);
        let d = disturbance;
        [f[0] + d[0], f[1] + d[1], f[2] + d[2]]
    }

    /// The evaluator of `τ_e` at the stage times of consecutive RK4 steps (see
    /// [`StageDisturbances`]), which a simulation creates once per run and owns.
    ///
    /// [`EachStageTime`] calls [`Environment::disturbance`] once per distinct time; an
    /// environment may use an evaluator that shares work between the times, whose values
    /// agree with `disturbance` to rounding. A new environment without such sharing writes
    /// `type Stages = EachStageTime;` and `EachStageTime::new(h)`.
    type Stages: StageDisturbances<Self> + Clone + std::fmt::Debug;

    /// The [`Environment::Stages`] evaluator for steps of length `h`, fresh (before the first
    /// step of a run).
    fn stage_disturbances(&self, h: f64) -> Self::Stages;
}

/// `τ_e` at the distinct stage times of consecutive RK4 steps of a fixed length `h`, for the
/// environment `E` it was created by ([`Environment::stage_disturbances`]). It keeps only
/// what it shares between steps (never the environment itself), so a simulation can own it
/// beside its plant.
pub trait StageDisturbances<E: ?Sized> {
    /// `[τ_e(t), τ_e(t + h/2), τ_e(t + h)]` of `environment` for the step from `t`, the times
    /// as [`rk4_distinct_times`] computes them (stages 2 and 3 share `t + h/2`).
    fn at_step(&mut self, environment: &E, t: f64) -> [[f64; 3]; 3];
}

/// The plain [`StageDisturbances`]: [`Environment::disturbance`] at each distinct stage time,
/// with the values of `t + h` kept for the next step, whose `t` is usually the same number
/// (three evaluations for the first step, mostly two after it; the values are exactly those
/// of `disturbance`).
#[derive(Debug, Clone)]
pub struct EachStageTime {
    h: f64,
    /// The last step's end time and `τ_e` there.
    last_end: Option<(f64, [f64; 3])>,
}

impl EachStageTime {
    /// The evaluator for steps of length `h`.
    pub fn new(h: f64) -> Self {
        Self { h, last_end: None }
    }
}

impl<E: Environment + ?Sized> StageDisturbances<E> for EachStageTime {
    fn at_step(&mut self, env: &E, t: f64) -> [[f64; 3]; 3] {
        let [_, t_half, t_end] = rk4_distinct_times(t, self.h);
        let start = match self.last_end {
            // The same time to the last bit, so the same value.
            Some((last, d)) if last.to_bits() == t.to_bits() => d,
            _ => env.disturbance(t),
        };
        let end = env.disturbance(t_end);
        self.last_end = Some((t_end, end));
        [start, env.disturbance(t_half), end]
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

    /// SPEC §2 Case 1 for a plant with the given data:
    /// `f_u = 0.2 d11|u|u`, `f_v = 0.2 d22|v|v`, `f_r = 0.2|r|r` (as printed: no d33), with
    /// `d11`, `d22` the diagonal of the plant's linear damping, and the three sinusoidal
    /// disturbances.
    pub fn case1(plant: &VesselSpec) -> Self {
        use std::f64::consts::{FRAC_PI_4, FRAC_PI_6};
        let term = |wave, amplitude, angular_frequency, phase| Sinusoid {
            wave,
            amplitude,
            angular_frequency,
            phase,
        };
        Self {
            drag: [
                0.2 * plant.linear_damping[0][0],
                0.2 * plant.linear_damping[1][1],
                0.2,
            ],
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
    pub fn paper(case: PaperCase, plant: &VesselSpec) -> Self {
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

/// One sinusoid `a sin(ωt + ψ)` or `a cos(ωt + ψ)` of a [`SinusoidalStages`], written as
/// `a (sin ωt · P + cos ωt · Q)`: `(P, Q) = (cos ψ, sin ψ)` for a sine,
/// `(−sin ψ, cos ψ)` for a cosine. (For a cosine this is `−sin ωt sin ψ + cos ωt cos ψ`, the
/// same two products and the same sum as `cos ωt cos ψ − sin ωt sin ψ`.)
#[derive(Debug, Clone, Copy, Default)]
struct StageTerm {
    amplitude: f64,
    p: f64,
    q: f64,
    /// Index of the term's angular frequency in [`SinusoidalStages::frequencies`].
    frequency: usize,
}

/// One distinct angular frequency `ω` of a [`SinusoidalStages`], with the rotations by
/// `ω h/2` and `ω h` as `(cos, sin)`.
#[derive(Debug, Clone, Copy, Default)]
struct StageFrequency {
    omega: f64,
    half: (f64, f64),
    full: (f64, f64),
}

/// How many consecutive steps a [`SinusoidalStages`] advances its sines by rotation before it
/// evaluates them afresh with `sin_cos`.
pub const REANCHOR_PERIOD: usize = 32;

/// The [`StageDisturbances`] of a [`SinusoidalEnvironment`], without a `sin`, `cos` per term:
///
/// - each term by the angle-addition formulas `sin(ωt + ψ) = sin ωt cos ψ + cos ωt sin ψ`,
///   `cos(ωt + ψ) = cos ωt cos ψ − sin ωt sin ψ`, so one `(sin ωt, cos ωt)` serves every term of
///   the same frequency (three for the paper's six terms), with `cos ψ`, `sin ψ` computed once
///   per run;
/// - the stage times `t + h/2` and `t + h` by rotating `(sin ωt, cos ωt)` by `ω h/2` and `ω h`
///   (their `sin`, `cos` computed once per run);
/// - consecutive steps chained: when a step starts where the previous one ended (`t` equal to
///   the previous `t + h` to rounding), its `(sin ωt, cos ωt)` are the previous step's rotated
///   end values. Every [`REANCHOR_PERIOD`] steps, or when `t` is not the previous end, they are
///   computed afresh by `sin_cos`, so the rounding of the rotations (about one ulp each, in
///   amplitude and phase) cannot accumulate beyond some tens of ulps.
///
/// The values agree with [`SinusoidalEnvironment::disturbance`] to rounding: the direct form
/// itself rounds `ω t + ψ` before the sine, an error of about `ulp(ω t)` (10⁻¹⁴ rad at
/// `ω t ≈ 100`). A step costs three `sin_cos` every [`REANCHOR_PERIOD`] steps and some forty
/// multiplications, instead of 12 to 18 `sin` or `cos`.
#[derive(Debug, Clone)]
pub struct SinusoidalStages {
    terms: [[StageTerm; 2]; 3],
    bias: [f64; 3],
    frequencies: [StageFrequency; 6],
    distinct: usize,
    h: f64,
    /// `(sin ωt, cos ωt)` of each frequency at the end of the last step.
    end_trig: [(f64, f64); 6],
    /// Scratch: `(sin ωt, cos ωt)` of each frequency at the three times of the current step.
    trig: [[(f64, f64); 3]; 6],
    /// The end time of the last step and the number of chained steps since the last exact
    /// evaluation.
    chain: Option<(f64, usize)>,
}

impl SinusoidalStages {
    /// The evaluator of `environment`'s disturbance for RK4 steps of length `h`.
    pub fn new(environment: &SinusoidalEnvironment, h: f64) -> Self {
        let mut frequencies = [StageFrequency::default(); 6];
        let mut distinct = 0;
        let terms = environment.disturbance.map(|axis| {
            axis.terms.map(|term| {
                let omega = term.angular_frequency;
                let known = frequencies[..distinct]
                    .iter()
                    .position(|f| f.omega.to_bits() == omega.to_bits());
                let frequency = known.unwrap_or_else(|| {
                    let (sin_half, cos_half) = (omega * (0.5 * h)).sin_cos();
                    let (sin_full, cos_full) = (omega * h).sin_cos();
                    frequencies[distinct] = StageFrequency {
                        omega,
                        half: (cos_half, sin_half),
                        full: (cos_full, sin_full),
                    };
                    distinct += 1;
                    distinct - 1
                });
                let (sin_phase, cos_phase) = term.phase.sin_cos();
                let (p, q) = match term.wave {
                    Wave::Sin => (cos_phase, sin_phase),
                    Wave::Cos => (-sin_phase, cos_phase),
                };
                StageTerm {
                    amplitude: term.amplitude,
                    p,
                    q,
                    frequency,
                }
            })
        });
        Self {
            terms,
            bias: environment.disturbance.map(|axis| axis.bias),
            frequencies,
            distinct,
            h,
            end_trig: [(0.0, 0.0); 6],
            trig: [[(0.0, 0.0); 3]; 6],
            chain: None,
        }
    }
}

impl StageDisturbances<SinusoidalEnvironment> for SinusoidalStages {
    #[inline(always)]
    fn at_step(&mut self, _: &SinusoidalEnvironment, t: f64) -> [[f64; 3]; 3] {
        // Chain on from the last step, or evaluate afresh.
        let chained = match self.chain {
            Some((end, n)) if n < REANCHOR_PERIOD && follows(t, end) => {
                self.chain = Some((t + self.h, n + 1));
                true
            }
            _ => {
                self.chain = Some((t + self.h, 0));
                false
            }
        };
        // (sin ωt, cos ωt) of each frequency at t, t + h/2 and t + h.
        let frequencies = self.frequencies[..self.distinct].iter();
        for ((f, end), trig) in frequencies.zip(&mut self.end_trig).zip(&mut self.trig) {
            let (s, c) = if chained {
                *end
            } else {
                (f.omega * t).sin_cos()
            };
            let rotate = |(cr, sr): (f64, f64)| (s * cr + c * sr, c * cr - s * sr);
            *trig = [(s, c), rotate(f.half), rotate(f.full)];
            *end = trig[2];
        }
        let trig = &self.trig;
        let term = |term: &StageTerm, time: usize| {
            let (s, c) = trig[term.frequency][time];
            term.amplitude * (s * term.p + c * term.q)
        };
        let mut out = [[0.0; 3]; 3];
        for (time, out) in out.iter_mut().enumerate() {
            for ((out, [first, second]), bias) in out.iter_mut().zip(&self.terms).zip(self.bias) {
                // First term + second term + bias, as `AxisDisturbance::at` sums them.
                *out = term(first, time) + term(second, time) + bias;
            }
        }
        out
    }
}

impl Environment for SinusoidalEnvironment {
    /// SPEC §2: `f_i = c_i |ν_i| ν_i`.
    #[inline(always)]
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

    /// [`SinusoidalStages`]: three `sin_cos` per step for the paper's cases.
    type Stages = SinusoidalStages;

    fn stage_disturbances(&self, h: f64) -> SinusoidalStages {
        SinusoidalStages::new(self, h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessel::VesselParams;

    fn supply() -> VesselSpec {
        VesselSpec::diagonal(&VesselParams::SUPPLY_VESSEL)
    }

    /// The largest `|stages − direct|` over a run of `steps` steps of `h`, relative to the
    /// axis's scale `Σ|a| + |bias|`.
    fn worst_stage_error(env: &SinusoidalEnvironment, h: f64, steps: usize) -> f64 {
        let mut stages = env.stage_disturbances(h);
        let scale = env
            .disturbance
            .map(|d| d.terms.iter().map(|t| t.amplitude.abs()).sum::<f64>() + d.bias.abs());
        let mut worst = 0.0_f64;
        for k in 0..steps {
            let t = k as f64 * h;
            let got = stages.at_step(env, t);
            let times = rk4_distinct_times(t, h);
            for (g, time) in got.iter().zip(times) {
                let want = env.disturbance(time);
                for axis in 0..3 {
                    worst = worst.max((g[axis] - want[axis]).abs() / scale[axis]);
                }
            }
        }
        worst
    }

    /// The default evaluator gives the bits of `disturbance` at each stage time, in order or
    /// not.
    #[test]
    fn each_stage_time_is_disturbance_bit_for_bit() {
        let env = SinusoidalEnvironment::paper(PaperCase::Case1, &supply());
        let h = 0.01;
        let mut stages = EachStageTime::new(h);
        for k in (0..3_000).chain([17, 5, 2_000, 2_001]) {
            let t = k as f64 * h;
            let got = stages.at_step(&env, t);
            for (g, time) in got.iter().zip(rk4_distinct_times(t, h)) {
                let want = env.disturbance(time);
                assert_eq!(g.map(f64::to_bits), want.map(f64::to_bits), "t = {t}");
            }
        }
    }

    /// Out-of-order calls are evaluated afresh, so they agree as well as sequential ones.
    #[test]
    fn stage_disturbances_called_out_of_order_still_agree() {
        let env = SinusoidalEnvironment::paper(PaperCase::Case2, &supply());
        let h = 0.01;
        let mut stages = env.stage_disturbances(h);
        for k in [0, 1, 2, 3, 40, 41, 7, 8, 29_999, 100, 101, 102] {
            let t = k as f64 * h;
            let got = stages.at_step(&env, t);
            for (g, time) in got.iter().zip(rk4_distinct_times(t, h)) {
                let want = env.disturbance(time);
                for axis in 0..3 {
                    assert!((g[axis] - want[axis]).abs() <= 1e-13 * 4e5, "t = {t}");
                }
            }
        }
    }

    #[test]
    fn stage_disturbances_agree_with_direct_evaluation_to_rounding() {
        let p = supply();
        for case in [PaperCase::Case1, PaperCase::Case2] {
            let env = SinusoidalEnvironment::paper(case, &p);
            for h in [0.01, 0.003, 0.05] {
                let worst = worst_stage_error(&env, h, (300.0 / h) as usize);
                eprintln!("{case:?} h = {h}: worst {worst:e}");
                assert!(worst < 1e-13, "{case:?} h = {h}: {worst:e}");
            }
        }
    }
}

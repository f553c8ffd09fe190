//! The extended Kalman filter of CONTROL §2 (Fossen 2021 §13; MSS `EKF_5states.m` for a smaller
//! one) on the nominal process model of [`super::model`]: the state
//! `x̂ = (x, y, ψ, u, v, r[, b_u, b_v, b_r])`, predicted at every controller period with the
//! input the plant received, corrected at every new sample of the sensor with the measured
//! subset of its channels.
//!
//! Prediction over one period `h`, from `x̂_k⁺`, `P_k⁺`:
//!
//! ```text
//! x̂_{k+1}⁻ = RK4 of f(x̂, τ) over h        (the input at each RK4 stage's time)
//! Φ_k = I + h A_k,   A_k = ∂f/∂s (x̂_k⁺)    (the discretised Jacobian, first order)
//! P_{k+1}⁻ = Φ_k P_k⁺ Φ_kᵀ + h Q            (Q: spectral densities, so h Q the period's)
//! ```
//!
//! Correction at a new sample `y` of the measured channels `c = (c_1 … c_m)` (`H` selects them):
//!
//! ```text
//! e = y_c − x̂_c⁻   (the heading's component wrapped to (−π, π])
//! S = H P⁻ Hᵀ + R,   K = P⁻ Hᵀ S⁻¹,   x̂⁺ = x̂⁻ + K e
//! P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ     (Joseph form: symmetric and positive
//!                                             semi-definite whatever the rounding)
//! NIS = eᵀ S⁻¹ e                             (χ² with m degrees of freedom when consistent)
//! ```
//!
//! `S` is factorised by Cholesky (`m ≤ 6`); a pivot that is not positive is a typed fault.
//! Everything is held in fixed arrays: a step allocates nothing.

// The dense matrix products are written as the formulas' index loops over the leading `n × n`
// block of fixed arrays.
#![allow(clippy::needless_range_loop)]

use crate::params::Violation;
use crate::vessel::{InvalidVessel, Measurement, VesselSpec, VesselState};

use super::model::{MAX_STATES, Matrix, ProcessModel, Vector};

/// The names of the filter's states, in order (the rigid-body six, then the bias forces).
pub const STATE_NAMES: [&str; MAX_STATES] = ["x", "y", "phi", "u", "v", "r", "b_u", "b_v", "b_r"];

/// The floor on a measured channel's noise standard deviation, per channel `(x, y, φ, u, v,
/// r)`, when `R` comes from the sensor's `σ`: a channel with `σ = 0` (an exact measurement)
/// would make `R = 0`, and `S = H P Hᵀ` singular once `P` has converged. The floor is 1/100 of
/// the GNSS-grade σ of `scenarios/case1-noisy.toml` (0.5 m, 0.01 rad, 0.05 m/s, 0.001 rad/s):
/// far below any real sensor's noise, so the filter follows an exact sensor to within it.
pub const R_FLOOR_STD: [f64; 6] = [5e-3, 5e-3, 1e-4, 5e-4, 5e-4, 1e-5];

/// The default process noise spectral densities `Q` per state (units: the state's squared per
/// second; m²/s, rad²/s, m²/s³, rad²/s³, N²/s, N²·m²/s), for the paper's supply vessel:
///
/// - positions and heading: the kinematics are exact, so only a small density (a 0.1 m and
///   0.003 rad random walk over 100 s) that keeps `P` positive definite;
/// - velocities: white accelerations of `√(q/τ)` over a correlation time `τ`; `q_u = q_v =
///   0.01 m²/s³` is 0.3 m/s² over 0.1 s (the size of SPEC §2's unknown forces over the
///   supply vessel's inertia, f_u + τ_eu ≈ 9·10⁴ N / 1.2·10⁵ kg ≈ 0.7 m/s² at 4 m/s), `q_r =
///   10⁻⁶ rad²/s³` is 3·10⁻³ rad/s² over 0.1 s (τ_er ≈ 3·10⁵ N·m / 6.36·10⁷ kg·m²);
/// - bias forces: a random walk that follows the rate of change of SPEC §2's sinusoids
///   (τ_eu changes by up to 5·10³ N/s, τ_ev 5·10² N/s, τ_er 7·10⁴ N·m/s): `q_b = rate² × 1 s`.
pub const DEFAULT_PROCESS_NOISE: [f64; MAX_STATES] =
    [1e-4, 1e-4, 1e-7, 1e-2, 1e-2, 1e-6, 2.5e7, 2.5e5, 5e9];

/// The default initial variances `P_0` per state: the initial estimate (the scenario's initial
/// state) within 1 m, 0.05 rad, 0.1 m/s, 0.01 rad/s (one σ), the bias forces within the size of
/// SPEC §2's unknown forces on the supply vessel (10⁵ N, 10⁴ N, 10⁶ N·m).
pub const DEFAULT_INITIAL_VARIANCE: [f64; MAX_STATES] =
    [1.0, 1.0, 2.5e-3, 1e-2, 1e-2, 1e-4, 1e10, 1e8, 1e12];

/// The filter's data, unchecked: [`EkfSpec::check`] makes the [`Ekf`] that runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EkfSpec {
    /// The nominal vessel (the scenario's `M`, `D_L` and nonlinear damping). The process model
    /// is this vessel as given, a cross-flow drag (BOATS §1.2) included if it has one; the
    /// command line gives it the plant's vessel without its cross-flow drag, which, like
    /// SPEC §2's `f(ν)`, stays the plant's (docs/world.md, "Hull cross-flow drag").
    pub vessel: VesselSpec,
    /// Which of the sensor's channels `(x, y, φ, u, v, r)` the filter corrects with.
    pub measured: [bool; 6],
    /// `R`: the measurement noise variance per channel (its square units; > 0 for a measured
    /// channel, unused for the others).
    pub measurement_variance: [f64; 6],
    /// `Q`: the process noise spectral density per state ([`DEFAULT_PROCESS_NOISE`]; > 0; the
    /// bias entries are used only with `bias`).
    pub process_noise: [f64; MAX_STATES],
    /// Whether the state has the three body-frame bias forces.
    pub bias: bool,
    /// The bias's time constant `T_b` (s, > 0): first-order Gauss–Markov; `∞` for a random
    /// walk.
    pub bias_time_constant: f64,
    /// The initial estimate of the rigid-body states.
    pub initial: VesselState,
    /// The initial estimate of the bias forces (N, N, N·m).
    pub initial_bias: [f64; 3],
    /// `P_0`: the initial variance per state (> 0).
    pub initial_variance: [f64; MAX_STATES],
}

impl EkfSpec {
    /// The defaults for the nominal `vessel` with a sensor of noise standard deviations
    /// `sensor_std`: every channel measured, `R` from the sensor
    /// ([`EkfSpec::variance_from_sensor`]), [`DEFAULT_PROCESS_NOISE`], no bias states (a
    /// random walk with them), the estimate starting at `initial` with
    /// [`DEFAULT_INITIAL_VARIANCE`].
    pub fn new(vessel: VesselSpec, sensor_std: [f64; 6], initial: VesselState) -> Self {
        Self {
            vessel,
            measured: [true; 6],
            measurement_variance: Self::variance_from_sensor(sensor_std),
            process_noise: DEFAULT_PROCESS_NOISE,
            bias: false,
            bias_time_constant: f64::INFINITY,
            initial,
            initial_bias: [0.0; 3],
            initial_variance: DEFAULT_INITIAL_VARIANCE,
        }
    }

    /// `R` from a sensor's noise: `σ_i²`, with `σ_i` at least [`R_FLOOR_STD`]`[i]`.
    pub fn variance_from_sensor(sensor_std: [f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| {
            let s = sensor_std[i].max(R_FLOOR_STD[i]);
            s * s
        })
    }

    /// The state dimension: 6, or 9 with the bias states.
    pub fn states(&self) -> usize {
        if self.bias { 9 } else { 6 }
    }

    /// Every rule the data breaks: at least one channel measured; `R` of every measured
    /// channel, `Q` and `P_0` of every state finite and > 0 (diagonal, so positive definite);
    /// `T_b > 0` (∞ allowed); the initial estimate finite; the vessel valid. Fields are named
    /// `measured`, `r_<channel>`, `q_<state>`, `p0_<state>`, `bias_time_constant`,
    /// `initial_<state>`, and the vessel's own.
    // `!(a > b)`: a NaN must break the rules.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        if !self.measured.iter().any(|m| *m) {
            out.push(Violation::new(
                "measured",
                0.0,
                "at least one channel (x, y, phi, u, v, r) must be measured",
            ));
        }
        for (i, name) in STATE_NAMES[..6].iter().enumerate() {
            if self.measured[i] {
                Violation::check_positive(
                    &mut out,
                    &format!("r_{name}"),
                    self.measurement_variance[i],
                );
            }
        }
        let n = self.states();
        for (i, name) in STATE_NAMES[..n].iter().enumerate() {
            Violation::check_positive(&mut out, &format!("q_{name}"), self.process_noise[i]);
        }
        for (i, name) in STATE_NAMES[..n].iter().enumerate() {
            Violation::check_positive(&mut out, &format!("p0_{name}"), self.initial_variance[i]);
        }
        if self.bias && !(self.bias_time_constant > 0.0) {
            out.push(Violation::new(
                "bias_time_constant",
                self.bias_time_constant,
                "must be > 0 (inf for a random walk)",
            ));
        }
        let initial = self.initial.to_array();
        for (i, name) in STATE_NAMES.iter().enumerate() {
            let value = if i < 6 {
                initial[i]
            } else {
                self.initial_bias[i - 6]
            };
            Violation::check_finite(&mut out, &format!("initial_{name}"), value);
        }
        out.extend(self.vessel.violations());
        out
    }

    /// Checks the data; the only way to make an [`Ekf`].
    pub fn check(self) -> Result<Ekf, InvalidEkf> {
        let violations = self.violations();
        if !violations.is_empty() {
            return Err(InvalidEkf(violations));
        }
        let vessel = self
            .vessel
            .check()
            .map_err(|InvalidVessel(v)| InvalidEkf(v))?;
        let mut channels = [0; 6];
        let mut m = 0;
        for (i, measured) in self.measured.iter().enumerate() {
            if *measured {
                channels[m] = i;
                m += 1;
            }
        }
        let model = ProcessModel {
            vessel,
            bias: self.bias,
            bias_rate: if self.bias_time_constant.is_finite() {
                1.0 / self.bias_time_constant
            } else {
                0.0
            },
        };
        let mut ekf = Ekf {
            spec: self,
            model,
            channels,
            m,
            x: [0.0; MAX_STATES],
            p: [[0.0; MAX_STATES]; MAX_STATES],
            pending: None,
            nis: 0.0,
        };
        ekf.reset();
        Ok(ekf)
    }
}

/// The error of checking filter data that breaks rules: every broken rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid navigation filter: {}", crate::params::join_violations(.0))]
pub struct InvalidEkf(pub Vec<Violation>);

/// A numerical fault of the filter, naming the time, the quantity and the estimate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NavigationError {
    /// The innovation covariance `S` lost positive definiteness.
    #[error(
        "t = {t} s: navigation filter: the innovation covariance S is not positive definite (Cholesky pivot {pivot} = {value:e}); estimate {estimate}"
    )]
    NotPositiveDefinite {
        /// Time (s).
        t: f64,
        /// The pivot (1-based, in measured-channel order).
        pivot: usize,
        /// Its value.
        value: f64,
        /// The estimate before the correction.
        estimate: VesselState,
    },
    /// An estimate or a variance is not finite.
    #[error(
        "t = {t} s: navigation filter: {quantity} is not finite ({value}); estimate {estimate}"
    )]
    NonFinite {
        /// Time (s).
        t: f64,
        /// Which quantity (`x_hat`, …, `variance of r_hat`, …).
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The estimate.
        estimate: VesselState,
    },
}

impl NavigationError {
    /// The time of the fault (s).
    pub fn time(&self) -> f64 {
        match self {
            Self::NotPositiveDefinite { t, .. } | Self::NonFinite { t, .. } => *t,
        }
    }
}

/// What the filter logs at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigationSample {
    /// The estimate of the rigid-body states (what the controller sees).
    pub estimate: VesselState,
    /// The estimate of the bias forces (N, N, N·m; zeros without bias states).
    pub bias: [f64; 3],
    /// The normalised innovation squared of the last correction (0 before the first).
    pub nis: f64,
    /// Its degrees of freedom at a correction step (the number of measured channels), 0 at a
    /// step without a new sample.
    pub nis_dof: usize,
}

/// A checked filter and its state: the estimate, its covariance, the input of the last period.
#[derive(Debug, Clone)]
pub struct Ekf {
    spec: EkfSpec,
    model: ProcessModel,
    /// The measured channels, in channel order: `channels[..m]`.
    channels: [usize; 6],
    m: usize,
    x: Vector,
    p: Matrix,
    /// The stage inputs and step of the period to predict over, set after the plant's step.
    pending: Option<([[f64; 2]; 4], f64)>,
    nis: f64,
}

/// `a` wrapped to `(−π, π]`.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    a - TAU * ((a - PI) / TAU).ceil()
}

const DOF_NAMES: [&str; MAX_STATES] = [
    "x_hat", "y_hat", "phi_hat", "u_hat", "v_hat", "r_hat", "b_u_hat", "b_v_hat", "b_r_hat",
];
const VARIANCE_NAMES: [&str; MAX_STATES] = [
    "variance of x_hat",
    "variance of y_hat",
    "variance of phi_hat",
    "variance of u_hat",
    "variance of v_hat",
    "variance of r_hat",
    "variance of b_u_hat",
    "variance of b_v_hat",
    "variance of b_r_hat",
];

impl Ekf {
    /// The checked data.
    pub fn spec(&self) -> &EkfSpec {
        &self.spec
    }

    /// The state dimension `n` (6, or 9 with bias states).
    pub fn states(&self) -> usize {
        self.model.states()
    }

    /// The number of measured channels `m` (the NIS's degrees of freedom).
    pub fn measured_channels(&self) -> usize {
        self.m
    }

    /// Back to the initial estimate and covariance, nothing to predict.
    pub fn reset(&mut self) {
        let initial = self.spec.initial.to_array();
        self.x = [0.0; MAX_STATES];
        self.x[..6].copy_from_slice(&initial);
        self.x[6..].copy_from_slice(&self.spec.initial_bias);
        self.p = [[0.0; MAX_STATES]; MAX_STATES];
        for i in 0..self.states() {
            self.p[i][i] = self.spec.initial_variance[i];
        }
        self.pending = None;
        self.nis = 0.0;
    }

    /// The estimate of the rigid-body states.
    pub fn estimate(&self) -> VesselState {
        VesselState::from_array([
            self.x[0], self.x[1], self.x[2], self.x[3], self.x[4], self.x[5],
        ])
    }

    /// The estimate as a [`Measurement`] (with its heading's `sin`, `cos`): what the controller
    /// sees.
    pub fn measurement(&self) -> Measurement {
        Measurement::new(self.estimate())
    }

    /// The estimate of the bias forces (zeros without bias states).
    pub fn bias(&self) -> [f64; 3] {
        if self.model.bias {
            [self.x[6], self.x[7], self.x[8]]
        } else {
            [0.0; 3]
        }
    }

    /// The covariance entry `P_ij` (states in [`STATE_NAMES`] order).
    pub fn covariance(&self, i: usize, j: usize) -> f64 {
        self.p[i][j]
    }

    /// The input the plant received over the period just taken, of length `h`: the input at
    /// RK4's stage times `t`, `t + h/2`, `t + h/2`, `t + h` (four equal values for an input held
    /// over the period). The next [`Ekf::update`] predicts over it.
    #[inline]
    pub fn set_input(&mut self, stage_inputs: [[f64; 2]; 4], h: f64) {
        self.pending = Some((stage_inputs, h));
    }

    /// The filter's step at time `t`: the prediction over the period set by
    /// [`Ekf::set_input`] (none at the first step), then the correction with `sample` when the
    /// sensor has a new one (`None` between samples). Returns what the step logs.
    pub fn update(
        &mut self,
        t: f64,
        sample: Option<&VesselState>,
    ) -> Result<NavigationSample, NavigationError> {
        if let Some((inputs, h)) = self.pending.take() {
            self.predict(&inputs, h);
        }
        let nis_dof = match sample {
            Some(y) => {
                self.correct(t, y)?;
                self.m
            }
            None => 0,
        };
        self.check_finite(t)?;
        Ok(NavigationSample {
            estimate: self.estimate(),
            bias: self.bias(),
            nis: self.nis,
            nis_dof,
        })
    }

    /// The prediction over one period: RK4 of the process model, `P ← Φ P Φᵀ + h Q`.
    fn predict(&mut self, inputs: &[[f64; 2]; 4], h: f64) {
        let n = self.states();
        let a = self.model.jacobian(&self.x);
        self.x = self.model.rk4(&self.x, inputs, h);
        // Φ = I + h A; Φ P, then (Φ P) Φᵀ.
        let mut phi = [[0.0; MAX_STATES]; MAX_STATES];
        for i in 0..n {
            for j in 0..n {
                phi[i][j] = h * a[i][j];
            }
            phi[i][i] += 1.0;
        }
        let mut fp = [[0.0; MAX_STATES]; MAX_STATES];
        for i in 0..n {
            for k in 0..n {
                let f = phi[i][k];
                if f != 0.0 {
                    for j in 0..n {
                        fp[i][j] += f * self.p[k][j];
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..=i {
                let mut s = 0.0;
                for k in 0..n {
                    s += fp[i][k] * phi[j][k];
                }
                self.p[i][j] = s;
                self.p[j][i] = s;
            }
            self.p[i][i] += h * self.spec.process_noise[i];
        }
    }

    /// The correction with the sample `y` (Joseph form), and its NIS.
    fn correct(&mut self, t: f64, y: &VesselState) -> Result<(), NavigationError> {
        let (n, m) = (self.states(), self.m);
        let c = &self.channels;
        let y = y.to_array();
        let r = &self.spec.measurement_variance;
        let mut e = [0.0; 6];
        for (j, &ch) in c[..m].iter().enumerate() {
            let d = y[ch] - self.x[ch];
            e[j] = if ch == 2 { wrap_angle(d) } else { d };
        }
        // S = P_cc + R, factorised S = L Lᵀ.
        let mut l = [[0.0; 6]; 6];
        for i in 0..m {
            for j in 0..=i {
                let mut s = self.p[c[i]][c[j]];
                if i == j {
                    s += r[c[i]];
                }
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                if i == j {
                    if s.is_nan() || s <= 0.0 || s.is_infinite() {
                        return Err(NavigationError::NotPositiveDefinite {
                            t,
                            pivot: i + 1,
                            value: s,
                            estimate: self.estimate(),
                        });
                    }
                    l[i][i] = s.sqrt();
                } else {
                    l[i][j] = s / l[j][j];
                }
            }
        }
        // Solves S z = b for an m-vector b in place (forward, then back substitution).
        let solve = |b: &mut [f64; 6]| {
            for i in 0..m {
                let mut s = b[i];
                for k in 0..i {
                    s -= l[i][k] * b[k];
                }
                b[i] = s / l[i][i];
            }
            for i in (0..m).rev() {
                let mut s = b[i];
                for k in i + 1..m {
                    s -= l[k][i] * b[k];
                }
                b[i] = s / l[i][i];
            }
        };
        // NIS = eᵀ S⁻¹ e = |L⁻¹ e|².
        let mut z = e;
        let mut nis = 0.0;
        for i in 0..m {
            let mut s = z[i];
            for k in 0..i {
                s -= l[i][k] * z[k];
            }
            z[i] = s / l[i][i];
            nis += z[i] * z[i];
        }
        // K = P Hᵀ S⁻¹: row i of K solves S kᵢ = (P Hᵀ)ᵢ (S symmetric).
        let mut k = [[0.0; 6]; MAX_STATES];
        for (i, row) in k[..n].iter_mut().enumerate() {
            for (j, &ch) in c[..m].iter().enumerate() {
                row[j] = self.p[i][ch];
            }
            solve(row);
        }
        for (xi, row) in self.x[..n].iter_mut().zip(&k) {
            *xi += (0..m).map(|j| row[j] * e[j]).sum::<f64>();
        }
        // Joseph form: P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ.
        let mut ikh = [[0.0; MAX_STATES]; MAX_STATES];
        for i in 0..n {
            ikh[i][i] = 1.0;
            for (j, &ch) in c[..m].iter().enumerate() {
                ikh[i][ch] -= k[i][j];
            }
        }
        let mut ap = [[0.0; MAX_STATES]; MAX_STATES];
        for i in 0..n {
            for q in 0..n {
                let f = ikh[i][q];
                if f != 0.0 {
                    for j in 0..n {
                        ap[i][j] += f * self.p[q][j];
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..=i {
                let mut s = 0.0;
                for q in 0..n {
                    s += ap[i][q] * ikh[j][q];
                }
                for (jj, &ch) in c[..m].iter().enumerate() {
                    s += k[i][jj] * r[ch] * k[j][jj];
                }
                self.p[i][j] = s;
                self.p[j][i] = s;
            }
        }
        self.nis = nis;
        Ok(())
    }

    /// Every estimate and variance finite, or the first that is not.
    fn check_finite(&self, t: f64) -> Result<(), NavigationError> {
        let n = self.states();
        let clear = (0..n).fold(true, |ok, i| {
            ok & self.x[i].is_finite() & self.p[i][i].is_finite()
        }) & self.nis.is_finite();
        if clear {
            return Ok(());
        }
        let estimate = self.estimate();
        for i in 0..n {
            if !self.x[i].is_finite() {
                return Err(NavigationError::NonFinite {
                    t,
                    quantity: DOF_NAMES[i],
                    value: self.x[i],
                    estimate,
                });
            }
            if !self.p[i][i].is_finite() {
                return Err(NavigationError::NonFinite {
                    t,
                    quantity: VARIANCE_NAMES[i],
                    value: self.p[i][i],
                    estimate,
                });
            }
        }
        Err(NavigationError::NonFinite {
            t,
            quantity: "nis",
            value: self.nis,
            estimate,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_is_to_the_half_open_interval() {
        use std::f64::consts::PI;
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert_eq!(wrap_angle(0.25), 0.25);
        assert!((wrap_angle(-0.25 - 4.0 * PI) + 0.25).abs() < 1e-14);
    }

    #[test]
    fn bad_data_names_every_broken_rule() {
        let mut spec = EkfSpec::new(VesselSpec::supply(), [0.0; 6], VesselState::default());
        spec.measured = [false; 6];
        spec.process_noise[4] = 0.0;
        spec.initial_variance[0] = -1.0;
        spec.bias = true;
        spec.bias_time_constant = 0.0;
        spec.process_noise[8] = f64::NAN;
        let fields: Vec<String> = spec.violations().into_iter().map(|v| v.field).collect();
        assert_eq!(
            fields,
            ["measured", "q_v", "q_b_r", "p0_x", "bias_time_constant"]
        );
        let mut spec = EkfSpec::new(VesselSpec::supply(), [0.0; 6], VesselState::default());
        spec.measured = [true, false, false, false, false, false];
        spec.measurement_variance = [0.0, -1.0, -1.0, -1.0, -1.0, -1.0];
        let fields: Vec<String> = spec.violations().into_iter().map(|v| v.field).collect();
        assert_eq!(fields, ["r_x"]);
    }

    /// A measurement equal to the estimate leaves it unchanged and gives NIS 0; the Joseph
    /// update shrinks the measured variances below both the prior and R.
    #[test]
    fn a_correction_shrinks_the_covariance() {
        let spec = EkfSpec::new(
            VesselSpec::supply(),
            [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
            VesselState::default(),
        );
        let mut ekf = spec.check().unwrap();
        let y = ekf.estimate();
        let s = ekf.update(0.0, Some(&y)).unwrap();
        assert_eq!(s.estimate, y);
        assert_eq!(s.nis, 0.0);
        assert_eq!(s.nis_dof, 6);
        for i in 0..6 {
            let post = ekf.covariance(i, i);
            // The scalar update of independent channels: 1/P⁺ = 1/P⁻ + 1/R.
            let (p0, r) = (spec.initial_variance[i], spec.measurement_variance[i]);
            let want = 1.0 / (1.0 / p0 + 1.0 / r);
            assert!((post - want).abs() <= 1e-12 * want, "{i}: {post} vs {want}");
        }
    }
}

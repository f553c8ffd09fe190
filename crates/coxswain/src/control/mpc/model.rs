//! The MPC's prediction model (CONTROL §3): the nominal 3-DOF model of WORLD §1 with a
//! diagonal `M` and `D` (the paper's (1d)–(1f)) plus a constant input disturbance, discretised
//! by one RK4 step per period with the input held, and its exact Jacobian; and the reference
//! extrapolated over the horizon.

use crate::reference::ReferenceSample;
use crate::vessel::VesselParams;

/// A state `(x, y, ψ, u, v, r)` of the prediction model.
pub type State = [f64; 6];

/// The Jacobian of one discrete step: `∂x_{k+1}/∂(x_k, τ_k)`, six rows of eight columns
/// (six state columns, then `τ_u`, `τ_r`).
pub type StepJacobian = [[f64; 8]; 6];

/// The nominal model `M ν̇ + C(ν) ν + D ν = τ + d`, `η̇ = R(ψ) ν` with diagonal `M`, `D`
/// (SPEC (1d)–(1f)) and a constant body-frame disturbance `d = (d_u, d_v, d_r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalModel {
    /// Inertia and linear damping.
    pub vessel: VesselParams,
    /// The input disturbance `d` (N, N, N·m), held over the horizon.
    pub disturbance: [f64; 3],
}

impl NominalModel {
    /// The state derivative under input `tau = (τ_u, τ_r)`.
    #[inline]
    pub fn derivative(&self, s: &State, tau: [f64; 2]) -> State {
        let p = &self.vessel;
        let d = &self.disturbance;
        let [_, _, psi, u, v, r] = *s;
        let (sn, cs) = psi.sin_cos();
        [
            u * cs - v * sn,
            u * sn + v * cs,
            r,
            (p.m22 * v * r - p.d11 * u + tau[0] + d[0]) / p.m11,
            (-p.m11 * u * r - p.d22 * v + d[1]) / p.m22,
            ((p.m11 - p.m22) * u * v - p.d33 * r + tau[1] + d[2]) / p.m33,
        ]
    }

    /// `∂f/∂x` at `s` (six by six; the input Jacobian is constant: `1/m11` and `1/m33`).
    #[inline]
    fn state_jacobian(&self, s: &State) -> [[f64; 6]; 6] {
        let p = &self.vessel;
        let [_, _, psi, u, v, r] = *s;
        let (sn, cs) = psi.sin_cos();
        let c = p.m11 - p.m22;
        [
            [0.0, 0.0, -u * sn - v * cs, cs, -sn, 0.0],
            [0.0, 0.0, u * cs - v * sn, sn, cs, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [
                0.0,
                0.0,
                0.0,
                -p.d11 / p.m11,
                p.m22 * r / p.m11,
                p.m22 * v / p.m11,
            ],
            [
                0.0,
                0.0,
                0.0,
                -p.m11 * r / p.m22,
                -p.d22 / p.m22,
                -p.m11 * u / p.m22,
            ],
            [0.0, 0.0, 0.0, c * v / p.m33, c * u / p.m33, -p.d33 / p.m33],
        ]
    }

    /// One RK4 step of length `h` from `s` with `tau` held.
    pub fn step(&self, s: &State, tau: [f64; 2], h: f64) -> State {
        let k1 = self.derivative(s, tau);
        let k2 = self.derivative(&axpy(s, h / 2.0, &k1), tau);
        let k3 = self.derivative(&axpy(s, h / 2.0, &k2), tau);
        let k4 = self.derivative(&axpy(s, h, &k3), tau);
        std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// One RK4 step as [`NominalModel::step`], with its exact Jacobian with respect to the
    /// state and the input (the RK4 map differentiated stage by stage: each stage's
    /// sensitivity is `J(point) · ∂point/∂(x, τ) + ∂f/∂τ`).
    pub fn step_with_jacobian(&self, s: &State, tau: [f64; 2], h: f64) -> (State, StepJacobian) {
        let p = &self.vessel;
        // ∂f/∂τ: τ_u enters u̇ as 1/m11, τ_r enters ṙ as 1/m33.
        let add_input = |k: &mut StepJacobian| {
            k[3][6] += 1.0 / p.m11;
            k[5][7] += 1.0 / p.m33;
        };
        let identity: StepJacobian = std::array::from_fn(|i| {
            let mut row = [0.0; 8];
            row[i] = 1.0;
            row
        });
        // The sensitivity of a stage's evaluation point: [I | 0] + c h K_prev.
        let stage_point = |c: f64, k: &StepJacobian| -> StepJacobian {
            std::array::from_fn(|i| std::array::from_fn(|j| identity[i][j] + c * k[i][j]))
        };
        let stage = |point: &State, y: &StepJacobian| -> StepJacobian {
            let j = self.state_jacobian(point);
            let mut k: StepJacobian = [[0.0; 8]; 6];
            for (row, jrow) in k.iter_mut().zip(&j) {
                for (l, &jl) in jrow.iter().enumerate() {
                    if jl != 0.0 {
                        for (out, &yl) in row.iter_mut().zip(&y[l]) {
                            *out += jl * yl;
                        }
                    }
                }
            }
            add_input(&mut k);
            k
        };
        let k1 = self.derivative(s, tau);
        let mut kk1: StepJacobian = [[0.0; 8]; 6];
        {
            let j = self.state_jacobian(s);
            for (row, jrow) in kk1.iter_mut().zip(&j) {
                row[..6].copy_from_slice(jrow);
            }
            add_input(&mut kk1);
        }
        let x2 = axpy(s, h / 2.0, &k1);
        let k2 = self.derivative(&x2, tau);
        let kk2 = stage(&x2, &stage_point(h / 2.0, &kk1));
        let x3 = axpy(s, h / 2.0, &k2);
        let k3 = self.derivative(&x3, tau);
        let kk3 = stage(&x3, &stage_point(h / 2.0, &kk2));
        let x4 = axpy(s, h, &k3);
        let k4 = self.derivative(&x4, tau);
        let kk4 = stage(&x4, &stage_point(h, &kk3));
        let next =
            std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        let jac = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                identity[i][j]
                    + h / 6.0 * (kk1[i][j] + 2.0 * kk2[i][j] + 2.0 * kk3[i][j] + kk4[i][j])
            })
        });
        (next, jac)
    }
}

/// `s + a k`.
#[inline]
fn axpy(s: &State, a: f64, k: &State) -> State {
    std::array::from_fn(|i| s[i] + a * k[i])
}

/// The reference extrapolated from one [`ReferenceSample`] at constant speed and constant turn
/// rate (the coordinated-turn model of target tracking): speed `V = |ṗ_d|`, course
/// `χ = atan2(ẏ_d, ẋ_d)`, turn rate `ω = (ẋ_d ÿ_d − ẏ_d ẍ_d) / V²`. Exact for the circle and
/// the straight line; for a path of varying curvature or speed the error grows with the
/// prediction time as the curvature's (or speed's) change does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferencePrediction {
    origin: [f64; 2],
    speed: f64,
    course: f64,
    turn_rate: f64,
}

/// Below this speed (m/s) the reference is taken to be at rest: no course, no heading target.
pub const REST_SPEED: f64 = 1e-9;

impl ReferencePrediction {
    /// The prediction from `sample`.
    pub fn new(sample: &ReferenceSample) -> Self {
        let (vx, vy) = (sample.x_d_dot, sample.y_d_dot);
        let v2 = vx * vx + vy * vy;
        let speed = v2.sqrt();
        let (course, turn_rate) = if speed > REST_SPEED {
            (
                vy.atan2(vx),
                (vx * sample.y_d_ddot - vy * sample.x_d_ddot) / v2,
            )
        } else {
            (0.0, 0.0)
        };
        Self {
            origin: [sample.x_d, sample.y_d],
            speed,
            course,
            turn_rate,
        }
    }

    /// The reference's speed `V = |ṗ_d|` (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Whether the reference moves (a heading target exists).
    pub fn has_course(&self) -> bool {
        self.speed > REST_SPEED
    }

    /// The desired point `p_d` and heading `ψ_d` (the course) `s` seconds ahead.
    pub fn at(&self, s: f64) -> ([f64; 2], f64) {
        let w = self.turn_rate;
        // The chord of the arc: length 2 sin(ω s / 2) / ω · V, at the mean course χ + ω s / 2.
        let half = 0.5 * w * s;
        let chord = if half.abs() < 1e-8 {
            s
        } else {
            half.sin() / (0.5 * w)
        };
        let mid = self.course + half;
        let d = self.speed * chord;
        (
            [
                self.origin[0] + d * mid.cos(),
                self.origin[1] + d * mid.sin(),
            ],
            self.course + w * s,
        )
    }
}

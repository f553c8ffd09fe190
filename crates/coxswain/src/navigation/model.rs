//! The filter's process model (CONTROL §2): the nominal 3-DOF Fossen model of WORLD §1, the
//! known part of the plant, without SPEC §2's uncertain dynamics `f(ν)`, the disturbance
//! `τ_e(t)` and the current, and with optional slowly varying body-frame bias forces `b`
//! (Fossen 2021 §13: the first-order Gauss–Markov bias `ḃ = −T_b⁻¹ b + w_b`, which is a random
//! walk `ḃ = w_b` for `T_b = ∞`):
//!
//! ```text
//! ẋ = u cos ψ − v sin ψ,   ẏ = u sin ψ + v cos ψ,   ψ̇ = r,
//! ν̇ = M⁻¹ (τ + b − C(ν) ν − D(ν) ν),   τ = (τ_u, 0, τ_r),
//! ḃ = −b / T_b.
//! ```
//!
//! The state is `s = (x, y, ψ, u, v, r[, b_u, b_v, b_r])`, `n = 6` or `9`, held in fixed
//! arrays of [`MAX_STATES`]; nothing here allocates.

use crate::vessel::Vessel;

/// The largest filter state: the six rigid-body states and three bias forces.
pub const MAX_STATES: usize = 9;

/// A state vector (the first `n` entries are used).
pub type Vector = [f64; MAX_STATES];

/// A square matrix (the leading `n × n` block is used).
pub type Matrix = [[f64; MAX_STATES]; MAX_STATES];

/// The process model: the nominal vessel and the bias dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessModel {
    /// The nominal vessel (the scenario's `M`, `C(ν)`, `D(ν)`).
    pub vessel: Vessel,
    /// Whether the state has the three bias forces (`n = 9`) or not (`n = 6`).
    pub bias: bool,
    /// `1 / T_b` (1/s): 0 for a random walk.
    pub bias_rate: f64,
}

impl ProcessModel {
    /// The state dimension `n`.
    pub fn states(&self) -> usize {
        if self.bias { 9 } else { 6 }
    }

    /// The body forces `τ + b + n(ν)`, `n(ν) = −C(ν)ν − D(ν)ν`, on `s` with input `tau`.
    #[inline]
    fn body_forces(&self, s: &Vector, tau: [f64; 2]) -> [f64; 3] {
        let n = self.vessel.internal_forces([s[3], s[4], s[5]]);
        let b = if self.bias {
            [s[6], s[7], s[8]]
        } else {
            [0.0; 3]
        };
        [n[0] + tau[0] + b[0], n[1] + b[1], n[2] + tau[1] + b[2]]
    }

    /// The state derivative `ṡ = f(s, τ)`.
    #[inline]
    pub fn derivative(&self, s: &Vector, tau: [f64; 2]) -> Vector {
        let (sin, cos) = s[2].sin_cos();
        let a = self.vessel.accelerations(self.body_forces(s, tau));
        let mut d = [0.0; MAX_STATES];
        d[0] = s[3] * cos - s[4] * sin;
        d[1] = s[3] * sin + s[4] * cos;
        d[2] = s[5];
        d[3..6].copy_from_slice(&a);
        if self.bias {
            for i in 6..9 {
                d[i] = -self.bias_rate * s[i];
            }
        }
        d
    }

    /// One classical RK4 step of `h` from `s`, stage `i` with the input `inputs[i]` (the input
    /// at `t`, `t + h/2`, `t + h/2`, `t + h`; all four equal for an input held over the step).
    pub fn rk4(&self, s: &Vector, inputs: &[[f64; 2]; 4], h: f64) -> Vector {
        let n = self.states();
        let at = |k: &Vector, c: f64| {
            let mut out = *s;
            for i in 0..n {
                out[i] += c * k[i];
            }
            out
        };
        let k1 = self.derivative(s, inputs[0]);
        let k2 = self.derivative(&at(&k1, 0.5 * h), inputs[1]);
        let k3 = self.derivative(&at(&k2, 0.5 * h), inputs[2]);
        let k4 = self.derivative(&at(&k3, h), inputs[3]);
        let mut out = *s;
        for i in 0..n {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// The Jacobian `A = ∂f/∂s` at `s` (it does not depend on the input: `τ` enters `f`
    /// additively). The kinematic rows are exact; `∂n/∂ν` is taken by central differences of
    /// the vessel's internal forces, with steps `δ_j = 10⁻⁶ (1 + |ν_j|)`: exact up to rounding
    /// for the quadratic Coriolis and the linear damping terms (a central difference of a
    /// quadratic is exact), and `O(δ²)` for the nonlinear damping of WORLD §1.2.
    pub fn jacobian(&self, s: &Vector) -> Matrix {
        let mut a = [[0.0; MAX_STATES]; MAX_STATES];
        let (sin, cos) = s[2].sin_cos();
        let (u, v) = (s[3], s[4]);
        a[0][2] = -u * sin - v * cos;
        a[0][3] = cos;
        a[0][4] = -sin;
        a[1][2] = u * cos - v * sin;
        a[1][3] = sin;
        a[1][4] = cos;
        a[2][5] = 1.0;
        // ∂ν̇/∂ν = M⁻¹ ∂n/∂ν, column by column.
        let nu = [s[3], s[4], s[5]];
        for j in 0..3 {
            let delta = 1e-6 * (1.0 + nu[j].abs());
            let (mut plus, mut minus) = (nu, nu);
            plus[j] += delta;
            minus[j] -= delta;
            let (fp, fm) = (
                self.vessel.internal_forces(plus),
                self.vessel.internal_forces(minus),
            );
            let column = self
                .vessel
                .accelerations([0, 1, 2].map(|i| (fp[i] - fm[i]) / (plus[j] - minus[j])));
            for i in 0..3 {
                a[3 + i][3 + j] = column[i];
            }
        }
        if self.bias {
            // ∂ν̇/∂b = M⁻¹, ∂ḃ/∂b = −I / T_b.
            for j in 0..3 {
                let mut e = [0.0; 3];
                e[j] = 1.0;
                let column = self.vessel.accelerations(e);
                for i in 0..3 {
                    a[3 + i][6 + j] = column[i];
                }
                a[6 + j][6 + j] = -self.bias_rate;
            }
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobian against central differences of the whole derivative, on the supply vessel
    /// and on CyberShip II (coupled inertia, nonlinear damping), with bias states.
    #[test]
    fn the_jacobian_is_the_derivative_of_f() {
        for vessel in [Vessel::supply(), Vessel::cybership2()] {
            let model = ProcessModel {
                vessel,
                bias: true,
                bias_rate: 1e-2,
            };
            let s: Vector = [10.0, -5.0, 0.7, 1.3, -0.4, 0.05, 100.0, -20.0, 3.0];
            let a = model.jacobian(&s);
            for j in 0..9 {
                let delta = 1e-6 * (1.0 + s[j].abs());
                let (mut p, mut m) = (s, s);
                p[j] += delta;
                m[j] -= delta;
                let (fp, fm) = (
                    model.derivative(&p, [1.0, 2.0]),
                    model.derivative(&m, [1.0, 2.0]),
                );
                for i in 0..9 {
                    let want = (fp[i] - fm[i]) / (2.0 * delta);
                    // Rounding of the difference quotient: a few ulps of f over δ.
                    let tol = 1e-7 * (1.0 + want.abs());
                    assert!(
                        (a[i][j] - want).abs() <= tol,
                        "A[{i}][{j}] = {} vs {want}",
                        a[i][j]
                    );
                }
            }
        }
    }
}

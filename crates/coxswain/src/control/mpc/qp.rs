//! The MPC's quadratic program (CONTROL §3): the cost and the model linearised along a
//! trajectory, condensed onto the inputs, and solved by `clarabel`'s interior-point method.
//!
//! # The condensed QP
//!
//! The decision variables are the `N_c` moves `τ_0 … τ_{N_c−1}` (the spec's `τ_1 … τ_N`:
//! `τ_i` is held over `[t + i T_s, t + (i+1) T_s)`; with a control horizon `N_c < N` the last
//! move is held to the end of the prediction, `τ_i = τ_{N_c−1}` for `i ≥ N_c`, the classical
//! move blocking of industrial MPC), scaled by the limits, `z = τ / σ` with
//! `σ = (max(|τ_u,min|, τ_u,max), τ_r,max)`, interleaved `(z_u,0, z_r,0, z_u,1, …)`. Along the
//! linearisation trajectory `(x̄_i, τ̄_i)` (the model rolled out from the measured state under
//! `τ̄`), each step's Jacobian `(Φ_i, Γ_i)` gives the states' sensitivities
//! `S_{i+1} = Φ_i S_i + Γ_i E_{m(i)}` (`S_0 = 0`: the measured state is fixed; `E_m` selects
//! move `m(i) = min(i, N_c − 1)`), so that
//! `x_{i+1} ≈ x̄_{i+1} + S_{i+1} (τ − τ̄)`. The cost terms, at each predicted state:
//!
//! - position, `q_p ‖c_i‖²` with `c_i = p_i − z0 (cos ψ_i, sin ψ_i) − p_d,i` (the point `z0`
//!   behind the vessel on its centre line, the task's target, SPEC §4): linearised,
//!   `c_i ≈ c̄_i + J_i S_i δτ` with `J_i = [[1, 0, z0 sin ψ̄], [0, 1, −z0 cos ψ̄]]`, exact in the
//!   quadratic (Gauss–Newton);
//! - course, `½ q_ψ ρ_i²` with `ρ = (V / V_d) wrap(χ − ψ_d)`: `χ = ψ + atan2(v, u)` the
//!   vessel's course over ground, `V = |ν|` its speed, `ψ_d`, `V_d` the reference's course and
//!   speed, the error wrapped into `[−π, π)`. At the reference's speed it is
//!   `½ q_ψ wrap(χ − ψ_d)²`, CONTROL §3's `q_ψ (1 − cos e)` to fourth order, with a slope that
//!   grows to `q_ψ π` at a reversed course (`1 − cos e` is stationary at `π`: a linearisation
//!   there does not see its own maximum). Weighed on the course, not the heading: the task's
//!   `z_e = θ_e = 0` holds sailing ahead or astern (SPEC §11), and a heading error of `π`
//!   astern would sit at the term's maximum for good, a 3-s prediction being too short to turn
//!   about. The factor `V / V_d` keeps `ρ`'s gradient bounded at rest,
//!   `∇_(u,v) ρ = (ē t_χ + n_χ) / V_d`. Gauss–Newton in the linearised `ρ`;
//! - input and rate, `‖τ_i‖²_R + ‖τ_i − τ_{i−1}‖²_S` with `τ_{−1}` the input held now: exact
//!   (the last move's `R` counted `N − N_c + 1` times; a held move has no rate term).
//!
//! Constraints, all linear in `z` and the same matrix every solve: the box
//! `τ_min ≤ τ_i ≤ τ_max`, and for a channel with a finite rate limit
//! `|τ_i − τ_{i−1}| ≤ ρ T_s` for each move (the rows of `i = 0` take `τ_{−1}` in their
//! right-hand side; the held inputs change by nothing).
//! The QP is always feasible: holding `τ_{−1}` (within the box) satisfies every row.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
};

use super::model::{NominalModel, REST_SPEED, ReferencePrediction, State};

/// The weights of the cost, in physical units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// `q_p` (1/m²).
    pub q_p: f64,
    /// `q_ψ` (1).
    pub q_psi: f64,
    /// `R` diagonal (1/N², 1/(N·m)²).
    pub r: [f64; 2],
    /// `S` diagonal (1/N², 1/(N·m)²).
    pub s: [f64; 2],
}

/// The input limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// `(τ_u,min, −τ_r,max)`.
    pub min: [f64; 2],
    /// `(τ_u,max, τ_r,max)`.
    pub max: [f64; 2],
    /// The largest change per period `ρ T_s` of each channel (`inf` for none).
    pub step: [f64; 2],
}

impl Limits {
    /// `tau` clamped into the box and within the rate limit of `previous`: the command the
    /// MPC may give, whatever a solver returned.
    pub fn admissible(&self, tau: [f64; 2], previous: [f64; 2]) -> [f64; 2] {
        std::array::from_fn(|c| {
            let lo = self.min[c].max(previous[c] - self.step[c]);
            let hi = self.max[c].min(previous[c] + self.step[c]);
            tau[c].clamp(lo, hi)
        })
    }
}

/// What one solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveReport {
    /// Whether the solver returned a solution (full or reduced accuracy) with finite values.
    pub solved: bool,
    /// Reduced accuracy (`AlmostSolved`).
    pub reduced: bool,
    /// The solver's interior-point iterations.
    pub iterations: u32,
}

/// The condensed QP's workspace and its solver, sized once for a horizon.
pub struct Qp {
    horizon: usize,
    /// The control horizon `N_c` (the number of moves, `1 ≤ N_c ≤ N`).
    moves: usize,
    sigma: [f64; 2],
    limits: Limits,
    weights: Weights,
    /// The predicted trajectory `x̄_1 … x̄_N` of the last linearisation.
    pub(super) states: Vec<State>,
    /// The Jacobians `(Φ_i | Γ_i)` of its steps.
    jacobians: Vec<[[f64; 8]; 6]>,
    /// The sensitivity `S_i` (6 rows of `2 N_c`, row-major).
    sens: Vec<f64>,
    /// Three rows of `2 N_c`: the cost rows of one predicted state.
    rows: Vec<f64>,
    /// The dense Hessian (row-major, upper triangle used).
    hessian: Vec<f64>,
    /// Its upper triangle in CSC order, as the solver takes it.
    hessian_csc: Vec<f64>,
    gradient: Vec<f64>,
    /// The right-hand side of the constraints.
    rhs: Vec<f64>,
    /// The rows of the first period's rate constraints: `(row, channel, sign)`.
    first_rate_rows: Vec<(usize, usize, f64)>,
    constraints: CscMatrix<f64>,
    settings: DefaultSettings<f64>,
    solver: Option<DefaultSolver<f64>>,
    /// The solution's moves `τ_0 … τ_{N_c−1}` (physical units, interleaved) of the last solve.
    pub(super) solution: Vec<f64>,
}

impl std::fmt::Debug for Qp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Qp")
            .field("horizon", &self.horizon)
            .field("moves", &self.moves)
            .field("limits", &self.limits)
            .field("weights", &self.weights)
            .finish_non_exhaustive()
    }
}

impl Qp {
    /// The workspace for horizon `horizon` with `moves` free moves (the control horizon
    /// `N_c`, clamped into `1..=horizon`), these limits and weights, and an iteration limit.
    pub fn new(
        horizon: usize,
        moves: usize,
        limits: Limits,
        weights: Weights,
        max_iterations: u32,
    ) -> Self {
        let horizon = horizon.max(1);
        let moves = moves.clamp(1, horizon);
        let nv = 2 * moves;
        let sigma = [
            limits.min[0].abs().max(limits.max[0]),
            limits.max[1].abs().max(limits.min[1].abs()),
        ];
        // Rows: the box (upper, lower), then the rate rows of the channels with a limit.
        let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
        let mut rhs = Vec::new();
        for j in 0..nv {
            ri.push(rhs.len());
            ci.push(j);
            vi.push(1.0);
            rhs.push(limits.max[j % 2] / sigma[j % 2]);
        }
        for j in 0..nv {
            ri.push(rhs.len());
            ci.push(j);
            vi.push(-1.0);
            rhs.push(-limits.min[j % 2] / sigma[j % 2]);
        }
        let mut first_rate_rows = Vec::new();
        for sign in [1.0, -1.0] {
            // `c` indexes the channel's limit and scale and names its columns `2 i + c`.
            #[allow(clippy::needless_range_loop)]
            for c in 0..2 {
                if !limits.step[c].is_finite() {
                    continue;
                }
                for i in 0..moves {
                    let row = rhs.len();
                    ri.push(row);
                    ci.push(2 * i + c);
                    vi.push(sign);
                    if i > 0 {
                        ri.push(row);
                        ci.push(2 * (i - 1) + c);
                        vi.push(-sign);
                    } else {
                        first_rate_rows.push((row, c, sign));
                    }
                    rhs.push(limits.step[c] / sigma[c]);
                }
            }
        }
        let constraints = CscMatrix::new_from_triplets(rhs.len(), nv, ri, ci, vi);
        let settings = DefaultSettings::<f64> {
            verbose: false,
            max_iter: max_iterations,
            // Data are updated in place between solves: no presolve (it could drop rows).
            presolve_enable: false,
            ..DefaultSettings::default()
        };
        Self {
            horizon,
            moves,
            sigma,
            limits,
            weights,
            states: vec![[0.0; 6]; horizon],
            jacobians: vec![[[0.0; 8]; 6]; horizon],
            sens: vec![0.0; 6 * nv],
            rows: vec![0.0; 3 * nv],
            hessian: vec![0.0; nv * nv],
            hessian_csc: vec![0.0; nv * (nv + 1) / 2],
            gradient: vec![0.0; nv],
            rhs,
            first_rate_rows,
            constraints,
            settings,
            solver: None,
            solution: vec![0.0; nv],
        }
    }

    /// The limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// Forgets the solver (its equilibration is taken from the next problem).
    pub fn reset(&mut self) {
        self.solver = None;
    }

    /// Builds the QP of the model linearised along `x0` rolled out under `guess` (`2 N_c`
    /// moves, physical units), with the input `previous` held now, then solves it; the
    /// solution (clamped into the box, in physical units) is left in `self.solution`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        model: &NominalModel,
        x0: &State,
        previous: [f64; 2],
        guess: &[f64],
        reference: &ReferencePrediction,
        z0: f64,
        period: f64,
    ) -> SolveReport {
        self.build(model, x0, previous, guess, reference, z0, period);
        let nv = 2 * self.moves;
        // The upper triangle, column by column.
        let mut k = 0;
        for col in 0..nv {
            for row in 0..=col {
                self.hessian_csc[k] = self.hessian[row * nv + col];
                k += 1;
            }
        }
        for &(row, c, sign) in &self.first_rate_rows {
            self.rhs[row] = (self.limits.step[c] + sign * previous[c]) / self.sigma[c];
        }
        let solver = match &mut self.solver {
            Some(s) => {
                let updated = s
                    .update_P(&self.hessian_csc)
                    .and_then(|()| s.update_q(&self.gradient))
                    .and_then(|()| s.update_b(&self.rhs));
                if updated.is_err() {
                    self.solver = None;
                    return self.solve_fresh();
                }
                s
            }
            None => return self.solve_fresh(),
        };
        solver.solve();
        Self::read(solver, &mut self.solution, &self.sigma, &self.limits)
    }

    /// A new solver on the current data (its equilibration from them), then its solve.
    fn solve_fresh(&mut self) -> SolveReport {
        let nv = 2 * self.moves;
        let colptr: Vec<usize> = (0..=nv).map(|c| c * (c + 1) / 2).collect();
        let rowval: Vec<usize> = (0..nv).flat_map(|c| 0..=c).collect();
        let p = CscMatrix::new(nv, nv, colptr, rowval, self.hessian_csc.clone());
        let cones = [NonnegativeConeT(self.rhs.len())];
        let solver = self.solver.insert(DefaultSolver::new(
            &p,
            &self.gradient,
            &self.constraints,
            &self.rhs,
            &cones,
            self.settings.clone(),
        ));
        solver.solve();
        Self::read(solver, &mut self.solution, &self.sigma, &self.limits)
    }

    /// The solver's status and iterations; the solution into `out` when there is one.
    fn read(
        solver: &DefaultSolver<f64>,
        out: &mut [f64],
        sigma: &[f64; 2],
        limits: &Limits,
    ) -> SolveReport {
        let sol = &solver.solution;
        let reduced = sol.status == SolverStatus::AlmostSolved;
        let solved =
            (sol.status == SolverStatus::Solved || reduced) && sol.x.iter().all(|v| v.is_finite());
        if solved {
            for (j, (o, z)) in out.iter_mut().zip(&sol.x).enumerate() {
                let c = j % 2;
                *o = (z * sigma[c]).clamp(limits.min[c], limits.max[c]);
            }
        }
        SolveReport {
            solved,
            reduced,
            iterations: sol.iterations,
        }
    }

    /// The linearisation, the condensing and the cost: fills the Hessian and the gradient.
    #[allow(clippy::too_many_arguments)]
    fn build(
        &mut self,
        model: &NominalModel,
        x0: &State,
        previous: [f64; 2],
        guess: &[f64],
        reference: &ReferencePrediction,
        z0: f64,
        period: f64,
    ) {
        let n = self.horizon;
        let nc = self.moves;
        let nv = 2 * nc;
        let sigma = self.sigma;
        let w = self.weights;
        // Roll out the guess with the Jacobians.
        let mut x = *x0;
        for i in 0..n {
            let m = i.min(nc - 1);
            let (next, jac) =
                model.step_with_jacobian(&x, [guess[2 * m], guess[2 * m + 1]], period);
            self.states[i] = next;
            self.jacobians[i] = jac;
            x = next;
        }
        self.hessian.fill(0.0);
        self.gradient.fill(0.0);
        self.sens.fill(0.0);
        let heading = reference.has_course();
        for i in 0..n {
            // S_{i+1} = Φ_i S_i + Γ_i E_m, m = min(i, N_c − 1); S_i has nonzero columns
            // 0 .. 2 min(i, N_c) only.
            let jac = &self.jacobians[i];
            let used = 2 * i.min(nc);
            let m = i.min(nc - 1);
            // Φ_i S_i in place, column by column.
            for col in 0..used {
                let column: [f64; 6] = std::array::from_fn(|r| self.sens[r * nv + col]);
                for (r, jrow) in jac.iter().enumerate() {
                    let mut acc = 0.0;
                    for (l, &c) in column.iter().enumerate() {
                        acc += jrow[l] * c;
                    }
                    self.sens[r * nv + col] = acc;
                }
            }
            for (r, jrow) in jac.iter().enumerate() {
                if i < nc {
                    // A new move: its columns were zero.
                    self.sens[r * nv + 2 * m] = jrow[6];
                    self.sens[r * nv + 2 * m + 1] = jrow[7];
                } else {
                    // The last move, held: its input acts again.
                    self.sens[r * nv + 2 * m] += jrow[6];
                    self.sens[r * nv + 2 * m + 1] += jrow[7];
                }
            }
            let cols = 2 * m + 2;
            // The cost rows of x_{i+1}: the two residual rows J_i S, then the heading row,
            // each scaled by σ of its column.
            let s = &self.states[i];
            let (sn, cs) = s[2].sin_cos();
            let (pd, psi_d) = reference.at((i + 1) as f64 * period);
            let residual = [s[0] - z0 * cs - pd[0], s[1] - z0 * sn - pd[1]];
            let (rho, [d_psi, d_u, d_v]) = course_residual(s, psi_d, reference.speed());
            for col in 0..cols {
                let sc = sigma[col % 2];
                let (sx, sy, sp) = (self.sens[col], self.sens[nv + col], self.sens[2 * nv + col]);
                let (su, sv) = (self.sens[3 * nv + col], self.sens[4 * nv + col]);
                self.rows[col] = (sx + z0 * sn * sp) * sc;
                self.rows[nv + col] = (sy - z0 * cs * sp) * sc;
                self.rows[2 * nv + col] = (d_psi * sp + d_u * su + d_v * sv) * sc;
            }
            // The rows' values at the guess: G z̄.
            let dot = |row: &[f64]| -> f64 {
                row[..cols]
                    .iter()
                    .enumerate()
                    .map(|(j, g)| g * guess[j] / sigma[j % 2])
                    .sum()
            };
            let mut terms = [(0.0, 0.0); 3];
            for (k, &r) in residual.iter().enumerate() {
                let g_zbar = dot(&self.rows[k * nv..(k + 1) * nv]);
                // w ‖r̄ + G (z − z̄)‖²: Hessian 2w GᵀG, gradient 2w Gᵀ(r̄ − G z̄).
                terms[k] = (2.0 * w.q_p, 2.0 * w.q_p * (r - g_zbar));
            }
            if heading && w.q_psi > 0.0 {
                let g_zbar = dot(&self.rows[2 * nv..3 * nv]);
                // ½ q_ψ ‖ρ̄ + G (z − z̄)‖²: Hessian q_ψ GᵀG, gradient q_ψ Gᵀ(ρ̄ − G z̄).
                terms[2] = (w.q_psi, w.q_psi * (rho - g_zbar));
            }
            for (k, &(h, g)) in terms.iter().enumerate() {
                if h == 0.0 && g == 0.0 {
                    continue;
                }
                let row = &self.rows[k * nv..k * nv + cols];
                for (a, &ra) in row.iter().enumerate() {
                    self.gradient[a] += g * ra;
                    if ra == 0.0 {
                        continue;
                    }
                    let hr = h * ra;
                    let line = &mut self.hessian[a * nv..a * nv + cols];
                    for (b, &rb) in row.iter().enumerate().skip(a) {
                        line[b] += hr * rb;
                    }
                }
            }
        }
        // Input and rate weights, exact: 2 R σ² (the last move's counted for each period it
        // is held), and S on the differences between moves (τ_{−1} = previous).
        for i in 0..nc {
            let held = if i + 1 < nc { 1.0 } else { (n - nc + 1) as f64 };
            for c in 0..2 {
                let j = 2 * i + c;
                let s2 = sigma[c] * sigma[c];
                let rate = 2.0 * w.s[c] * s2;
                let twice = if i + 1 < nc { 2.0 } else { 1.0 };
                self.hessian[j * nv + j] += 2.0 * w.r[c] * s2 * held + twice * rate;
                if i > 0 {
                    let p = j - 2;
                    self.hessian[p * nv + j] -= rate;
                } else {
                    self.gradient[j] -= 2.0 * w.s[c] * sigma[c] * previous[c];
                }
            }
        }
    }

    /// The cost of CONTROL §3 of the moves `inputs` (`2 N_c`, the last held to the horizon)
    /// from `x0` on the (nonlinear) model, with
    /// `previous` held now: `Σ q_p ‖c_i‖² + ½ q_ψ ρ_i² + ‖τ_i‖²_R + ‖Δτ_i‖²_S`.
    #[allow(clippy::too_many_arguments)]
    pub fn cost(
        &self,
        model: &NominalModel,
        x0: &State,
        previous: [f64; 2],
        inputs: &[f64],
        reference: &ReferencePrediction,
        z0: f64,
        period: f64,
    ) -> f64 {
        let w = &self.weights;
        let mut x = *x0;
        let mut last = previous;
        let mut total = 0.0;
        for i in 0..self.horizon {
            let m = i.min(self.moves - 1);
            let tau = [inputs[2 * m], inputs[2 * m + 1]];
            x = model.step(&x, tau, period);
            let (sn, cs) = x[2].sin_cos();
            let (pd, psi_d) = reference.at((i + 1) as f64 * period);
            let (cx, cy) = (x[0] - z0 * cs - pd[0], x[1] - z0 * sn - pd[1]);
            total += w.q_p * (cx * cx + cy * cy);
            if reference.has_course() {
                total += 0.5 * w.q_psi * course_residual(&x, psi_d, reference.speed()).0.powi(2);
            }
            for c in 0..2 {
                let d = tau[c] - last[c];
                total += w.r[c] * tau[c] * tau[c] + w.s[c] * d * d;
            }
            last = tau;
        }
        total
    }
}

/// The course residual `ρ = (V / V_d) wrap(χ − ψ_d)` of state `s` (course `χ = ψ + atan2(v, u)`,
/// speed `V = |(u, v)|`) against course `psi_d` at speed `v_d > 0`, and its gradient
/// `(∂ρ/∂ψ, ∂ρ/∂u, ∂ρ/∂v)`. At rest `ρ = 0` and the gradient is the limit of a start along the
/// bow (`χ = ψ`).
pub fn course_residual(s: &State, psi_d: f64, v_d: f64) -> (f64, [f64; 3]) {
    let (u, v) = (s[3], s[4]);
    let speed = u.hypot(v);
    if speed <= REST_SPEED {
        let e = wrap(s[2] - psi_d);
        return (0.0, [0.0, e / v_d, 1.0 / v_d]);
    }
    let e = wrap(s[2] + v.atan2(u) - psi_d);
    let k = speed * v_d;
    (
        speed / v_d * e,
        [speed / v_d, (e * u - v) / k, (e * v + u) / k],
    )
}

/// An angle wrapped into `[−π, π)`: the course error the cost weighs.
pub fn wrap(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (angle + PI).rem_euclid(TAU) - PI
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{Circle, Reference};
    use crate::vessel::VesselParams;

    /// The course residual's gradient against central differences, ahead, astern (a course
    /// error near π, where `1 − cos` would be flat) and sideways.
    #[test]
    fn the_course_residual_gradient_matches_central_differences() {
        for s in [
            [0.0, 0.0, 0.3, 3.5, -0.4, 0.0],
            [0.0, 0.0, 3.0, -4.0, 0.2, 0.0],
            [0.0, 0.0, -1.0, 0.1, 2.0, 0.0],
        ] {
            let (psi_d, v_d) = (0.2, 4.0);
            let (rho, grad) = course_residual(&s, psi_d, v_d);
            for (g, i) in grad.iter().zip([2, 3, 4]) {
                let d = 1e-6;
                let (mut plus, mut minus) = (s, s);
                plus[i] += d;
                minus[i] -= d;
                let fd = (course_residual(&plus, psi_d, v_d).0
                    - course_residual(&minus, psi_d, v_d).0)
                    / (2.0 * d);
                // O(d²) truncation and 1e-16 / 1e-6 rounding: 1e-8 of the unit-size entries.
                assert!((fd - g).abs() < 1e-8, "state {s:?}, ∂ρ/∂x{i}: {g} vs {fd}");
            }
            // |ρ| = (V / V_d) |wrap(χ − ψ_d)|: astern (χ = 3.0 + atan2(0.2, −4) ≈ 6.09 ≡ −0.19)
            // the course is 0.39 rad off at 4.005 m/s, |ρ| ≈ 0.39.
            let course = s[2] + s[4].atan2(s[3]);
            let speed = s[3].hypot(s[4]);
            assert!((rho.abs() - speed / v_d * wrap(course - psi_d).abs()).abs() < 1e-15);
        }
        // A reversed course is not stationary: the slope in ψ is V / V_d there.
        let (_, grad) = course_residual(&[0.0, 0.0, 0.2 + 3.1, 4.0, 0.0, 0.0], 0.2, 4.0);
        assert!((grad[0] - 1.0).abs() < 1e-15);
    }

    const LIMITS: Limits = Limits {
        min: [-3e5, -5e6],
        max: [3e5, 5e6],
        step: [2e4, 5e5],
    };
    const WEIGHTS: Weights = Weights {
        q_p: 1.0,
        q_psi: 10.0,
        r: [1e-13, 1e-15],
        s: [1e-11, 1e-13],
    };

    /// The QP with `N_c` moves is the full QP (`N_c = N`) restricted to inputs held after the
    /// last move: `H_c = Tᵀ H T`, `g_c = Tᵀ g` with `T` the blocking matrix (period `i`'s input
    /// is move `min(i, N_c − 1)`), linearised along the same trajectory (`τ̄ = T τ̄_c`).
    #[test]
    fn move_blocking_restricts_the_full_qp() {
        let (n, nc) = (12, 4);
        let model = NominalModel {
            vessel: VesselParams::SUPPLY_VESSEL,
            disturbance: [1e3, -2e3, 5e4],
        };
        let x0 = [21.0, 188.0, -0.05, 1.2, 0.1, 0.004];
        let reference = ReferencePrediction::new(&Circle::PAPER.sample(3.0));
        let previous = [5e4, -4e5];
        let moves: Vec<f64> = (0..2 * nc)
            .map(|j| {
                if j % 2 == 0 {
                    6e4 + 1e4 * j as f64
                } else {
                    -3e5
                }
            })
            .collect();
        let block = |i: usize| i.min(nc - 1);
        let full_guess: Vec<f64> = (0..2 * n)
            .map(|j| moves[2 * block(j / 2) + j % 2])
            .collect();
        let mut full = Qp::new(n, n, LIMITS, WEIGHTS, 50);
        let mut blocked = Qp::new(n, nc, LIMITS, WEIGHTS, 50);
        full.build(&model, &x0, previous, &full_guess, &reference, 10.0, 0.1);
        blocked.build(&model, &x0, previous, &moves, &reference, 10.0, 0.1);
        let (nv, nvc) = (2 * n, 2 * nc);
        // The upper triangles hold the Hessians: symmetrise before projecting.
        let h = |q: &Qp, dim: usize, a: usize, b: usize| {
            let (r, c) = (a.min(b), a.max(b));
            q.hessian[r * dim + c]
        };
        for a in 0..nvc {
            let mut g = 0.0;
            for i in (0..nv).filter(|&i| 2 * block(i / 2) + i % 2 == a) {
                g += full.gradient[i];
            }
            // Sums of up to 9 terms of the full QP's entries: 1e-12 of their size.
            let scale = full.gradient.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(
                (blocked.gradient[a] - g).abs() <= 1e-12 * scale,
                "g[{a}]: {} vs {g}",
                blocked.gradient[a]
            );
            for b in a..nvc {
                let mut hp = 0.0;
                for i in (0..nv).filter(|&i| 2 * block(i / 2) + i % 2 == a) {
                    for j in (0..nv).filter(|&j| 2 * block(j / 2) + j % 2 == b) {
                        hp += h(&full, nv, i, j);
                    }
                }
                let scale = (0..nv).fold(0.0_f64, |m, i| m.max(h(&full, nv, i, i).abs()));
                assert!(
                    (h(&blocked, nvc, a, b) - hp).abs() <= 1e-11 * scale,
                    "H[{a}][{b}]: {} vs {hp}",
                    h(&blocked, nvc, a, b)
                );
            }
        }
        // And the nonlinear cost of a blocked plan is the full cost of its expansion.
        let c_full = full.cost(&model, &x0, previous, &full_guess, &reference, 10.0, 0.1);
        let c_blocked = blocked.cost(&model, &x0, previous, &moves, &reference, 10.0, 0.1);
        assert_eq!(c_full, c_blocked);
    }
}

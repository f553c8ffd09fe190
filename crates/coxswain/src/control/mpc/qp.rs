//! The MPC's quadratic program (CONTROL §3): the cost and the model linearised along a
//! trajectory, condensed onto the inputs, and solved by `clarabel`'s interior-point method.
//!
//! # The condensed QP
//!
//! The decision variables are the `N` inputs `τ_0 … τ_{N−1}` (the spec's `τ_1 … τ_N`: `τ_i`
//! is held over `[t + i T_s, t + (i+1) T_s)`), scaled by the limits, `z = τ / σ` with
//! `σ = (max(|τ_u,min|, τ_u,max), τ_r,max)`, interleaved `(z_u,0, z_r,0, z_u,1, …)`. Along the
//! linearisation trajectory `(x̄_i, τ̄_i)` (the model rolled out from the measured state under
//! `τ̄`), each step's Jacobian `(Φ_i, Γ_i)` gives the states' sensitivities
//! `S_{i+1} = Φ_i S_i + Γ_i E_i` (`S_0 = 0`: the measured state is fixed), so that
//! `x_{i+1} ≈ x̄_{i+1} + S_{i+1} (τ − τ̄)`. The cost terms, at each predicted state:
//!
//! - position, `q_p ‖c_i‖²` with `c_i = p_i − z0 (cos ψ_i, sin ψ_i) − p_d,i` (the point `z0`
//!   behind the vessel on its centre line, the task's target, SPEC §4): linearised,
//!   `c_i ≈ c̄_i + J_i S_i δτ` with `J_i = [[1, 0, z0 sin ψ̄], [0, 1, −z0 cos ψ̄]]`, exact in the
//!   quadratic (Gauss–Newton);
//! - heading, `q_ψ (1 − cos e_i)`, `e_i = ψ_i − ψ_d,i`: `1 − cos e = 2 sin²(e/2)` is a squared
//!   residual, whose Gauss–Newton model is `sin ē δψ + ½ cos²(ē/2) δψ²` (convex for every ē);
//! - input and rate, `‖τ_i‖²_R + ‖τ_i − τ_{i−1}‖²_S` with `τ_{−1}` the input held now: exact.
//!
//! Constraints, all linear in `z` and the same matrix every solve: the box
//! `τ_min ≤ τ_i ≤ τ_max`, and for a channel with a finite rate limit
//! `|τ_i − τ_{i−1}| ≤ ρ T_s` (the rows of `i = 0` take `τ_{−1}` in their right-hand side).
//! The QP is always feasible: holding `τ_{−1}` (within the box) satisfies every row.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
};

use super::model::{NominalModel, ReferencePrediction, State};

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
    sigma: [f64; 2],
    limits: Limits,
    weights: Weights,
    /// The predicted trajectory `x̄_1 … x̄_N` of the last linearisation.
    pub(super) states: Vec<State>,
    /// The Jacobians `(Φ_i | Γ_i)` of its steps.
    jacobians: Vec<[[f64; 8]; 6]>,
    /// The sensitivity `S_i` (6 rows of `2N`, row-major).
    sens: Vec<f64>,
    /// Three rows of `2N`: the cost rows of one predicted state.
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
    /// The solution `τ_0 … τ_{N−1}` (physical units, interleaved) of the last solve.
    pub(super) solution: Vec<f64>,
}

impl std::fmt::Debug for Qp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Qp")
            .field("horizon", &self.horizon)
            .field("limits", &self.limits)
            .field("weights", &self.weights)
            .finish_non_exhaustive()
    }
}

impl Qp {
    /// The workspace for horizon `horizon`, these limits and weights, and an iteration limit.
    pub fn new(horizon: usize, limits: Limits, weights: Weights, max_iterations: u32) -> Self {
        let nv = 2 * horizon;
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
                for i in 0..horizon {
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

    /// Builds the QP of the model linearised along `x0` rolled out under `guess` (`2N`
    /// inputs, physical units), with the input `previous` held now, then solves it; the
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
        let nv = 2 * self.horizon;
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
        let nv = 2 * self.horizon;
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
        let nv = 2 * n;
        let sigma = self.sigma;
        let w = self.weights;
        // Roll out the guess with the Jacobians.
        let mut x = *x0;
        for i in 0..n {
            let (next, jac) =
                model.step_with_jacobian(&x, [guess[2 * i], guess[2 * i + 1]], period);
            self.states[i] = next;
            self.jacobians[i] = jac;
            x = next;
        }
        self.hessian.fill(0.0);
        self.gradient.fill(0.0);
        self.sens.fill(0.0);
        let heading = reference.has_course();
        for i in 0..n {
            // S_{i+1} = Φ_i S_i + Γ_i E_i; S_i has nonzero columns 0 .. 2i only.
            let jac = &self.jacobians[i];
            let used = 2 * i;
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
                self.sens[r * nv + used] = jrow[6];
                self.sens[r * nv + used + 1] = jrow[7];
            }
            let cols = used + 2;
            // The cost rows of x_{i+1}: the two residual rows J_i S, then the heading row,
            // each scaled by σ of its column.
            let s = &self.states[i];
            let (sn, cs) = s[2].sin_cos();
            let (pd, psi_d) = reference.at((i + 1) as f64 * period);
            let residual = [s[0] - z0 * cs - pd[0], s[1] - z0 * sn - pd[1]];
            for col in 0..cols {
                let sc = sigma[col % 2];
                let (sx, sy, sp) = (self.sens[col], self.sens[nv + col], self.sens[2 * nv + col]);
                self.rows[col] = (sx + z0 * sn * sp) * sc;
                self.rows[nv + col] = (sy - z0 * cs * sp) * sc;
                self.rows[2 * nv + col] = sp * sc;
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
                let e = s[2] - psi_d;
                let curvature = (0.5 * e).cos().powi(2);
                let g_zbar = dot(&self.rows[2 * nv..3 * nv]);
                terms[2] = (
                    w.q_psi * curvature,
                    w.q_psi * (e.sin() - curvature * g_zbar),
                );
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
        // Input and rate weights, exact: 2 R σ², and S on the differences (τ_{−1} = previous).
        for i in 0..n {
            for c in 0..2 {
                let j = 2 * i + c;
                let s2 = sigma[c] * sigma[c];
                let rate = 2.0 * w.s[c] * s2;
                let twice = if i + 1 < n { 2.0 } else { 1.0 };
                self.hessian[j * nv + j] += 2.0 * w.r[c] * s2 + twice * rate;
                if i > 0 {
                    let p = j - 2;
                    self.hessian[p * nv + j] -= rate;
                } else {
                    self.gradient[j] -= 2.0 * w.s[c] * sigma[c] * previous[c];
                }
            }
        }
    }

    /// The cost of CONTROL §3 of the inputs `inputs` from `x0` on the (nonlinear) model, with
    /// `previous` held now: `Σ q_p ‖c_i‖² + q_ψ (1 − cos e_i) + ‖τ_i‖²_R + ‖Δτ_i‖²_S`.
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
            let tau = [inputs[2 * i], inputs[2 * i + 1]];
            x = model.step(&x, tau, period);
            let (sn, cs) = x[2].sin_cos();
            let (pd, psi_d) = reference.at((i + 1) as f64 * period);
            let (cx, cy) = (x[0] - z0 * cs - pd[0], x[1] - z0 * sn - pd[1]);
            total += w.q_p * (cx * cx + cy * cy);
            if reference.has_course() {
                total += w.q_psi * (1.0 - (x[2] - psi_d).cos());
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

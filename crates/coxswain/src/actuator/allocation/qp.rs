//! The constrained allocation of BOATS §3 (`qp`): over the thrusts `f` of fixed propellers and
//! tunnel thrusters,
//!
//! ```text
//! minimise   ‖W (B f − τ_c)‖² + ε ‖f‖² + ρ ‖f − f_prev‖²
//! subject to f_lo,i ≤ f_i ≤ f_hi,i
//! ```
//!
//! i.e. `½ fᵀ P f + qᵀ f` with `P = 2 (Bᵀ W² B + (ε + ρ) I)` and
//! `q = −2 (Bᵀ W² τ_c + ρ f_prev)`, and the bounds as `A f + s = b`, `s ≥ 0`, with
//! `A = [I; −I]`, `b = [f_hi; −f_lo]`, solved by clarabel's interior-point method. `P` and `A`
//! do not change between periods: the solver is made once, and each period updates `q` and
//! `b` in place (no presolve, so the rows stay what they are).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
};

/// The QP's workspace for one thruster configuration, sized once.
pub struct ThrustQp {
    /// The columns of `B`.
    columns: Vec<[f64; 3]>,
    /// `W²` per degree of freedom.
    weights_sq: [f64; 3],
    epsilon: f64,
    rho: f64,
    gradient: Vec<f64>,
    rhs: Vec<f64>,
    solver: DefaultSolver<f64>,
}

impl std::fmt::Debug for ThrustQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ThrustQp")
            .field("columns", &self.columns)
            .field("weights_sq", &self.weights_sq)
            .field("rho", &self.rho)
            .finish_non_exhaustive()
    }
}

impl Clone for ThrustQp {
    /// A fresh workspace for the same problem (the solver's state is not shared).
    fn clone(&self) -> Self {
        let w = self.weights_sq.map(f64::sqrt);
        Self::new(&self.columns, w, self.epsilon, self.rho)
    }
}

impl ThrustQp {
    /// The workspace for thrusters of columns `columns` (one per thruster), weights
    /// `W = diag(weights)`, thrust penalty `epsilon` and rate penalty `rho` (checked by
    /// [`crate::actuator::AllocationSpec::violations`]).
    pub fn new(columns: &[[f64; 3]], weights: [f64; 3], epsilon: f64, rho: f64) -> Self {
        let m = columns.len();
        let weights_sq = weights.map(|w| w * w);
        // P's upper triangle, column by column.
        let (mut colptr, mut rowval, mut values) = (vec![0], Vec::new(), Vec::new());
        for j in 0..m {
            for i in 0..=j {
                let mut v: f64 = (0..3)
                    .map(|d| columns[i][d] * weights_sq[d] * columns[j][d])
                    .sum();
                if i == j {
                    v += epsilon + rho;
                }
                rowval.push(i);
                values.push(2.0 * v);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(m, m, colptr, rowval, values);
        let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
        for j in 0..m {
            ri.extend([j, m + j]);
            ci.extend([j, j]);
            vi.extend([1.0, -1.0]);
        }
        let a = CscMatrix::new_from_triplets(2 * m, m, ri, ci, vi);
        let gradient = vec![0.0; m];
        let rhs = vec![1.0; 2 * m];
        let settings = DefaultSettings::<f64> {
            verbose: false,
            presolve_enable: false,
            max_iter: 100,
            ..DefaultSettings::default()
        };
        let cones = [NonnegativeConeT(2 * m)];
        let solver = DefaultSolver::new(&p, &gradient, &a, &rhs, &cones, settings);
        Self {
            columns: columns.to_vec(),
            weights_sq,
            epsilon,
            rho,
            gradient,
            rhs,
            solver,
        }
    }

    /// The number of thrusters.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there is no thruster (never, for a checked set).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// Solves for `τ_c = tau` with the previous thrusts `f_prev` and the bounds `lo ≤ f ≤ hi`
    /// into `out`; `false` (and `out` untouched) when the solver found no solution.
    pub fn solve(
        &mut self,
        tau: [f64; 3],
        f_prev: &[f64],
        lo: &[f64],
        hi: &[f64],
        out: &mut [f64],
    ) -> bool {
        let m = self.columns.len();
        for j in 0..m {
            let c = &self.columns[j];
            let btw: f64 = (0..3).map(|d| c[d] * self.weights_sq[d] * tau[d]).sum();
            self.gradient[j] = -2.0 * (btw + self.rho * f_prev[j]);
            self.rhs[j] = hi[j];
            self.rhs[m + j] = -lo[j];
        }
        let updated = self
            .solver
            .update_q(&self.gradient)
            .and_then(|()| self.solver.update_b(&self.rhs));
        if updated.is_err() {
            return false;
        }
        self.solver.solve();
        let sol = &self.solver.solution;
        let solved = matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) && sol.x.iter().all(|v| v.is_finite());
        if solved {
            for j in 0..m {
                out[j] = sol.x[j].clamp(lo[j], hi[j]);
            }
        }
        solved
    }
}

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
//!
//! The interior-point solution is then polished: the bounds it finds active are taken as
//! equalities, the free thrusts solved for exactly from `P`'s rows, and the result kept when
//! it satisfies the optimality conditions (inside its bounds, every active bound's multiplier
//! of the right sign); otherwise the interior point, clamped to the bounds, stands. A yaw
//! weight far above the surge weight makes the cost nearly flat along surge, where the
//! solver's relative tolerance alone leaves the thrusts a few newtons off.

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
    /// `H = Bᵀ W² B + (ε + ρ) I`, row-major.
    hessian: Vec<f64>,
    /// The polish's work: a copy of `H`'s free block, its right-hand side, the bound state
    /// of each thrust (−1 lower, 0 free, 1 upper) and the candidate.
    work: Vec<f64>,
    work_rhs: Vec<f64>,
    active: Vec<i8>,
    candidate: Vec<f64>,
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
        let mut hessian = vec![0.0; m * m];
        for i in 0..m {
            for j in 0..m {
                hessian[i * m + j] = (0..3)
                    .map(|d| columns[i][d] * weights_sq[d] * columns[j][d])
                    .sum::<f64>()
                    + if i == j { epsilon + rho } else { 0.0 };
            }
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
            hessian,
            work: vec![0.0; m * m],
            work_rhs: vec![0.0; m],
            active: vec![0; m],
            candidate: vec![0.0; m],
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
            self.polish(lo, hi, out);
        }
        solved
    }

    /// The exact solution on the active set of `f` (see the module's text), into `f` when it
    /// is optimal: from the bounds the interior point nearly touches, a few steps of the
    /// primal active-set method (a free thrust past a bound is fixed at it, an active bound
    /// whose multiplier has the wrong sign is freed) until the optimality conditions hold.
    fn polish(&mut self, lo: &[f64], hi: &[f64], f: &mut [f64]) {
        let m = self.columns.len();
        for i in 0..m {
            let tol = 1e-4 * (hi[i] - lo[i]).abs().max(1e-9);
            self.active[i] = if f[i] <= lo[i] + tol {
                -1
            } else if f[i] >= hi[i] - tol {
                1
            } else {
                0
            };
        }
        for _ in 0..(2 * m + 2) {
            if !self.solve_on_active_set(lo, hi) {
                return;
            }
            // The first violation, if any: a free thrust past a bound, or an active bound
            // pushing the wrong way.
            let mut changed = false;
            for i in 0..m {
                let c = self.candidate[i];
                if self.active[i] == 0 && c < lo[i] {
                    self.active[i] = -1;
                    changed = true;
                } else if self.active[i] == 0 && c > hi[i] {
                    self.active[i] = 1;
                    changed = true;
                }
            }
            if !changed {
                for i in 0..m {
                    let grad = self.gradient_at_candidate(i);
                    let scale = 1e-9 * self.gradient_scale(i);
                    let wrong = match self.active[i] {
                        -1 => grad < -scale,
                        1 => grad > scale,
                        _ => false,
                    };
                    if wrong {
                        self.active[i] = 0;
                        changed = true;
                        break;
                    }
                }
            }
            if !changed {
                f.copy_from_slice(&self.candidate);
                return;
            }
        }
    }

    /// `(H f + g)_i` at the candidate (`g = q / 2`).
    fn gradient_at_candidate(&self, i: usize) -> f64 {
        let m = self.columns.len();
        (0..m)
            .map(|j| self.hessian[i * m + j] * self.candidate[j])
            .sum::<f64>()
            + 0.5 * self.gradient[i]
    }

    /// The size of the terms of `(H f + g)_i`, for its tolerance.
    fn gradient_scale(&self, i: usize) -> f64 {
        let m = self.columns.len();
        (0..m)
            .map(|j| (self.hessian[i * m + j] * self.candidate[j]).abs())
            .sum::<f64>()
            + (0.5 * self.gradient[i]).abs()
            + f64::MIN_POSITIVE
    }

    /// The candidate with the active thrusts at their bounds and the free ones solving
    /// `H_ff f_f = −(g_f + H_fa f_a)` (Gaussian elimination with partial pivoting, in place);
    /// `false` when the free block is singular.
    fn solve_on_active_set(&mut self, lo: &[f64], hi: &[f64]) -> bool {
        let m = self.columns.len();
        let h = &self.hessian;
        for i in 0..m {
            self.candidate[i] = match self.active[i] {
                -1 => lo[i],
                1 => hi[i],
                _ => 0.0,
            };
        }
        for i in 0..m {
            self.work_rhs[i] = -0.5 * self.gradient[i];
            for j in 0..m {
                self.work[i * m + j] = h[i * m + j];
                if self.active[j] != 0 {
                    self.work_rhs[i] -= h[i * m + j] * self.candidate[j];
                }
            }
        }
        for col in 0..m {
            if self.active[col] != 0 {
                continue;
            }
            let mut pivot = col;
            for row in col..m {
                if self.active[row] == 0
                    && self.work[row * m + col].abs() > self.work[pivot * m + col].abs()
                {
                    pivot = row;
                }
            }
            if self.work[pivot * m + col] == 0.0 {
                return false;
            }
            if pivot != col {
                for k in 0..m {
                    self.work.swap(col * m + k, pivot * m + k);
                }
                self.work_rhs.swap(col, pivot);
            }
            for row in 0..m {
                if row != col && self.active[row] == 0 {
                    let factor = self.work[row * m + col] / self.work[col * m + col];
                    for k in 0..m {
                        self.work[row * m + k] -= factor * self.work[col * m + k];
                    }
                    self.work_rhs[row] -= factor * self.work_rhs[col];
                }
            }
        }
        for i in 0..m {
            if self.active[i] == 0 {
                self.candidate[i] = self.work_rhs[i] / self.work[i * m + i];
            }
        }
        self.candidate.iter().all(|c| c.is_finite())
    }
}

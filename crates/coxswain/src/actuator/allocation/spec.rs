//! The `[allocation]` data of BOATS §3 and their rules.

use crate::params::Violation;

/// Which allocator turns `τ_c` into the thrusters' commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllocationKind {
    /// MSS's: `f = B⁺ τ_c`, `n_c = sign(f) √|f / k_pos|`, clipped.
    PseudoInverse,
    /// The constrained least-squares allocation on clarabel.
    Qp,
}

impl AllocationKind {
    /// The name in files.
    pub fn name(&self) -> &'static str {
        match self {
            Self::PseudoInverse => "pseudo-inverse",
            Self::Qp => "qp",
        }
    }

    /// Every kind, in documentation order.
    pub const ALL: [Self; 2] = [Self::PseudoInverse, Self::Qp];
}

/// The allocation's data, unchecked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocationSpec {
    /// The allocator.
    pub kind: AllocationKind,
    /// The QP's priority weights `W = diag(w_X, w_Y, w_N)` (per N, N, N·m).
    pub weights: [f64; 3],
    /// The QP's thrust penalty `ε` (per N²).
    pub epsilon: f64,
    /// The QP's rate penalty `ρ` on `f − f_prev` (per N²).
    pub rho: f64,
}

impl AllocationSpec {
    /// The default weights: yaw a hundred times above surge and sway (a newton-metre of yaw
    /// missed costs 10⁴ times a newton of surge), so that a saturated allocation gives up
    /// speed, not heading.
    pub const DEFAULT_WEIGHTS: [f64; 3] = [1.0, 1.0, 100.0];

    /// MSS's pseudo-inverse.
    pub const PSEUDO_INVERSE: Self = Self {
        kind: AllocationKind::PseudoInverse,
        weights: Self::DEFAULT_WEIGHTS,
        epsilon: 1e-6,
        rho: 0.0,
    };

    /// The QP with the default weights, `ε = 10⁻⁶`, no rate term.
    pub const QP: Self = Self {
        kind: AllocationKind::Qp,
        ..Self::PSEUDO_INVERSE
    };

    /// Every rule the data break: the weights finite and ≥ 0 with one of them > 0, `ε` > 0
    /// (it makes the QP strictly convex), `ρ` finite and ≥ 0.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (field, w) in ["w_X", "w_Y", "w_N"].into_iter().zip(self.weights) {
            if !(w.is_finite() && w >= 0.0) {
                out.push(Violation::new(field, w, "must be finite and >= 0"));
            }
        }
        if self.weights.iter().all(|w| *w == 0.0) {
            out.push(Violation::new(
                "w_N",
                0.0,
                "one of w_X, w_Y, w_N must be > 0",
            ));
        }
        if !(self.epsilon > 0.0 && self.epsilon.is_finite()) {
            out.push(Violation::new(
                "epsilon",
                self.epsilon,
                "must be finite and > 0",
            ));
        }
        if !(self.rho >= 0.0 && self.rho.is_finite()) {
            out.push(Violation::new("rho", self.rho, "must be finite and >= 0"));
        }
        out
    }
}

impl Default for AllocationSpec {
    /// MSS's pseudo-inverse.
    fn default() -> Self {
        Self::PSEUDO_INVERSE
    }
}

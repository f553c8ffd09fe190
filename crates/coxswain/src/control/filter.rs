//! The first-order differentiating filter that supplies `α̇_u`, `α̇_r` (SPEC §9).
//!
//! The paper needs `α̇` in (18) and (33) but does not say how to obtain it. The reference
//! configuration uses a filter state `a` with time constant `T_f`:
//! `a(0) = α(0)`, `α̇ ≈ (α − a) / T_f`, `a_{k+1} = a_k + h (α_k − a_k) / T_f` (forward Euler).
//! The division is a multiplication by `1 / T_f`, formed once.

/// A first-order differentiating filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeFilter {
    /// `1 / T_f`.
    inverse_time_constant: f64,
    state: f64,
}

impl DerivativeFilter {
    /// A filter with time constant `T_f` whose state is set to `initial` (so that the first
    /// derivative estimate is zero when `initial = α(0)`).
    pub fn new(time_constant: f64, initial: f64) -> Self {
        Self {
            inverse_time_constant: 1.0 / time_constant,
            state: initial,
        }
    }

    /// The filter state `a`.
    pub fn state(&self) -> f64 {
        self.state
    }

    /// `α̇ ≈ (α − a) / T_f` at the current step.
    pub fn rate(&self, alpha: f64) -> f64 {
        (alpha - self.state) * self.inverse_time_constant
    }

    /// `a_{k+1} = a_k + h (α_k − a_k) / T_f`.
    pub fn advance(&mut self, alpha: f64, step: f64) {
        self.state += step * self.rate(alpha);
    }
}

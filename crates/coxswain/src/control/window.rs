//! The recorded-data window of (21), (22), (36), (37) (SPEC §8–9).
//!
//! The window keeps the last `M + 1` samples (`M = round(τ_d / h)` intervals, the current sample
//! included) in a fixed-size ring buffer allocated once. The trapezoid integrals over the window
//! are kept as running sums, so one step costs O(N) in the number of basis nodes and O(1) in the
//! window length: `∫ ≈ h (Σ s_i − (s_oldest + s_newest) / 2)`. The sums are recomputed from the
//! buffer every [`RESUM_PERIOD`] pushes so that rounding cannot drift.
//!
//! Before `M` intervals exist the integrals run over the samples that do; with one sample
//! (step 0) every integral is zero.

/// How many pushes separate two exact re-summations of the running sums.
pub const RESUM_PERIOD: usize = 1024;

/// The scalar part of one recorded sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindowSample {
    /// The integrand of (22): `Ŵ_uᵀΦ + d̂_u + k_u1 S_ιu(u_e) + k_u2 u_e`.
    pub integrand_u: f64,
    /// The integrand of (37): `Ŵ_rᵀΦ + d̂_r + k_r1 S_ιr(r_e) + k_r2 r_e`.
    pub integrand_r: f64,
    /// `u_e` at the sample's instant.
    pub u_e: f64,
    /// `r_e` at the sample's instant.
    pub r_e: f64,
}

/// The scalar window integrals at the current step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindowIntegrals {
    /// Trapezoid integral of [`WindowSample::integrand_u`] over the window.
    pub integrand_u: f64,
    /// Trapezoid integral of [`WindowSample::integrand_r`] over the window.
    pub integrand_r: f64,
    /// `u_e` of the oldest sample in the window (`u_e(t − τ_d)` once the window is full).
    pub oldest_u_e: f64,
    /// `r_e` of the oldest sample in the window.
    pub oldest_r_e: f64,
}

/// A fixed-size ring buffer of recorded samples with running trapezoid sums.
#[derive(Debug, Clone)]
pub struct RecordedWindow {
    capacity: usize,
    nodes: usize,
    phi: Vec<f64>,
    scalars: Vec<WindowSample>,
    newest: usize,
    len: usize,
    phi_sum: Vec<f64>,
    integrand_sum: [f64; 2],
    pushes_since_resum: usize,
}

impl RecordedWindow {
    /// A window of `intervals` (`M ≥ 1`) intervals over a basis of `nodes` nodes.
    pub fn new(intervals: usize, nodes: usize) -> Self {
        let capacity = intervals.max(1) + 1;
        Self {
            capacity,
            nodes,
            phi: vec![0.0; capacity * nodes],
            scalars: vec![WindowSample::default(); capacity],
            newest: capacity - 1,
            len: 0,
            phi_sum: vec![0.0; nodes],
            integrand_sum: [0.0; 2],
            pushes_since_resum: 0,
        }
    }

    /// Number of intervals `M` the full window spans.
    pub fn intervals(&self) -> usize {
        self.capacity - 1
    }

    /// Number of samples held (at most `M + 1`).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no sample has been recorded.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn oldest(&self) -> usize {
        (self.newest + self.capacity + 1 - self.len) % self.capacity
    }

    fn phi_at(&self, slot: usize) -> &[f64] {
        &self.phi[slot * self.nodes..(slot + 1) * self.nodes]
    }

    /// Records the sample of the current step: the basis `phi` (length N) and its scalars.
    /// Allocates nothing.
    pub fn push(&mut self, phi: &[f64], sample: WindowSample) {
        debug_assert_eq!(phi.len(), self.nodes);
        let slot = (self.newest + 1) % self.capacity;
        if self.len == self.capacity {
            // The slot holds the oldest sample: take it out of the sums.
            let old = self.scalars[slot];
            self.integrand_sum[0] -= old.integrand_u;
            self.integrand_sum[1] -= old.integrand_r;
            let range = slot * self.nodes..(slot + 1) * self.nodes;
            for (s, o) in self.phi_sum.iter_mut().zip(&self.phi[range]) {
                *s -= o;
            }
        } else {
            self.len += 1;
        }
        self.newest = slot;
        self.scalars[slot] = sample;
        self.phi[slot * self.nodes..(slot + 1) * self.nodes].copy_from_slice(phi);
        self.integrand_sum[0] += sample.integrand_u;
        self.integrand_sum[1] += sample.integrand_r;
        for (s, n) in self.phi_sum.iter_mut().zip(phi) {
            *s += n;
        }
        self.pushes_since_resum += 1;
        if self.pushes_since_resum >= RESUM_PERIOD {
            self.resum();
        }
    }

    /// Recomputes the running sums exactly from the buffer (in order, oldest first).
    pub fn resum(&mut self) {
        self.pushes_since_resum = 0;
        self.phi_sum.fill(0.0);
        self.integrand_sum = [0.0; 2];
        let oldest = self.oldest();
        for i in 0..self.len {
            let slot = (oldest + i) % self.capacity;
            let sample = self.scalars[slot];
            self.integrand_sum[0] += sample.integrand_u;
            self.integrand_sum[1] += sample.integrand_r;
            let range = slot * self.nodes..(slot + 1) * self.nodes;
            for (s, v) in self.phi_sum.iter_mut().zip(&self.phi[range]) {
                *s += v;
            }
        }
    }

    /// The window integrals for sample spacing `step`: writes `p = ∫ Φ dτ` (21) into `p`
    /// (length N) and returns the scalar integrals and the oldest velocity errors.
    /// Zero integrals while fewer than two samples exist.
    pub fn integrals(&self, step: f64, p: &mut [f64]) -> WindowIntegrals {
        debug_assert_eq!(p.len(), self.nodes);
        if self.len < 2 {
            p.fill(0.0);
            let s = self.scalars[self.newest];
            return WindowIntegrals {
                integrand_u: 0.0,
                integrand_r: 0.0,
                oldest_u_e: s.u_e,
                oldest_r_e: s.r_e,
            };
        }
        let (oldest, newest) = (self.oldest(), self.newest);
        let phi_old = self.phi_at(oldest);
        let phi_new = self.phi_at(newest);
        for (((p, s), o), n) in p.iter_mut().zip(&self.phi_sum).zip(phi_old).zip(phi_new) {
            *p = step * (s - 0.5 * (o + n));
        }
        let (so, sn) = (self.scalars[oldest], self.scalars[newest]);
        WindowIntegrals {
            integrand_u: step * (self.integrand_sum[0] - 0.5 * (so.integrand_u + sn.integrand_u)),
            integrand_r: step * (self.integrand_sum[1] - 0.5 * (so.integrand_r + sn.integrand_r)),
            oldest_u_e: so.u_e,
            oldest_r_e: so.r_e,
        }
    }
}

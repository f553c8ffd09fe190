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
        // (newest + capacity + 1 − len) mod capacity, without a division.
        let mut i = self.newest + 1 + (self.capacity - self.len);
        while i >= self.capacity {
            i -= self.capacity;
        }
        i
    }

    /// The slot after `slot` in the ring.
    fn next_slot(&self, slot: usize) -> usize {
        if slot + 1 == self.capacity {
            0
        } else {
            slot + 1
        }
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
        self.resum_basis();
        self.resum_scalars();
    }

    /// The first half of a split push, for callers whose sample depends on `p`: records the
    /// basis `phi` (length N) of the current step and writes `p = ∫ Φ dτ` (21) over the window
    /// that includes it. [`PendingScalars::push_scalars`] then records the sample's scalars and
    /// returns the scalar integrals. The two halves give, to the last bit, what
    /// [`RecordedWindow::push`] followed by [`RecordedWindow::integrals`] gives, in one pass over
    /// the nodes once the window is full. Allocates nothing.
    ///
    /// Until the scalars are pushed the new slot holds zero scalars (so dropping the
    /// [`PendingScalars`] leaves a consistent window that recorded a zero sample).
    pub fn push_basis(&mut self, phi: &[f64], step: f64, p: &mut [f64]) -> PendingScalars<'_> {
        debug_assert_eq!(phi.len(), self.nodes);
        debug_assert_eq!(p.len(), self.nodes);
        let n = self.nodes;
        let slot = self.next_slot(self.newest);
        let full = self.len == self.capacity;
        if full {
            let old = self.scalars[slot];
            self.integrand_sum[0] -= old.integrand_u;
            self.integrand_sum[1] -= old.integrand_r;
        } else {
            self.len += 1;
        }
        self.newest = slot;
        self.scalars[slot] = WindowSample::default();
        self.pushes_since_resum += 1;
        let resum_due = self.pushes_since_resum >= RESUM_PERIOD;
        if full && !resum_due {
            // The hot path: the new sample replaces the oldest in `slot`, and the oldest after
            // the push is in the slot that follows (capacity ≥ 2). Per node, the operations and
            // their order are those of `push` then `integrals`.
            let oldest = self.next_slot(slot);
            let (new_row, old_row) = if slot < oldest {
                let (lo, hi) = self.phi.split_at_mut(oldest * n);
                (&mut lo[slot * n..(slot + 1) * n], &hi[..n])
            } else {
                let (lo, hi) = self.phi.split_at_mut(slot * n);
                (&mut hi[..n], &lo[oldest * n..(oldest + 1) * n])
            };
            for ((((p, s), row), o), &v) in p
                .iter_mut()
                .zip(&mut self.phi_sum)
                .zip(new_row)
                .zip(old_row)
                .zip(phi)
            {
                *s -= *row;
                *s += v;
                *row = v;
                *p = step * (*s - 0.5 * (o + v));
            }
        } else {
            let row = slot * n..(slot + 1) * n;
            if full {
                for (s, o) in self.phi_sum.iter_mut().zip(&self.phi[row.clone()]) {
                    *s -= o;
                }
            }
            self.phi[row].copy_from_slice(phi);
            for (s, v) in self.phi_sum.iter_mut().zip(phi) {
                *s += v;
            }
            if resum_due {
                self.resum_basis();
            }
            self.basis_integral(step, p);
        }
        PendingScalars {
            window: self,
            resum_due,
            step,
        }
    }

    /// [`RecordedWindow::push_basis`] for a basis of `N` nodes known at compile time (the
    /// reference grid's 45): the same values to the last bit, but the common push (the window
    /// full, no re-summation due) runs as one loop of fixed length over separate rows, which
    /// the compiler unrolls and vectorises. Other pushes, and a window of another number of
    /// nodes, take [`RecordedWindow::push_basis`]. Allocates nothing.
    #[inline(always)]
    pub fn push_basis_fixed<const N: usize>(
        &mut self,
        phi: &[f64; N],
        step: f64,
        p: &mut [f64; N],
    ) -> PendingScalars<'_> {
        if self.nodes != N
            || self.len != self.capacity
            || self.pushes_since_resum + 1 >= RESUM_PERIOD
        {
            return self.push_basis(phi, step, p);
        }
        let slot = self.next_slot(self.newest);
        let old = self.scalars[slot];
        self.integrand_sum[0] -= old.integrand_u;
        self.integrand_sum[1] -= old.integrand_r;
        self.newest = slot;
        self.scalars[slot] = WindowSample::default();
        self.pushes_since_resum += 1;
        // As in `push_basis`: the new sample replaces the oldest in `slot`, and the oldest
        // after the push is in the slot that follows (capacity ≥ 2).
        let oldest = self.next_slot(slot);
        let (new_row, old_row) = if slot < oldest {
            let (lo, hi) = self.phi.split_at_mut(oldest * N);
            (&mut lo[slot * N..(slot + 1) * N], &hi[..N])
        } else {
            let (lo, hi) = self.phi.split_at_mut(slot * N);
            (&mut hi[..N], &lo[oldest * N..(oldest + 1) * N])
        };
        replace_rows(
            (&mut self.phi_sum[..]).try_into().expect("N nodes"),
            new_row.try_into().expect("N nodes"),
            old_row.try_into().expect("N nodes"),
            phi,
            step,
            p,
        );
        PendingScalars {
            window: self,
            resum_due: false,
            step,
        }
    }

    /// `p = ∫ Φ dτ` (21) from the running sums; zero with fewer than two samples.
    fn basis_integral(&self, step: f64, p: &mut [f64]) {
        if self.len < 2 {
            p.fill(0.0);
            return;
        }
        let (oldest, newest) = (self.oldest(), self.newest);
        let phi_old = self.phi_at(oldest);
        let phi_new = self.phi_at(newest);
        for (((p, s), o), n) in p.iter_mut().zip(&self.phi_sum).zip(phi_old).zip(phi_new) {
            *p = step * (s - 0.5 * (o + n));
        }
    }

    /// The scalar integrals from the running sums, as [`RecordedWindow::integrals`] returns
    /// them.
    fn scalar_integrals(&self, step: f64) -> WindowIntegrals {
        if self.len < 2 {
            let s = self.scalars[self.newest];
            return WindowIntegrals {
                integrand_u: 0.0,
                integrand_r: 0.0,
                oldest_u_e: s.u_e,
                oldest_r_e: s.r_e,
            };
        }
        let (oldest, newest) = (self.oldest(), self.newest);
        let (so, sn) = (self.scalars[oldest], self.scalars[newest]);
        WindowIntegrals {
            integrand_u: step * (self.integrand_sum[0] - 0.5 * (so.integrand_u + sn.integrand_u)),
            integrand_r: step * (self.integrand_sum[1] - 0.5 * (so.integrand_r + sn.integrand_r)),
            oldest_u_e: so.u_e,
            oldest_r_e: so.r_e,
        }
    }

    /// Recomputes the running basis sums exactly from the buffer (in order, oldest first).
    fn resum_basis(&mut self) {
        self.phi_sum.fill(0.0);
        let oldest = self.oldest();
        for i in 0..self.len {
            let slot = (oldest + i) % self.capacity;
            let range = slot * self.nodes..(slot + 1) * self.nodes;
            for (s, v) in self.phi_sum.iter_mut().zip(&self.phi[range]) {
                *s += v;
            }
        }
    }

    /// Recomputes the running scalar sums exactly from the buffer (in order, oldest first).
    fn resum_scalars(&mut self) {
        self.integrand_sum = [0.0; 2];
        let oldest = self.oldest();
        for i in 0..self.len {
            let sample = self.scalars[(oldest + i) % self.capacity];
            self.integrand_sum[0] += sample.integrand_u;
            self.integrand_sum[1] += sample.integrand_r;
        }
    }

    /// The window integrals for sample spacing `step`: writes `p = ∫ Φ dτ` (21) into `p`
    /// (length N) and returns the scalar integrals and the oldest velocity errors.
    /// Zero integrals while fewer than two samples exist.
    pub fn integrals(&self, step: f64, p: &mut [f64]) -> WindowIntegrals {
        debug_assert_eq!(p.len(), self.nodes);
        self.basis_integral(step, p);
        self.scalar_integrals(step)
    }
}

/// The per-node work of a common push of `N` nodes: per node, the running sum loses the
/// replaced (oldest) value and gains the new one, the row takes the new value, and
/// `p = h (Σ − (Φ_oldest + Φ_new) / 2)` (21), in the order of [`RecordedWindow::push_basis`].
/// Separate arguments of a function of its own, so the compiler knows the rows do not overlap
/// and vectorises the loop without checking (inlined, the arguments' no-alias facts are kept;
/// inlined always, so that it is compiled into `Simulation::run`'s AVX2 copy, `isa.rs`).
#[inline(always)]
fn replace_rows<const N: usize>(
    sum: &mut [f64; N],
    new_row: &mut [f64; N],
    old_row: &[f64; N],
    phi: &[f64; N],
    step: f64,
    p: &mut [f64; N],
) {
    for ((((p, s), row), &o), &v) in p.iter_mut().zip(sum).zip(new_row).zip(old_row).zip(phi) {
        *s -= *row;
        *s += v;
        *row = v;
        *p = step * (*s - 0.5 * (o + v));
    }
}

/// The second half of [`RecordedWindow::push_basis`]: the basis of the current step is
/// recorded and `p` written; the sample's scalars remain to be pushed.
#[derive(Debug)]
#[must_use = "push the sample's scalars with `push_scalars`"]
pub struct PendingScalars<'a> {
    window: &'a mut RecordedWindow,
    resum_due: bool,
    step: f64,
}

impl PendingScalars<'_> {
    /// Records the scalars of the current step's sample and returns the scalar window
    /// integrals, as [`RecordedWindow::integrals`] would.
    #[inline(always)]
    pub fn push_scalars(self, sample: WindowSample) -> WindowIntegrals {
        let w = self.window;
        w.scalars[w.newest] = sample;
        w.integrand_sum[0] += sample.integrand_u;
        w.integrand_sum[1] += sample.integrand_r;
        if self.resum_due {
            w.pushes_since_resum = 0;
            w.resum_scalars();
        }
        w.scalar_integrals(self.step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic, irregular sample sequence for `nodes` nodes.
    fn sample(k: usize, nodes: usize) -> (Vec<f64>, WindowSample) {
        let x = k as f64;
        let phi = (0..nodes)
            .map(|i| (0.37 * x + 1.3 * i as f64).sin().abs() * 0.9 + 1e-3 * i as f64)
            .collect();
        let scalars = WindowSample {
            integrand_u: 1e4 * (0.11 * x).sin() + 3e3,
            integrand_r: -2e6 * (0.07 * x).cos(),
            u_e: (0.5 * x).sin(),
            r_e: 1e-3 * (0.3 * x).cos(),
        };
        (phi, scalars)
    }

    /// The split push gives the bits of `push` then `integrals`, while the window fills, runs
    /// full and passes re-summations.
    #[test]
    fn split_push_matches_push_then_integrals_bit_for_bit() {
        for (intervals, nodes) in [(1, 3), (2, 45), (5, 45), (16, 7)] {
            let mut reference = RecordedWindow::new(intervals, nodes);
            let mut split = RecordedWindow::new(intervals, nodes);
            let (mut p_ref, mut p_split) = (vec![0.0; nodes], vec![0.0; nodes]);
            for k in 0..3 * RESUM_PERIOD + 7 {
                let (phi, scalars) = sample(k, nodes);
                reference.push(&phi, scalars);
                let want = reference.integrals(0.01, &mut p_ref);
                let got = split
                    .push_basis(&phi, 0.01, &mut p_split)
                    .push_scalars(scalars);
                assert_eq!(got, want, "M = {intervals}, k = {k}");
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&p_split), bits(&p_ref), "M = {intervals}, k = {k}");
                assert_eq!(split.len(), reference.len());
            }
        }
    }

    /// The fixed-size push gives the bits of `push_basis` while the window fills, runs full
    /// and passes re-summations.
    #[test]
    fn fixed_push_matches_push_basis_bit_for_bit() {
        fn run<const N: usize>(intervals: usize) {
            let mut generic = RecordedWindow::new(intervals, N);
            let mut fixed = RecordedWindow::new(intervals, N);
            let (mut p_generic, mut p_fixed) = (vec![0.0; N], [0.0; N]);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for k in 0..3 * RESUM_PERIOD + 7 {
                let (phi, scalars) = sample(k, N);
                let want = generic
                    .push_basis(&phi, 0.01, &mut p_generic)
                    .push_scalars(scalars);
                let phi: &[f64; N] = phi[..].try_into().expect("N nodes");
                let got = fixed
                    .push_basis_fixed(phi, 0.01, &mut p_fixed)
                    .push_scalars(scalars);
                assert_eq!(got, want, "M = {intervals}, k = {k}");
                assert_eq!(bits(&p_fixed), bits(&p_generic), "M = {intervals}, k = {k}");
                assert_eq!(bits(&fixed.phi_sum), bits(&generic.phi_sum), "k = {k}");
                assert_eq!(bits(&fixed.phi), bits(&generic.phi), "k = {k}");
            }
        }
        run::<45>(5);
        run::<3>(1);
        run::<7>(16);
    }

    /// Dropping the pending scalars records a zero sample and leaves the sums consistent.
    #[test]
    fn dropped_pending_scalars_leave_a_zero_sample() {
        let nodes = 4;
        let mut window = RecordedWindow::new(3, nodes);
        let mut p = vec![0.0; nodes];
        for k in 0..10 {
            let (phi, scalars) = sample(k, nodes);
            window.push(&phi, scalars);
        }
        let (phi, _) = sample(10, nodes);
        let _ = window.push_basis(&phi, 0.01, &mut p);
        let after_drop = window.integrals(0.01, &mut p);
        let mut exact = window.clone();
        exact.resum();
        let resummed = exact.integrals(0.01, &mut p);
        // Running and fresh sums differ by rounding only.
        for (a, b) in [
            (after_drop.integrand_u, resummed.integrand_u),
            (after_drop.integrand_r, resummed.integrand_r),
        ] {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
        }
        assert_eq!(window.scalars[window.newest], WindowSample::default());
    }
}

//! Hull cross-flow drag by strip theory (BOATS §1.2): a dissipative sway and yaw drag of any
//! hull, summed over 21 stations along its length.
//!
//! ```text
//! x_i = −L/2 + i L/20,  i = 0 … 20,   dx = L/20
//! Y_cf = −Σ ½ ρ T C_d |v_r + x_i r| (v_r + x_i r) dx
//! N_cf = −Σ ½ ρ T C_d x_i |v_r + x_i r| (v_r + x_i r) dx
//! ```
//!
//! with no surge force. `ν · τ_cf = −½ ρ T C_d dx Σ |v_r + x_i r|³ ≤ 0`: the term only takes
//! energy out, whatever the velocity. `C_d` is a number, or Hoerner's two-dimensional
//! cross-flow coefficient of a section of beam `B` and draft `T` ([`hoerner`]).

use crate::params::Violation;

/// Sea water's density ρ (kg/m³), the default of [`CrossFlowSpec::density`].
pub const SEA_WATER_DENSITY: f64 = 1025.0;

/// The number of strips the hull is summed over (BOATS §1.2: the stations `i = 0 … 20`).
pub const STATIONS: usize = 21;

/// Hoerner's cross-flow drag coefficient against `B/(2T)` (Hoerner 1965, as tabulated in
/// MSS's `Hoerner.m`): pairs `(B/(2T), C_D)`.
pub const HOERNER_TABLE: [(f64, f64); 20] = [
    (0.0108623, 1.96608),
    (0.176606, 1.96573),
    (0.353025, 1.89756),
    (0.451863, 1.78718),
    (0.472838, 1.58374),
    (0.492877, 1.27862),
    (0.493252, 1.21082),
    (0.558473, 1.08356),
    (0.646401, 0.998631),
    (0.833589, 0.87959),
    (0.988002, 0.828415),
    (1.30807, 0.759941),
    (1.63918, 0.691442),
    (1.85998, 0.657076),
    (2.31288, 0.630693),
    (2.59998, 0.596186),
    (3.00877, 0.586846),
    (3.45075, 0.585909),
    (3.7379, 0.559877),
    (4.00309, 0.559315),
];

/// Hoerner's cross-flow drag coefficient of a section of beam `beam` and draft `draft`
/// (BOATS §1.2): [`HOERNER_TABLE`] interpolated linearly in `B/(2T)`; beyond the table's last
/// point its last value 0.559315 (as MSS's `Hoerner.m`), below its first point its first
/// value 1.96608 (held: the table says nothing of thinner sections).
pub fn hoerner(beam: f64, draft: f64) -> f64 {
    let x = beam / (2.0 * draft);
    let (first, last) = (HOERNER_TABLE[0], HOERNER_TABLE[HOERNER_TABLE.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let k = HOERNER_TABLE
        .windows(2)
        .position(|w| x <= w[1].0)
        .unwrap_or(HOERNER_TABLE.len() - 2);
    let ((x0, y0), (x1, y1)) = (HOERNER_TABLE[k], HOERNER_TABLE[k + 1]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// The drag coefficient `C_d` of the strips.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DragCoefficient {
    /// A given coefficient (> 0).
    Value(f64),
    /// Hoerner's, from the hull's `B` and `T` ([`hoerner`]).
    Hoerner,
}

/// A hull's cross-flow drag (BOATS §1.2), before it is checked: its length, beam and draft,
/// the drag coefficient and the water's density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossFlowSpec {
    /// `L`: the length the strips cover (m).
    pub length: f64,
    /// `B`: the beam (m; it enters through Hoerner's `C_d` only).
    pub beam: f64,
    /// `T`: the draft (m).
    pub draft: f64,
    /// `C_d`.
    pub drag: DragCoefficient,
    /// `ρ` (kg/m³).
    pub density: f64,
}

impl CrossFlowSpec {
    /// A hull of length `length`, beam `beam` and draft `draft` with the coefficient `drag`, in
    /// sea water ([`SEA_WATER_DENSITY`]).
    pub fn new(length: f64, beam: f64, draft: f64, drag: DragCoefficient) -> Self {
        Self {
            length,
            beam,
            draft,
            drag,
            density: SEA_WATER_DENSITY,
        }
    }

    /// Every rule the data break, each naming its key (`crossflow.L`, `crossflow.B`,
    /// `crossflow.T`, `crossflow.C_d`, `crossflow.rho`): every one finite and > 0.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (key, v) in [
            ("crossflow.L", self.length),
            ("crossflow.B", self.beam),
            ("crossflow.T", self.draft),
        ] {
            Violation::check_positive(&mut out, key, v);
        }
        if let DragCoefficient::Value(c) = self.drag {
            Violation::check_positive(&mut out, "crossflow.C_d", c);
        }
        Violation::check_positive(&mut out, "crossflow.rho", self.density);
        out
    }

    /// The drag coefficient the strips use: the given one, or Hoerner's of `B` and `T`.
    pub fn drag_coefficient(&self) -> f64 {
        match self.drag {
            DragCoefficient::Value(c) => c,
            DragCoefficient::Hoerner => hoerner(self.beam, self.draft),
        }
    }

    /// Checks the data; the only way to make a [`CrossFlow`].
    pub fn check(self) -> Result<CrossFlow, Vec<Violation>> {
        let violations = self.violations();
        if !violations.is_empty() {
            return Err(violations);
        }
        let dx = self.length / (STATIONS - 1) as f64;
        let c_d = self.drag_coefficient();
        Ok(CrossFlow {
            spec: self,
            drag_coefficient: c_d,
            half_length: 0.5 * self.length,
            dx,
            strip: 0.5 * self.density * self.draft * c_d * dx,
        })
    }
}

/// A checked cross-flow drag: every dimension finite and positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossFlow {
    spec: CrossFlowSpec,
    drag_coefficient: f64,
    /// `L/2` (m).
    half_length: f64,
    /// `dx = L/20` (m).
    dx: f64,
    /// One strip's coefficient `½ ρ T C_d dx` (kg/m).
    strip: f64,
}

impl CrossFlow {
    /// The data it was checked from.
    pub fn spec(&self) -> &CrossFlowSpec {
        &self.spec
    }

    /// The drag coefficient in use (Hoerner's when the spec asks for it).
    pub fn drag_coefficient(&self) -> f64 {
        self.drag_coefficient
    }

    /// The station `x_i = −L/2 + i L/20` (m), `i = 0 … 20`.
    #[inline(always)]
    pub fn station(&self, i: usize) -> f64 {
        -self.half_length + i as f64 * self.dx
    }

    /// The forces `(0, Y_cf, N_cf)` (N, N, N·m) at the body-frame velocity `nu = (u, v, r)`
    /// through the water (the relative velocity in a current): BOATS §1.2's sums.
    #[inline]
    pub fn forces(&self, nu: [f64; 3]) -> [f64; 3] {
        let [_, v, r] = nu;
        let (mut y, mut n) = (0.0, 0.0);
        for i in 0..STATIONS {
            let x = self.station(i);
            let w = v + x * r;
            let s = w.abs() * w;
            y += s;
            n += x * s;
        }
        [0.0, -self.strip * y, -self.strip * n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn otter() -> CrossFlowSpec {
        // BOATS §1.2: one pontoon of the Otter, its draft from the displacement.
        CrossFlowSpec::new(2.0, 0.25, 0.19512195121951217, DragCoefficient::Hoerner)
    }

    #[test]
    fn hoerner_gives_the_otter_value_of_boats() {
        let c = otter().drag_coefficient();
        let want = 1.0042099953598398;
        assert!((c - want).abs() <= 1e-15 * want, "{c:e} vs {want:e}");
    }

    #[test]
    fn hoerner_interpolates_the_table_and_holds_its_ends() {
        // At each tabulated point the table's own value (B = 2 x T with T = 1).
        for &(x, c) in &HOERNER_TABLE {
            let got = hoerner(2.0 * x, 1.0);
            assert!(
                (got - c).abs() <= 4.0 * f64::EPSILON * c,
                "{x}: {got} vs {c}"
            );
        }
        // Half-way between two points: their mean.
        let ((x0, y0), (x1, y1)) = (HOERNER_TABLE[3], HOERNER_TABLE[4]);
        let mid = hoerner(x0 + x1, 1.0);
        assert!((mid - 0.5 * (y0 + y1)).abs() < 1e-12, "{mid}");
        assert_eq!(hoerner(10.0, 1.0), 0.559315);
        assert_eq!(hoerner(1e-3, 1.0), 1.96608);
    }

    #[test]
    fn straight_sway_is_one_strip_times_twenty_one() {
        // r = 0: every strip sees v, so Y = −21 ½ρ T C_d dx |v| v = −½ρ T C_d (1.05 L) |v| v,
        // and N = −½ρ T C_d dx |v| v Σ x_i = 0 by the stations' symmetry about midships.
        let cf = CrossFlowSpec::new(32.0, 7.0, 1.1, DragCoefficient::Hoerner)
            .check()
            .unwrap();
        let c = 0.5 * 1025.0 * 1.1 * cf.drag_coefficient() * 1.05 * 32.0;
        for v in [-6.0, -0.3, 0.01, 2.5] {
            let [x, y, n] = cf.forces([1.0, v, 0.0]);
            let want = -c * v.abs() * v;
            assert_eq!(x, 0.0);
            assert!((y - want).abs() <= 1e-14 * want.abs(), "{v}: {y} vs {want}");
            // Σ x_i cancels to rounding: a few ulps of the largest term, |Y| L / 2.
            assert!(n.abs() <= 1e-14 * want.abs() * 16.0, "{v}: N = {n:e}");
        }
    }

    #[test]
    fn pure_yaw_moment_is_the_sum_of_cubed_stations() {
        // v = 0: w_i = x_i r, Y = −k r|r| Σ x_i |x_i| = 0 (odd), N = −k r|r| Σ x_i² |x_i|,
        // and Σ x_i² |x_i| = 2 dx³ Σ_{j=1}^{10} j³ = 2 dx³ (10·11/2)² = 6050 dx³.
        let spec = CrossFlowSpec {
            density: 1000.0,
            ..CrossFlowSpec::new(20.0, 4.0, 2.0, DragCoefficient::Value(0.8))
        };
        let cf = spec.check().unwrap();
        let dx = 1.0;
        let k = 0.5 * 1000.0 * 2.0 * 0.8 * dx;
        for r in [-0.4, 0.05, 0.3] {
            let [_, y, n] = cf.forces([0.0, 0.0, r]);
            let want = -k * r * r.abs() * 6050.0 * dx * dx * dx;
            assert!((n - want).abs() <= 1e-14 * want.abs(), "{r}: {n} vs {want}");
            assert!(y.abs() <= 1e-14 * want.abs(), "{r}: Y = {y:e}");
        }
    }

    /// A deterministic spread of (v, r) over signs and magnitudes, including the cases where a
    /// strip's cross-flow changes sign along the hull.
    fn spread() -> impl Iterator<Item = [f64; 3]> {
        (0..400).map(|i| {
            let x = i as f64;
            [
                (0.7 * x).sin() * 5.0,
                (0.37 * x).sin() * 3.0 * (0.05 * x).cos(),
                (0.91 * x).cos() * 0.3,
            ]
        })
    }

    #[test]
    fn it_only_takes_energy_out() {
        // ν·τ_cf = −k Σ w_i |w_i|², w_i = v + x_i r: ≤ 0, and that sum computed apart.
        let cf = otter().check().unwrap();
        let k = 0.5 * 1025.0 * 0.19512195121951217 * cf.drag_coefficient() * 0.1;
        for nu in spread() {
            let f = cf.forces(nu);
            let power = nu[1] * f[1] + nu[2] * f[2];
            let want: f64 = -k
                * (0..=20)
                    .map(|i| (nu[1] + (-1.0 + 0.1 * i as f64) * nu[2]).abs().powi(3))
                    .sum::<f64>();
            assert!(power <= 0.0, "{nu:?}: ν·τ = {power:e}");
            assert!(
                (power - want).abs() <= 1e-12 * want.abs(),
                "{nu:?}: {power} vs {want}"
            );
        }
    }

    #[test]
    fn it_is_odd_in_the_velocity() {
        // |−w|(−w) = −|w| w exactly, and negated sums are the sums negated: bit for bit.
        let cf = otter().check().unwrap();
        for nu in spread() {
            let (a, b) = (cf.forces(nu), cf.forces(nu.map(|x| -x)));
            assert_eq!(a.map(|x| -x), b, "{nu:?}");
        }
    }

    #[test]
    fn bad_dimensions_are_refused_naming_the_key() {
        let spec = CrossFlowSpec {
            density: f64::NAN,
            ..CrossFlowSpec::new(0.0, -1.0, f64::INFINITY, DragCoefficient::Value(0.0))
        };
        let err = spec.check().unwrap_err();
        let fields: Vec<&str> = err.iter().map(|v| v.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "crossflow.L",
                "crossflow.B",
                "crossflow.T",
                "crossflow.C_d",
                "crossflow.rho"
            ]
        );
        assert!(
            err.iter().all(|v| v.rule == "must be finite and > 0"),
            "{err:?}"
        );
        assert!(otter().check().is_ok());
    }
}

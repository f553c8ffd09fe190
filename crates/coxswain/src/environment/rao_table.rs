//! A vessel's own force RAOs (WORLD §8: "a vessel-file table … MSS's `vessel.forceRAO`
//! layout"): first-order wave loads per unit amplitude tabulated by wave frequency and relative
//! direction, amplitude and phase per degree of freedom (surge, sway, yaw), and optionally the
//! mean drift per unit amplitude squared (surge, sway; MSS's `vessel.driftfrc`).
//!
//! **Conventions** (MSS's `waveForceRAO.m`): `ω` in rad/s; the relative direction
//! `β = β_wave − ψ` is the direction the waves travel to, relative to the bow (0 following sea,
//! π/2 waves travelling to starboard, π head sea), in rad; the load of one component of
//! amplitude `A` and phase `Φ` at the vessel's origin is `τ_i = A |F_i| cos(Φ + ∠F_i)`, that is
//! `Re(A F_i e^{iΦ})` (N per m of amplitude for surge and sway, N·m per m for yaw; body frame,
//! X forward, Y to starboard, N turning x towards y); the drift `T_i` is N/m² (the mean load is
//! `A² T_i`).
//!
//! **Interpolation** as MSS does it: the real and imaginary parts of `F_i` (not amplitude and
//! phase, which would need unwrapping) linearly in frequency and in direction, the drift
//! likewise. Below the first and above the last frequency the end values are held (MSS
//! extrapolates linearly, which can grow without bound). The directions are periodic: from the
//! last heading the table runs on to the first plus 2π. A **half table** (last heading ≤ π) is
//! one side of a port–starboard symmetric hull, from 0 to π: the other side is its mirror,
//! `F_X(−β) = F_X(β)`, `F_Y(−β) = −F_Y(β)`, `F_N(−β) = −F_N(β)`, `T_X` even, `T_Y` odd (the
//! phases keep their reference, the origin on the centre line).

use std::f64::consts::{PI, TAU};

use crate::params::Violation;

use super::rao::{HullDimensions, RaoSource};

/// The names of the tabulated fields, as [`ForceRaoSpec::violations`] reports them: the
/// amplitude and phase grids of surge, sway and yaw, then the two drift grids.
pub const GRID_FIELDS: [&str; 8] = [
    "surge_amp",
    "surge_phase",
    "sway_amp",
    "sway_phase",
    "yaw_amp",
    "yaw_phase",
    "surge_drift",
    "sway_drift",
];

/// How close (rad) a half table's last heading must be to π.
pub const HALF_TABLE_TOLERANCE: f64 = 1e-6;

/// A force-RAO table as a vessel file gives it; [`ForceRaoSpec::check`] makes the
/// [`ForceRaoTable`] the waves use.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ForceRaoSpec {
    /// The frequencies `ω_j` (rad/s), strictly increasing, > 0, at least two.
    pub frequencies: Vec<f64>,
    /// The relative directions `β_m` (rad), strictly increasing in [0, 2π), at least two.
    pub headings: Vec<f64>,
    /// `|F_i(ω_j, β_m)|` for surge, sway, yaw: one row per frequency, one column per heading
    /// (N/m, N/m, N·m/m), ≥ 0.
    pub amplitude: [Vec<Vec<f64>>; 3],
    /// `∠F_i(ω_j, β_m)` (rad), the same shape.
    pub phase: [Vec<Vec<f64>>; 3],
    /// The mean drift `T_X`, `T_Y` per unit amplitude squared (N/m²), the same shape; both or
    /// neither.
    pub drift: [Option<Vec<Vec<f64>>>; 2],
}

/// A checked force-RAO table: the real and imaginary parts of the RAOs and the drift, by
/// frequency and heading.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceRaoTable {
    frequencies: Vec<f64>,
    headings: Vec<f64>,
    /// Per degree of freedom, `(re, im)` row-major (frequency, heading).
    raos: [Vec<(f64, f64)>; 3],
    drift: Option<[Vec<f64>; 2]>,
    half: bool,
    /// The drift when the table has none.
    box_drift: Option<HullDimensions>,
}

fn is_increasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[0] < w[1])
}

impl ForceRaoSpec {
    /// Every broken rule, each naming its field (`frequencies`, `headings`, or one of
    /// [`GRID_FIELDS`]): finite values; frequencies > 0 and strictly increasing, at least
    /// two; headings in [0, 2π) and strictly increasing, at least two, a half table (last ≤ π)
    /// from 0 to π; every grid one row per frequency of one value per heading; amplitudes ≥ 0;
    /// the two drift grids both or neither.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        let f = &self.frequencies;
        if let Some(&v) = f.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            out.push(Violation::new("frequencies", v, "must be finite and > 0"));
        } else if f.len() < 2 {
            out.push(Violation::new(
                "frequencies",
                f.len() as f64,
                "must list at least 2 frequencies",
            ));
        } else if !is_increasing(f) {
            out.push(Violation::new(
                "frequencies",
                f.windows(2).find(|w| w[0] >= w[1]).map_or(0.0, |w| w[1]),
                "must be strictly increasing",
            ));
        }
        let h = &self.headings;
        if let Some(&v) = h
            .iter()
            .find(|v| !(v.is_finite() && (0.0..TAU).contains(*v)))
        {
            out.push(Violation::new("headings", v, "must be in [0, 2π) rad"));
        } else if h.len() < 2 {
            out.push(Violation::new(
                "headings",
                h.len() as f64,
                "must list at least 2 headings",
            ));
        } else if !is_increasing(h) {
            out.push(Violation::new(
                "headings",
                h.windows(2).find(|w| w[0] >= w[1]).map_or(0.0, |w| w[1]),
                "must be strictly increasing",
            ));
        } else if h[h.len() - 1] <= PI
            && (h[0] != 0.0 || PI - h[h.len() - 1] > HALF_TABLE_TOLERANCE)
        {
            out.push(Violation::new(
                "headings",
                if h[0] != 0.0 { h[0] } else { h[h.len() - 1] },
                "must run from 0 to π when they end at or before π (a half table of a symmetric hull)",
            ));
        }
        let grids = self.grids();
        for (name, grid) in GRID_FIELDS.iter().zip(&grids) {
            let Some(grid) = grid else { continue };
            let rows_ok = grid.len() == f.len();
            if let Some(row) = grid.iter().find(|r| r.len() != h.len()).filter(|_| rows_ok) {
                out.push(Violation::new(
                    *name,
                    row.len() as f64,
                    format!(
                        "must have {} values (one per heading) in every row",
                        h.len()
                    ),
                ));
            } else if !rows_ok {
                out.push(Violation::new(
                    *name,
                    grid.len() as f64,
                    format!("must have {} rows (one per frequency)", f.len()),
                ));
            } else if let Some(&v) = grid.iter().flatten().find(|v| !v.is_finite()) {
                out.push(Violation::new(*name, v, "must be finite"));
            } else if name.ends_with("_amp")
                && let Some(&v) = grid.iter().flatten().find(|v| **v < 0.0)
            {
                out.push(Violation::new(*name, v, "must be >= 0 (an amplitude)"));
            }
        }
        if self.drift[0].is_some() != self.drift[1].is_some() {
            let missing = if self.drift[0].is_none() { 6 } else { 7 };
            out.push(Violation::new(
                GRID_FIELDS[missing],
                f64::NAN,
                "is required with the other drift grid (both or neither)",
            ));
        }
        out
    }

    fn grids(&self) -> [Option<&Vec<Vec<f64>>>; 8] {
        let [ax, ay, an] = &self.amplitude;
        let [px, py, pn] = &self.phase;
        [
            Some(ax),
            Some(px),
            Some(ay),
            Some(py),
            Some(an),
            Some(pn),
            self.drift[0].as_ref(),
            self.drift[1].as_ref(),
        ]
    }

    /// The checked table, or every broken rule.
    pub fn check(&self) -> Result<ForceRaoTable, Vec<Violation>> {
        let problems = self.violations();
        if !problems.is_empty() {
            return Err(problems);
        }
        let raos = std::array::from_fn(|i| {
            self.amplitude[i]
                .iter()
                .flatten()
                .zip(self.phase[i].iter().flatten())
                .map(|(a, p)| {
                    let (s, c) = p.sin_cos();
                    (a * c, a * s)
                })
                .collect()
        });
        let drift = match &self.drift {
            [Some(x), Some(y)] => Some([x.concat(), y.concat()]),
            _ => None,
        };
        Ok(ForceRaoTable {
            frequencies: self.frequencies.clone(),
            headings: self.headings.clone(),
            raos,
            drift,
            half: self.headings[self.headings.len() - 1] <= PI,
            box_drift: None,
        })
    }
}

/// The bracketing indices and the weight of the upper one of `x` in the increasing `grid`,
/// the end values held outside it.
fn bracket(grid: &[f64], x: f64) -> (usize, usize, f64) {
    let n = grid.len();
    if x <= grid[0] {
        return (0, 0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 1, n - 1, 0.0);
    }
    let j = grid.partition_point(|&g| g <= x) - 1;
    (j, j + 1, (x - grid[j]) / (grid[j + 1] - grid[j]))
}

impl ForceRaoTable {
    /// The table with the drift of the box approximation of `hull` ([`super::rao`]) when it
    /// has no drift grids of its own (with them, `hull` is not used).
    pub fn with_box_drift(mut self, hull: HullDimensions) -> Self {
        self.box_drift = Some(hull);
        self
    }

    /// Whether the table has its own drift grids.
    pub fn has_drift(&self) -> bool {
        self.drift.is_some()
    }

    /// The heading brackets of `beta` (rad, any value): indices, upper weight, and the sign
    /// the odd loads take (−1 on a half table's mirrored side).
    fn heading_bracket(&self, beta: f64) -> (usize, usize, f64, f64) {
        let h = &self.headings;
        let b = beta.rem_euclid(TAU);
        if self.half {
            let (b, sign) = if b > PI { (TAU - b, -1.0) } else { (b, 1.0) };
            let (lo, hi, w) = bracket(h, b);
            return (lo, hi, w, sign);
        }
        let n = h.len();
        if b >= h[0] && b < h[n - 1] {
            let (lo, hi, w) = bracket(h, b);
            return (lo, hi, w, 1.0);
        }
        // Between the last heading and the first plus 2π.
        let span = h[0] + TAU - h[n - 1];
        let past = (b - h[n - 1]).rem_euclid(TAU);
        (n - 1, 0, past / span, 1.0)
    }

    /// The bilinear interpolation of `grid` (row-major: frequency, heading) at the brackets.
    fn lerp<T: Copy>(
        &self,
        grid: &[T],
        (f0, f1, wf): (usize, usize, f64),
        (h0, h1, wh): (usize, usize, f64),
        to: impl Fn(T) -> (f64, f64),
    ) -> (f64, f64) {
        let n = self.headings.len();
        let at = |j: usize, m: usize| to(grid[j * n + m]);
        let mix =
            |a: (f64, f64), b: (f64, f64), w: f64| (a.0 + w * (b.0 - a.0), a.1 + w * (b.1 - a.1));
        mix(
            mix(at(f0, h0), at(f0, h1), wh),
            mix(at(f1, h0), at(f1, h1), wh),
            wf,
        )
    }
}

impl RaoSource for ForceRaoTable {
    fn raos(&self, omega: f64, beta: f64) -> [(f64, f64); 3] {
        let fb = bracket(&self.frequencies, omega);
        let (h0, h1, wh, sign) = self.heading_bracket(beta);
        std::array::from_fn(|i| {
            let (re, im) = self.lerp(&self.raos[i], fb, (h0, h1, wh), |v| v);
            let s = if i == 0 { 1.0 } else { sign };
            (s * re, s * im)
        })
    }

    fn drift(&self, omega: f64, beta: f64) -> [f64; 2] {
        let Some(drift) = &self.drift else {
            return self
                .box_drift
                .map_or([0.0; 2], |hull| hull.drift(omega, beta));
        };
        let fb = bracket(&self.frequencies, omega);
        let (h0, h1, wh, sign) = self.heading_bracket(beta);
        let x = self.lerp(&drift[0], fb, (h0, h1, wh), |v| (v, 0.0)).0;
        let y = self.lerp(&drift[1], fb, (h0, h1, wh), |v| (v, 0.0)).0;
        [x, sign * y]
    }
}

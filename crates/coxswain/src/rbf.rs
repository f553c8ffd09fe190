//! Gaussian radial-basis-function networks on a tensor grid of centres (SPEC §9, paper (10)).
//!
//! `Φ_h(X) = exp(−‖X − c_h‖² / b²)` with input `X = (u / s_u, v / s_v, r / s_r)`. Because the
//! centres form a grid, the Gaussian factorises per input dimension:
//! `Φ_(i,j,k) = e_u[i] · e_v[j] · e_r[k]` with `e_d[i] = exp(−(X_d − c_d,i)² / b²)`, so the
//! reference 5 × 3 × 3 grid costs 5 + 3 + 3 exponentials instead of 45; and since its centres
//! are equally spaced, two per dimension suffice (the others follow by a recurrence, to a few
//! ulps: see `UniformGrid`).
//!
//! Node order: the surge index varies slowest, the yaw index fastest:
//! node `h = (i · n_v + j) · n_r + k`.

use crate::params::Violation;

/// The configuration of an RBF basis: input scaling, centre grid and width.
#[derive(Debug, Clone, PartialEq)]
pub struct RbfParams {
    /// Input scaling `(s_u, s_v, s_r)`: `X = (u / s_u, v / s_v, r / s_r)`.
    pub input_scale: [f64; 3],
    /// Grid values of the centres along each input dimension.
    pub centers: [Vec<f64>; 3],
    /// Width `b` of every Gaussian.
    pub width: f64,
}

impl Default for RbfParams {
    /// SPEC §9: X = (u / 2.5, v / 0.5, r / 0.1), centres {−2,…,2} × {−1,0,1} × {−1,0,1}, b = 1.5.
    fn default() -> Self {
        Self {
            input_scale: [2.5, 0.5, 0.1],
            centers: [
                vec![-2.0, -1.0, 0.0, 1.0, 2.0],
                vec![-1.0, 0.0, 1.0],
                vec![-1.0, 0.0, 1.0],
            ],
            width: 1.5,
        }
    }
}

impl RbfParams {
    /// Number of nodes `N`.
    pub fn len(&self) -> usize {
        self.centers.iter().map(Vec::len).product()
    }

    /// Whether the grid has no node.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every rule broken: positive finite scales and width, a non-empty grid of finite centres.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (name, s) in ["input_scale_u", "input_scale_v", "input_scale_r"]
            .into_iter()
            .zip(self.input_scale)
        {
            Violation::check_positive(&mut out, name, s);
        }
        Violation::check_positive(&mut out, "width", self.width);
        for (name, c) in ["centers_u", "centers_v", "centers_r"]
            .into_iter()
            .zip(&self.centers)
        {
            if c.is_empty() {
                out.push(Violation::new(name, 0.0, "must list at least one centre"));
            }
            for &value in c {
                Violation::check_finite(&mut out, name, value);
            }
        }
        out
    }
}

/// An RBF basis ready to evaluate, with its per-dimension scratch space.
#[derive(Debug, Clone)]
pub struct RbfBasis {
    params: RbfParams,
    inv_scale: [f64; 3],
    inv_width_sq: f64,
    factors: [Vec<f64>; 3],
    /// Scratch: the products `e_u[i] e_v[j]`, `j` fastest.
    uv: Vec<f64>,
    /// Per dimension, the recurrence for equally spaced centres, where it applies.
    grids: [Option<UniformGrid>; 3],
}

/// Equally spaced centres `c_i = c_0 + i Δ` of one dimension, whose Gaussians
/// `e_i = exp(−(x − c_i)² w)` (`w = 1/b²`) follow from two exponentials by the exact identities
/// `e_{i+1} = e_i ρ_i`, `ρ_i = exp(w Δ (2(x − c_i) − Δ))`, `ρ_{i+1} = ρ_i q` and
/// `e_{i−1} = e_i σ_i`, `σ_i = exp(−w Δ (2(x − c_i) + Δ)) = q / ρ_i`, `σ_{i−1} = σ_i q`, with
/// `q = exp(−2 w Δ²)`.
///
/// The recurrence starts at the centre nearest `x`, whose Gaussian is computed as the direct
/// form computes it, and walks outwards, so every factor is a product of ratios below one and
/// nothing under- or overflows before the true values do. Each step adds about an ulp: inside
/// the grid the factors agree with the direct exponentials to a few 10⁻¹⁶, farther out (where
/// the direct form's own rounding of a large exponent grows) to about 10⁻¹⁴. The reference
/// 5 × 3 × 3 grid then needs 6 exponentials instead of 11.
#[derive(Debug, Clone, Copy, PartialEq)]
struct UniformGrid {
    first: f64,
    spacing: f64,
    inv_spacing: f64,
    /// `q = exp(−2 w Δ²)`.
    q: f64,
}

impl UniformGrid {
    /// Fewest centres for which the recurrence saves an exponential.
    const MIN_CENTRES: usize = 3;
    /// The recurrence serves inputs within this many spacings of the grid; beyond, the direct
    /// form.
    const REACH: f64 = 8.0;
    /// The largest `w Δ²` for which the recurrence is used: with [`UniformGrid::REACH`] it keeps
    /// every ratio within `e^±340`.
    const MAX_SCALED_SPACING: f64 = 20.0;

    /// The recurrence for `centers` and `w = 1/b²`, if the centres are equally spaced to the
    /// last bit (`c_0 + i Δ == c_i`), increasing, and at least [`UniformGrid::MIN_CENTRES`].
    fn of(centers: &[f64], w: f64) -> Option<Self> {
        if centers.len() < Self::MIN_CENTRES {
            return None;
        }
        let (first, spacing) = (centers[0], centers[1] - centers[0]);
        let uniform = centers
            .iter()
            .enumerate()
            .all(|(i, &c)| (first + i as f64 * spacing).to_bits() == c.to_bits());
        let scaled = spacing * spacing * w;
        (uniform && spacing > 0.0 && scaled <= Self::MAX_SCALED_SPACING).then(|| Self {
            first,
            spacing,
            inv_spacing: 1.0 / spacing,
            q: (-2.0 * scaled).exp(),
        })
    }

    /// Writes `exp(−(x − c_i)² w)` for every centre into `factors`; returns `false`, having
    /// written nothing, when `x` is beyond [`UniformGrid::REACH`] (or not a number).
    #[inline(always)]
    fn evaluate(&self, x: f64, w: f64, centers: &[f64], factors: &mut [f64]) -> bool {
        let last = centers.len() - 1;
        let position = (x - self.first) * self.inv_spacing;
        if !(position > -Self::REACH && position < last as f64 + Self::REACH) {
            return false;
        }
        let nearest = if position <= 0.0 {
            0
        } else {
            ((position + 0.5) as usize).min(last)
        };
        let e = x - centers[nearest];
        let d = self.spacing;
        let (below, rest) = factors.split_at_mut(nearest);
        let (at, above) = rest.split_first_mut().expect("nearest < len");
        *at = (-e * e * w).exp();
        let rho = (w * d * (2.0 * e - d)).exp();
        let (mut f, mut ratio) = (*at, rho);
        for a in above {
            f *= ratio;
            *a = f;
            ratio *= self.q;
        }
        let (mut f, mut ratio) = (*at, self.q / rho);
        for b in below.iter_mut().rev() {
            f *= ratio;
            *b = f;
            ratio *= self.q;
        }
        true
    }
}

impl RbfBasis {
    /// The basis of `params`, which the caller has validated (see [`RbfParams::violations`]).
    pub fn new(params: RbfParams) -> Self {
        let inv_scale = params.input_scale.map(|s| 1.0 / s);
        let inv_width_sq = 1.0 / (params.width * params.width);
        let factors = [
            vec![0.0; params.centers[0].len()],
            vec![0.0; params.centers[1].len()],
            vec![0.0; params.centers[2].len()],
        ];
        let uv = vec![0.0; params.centers[0].len() * params.centers[1].len()];
        let grids = [0, 1, 2].map(|d| UniformGrid::of(&params.centers[d], inv_width_sq));
        Self {
            params,
            inv_scale,
            inv_width_sq,
            factors,
            uv,
            grids,
        }
    }

    /// The configuration.
    pub fn params(&self) -> &RbfParams {
        &self.params
    }

    /// Number of nodes `N`.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Whether the basis has no node.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The network input `X` for body velocity `ν`.
    pub fn input(&self, nu: [f64; 3]) -> [f64; 3] {
        [
            nu[0] * self.inv_scale[0],
            nu[1] * self.inv_scale[1],
            nu[2] * self.inv_scale[2],
        ]
    }

    /// The shape of the centre grid: the number of centres along `u`, `v`, `r`.
    pub fn shape(&self) -> [usize; 3] {
        self.params.centers.each_ref().map(Vec::len)
    }

    /// (10b): writes `Φ(X(ν))` into `out` (length [`RbfBasis::len`]). Allocates nothing.
    ///
    /// The reference 5 × 3 × 3 grid takes the fixed-size kernel [`RbfBasis::evaluate_fixed`],
    /// which gives the same values to the last bit.
    pub fn evaluate(&mut self, nu: [f64; 3], out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.len());
        if let Ok(out) = <&mut [f64; 45]>::try_from(&mut *out)
            && self.evaluate_fixed::<5, 3, 3, 45>(nu, out)
        {
            return;
        }
        self.evaluate_generic(nu, out);
    }

    /// [`RbfBasis::evaluate`] for any grid: the factors into the per-dimension scratch, then
    /// their outer products.
    fn evaluate_generic(&mut self, nu: [f64; 3], out: &mut [f64]) {
        let x = self.input(nu);
        let w = self.inv_width_sq;
        for (((factors, centers), x), grid) in self
            .factors
            .iter_mut()
            .zip(&self.params.centers)
            .zip(x)
            .zip(&self.grids)
        {
            if grid.is_none_or(|g| !g.evaluate(x, w, centers, factors)) {
                direct_factors(x, w, centers, factors);
            }
        }
        // Φ_(i,j,k) = (e_u[i] e_v[j]) e_r[k]: the products e_u[i] e_v[j], then those times e_r.
        let [fu, fv, fr] = &self.factors;
        outer_product(&mut self.uv, fu, fv);
        outer_product(out, &self.uv, fr);
    }

    /// The fixed-size kernel for a grid of `NU × NV × NR = N` centres: writes `Φ(X(ν))` into
    /// `out` and returns `true`; returns `false`, writing nothing, when the grid has another
    /// shape.
    ///
    /// The values are those of [`RbfBasis::evaluate`] to the last bit (the same
    /// per-dimension factors, the same products `(e_u[i] e_v[j]) e_r[k]`), but every loop has
    /// a compile-time length: the factors live in registers, the products are unrolled, and
    /// there is no scratch space and no bounds check.
    #[inline(always)]
    pub fn evaluate_fixed<const NU: usize, const NV: usize, const NR: usize, const N: usize>(
        &self,
        nu: [f64; 3],
        out: &mut [f64; N],
    ) -> bool {
        let [cu, cv, cr] = &self.params.centers;
        let (Ok(cu), Ok(cv), Ok(cr)) = (
            <&[f64; NU]>::try_from(&cu[..]),
            <&[f64; NV]>::try_from(&cv[..]),
            <&[f64; NR]>::try_from(&cr[..]),
        ) else {
            return false;
        };
        if NU * NV * NR != N {
            return false;
        }
        let x = self.input(nu);
        let w = self.inv_width_sq;
        let fu = fixed_factors(x[0], w, cu, &self.grids[0]);
        let fv = fixed_factors(x[1], w, cv, &self.grids[1]);
        let fr = fixed_factors(x[2], w, cr, &self.grids[2]);
        for (a, plane) in fu.iter().zip(out.chunks_exact_mut(NV * NR)) {
            for (b, row) in fv.iter().zip(plane.chunks_exact_mut(NR)) {
                let ab = a * b;
                for (c, o) in fr.iter().zip(row) {
                    *o = ab * c;
                }
            }
        }
        true
    }

    /// The centre of node `h` in input space `X` (for tests and plots).
    pub fn center(&self, h: usize) -> [f64; 3] {
        let c = &self.params.centers;
        let (nv, nr) = (c[1].len(), c[2].len());
        [c[0][h / (nv * nr)], c[1][(h / nr) % nv], c[2][h % nr]]
    }
}

/// `e_i = exp(−(x − c_i)² w)` for every centre, one exponential each.
#[inline(always)]
fn direct_factors(x: f64, w: f64, centers: &[f64], factors: &mut [f64]) {
    for (f, c) in factors.iter_mut().zip(centers) {
        let e = x - c;
        *f = (-e * e * w).exp();
    }
}

/// The factors of one dimension of `N` centres, as [`RbfBasis::evaluate`] computes them: by
/// the recurrence where it applies, else directly.
#[inline(always)]
fn fixed_factors<const N: usize>(
    x: f64,
    w: f64,
    centers: &[f64; N],
    grid: &Option<UniformGrid>,
) -> [f64; N] {
    let mut factors = [0.0; N];
    if grid.is_none_or(|g| !g.evaluate(x, w, centers, &mut factors)) {
        direct_factors(x, w, centers, &mut factors);
    }
    factors
}

/// `out[i n + j] = left[i] · right[j]` with `n = right.len()` and `out.len() = left.len() · n`.
///
/// The rows are short (three centres per dimension in the reference basis), so for up to five
/// columns the row length is made a compile-time constant: a generic inner loop of length 3
/// spends more on its loop set-up than on its three products.
fn outer_product(out: &mut [f64], left: &[f64], right: &[f64]) {
    debug_assert_eq!(out.len(), left.len() * right.len());
    match right.len() {
        1 => outer_product_fixed::<1>(out, left, right),
        2 => outer_product_fixed::<2>(out, left, right),
        3 => outer_product_fixed::<3>(out, left, right),
        4 => outer_product_fixed::<4>(out, left, right),
        5 => outer_product_fixed::<5>(out, left, right),
        n => {
            for (row, &a) in out.chunks_exact_mut(n).zip(left) {
                for (o, &b) in row.iter_mut().zip(right) {
                    *o = a * b;
                }
            }
        }
    }
}

/// [`outer_product`] for `right.len() == N`.
#[inline(always)]
fn outer_product_fixed<const N: usize>(out: &mut [f64], left: &[f64], right: &[f64]) {
    let right: &[f64; N] = right.try_into().expect("N columns");
    for (row, &a) in out.chunks_exact_mut(N).zip(left) {
        let row: &mut [f64; N] = row.try_into().expect("rows of N");
        for (o, &b) in row.iter_mut().zip(right) {
            *o = a * b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On grids that are not equally spaced (so every factor is a direct exponential), the
    /// factorised evaluation gives, to the last bit, the plain triple loop
    /// `(e_u[i] e_v[j]) e_r[k]`, for every grid size the fixed-width products cover and beyond.
    #[test]
    fn evaluate_matches_the_plain_triple_loop() {
        for (nu, nv, nr) in [
            (5, 3, 3),
            (1, 1, 1),
            (2, 4, 5),
            (3, 6, 2),
            (7, 2, 8),
            (4, 5, 4),
        ] {
            let grid = |n: usize| {
                (0..n)
                    .map(|i| i as f64 - 0.5 * n as f64 + 0.01 * (i * i) as f64)
                    .collect::<Vec<_>>()
            };
            let params = RbfParams {
                input_scale: [2.5, 0.5, 0.1],
                centers: [grid(nu), grid(nv), grid(nr)],
                width: 1.5,
            };
            let mut basis = RbfBasis::new(params.clone());
            let mut out = vec![0.0; basis.len()];
            let nu_in = [0.7, -0.1, 0.02];
            basis.evaluate(nu_in, &mut out);
            let x = basis.input(nu_in);
            let w = 1.0 / (params.width * params.width);
            let g = |d: usize, c: f64| {
                let e = x[d] - c;
                (-e * e * w).exp()
            };
            let mut h = 0;
            for &cu in &params.centers[0] {
                for &cv in &params.centers[1] {
                    for &cr in &params.centers[2] {
                        let want = g(0, cu) * g(1, cv) * g(2, cr);
                        assert_eq!(out[h].to_bits(), want.to_bits(), "{nu}x{nv}x{nr}, node {h}");
                        h += 1;
                    }
                }
            }
        }
    }

    /// The fixed-size kernel gives the generic evaluation's values to the last bit on the
    /// reference grid (by the recurrence: every dimension is equally spaced), on an unequally
    /// spaced 5 × 3 × 3 grid (direct exponentials), inside the grid, beyond it and beyond the
    /// recurrence's reach (8 spacings out, where it hands over to the direct form); and it
    /// declines other shapes.
    #[test]
    fn fixed_kernel_matches_the_generic_evaluation_bit_for_bit() {
        let uneven = RbfParams {
            centers: [
                vec![-2.0, -0.9, 0.1, 1.0, 2.2],
                vec![-1.0, 0.1, 1.0],
                vec![-1.0, 0.0, 1.1],
            ],
            ..RbfParams::default()
        };
        for params in [RbfParams::default(), uneven] {
            let mut basis = RbfBasis::new(params);
            let (mut fixed, mut generic) = (vec![0.0; 45], vec![0.0; 45]);
            for i in 0..2_000 {
                let x = i as f64 * 0.37;
                // Scaled inputs sweep about ±12 spacings in u, ±25 in v and r.
                let nu = [
                    30.0 * (0.011 * x).sin(),
                    12.5 * (0.017 * x).cos(),
                    2.5 * (0.013 * x).sin(),
                ];
                let out: &mut [f64; 45] = (&mut fixed[..]).try_into().unwrap();
                assert!(basis.evaluate_fixed::<5, 3, 3, 45>(nu, out));
                basis.evaluate_generic(nu, &mut generic);
                for h in 0..45 {
                    assert_eq!(
                        fixed[h].to_bits(),
                        generic[h].to_bits(),
                        "ν = {nu:?}, node {h}"
                    );
                }
            }
        }
        let basis = RbfBasis::new(RbfParams {
            centers: [vec![0.0; 5], vec![0.0; 3], vec![0.0; 2]],
            ..RbfParams::default()
        });
        let mut out = [f64::NAN; 45];
        assert!(!basis.evaluate_fixed::<5, 3, 3, 45>([0.0; 3], &mut out));
        assert!(out.iter().all(|v| v.is_nan()), "nothing written");
        let basis = RbfBasis::new(RbfParams::default());
        let mut out = [f64::NAN; 30];
        assert!(!basis.evaluate_fixed::<5, 3, 2, 30>([0.0; 3], &mut out));
    }

    /// On equally spaced grids the recurrence agrees with the direct exponentials to a few
    /// ulps, inside the grid and out to where it hands over to the direct form.
    #[test]
    fn uniform_grid_recurrence_agrees_with_direct_exponentials() {
        let w = 1.0 / (1.5 * 1.5);
        let (mut worst, mut worst_inside) = (0.0_f64, 0.0_f64);
        for centers in [
            vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            vec![-1.0, 0.0, 1.0],
            vec![-1.5, 0.0, 1.5],
            vec![0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5],
        ] {
            let grid = UniformGrid::of(&centers, w).expect("equally spaced");
            let mut factors = vec![0.0; centers.len()];
            for i in 0..4_001 {
                let x = -12.0 + 0.006 * i as f64;
                let inside = x >= centers[0] && x <= centers[centers.len() - 1];
                if !grid.evaluate(x, w, &centers, &mut factors) {
                    continue;
                }
                for (f, c) in factors.iter().zip(&centers) {
                    let e = x - c;
                    let direct = (-e * e * w).exp();
                    if direct > 1e-300 {
                        let rel = (f - direct).abs() / direct;
                        worst = worst.max(rel);
                        if inside {
                            worst_inside = worst_inside.max(rel);
                        }
                    }
                }
            }
        }
        eprintln!("worst relative difference {worst:e}, inside the grid {worst_inside:e}");
        // Far out, the direct form's own rounding of a large exponent dominates.
        assert!(worst < 2e-14, "worst relative difference {worst:e}");
        assert!(worst_inside < 2e-15, "inside the grid {worst_inside:e}");
        assert!(
            UniformGrid::of(&[0.1, 0.2, 0.3], w).is_none(),
            "0.3 − 0.2 ≠ 0.2 − 0.1 in binary"
        );
        assert!(
            UniformGrid::of(&[-1.0, 1.0], w).is_none(),
            "two centres: nothing to save"
        );
    }
}

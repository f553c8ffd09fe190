//! Gaussian radial-basis-function networks on a tensor grid of centres (SPEC §9, paper (10)).
//!
//! `Φ_h(X) = exp(−‖X − c_h‖² / b²)` with input `X = (u / s_u, v / s_v, r / s_r)`. Because the
//! centres form a grid, the Gaussian factorises per input dimension:
//! `Φ_(i,j,k) = e_u[i] · e_v[j] · e_r[k]` with `e_d[i] = exp(−(X_d − c_d,i)² / b²)`, so the
//! reference 5 × 3 × 3 grid costs 5 + 3 + 3 exponentials instead of 45.
//!
//! Node order: the surge index varies slowest, the yaw index fastest:
//! node `h = (i · n_v + j) · n_r + k`.

use crate::Violation;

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
        Self {
            params,
            inv_scale,
            inv_width_sq,
            factors,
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

    /// (10b): writes `Φ(X(ν))` into `out` (length [`RbfBasis::len`]). Allocates nothing.
    pub fn evaluate(&mut self, nu: [f64; 3], out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.len());
        let x = self.input(nu);
        for d in 0..3 {
            for (f, c) in self.factors[d].iter_mut().zip(&self.params.centers[d]) {
                let e = x[d] - c;
                *f = (-e * e * self.inv_width_sq).exp();
            }
        }
        let [fu, fv, fr] = &self.factors;
        let mut h = 0;
        for &a in fu {
            for &b in fv {
                let ab = a * b;
                for &c in fr {
                    out[h] = ab * c;
                    h += 1;
                }
            }
        }
    }

    /// The centre of node `h` in input space `X` (for tests and plots).
    pub fn center(&self, h: usize) -> [f64; 3] {
        let c = &self.params.centers;
        let (nv, nr) = (c[1].len(), c[2].len());
        [c[0][h / (nv * nr)], c[1][(h / nr) % nv], c[2][h % nr]]
    }
}

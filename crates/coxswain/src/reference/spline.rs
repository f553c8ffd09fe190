//! Interpolating cubic splines (C²) of one coordinate over increasing knots, with natural or
//! periodic end conditions: the curve of [`Waypoints`](super::Waypoints) (WORLD §5).
//!
//! On the segment `[s_i, s_i+1]` of length `h_i`, with `a = (s_i+1 − s)/h_i`, `b = 1 − a` and
//! the second derivatives `M_i` at the knots:
//!
//! ```text
//! y(s)   = a y_i + b y_i+1 + ((a³ − a) M_i + (b³ − b) M_i+1) h_i² / 6
//! y'(s)  = (y_i+1 − y_i) / h_i − (3a² − 1) h_i M_i / 6 + (3b² − 1) h_i M_i+1 / 6
//! y''(s) = a M_i + b M_i+1
//! ```
//!
//! Continuity of `y'` at the interior knots gives
//! `h_i−1 M_i−1 + 2 (h_i−1 + h_i) M_i + h_i M_i+1 = 6 ((y_i+1 − y_i)/h_i − (y_i − y_i−1)/h_i−1)`;
//! natural ends add `M_0 = M_n = 0` (a tridiagonal system), periodic ends `y_n = y_0`,
//! `M_n = M_0` and the same equation at knot 0 across the join (a cyclic one).

/// A cubic spline of one coordinate: its knots, values and second derivatives there.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct CubicSpline {
    knots: Vec<f64>,
    values: Vec<f64>,
    second: Vec<f64>,
}

/// The value, first and second derivative of a spline at one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SplinePoint {
    pub value: f64,
    pub first: f64,
    pub second: f64,
}

/// Solves the tridiagonal system `sub[i] x[i−1] + diag[i] x[i] + sup[i] x[i+1] = rhs[i]`
/// (`sub[0]`, `sup[n−1]` unused) by the Thomas algorithm; the matrices here are strictly
/// diagonally dominant, so no pivoting is needed.
fn solve_tridiagonal(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 0..n {
        let (lower, prev_c, prev_d) = if i == 0 {
            (0.0, 0.0, 0.0)
        } else {
            (sub[i], c[i - 1], d[i - 1])
        };
        let pivot = diag[i] - lower * prev_c;
        c[i] = sup[i] / pivot;
        d[i] = (rhs[i] - lower * prev_d) / pivot;
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = d[i] - if i + 1 < n { c[i] * x[i + 1] } else { 0.0 };
    }
    x
}

impl CubicSpline {
    /// The natural spline (`y'' = 0` at both ends) through `values` at `knots` (strictly
    /// increasing, at least two).
    pub(super) fn natural(knots: Vec<f64>, values: Vec<f64>) -> Self {
        let n = knots.len() - 1;
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let mut second = vec![0.0; n + 1];
        if n >= 2 {
            let m = n - 1;
            let (mut sub, mut diag, mut sup, mut rhs) =
                (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
            for j in 0..m {
                let i = j + 1;
                sub[j] = h[i - 1];
                diag[j] = 2.0 * (h[i - 1] + h[i]);
                sup[j] = h[i];
                rhs[j] = 6.0
                    * ((values[i + 1] - values[i]) / h[i] - (values[i] - values[i - 1]) / h[i - 1]);
            }
            let interior = solve_tridiagonal(&sub, &diag, &sup, &rhs);
            second[1..n].copy_from_slice(&interior);
        }
        Self {
            knots,
            values,
            second,
        }
    }

    /// The periodic spline through `values` at `knots` (strictly increasing, at least four:
    /// three points and the join), whose last value is the first (`values[n] = values[0]`):
    /// value, slope and curvature continuous across the join.
    pub(super) fn periodic(knots: Vec<f64>, values: Vec<f64>) -> Self {
        let n = knots.len() - 1; // segments = distinct points, ≥ 3
        let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let prev = |i: usize| (i + n - 1) % n;
        let (mut sub, mut diag, mut sup, mut rhs) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let hp = h[prev(i)];
            let yp = values[prev(i)];
            sub[i] = hp;
            diag[i] = 2.0 * (hp + h[i]);
            sup[i] = h[i];
            rhs[i] = 6.0 * ((values[i + 1] - values[i]) / h[i] - (values[i] - yp) / hp);
        }
        // Cyclic tridiagonal by Sherman–Morrison: A = T + w zᵀ with the corners
        // A[0][n−1] = sub[0], A[n−1][0] = sup[n−1]; w = (γ, 0, …, 0, sup[n−1]),
        // z = (1, 0, …, 0, sub[0]/γ), γ = −diag[0].
        let gamma = -diag[0];
        let (alpha, beta) = (sup[n - 1], sub[0]);
        let mut diag_t = diag.clone();
        diag_t[0] -= gamma;
        diag_t[n - 1] -= alpha * beta / gamma;
        let x = solve_tridiagonal(&sub, &diag_t, &sup, &rhs);
        let mut w = vec![0.0; n];
        w[0] = gamma;
        w[n - 1] = alpha;
        let q = solve_tridiagonal(&sub, &diag_t, &sup, &w);
        let factor = (x[0] + beta * x[n - 1] / gamma) / (1.0 + q[0] + beta * q[n - 1] / gamma);
        let mut second: Vec<f64> = x.iter().zip(&q).map(|(x, q)| x - factor * q).collect();
        second.push(second[0]);
        Self {
            knots,
            values,
            second,
        }
    }

    /// The last knot.
    pub(super) fn end(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// The value and derivatives at `s` within `[s_0, s_n]` (clamped to it).
    pub(super) fn at(&self, s: f64) -> SplinePoint {
        let n = self.knots.len() - 1;
        let i = self.knots.partition_point(|&k| k <= s).clamp(1, n) - 1;
        let (s0, s1) = (self.knots[i], self.knots[i + 1]);
        let h = s1 - s0;
        let a = ((s1 - s) / h).clamp(0.0, 1.0);
        let b = 1.0 - a;
        let (y0, y1) = (self.values[i], self.values[i + 1]);
        let (m0, m1) = (self.second[i], self.second[i + 1]);
        SplinePoint {
            value: a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            first: (y1 - y0) / h - (3.0 * a * a - 1.0) * h * m0 / 6.0
                + (3.0 * b * b - 1.0) * h * m1 / 6.0,
            second: a * m0 + b * m1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A natural spline reproduces a straight line exactly, and its curvature vanishes at the
    /// ends.
    #[test]
    fn natural_spline_of_a_line_is_the_line() {
        let knots = vec![0.0, 1.0, 3.0, 3.5, 7.0];
        let values: Vec<f64> = knots.iter().map(|s| 2.0 * s - 1.0).collect();
        let spline = CubicSpline::natural(knots, values);
        for k in 0..=70 {
            let s = k as f64 * 0.1;
            let p = spline.at(s);
            assert!((p.value - (2.0 * s - 1.0)).abs() < 1e-12, "{s}");
            assert!((p.first - 2.0).abs() < 1e-12 && p.second.abs() < 1e-12);
        }
    }

    /// A periodic spline through samples of a sine over one period has value, slope and
    /// curvature continuous across the join and stays close to the sine.
    #[test]
    fn periodic_spline_joins_smoothly() {
        let n = 12;
        let tau = std::f64::consts::TAU;
        let knots: Vec<f64> = (0..=n).map(|i| tau * i as f64 / n as f64).collect();
        let values: Vec<f64> = knots.iter().map(|s| s.sin()).collect();
        let spline = CubicSpline::periodic(knots, values);
        let (start, end) = (spline.at(0.0), spline.at(tau - 1e-12));
        assert!((start.value - end.value).abs() < 1e-9);
        assert!((start.first - end.first).abs() < 1e-9);
        assert!((start.second - end.second).abs() < 1e-9);
        // The interpolation error of a cubic spline is O(h⁴ max|y''''|) = (π/6)⁴·5/384 ≈ 1e-3.
        for k in 0..100 {
            let s = tau * k as f64 / 100.0;
            assert!((spline.at(s).value - s.sin()).abs() < 1e-3, "{s}");
            assert!((spline.at(s).first - s.cos()).abs() < 1e-2, "{s}");
        }
    }
}

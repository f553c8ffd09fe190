//! MSS's allocation (BOATS §3, `pseudo-inverse`; SIMotter's): `f = B⁺ τ_c`, then
//! `n_c = sign(f) √|f / k_pos|` clipped to `[n_min, n_max]`.
//!
//! The same coefficient `k_pos` for both signs, as MSS: a reverse thrust is commanded at
//! `√(k_neg / k_pos)` of the speed it needs, and once a speed clips the two propellers no longer
//! produce the requested `τ_X : τ_N` ratio. An azimuth takes two columns of the extended
//! thrust `(f_x, f_y)`, `(1, 0, −l_y)` and `(0, 1, l_x)`; its angle command is
//! `atan2(f_y, f_x)` clamped into its sector, its thrust the projection of `(f_x, f_y)` on it.
//!
//! `B⁺` is the Moore–Penrose inverse of `B` without its zero rows (two fixed propellers push
//! no sway): `Bᵀ (B Bᵀ)⁻¹` for at least as many columns as rows, `(Bᵀ B)⁻¹ Bᵀ` otherwise. A
//! configuration whose `B` lacks full rank has no such inverse and is refused.

use crate::actuator::thruster::{ThrusterKind, ThrusterSpec};

/// The extended configuration matrix of `thrusters`: one column per propeller or tunnel
/// thruster, two per azimuth (`f_x`, `f_y`).
pub fn extended_columns(thrusters: &[ThrusterSpec]) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for t in thrusters {
        match t.kind {
            ThrusterKind::Azimuth { .. } => {
                out.push([1.0, 0.0, -t.l_y]);
                out.push([0.0, 1.0, t.l_x]);
            }
            _ => out.push(t.column(0.0)),
        }
    }
    out
}

/// The inverse of the `n × n` row-major matrix `a` (`n ≤ 3` here) by Gauss–Jordan with partial
/// pivoting, or `None` when a pivot is below `1e-12` of the matrix's largest entry.
fn invert(mut a: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(scale > 0.0 && scale.is_finite()) {
        return None;
    }
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        inv[i * n + i] = 1.0;
    }
    for col in 0..n {
        let pivot =
            (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[pivot * n + col].abs() <= 1e-12 * scale {
            return None;
        }
        for k in 0..n {
            a.swap(col * n + k, pivot * n + k);
            inv.swap(col * n + k, pivot * n + k);
        }
        let p = a[col * n + col];
        for k in 0..n {
            a[col * n + k] /= p;
            inv[col * n + k] /= p;
        }
        for row in 0..n {
            if row != col {
                let factor = a[row * n + col];
                for k in 0..n {
                    a[row * n + k] -= factor * a[col * n + k];
                    inv[row * n + k] -= factor * inv[col * n + k];
                }
            }
        }
    }
    Some(inv)
}

/// `B⁺` of the columns `b` (3 rows each): one row of three per column, `f = B⁺ τ`; `None`
/// when `B` without its zero rows lacks full rank.
pub fn pseudo_inverse(b: &[[f64; 3]]) -> Option<Vec<[f64; 3]>> {
    let m = b.len();
    let rows: Vec<usize> = (0..3).filter(|&r| b.iter().any(|c| c[r] != 0.0)).collect();
    let r = rows.len();
    if m == 0 || r == 0 {
        return None;
    }
    // The reduced matrix Bᵣ (r × m), entry (i, j) = b[j][rows[i]].
    let br = |i: usize, j: usize| b[j][rows[i]];
    let mut out = vec![[0.0; 3]; m];
    if m >= r {
        // Bᵣᵀ (Bᵣ Bᵣᵀ)⁻¹: m × r.
        let mut g = vec![0.0; r * r];
        for i in 0..r {
            for k in 0..r {
                g[i * r + k] = (0..m).map(|j| br(i, j) * br(k, j)).sum();
            }
        }
        let gi = invert(g, r)?;
        for (j, row) in out.iter_mut().enumerate() {
            for k in 0..r {
                row[rows[k]] = (0..r).map(|i| br(i, j) * gi[i * r + k]).sum();
            }
        }
    } else {
        // (Bᵣᵀ Bᵣ)⁻¹ Bᵣᵀ: m × r.
        let mut g = vec![0.0; m * m];
        for j in 0..m {
            for l in 0..m {
                g[j * m + l] = (0..r).map(|i| br(i, j) * br(i, l)).sum();
            }
        }
        let gi = invert(g, m)?;
        for (j, row) in out.iter_mut().enumerate() {
            for k in 0..r {
                row[rows[k]] = (0..m).map(|l| gi[j * m + l] * br(k, l)).sum();
            }
        }
    }
    Some(out)
}

/// The pseudo-inverse allocator of a thruster configuration: `B⁺` of its extended columns.
#[derive(Debug, Clone, PartialEq)]
pub struct PseudoInverse {
    /// `B⁺`, one row per extended column.
    rows: Vec<[f64; 3]>,
}

/// A thruster's command from an allocator: its shaft speed before clipping and, for an
/// azimuth, its angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// The commanded speed before it is clipped to `[n_min, n_max]` (rad/s).
    pub n_c: f64,
    /// The commanded angle (rad; an azimuth's, inside its sector).
    pub alpha_c: f64,
}

impl PseudoInverse {
    /// The allocator of `thrusters`, or `None` when their configuration matrix lacks full
    /// rank.
    pub fn new(thrusters: &[ThrusterSpec]) -> Option<Self> {
        pseudo_inverse(&extended_columns(thrusters)).map(|rows| Self { rows })
    }

    /// The thrusts `B⁺ τ` of the extended columns, into `f` (one per column).
    #[inline]
    pub fn thrusts(&self, tau: [f64; 3], f: &mut [f64]) {
        for (f, row) in f.iter_mut().zip(&self.rows) {
            *f = row[0] * tau[0] + row[1] * tau[1] + row[2] * tau[2];
        }
    }

    /// The commands for `τ_c` into `out` (one per thruster), `scratch` the extended thrusts
    /// (its length the number of extended columns).
    pub fn allocate(
        &self,
        thrusters: &[ThrusterSpec],
        tau: [f64; 3],
        scratch: &mut [f64],
        out: &mut [Command],
    ) {
        self.thrusts(tau, scratch);
        let mut j = 0;
        for (t, cmd) in thrusters.iter().zip(out.iter_mut()) {
            let f = match t.kind {
                ThrusterKind::Azimuth { sector, .. } => {
                    let (fx, fy) = (scratch[j], scratch[j + 1]);
                    j += 2;
                    let alpha = fy.atan2(fx).clamp(sector[0], sector[1]);
                    cmd.alpha_c = alpha;
                    let (s, c) = alpha.sin_cos();
                    fx * c + fy * s
                }
                _ => {
                    j += 1;
                    scratch[j - 1]
                }
            };
            // MSS: n_c = sign(f) √|f / k_pos|, whatever the sign.
            cmd.n_c = (f / t.k_pos).abs().sqrt().copysign(f);
        }
    }

    /// The number of extended columns (the scratch length [`PseudoInverse::allocate`] needs).
    pub fn columns(&self) -> usize {
        self.rows.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pseudo_inverse_inverts_a_square_and_a_wide_matrix() {
        // Two propellers at ∓0.4: B = [[1, 1], [0.4, −0.4]] without its zero sway row.
        let b = [[1.0, 0.0, 0.4], [1.0, 0.0, -0.4]];
        let p = pseudo_inverse(&b).unwrap();
        // B B⁺ = I on (X, N): (1, 0) ↦ f = (0.5, 0.5), (0, 1) ↦ f = (1.25, −1.25).
        assert!((p[0][0] - 0.5).abs() < 1e-15 && (p[1][0] - 0.5).abs() < 1e-15);
        assert!((p[0][2] - 1.25).abs() < 1e-15 && (p[1][2] + 1.25).abs() < 1e-15);
        assert_eq!([p[0][1], p[1][1]], [0.0, 0.0]);
        // Four propellers: B⁺ = Bᵀ (B Bᵀ)⁻¹, and B B⁺ τ = τ.
        let b4 = [
            [1.0, 0.0, 0.4],
            [1.0, 0.0, -0.4],
            [1.0, 0.0, 1.0],
            [1.0, 0.0, -1.0],
        ];
        let p4 = pseudo_inverse(&b4).unwrap();
        let tau = [3.0, 0.0, -2.0];
        let f: Vec<f64> = p4.iter().map(|r| r[0] * tau[0] + r[2] * tau[2]).collect();
        let back = [0, 2].map(|i| (0..4).map(|j| b4[j][i] * f[j]).sum::<f64>());
        assert!((back[0] - 3.0).abs() < 1e-14 && (back[1] + 2.0).abs() < 1e-14);
        // Two propellers on one line give no yaw: refused.
        assert!(pseudo_inverse(&[[1.0, 0.0, 0.4], [1.0, 0.0, 0.4]]).is_none());
    }
}

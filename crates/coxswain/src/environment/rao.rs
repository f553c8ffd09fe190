//! First-order wave force RAOs and mean drift coefficients from a vessel's main dimensions
//! (WORLD §8, "a stated approximation"), tabulated by relative wave direction.
//!
//! **First order: the Froude–Krylov force on a box** of the vessel's length `L`, beam `B` and
//! draft `T` (the undisturbed wave's pressure integrated over the wetted box; Newman 1977,
//! *Marine Hydrodynamics* §6.17; Faltinsen 1990, *Sea Loads on Ships and Offshore Structures*
//! §3). In deep water the pressure is `ρ g A e^{kz} cos(ω t − k (x cos β + y sin β))`; with
//! `β` the direction the waves travel to relative to the bow, `c = cos β`, `s = sin β`,
//! `Z = (1 − e^{−kT}) / k`, `sinc x = sin x / x` and `J(κ, ℓ) = 2 (sin(κℓ/2) − (κℓ/2) cos(κℓ/2)) / κ²`,
//! the complex amplitudes per unit wave amplitude, relative to the elevation at the box's
//! centre (the vessel's origin), are
//!
//! ```text
//! F_X = 2i ρ g Z B sinc(k B s / 2) sin(k L c / 2)
//! F_Y = 2i ρ g Z L sinc(k L c / 2) sin(k B s / 2)
//! F_N = 2 ρ g Z (sin(k B s / 2) J(k c, L) − sin(k L c / 2) J(k s, B))
//! ```
//!
//! (`τ = Re(A F e^{iΦ})`, `Φ` the wave's phase at the vessel). For long waves
//! `F_X → i ρ g L B T k c`: `−ρ g ∇ ∂ζ/∂x`, the pressure gradient over the displaced volume. It
//! leaves out diffraction and radiation, so it overestimates short waves' loads on a real hull
//! less than it misses their resonances; a vessel file's own RAOs are better when known.
//!
//! **Mean drift: the short-wave asymptote of a wall-sided hull** (Faltinsen 1990 §5.2:
//! `F̄ = ½ ρ g A² ∫ sin²θ n dl` over the side the waves meet), per unit amplitude squared,
//! `T_X = ½ ρ g B c |c|`, `T_Y = ½ ρ g L s |s|`, `T_N = 0` (the box is symmetric), scaled by the
//! part of the wave's energy flux above the keel, `1 − e^{−2kT}` (long waves pass under the
//! hull and push it less). The drift pushes the vessel the way the waves travel.

use std::f64::consts::PI;

use super::spectrum::G;

/// Sea water density (kg/m³).
pub const RHO_WATER: f64 = 1025.0;

/// The relative directions the tables are sampled at: every 5°, from 0 to 355°.
pub const HEADING_BINS: usize = 72;

/// The main dimensions the approximations take (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullDimensions {
    /// Length `L` (waterline).
    pub length: f64,
    /// Beam `B`.
    pub beam: f64,
    /// Draft `T`.
    pub draft: f64,
}

/// `sin x / x`.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// `J(κ, ℓ) = ∫_{−ℓ/2}^{ℓ/2} x sin(κ x) dx = 2 (sin(κℓ/2) − (κℓ/2) cos(κℓ/2)) / κ²`, by its
/// series `ℓ³ κ/12 (1 − (κℓ/2)²/10 + (κℓ/2)⁴/280)` for small `κℓ`.
fn moment_integral(kappa: f64, l: f64) -> f64 {
    let x = 0.5 * kappa * l;
    if x.abs() < 1e-2 {
        let x2 = x * x;
        l * l * l * kappa / 12.0 * (1.0 - x2 / 10.0 + x2 * x2 / 280.0)
    } else {
        2.0 * (x.sin() - x * x.cos()) / (kappa * kappa)
    }
}

impl HullDimensions {
    /// The Froude–Krylov box force RAOs `(F_X, F_Y, F_N)` as `(re, im)` per unit wave
    /// amplitude (N/m, N/m, N·m/m) at `ω` (rad/s) and relative direction `β` (rad).
    pub fn froude_krylov(&self, omega: f64, beta: f64) -> [(f64, f64); 3] {
        let k = omega * omega / G;
        let (s, c) = beta.sin_cos();
        let (l, b, t) = (self.length, self.beam, self.draft);
        let z = if k * t < 1e-8 {
            t
        } else {
            -(-k * t).exp_m1() / k
        };
        let rg = RHO_WATER * G * z;
        let fx = 2.0 * rg * b * sinc(0.5 * k * b * s) * (0.5 * k * l * c).sin();
        let fy = 2.0 * rg * l * sinc(0.5 * k * l * c) * (0.5 * k * b * s).sin();
        let fn_ = 2.0
            * rg
            * ((0.5 * k * b * s).sin() * moment_integral(k * c, l)
                - (0.5 * k * l * c).sin() * moment_integral(k * s, b));
        [(0.0, fx), (0.0, fy), (fn_, 0.0)]
    }

    /// The mean drift per unit amplitude squared `(T_X, T_Y)` (N/m², N/m²) at `ω` and
    /// relative direction `β`.
    pub fn drift(&self, omega: f64, beta: f64) -> [f64; 2] {
        let k = omega * omega / G;
        let (s, c) = beta.sin_cos();
        let flux = -(-2.0 * k * self.draft).exp_m1();
        let half = 0.5 * RHO_WATER * G * flux;
        [
            half * self.beam * c * c.abs(),
            half * self.length * s * s.abs(),
        ]
    }
}

/// Where the waves take their first-order force RAOs and drift coefficients from: the box
/// approximations of a hull's main dimensions ([`HullDimensions`]) or a vessel's own table
/// ([`super::rao_table::ForceRaoTable`]).
pub trait RaoSource {
    /// The force RAOs `(F_X, F_Y, F_N)` as `(re, im)` per unit wave amplitude (N/m, N/m,
    /// N·m/m) at `ω` (rad/s) and relative direction `β` (rad, the direction the waves travel
    /// to relative to the bow).
    fn raos(&self, omega: f64, beta: f64) -> [(f64, f64); 3];

    /// The mean drift per unit amplitude squared `(T_X, T_Y)` (N/m²) at `ω` and `β`.
    fn drift(&self, omega: f64, beta: f64) -> [f64; 2];
}

impl RaoSource for HullDimensions {
    fn raos(&self, omega: f64, beta: f64) -> [(f64, f64); 3] {
        self.froude_krylov(omega, beta)
    }

    fn drift(&self, omega: f64, beta: f64) -> [f64; 2] {
        HullDimensions::drift(self, omega, beta)
    }
}

/// One component's loads per unit amplitude at one relative direction, as the wave sums use
/// them: `[F_X re, F_X im, F_Y re, F_Y im, F_N re, F_N im, √|T_X|, sign(T_X) √|T_X|, √|T_Y|,
/// sign(T_Y) √|T_Y|]`.
pub type ComponentLoads = [f64; 10];

/// The relative direction of heading bin `bin` (rad): `2π bin / HEADING_BINS`.
pub fn bin_heading(bin: usize) -> f64 {
    2.0 * PI * bin as f64 / HEADING_BINS as f64
}

/// [`ComponentLoads`] of `source` at `ω`, for each of the [`HEADING_BINS`] relative
/// directions ([`bin_heading`]).
pub fn component_table(source: &dyn RaoSource, omega: f64) -> Vec<ComponentLoads> {
    (0..HEADING_BINS)
        .map(|bin| {
            let beta = bin_heading(bin);
            let [x, y, n] = source.raos(omega, beta);
            let [tx, ty] = source.drift(omega, beta);
            let root = |t: f64| t.abs().sqrt();
            [
                x.0,
                x.1,
                y.0,
                y.1,
                n.0,
                n.1,
                root(tx),
                tx.signum() * root(tx),
                root(ty),
                ty.signum() * root(ty),
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const HULL: HullDimensions = HullDimensions {
        length: 32.0,
        beam: 7.0,
        draft: 1.1,
    };

    /// The box integrals against a direct midpoint quadrature of the pressure over the wetted
    /// surface.
    #[test]
    fn froude_krylov_box_equals_the_integrated_pressure() {
        let n = 400;
        for (omega, beta) in [(0.4, 0.3), (0.9, 2.0), (1.7, -0.8), (2.5, 1.2)] {
            let k: f64 = omega * omega / G;
            let (s, c) = f64::sin_cos(beta);
            let (l, b, t) = (HULL.length, HULL.beam, HULL.draft);
            // Complex pressure per unit amplitude at (x, y, z): ρ g e^{kz} e^{−ik(xc + ys)}.
            let p = |x: f64, y: f64, z: f64| {
                let a = -k * (x * c + y * s);
                let m = RHO_WATER * G * (k * z).exp();
                (m * a.cos(), m * a.sin())
            };
            let (mut fx, mut fy, mut fn_) = ((0.0, 0.0), (0.0, 0.0), (0.0, 0.0));
            let add = |acc: &mut (f64, f64), v: (f64, f64), w: f64| {
                acc.0 += v.0 * w;
                acc.1 += v.1 * w;
            };
            for i in 0..n {
                let z = -t * (i as f64 + 0.5) / n as f64;
                let dz = t / n as f64;
                for j in 0..n {
                    // Sides y = ±B/2 (outward normal ±y): F_y = −∫ p n_y, N = ∫ x dF_y.
                    let x = -0.5 * l + l * (j as f64 + 0.5) / n as f64;
                    let da = l / n as f64 * dz;
                    let (pp, pm) = (p(x, 0.5 * b, z), p(x, -0.5 * b, z));
                    let net = (pm.0 - pp.0, pm.1 - pp.1);
                    add(&mut fy, net, da);
                    add(&mut fn_, net, x * da);
                    // Ends x = ±L/2: F_x = −∫ p n_x, N = −∫ y dF_x.
                    let y = -0.5 * b + b * (j as f64 + 0.5) / n as f64;
                    let da = b / n as f64 * dz;
                    let (pp, pm) = (p(0.5 * l, y, z), p(-0.5 * l, y, z));
                    let net = (pm.0 - pp.0, pm.1 - pp.1);
                    add(&mut fx, net, da);
                    add(&mut fn_, net, -y * da);
                }
            }
            let got = HULL.froude_krylov(omega, beta);
            let scale = RHO_WATER * G * t * l;
            for (i, (g, want)) in got.iter().zip([fx, fy, fn_]).enumerate() {
                // Midpoint quadrature on 400 × 400 cells: far below 1e-4 of the scale.
                let tol = 1e-4 * scale * if i == 2 { l } else { 1.0 };
                assert!(
                    (g.0 - want.0).abs() < tol && (g.1 - want.1).abs() < tol,
                    "{g:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn drift_pushes_the_way_the_waves_travel_and_is_symmetric() {
        for i in 0..72 {
            let beta = 0.1 + i as f64 * 0.087;
            let [tx, ty] = HULL.drift(1.0, beta);
            assert!(tx * beta.cos() >= 0.0 && ty * beta.sin() >= 0.0);
            let [mx, my] = HULL.drift(1.0, -beta);
            assert!((mx - tx).abs() < 1e-9 && (my + ty).abs() < 1e-9);
        }
        // Short waves: the full wall-sided asymptote ½ ρ g L in beam seas.
        // (ω = 20 rad/s: 2kT = 90, the flux factor 1 to 1e-39.)
        let [_, ty] = HULL.drift(20.0, PI / 2.0);
        assert!((ty - 0.5 * RHO_WATER * G * HULL.length).abs() < 1e-6 * ty);
    }
}

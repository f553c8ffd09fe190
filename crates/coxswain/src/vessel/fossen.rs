//! Fossen-form vessel data (WORLD §1): `M ν̇ + C(ν) ν + D(ν) ν = τ + τ_e + f(ν)`.

use super::crossflow::{CrossFlow, CrossFlowSpec};
use super::state::{VesselParams, VesselState};
use crate::params::Violation;

/// The nonlinear hydrodynamic damping coefficients of WORLD §1.2, with the signs of the
/// published hydrodynamic derivatives (negative for damping). They enter `D(ν)` as
///
/// ```text
/// d11 += −X_|u|u |u| − X_uuu u²
/// d22 += −Y_|v|v |v| − Y_|r|v |r|      d23 += −Y_|v|r |v| − Y_|r|r |r|
/// d32 += −N_|v|v |v| − N_|r|v |r|      d33 += −N_|v|r |v| − N_|r|r |r|
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NonlinearDamping {
    /// `X_|u|u` (kg/m).
    pub x_abs_u_u: f64,
    /// `X_uuu` (kg·s/m²).
    pub x_uuu: f64,
    /// `Y_|v|v` (kg/m).
    pub y_abs_v_v: f64,
    /// `Y_|r|v` (kg).
    pub y_abs_r_v: f64,
    /// `Y_|v|r` (kg).
    pub y_abs_v_r: f64,
    /// `Y_|r|r` (kg·m).
    pub y_abs_r_r: f64,
    /// `N_|v|v` (kg).
    pub n_abs_v_v: f64,
    /// `N_|r|v` (kg·m).
    pub n_abs_r_v: f64,
    /// `N_|v|r` (kg·m).
    pub n_abs_v_r: f64,
    /// `N_|r|r` (kg·m²).
    pub n_abs_r_r: f64,
}

impl NonlinearDamping {
    /// The coefficients by name, in declaration order.
    pub fn fields(&self) -> [(&'static str, f64); 10] {
        [
            ("x_abs_u_u", self.x_abs_u_u),
            ("x_uuu", self.x_uuu),
            ("y_abs_v_v", self.y_abs_v_v),
            ("y_abs_r_v", self.y_abs_r_v),
            ("y_abs_v_r", self.y_abs_v_r),
            ("y_abs_r_r", self.y_abs_r_r),
            ("n_abs_v_v", self.n_abs_v_v),
            ("n_abs_r_v", self.n_abs_r_v),
            ("n_abs_v_r", self.n_abs_v_r),
            ("n_abs_r_r", self.n_abs_r_r),
        ]
    }

    /// Whether every coefficient is zero (the damping is then linear).
    pub fn is_zero(&self) -> bool {
        self.fields().iter().all(|(_, c)| *c == 0.0)
    }
}

/// A vessel's data in Fossen's form, before it is checked: the inertia `M` (rigid body plus
/// added mass), the linear damping `D_L`, the nonlinear damping coefficients and, optionally,
/// the hull's cross-flow drag (BOATS §1.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VesselSpec {
    /// `M`: symmetric, positive definite (kg, kg·m, kg·m²).
    pub mass: [[f64; 3]; 3],
    /// `D_L`: the linear damping (kg/s, kg·m/s, kg·m²/s).
    pub linear_damping: [[f64; 3]; 3],
    /// The nonlinear part of `D(ν)`.
    pub nonlinear: NonlinearDamping,
    /// The hull's strip-theory cross-flow drag `τ_cf(ν)` (BOATS §1.2), a force beside
    /// `−D(ν)ν` in [`Vessel::internal_forces`]; `None` (every named vessel): no such term.
    pub crossflow: Option<CrossFlowSpec>,
}

impl VesselSpec {
    /// The paper's supply vessel (SPEC §1, WORLD §1.1): [`VesselParams::SUPPLY_VESSEL`] on the
    /// diagonal, no coupling, linear damping only.
    pub fn supply() -> Self {
        Self::diagonal(&VesselParams::SUPPLY_VESSEL)
    }

    /// CyberShip II (WORLD §1.2; Skjetne, Fossen and Kokotović 2004), the 1:70 model of a
    /// supply ship (L = 1.255 m), from its published parameters: `m = 23.8 kg`,
    /// `I_z = 1.76 kg·m²`, `x_g = 0.046 m`, `X_u̇ = −2`, `Y_v̇ = −10`, `Y_ṙ = N_v̇ = 0`,
    /// `N_ṙ = −1`, so `m11 = m − X_u̇ = 25.8`, `m22 = m − Y_v̇ = 33.8`,
    /// `m23 = m32 = m x_g − Y_ṙ = 1.0948`, `m33 = I_z − N_ṙ = 2.76`; the linear damping
    /// `d11 = −X_u = 0.72253`, `d22 = −Y_v = 0.88965`, `d23 = −Y_r = 7.25`,
    /// `d32 = −N_v = −0.0313`, `d33 = −N_r = 1.9`, and the nonlinear coefficients of the table.
    ///
    /// The published linear damping is not symmetric, and its symmetric part is indefinite
    /// (`4 d22 d33 = 6.76 < (d23 + d32)² = 52.1`): near rest, with sway and yaw of opposite
    /// signs, `νᵀ D(ν) ν` is slightly negative (at most −0.024 W, for `|v| < 0.17 m/s`,
    /// `|r| < 0.37 rad/s`); the nonlinear sway damping makes it dissipative beyond.
    pub fn cybership2() -> Self {
        let (m, i_z, x_g) = (23.8, 1.76, 0.046);
        let (x_u_dot, y_v_dot, y_r_dot, n_r_dot) = (-2.0, -10.0, 0.0, -1.0);
        let m23 = m * x_g - y_r_dot;
        Self {
            mass: [
                [m - x_u_dot, 0.0, 0.0],
                [0.0, m - y_v_dot, m23],
                [0.0, m23, i_z - n_r_dot],
            ],
            linear_damping: [
                [0.72253, 0.0, 0.0],
                [0.0, 0.88965, 7.250],
                [0.0, -0.03130, 1.900],
            ],
            nonlinear: NonlinearDamping {
                x_abs_u_u: -1.32742,
                x_uuu: -5.86643,
                y_abs_v_v: -36.47287,
                y_abs_r_v: -0.805,
                y_abs_v_r: -0.845,
                y_abs_r_r: -3.450,
                n_abs_v_v: 3.95645,
                n_abs_r_v: 0.130,
                n_abs_v_r: 0.080,
                n_abs_r_r: -0.750,
            },
            crossflow: None,
        }
    }

    /// The diagonal model (1d)–(1f): `M = diag(m11, m22, m33)`, `D = diag(d11, d22, d33)`.
    pub fn diagonal(p: &VesselParams) -> Self {
        Self {
            mass: [[p.m11, 0.0, 0.0], [0.0, p.m22, 0.0], [0.0, 0.0, p.m33]],
            linear_damping: [[p.d11, 0.0, 0.0], [0.0, p.d22, 0.0], [0.0, 0.0, p.d33]],
            nonlinear: NonlinearDamping::default(),
            crossflow: None,
        }
    }

    /// The same data with the hull's cross-flow drag `crossflow` (BOATS §1.2).
    pub fn with_crossflow(self, crossflow: CrossFlowSpec) -> Self {
        Self {
            crossflow: Some(crossflow),
            ..self
        }
    }

    /// Every rule the data breaks: all entries finite, `M` symmetric and positive definite,
    /// and the cross-flow drag's dimensions finite and positive (named `crossflow.L` …).
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = self.matrix_violations();
        if let Some(cf) = &self.crossflow {
            out.extend(cf.violations());
        }
        out
    }

    /// The rules of `M`, `D_L` and the nonlinear coefficients.
    fn matrix_violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (i, row) in self.mass.iter().enumerate() {
            for (j, &m) in row.iter().enumerate() {
                Violation::check_finite(&mut out, &format!("m{}{}", i + 1, j + 1), m);
            }
        }
        for (i, row) in self.linear_damping.iter().enumerate() {
            for (j, &d) in row.iter().enumerate() {
                Violation::check_finite(&mut out, &format!("d{}{}", i + 1, j + 1), d);
            }
        }
        for (name, c) in self.nonlinear.fields() {
            Violation::check_finite(&mut out, name, c);
        }
        if !out.is_empty() {
            return out;
        }
        let m = &self.mass;
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if m[i][j] != m[j][i] {
                out.push(Violation::new(
                    format!("m{}{}", j + 1, i + 1),
                    m[j][i],
                    format!(
                        "must equal m{}{} = {} (M is symmetric)",
                        i + 1,
                        j + 1,
                        m[i][j]
                    ),
                ));
            }
        }
        // Positive definite: every pivot of M = L D Lᵀ is > 0 (pivots, unlike leading minors,
        // do not underflow for small but valid masses).
        let d1 = m[0][0];
        let l21 = m[1][0] / d1;
        let l31 = m[2][0] / d1;
        let d2 = m[1][1] - l21 * m[1][0];
        let l32 = (m[2][1] - l31 * m[1][0]) / d2;
        let d3 = m[2][2] - l31 * m[2][0] - l32 * l32 * d2;
        if let Some(k) = [d1, d2, d3].iter().position(|d| d.is_nan() || *d <= 0.0) {
            out.push(Violation::new(
                "mass",
                [d1, d2, d3][k],
                format!(
                    "M must be positive definite: pivot {} of its LDLᵀ factorisation is not > 0",
                    k + 1
                ),
            ));
        }
        out
    }

    /// Checks the data; the only way to make a [`Vessel`].
    pub fn check(self) -> Result<Vessel, InvalidVessel> {
        let violations = self.violations();
        if !violations.is_empty() {
            return Err(InvalidVessel(violations));
        }
        let m = &self.mass;
        let l = &self.linear_damping;
        let diagonal_mass = m[0][1] == 0.0 && m[0][2] == 0.0 && m[1][2] == 0.0;
        let off_diagonal_damping = (0..3).any(|i| (0..3).any(|j| i != j && l[i][j] != 0.0));
        let inverse = (!diagonal_mass).then(|| inverse3(m));
        let crossflow = self
            .crossflow
            .map(|c| c.check().map_err(InvalidVessel))
            .transpose()?;
        Ok(Vessel {
            spec: self,
            inverse,
            coupled: !diagonal_mass
                || off_diagonal_damping
                || !self.nonlinear.is_zero()
                || crossflow.is_some(),
            crossflow,
        })
    }
}

/// The determinant of a 3×3 matrix (cofactor expansion along the first row).
fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// The inverse of a 3×3 matrix by its adjugate (the caller ensures `det ≠ 0`).
fn inverse3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det = det3(m);
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let mut inv = [[0.0; 3]; 3];
    for (i, row) in inv.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            // (M⁻¹)_ij = cofactor_ji / det.
            *x = c(j, i) / det;
        }
    }
    inv
}

/// The error of checking vessel data that breaks rules.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid vessel: {}", crate::params::join_violations(.0))]
pub struct InvalidVessel(pub Vec<Violation>);

/// A checked vessel: `M` symmetric positive definite, every coefficient finite.
///
/// For a diagonal `M` and `D` the dynamics are evaluated by the paper's own expressions
/// (1d)–(1f), divisions included, so the supply vessel's runs are those of SPEC §9 to the bit;
/// otherwise by the general Fossen form, which equals them in exact arithmetic (a test checks
/// the two paths agree to rounding). A vessel with cross-flow drag (BOATS §1.2) always takes
/// the general form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vessel {
    spec: VesselSpec,
    /// `M⁻¹`, for a non-diagonal `M` (a diagonal one is divided by, axis by axis).
    inverse: Option<[[f64; 3]; 3]>,
    /// Whether any off-diagonal inertia or damping, any nonlinear damping, or cross-flow drag
    /// is present.
    coupled: bool,
    /// The hull's cross-flow drag, checked.
    crossflow: Option<CrossFlow>,
}

impl Vessel {
    /// The paper's supply vessel (SPEC §1).
    pub fn supply() -> Self {
        VesselSpec::supply()
            .check()
            .expect("the supply vessel's data are valid")
    }

    /// CyberShip II (WORLD §1.2): [`VesselSpec::cybership2`].
    pub fn cybership2() -> Self {
        VesselSpec::cybership2()
            .check()
            .expect("CyberShip II's data are valid")
    }

    /// The data the vessel was checked from.
    pub fn spec(&self) -> &VesselSpec {
        &self.spec
    }

    /// Whether `M` and `D_L` are diagonal, the damping linear and the hull without cross-flow
    /// drag: the paper's expressions (1d)–(1f) apply.
    pub fn is_diagonal(&self) -> bool {
        !self.coupled
    }

    /// The inertia `M`.
    pub fn mass(&self) -> &[[f64; 3]; 3] {
        &self.spec.mass
    }

    /// The general Fossen-form path, even for diagonal data (for tests of the fast path).
    pub fn general(mut self) -> Self {
        self.coupled = true;
        self.inverse = Some(inverse3(&self.spec.mass));
        self
    }

    /// `C(ν)` (WORLD §1) for the symmetric `M`: `[[0, 0, −a], [0, 0, b], [a, −b, 0]]` with
    /// `a = m21 u + m22 v + m23 r`, `b = m11 u + m12 v + m13 r`; skew-symmetric, so
    /// `νᵀ C(ν) ν = 0`.
    pub fn coriolis(&self, nu: [f64; 3]) -> [[f64; 3]; 3] {
        let m = &self.spec.mass;
        let [u, v, r] = nu;
        let a = m[1][0] * u + m[1][1] * v + m[1][2] * r;
        let b = m[0][0] * u + m[0][1] * v + m[0][2] * r;
        [[0.0, 0.0, -a], [0.0, 0.0, b], [a, -b, 0.0]]
    }

    /// The hull's cross-flow drag (BOATS §1.2), if it has one.
    pub fn crossflow(&self) -> Option<&CrossFlow> {
        self.crossflow.as_ref()
    }

    /// `D(ν) = D_L + D_n(ν)` (WORLD §1.2). The cross-flow drag is not part of it: it is a
    /// force of its own, `τ_cf(ν)` ([`CrossFlow::forces`]), which
    /// [`Vessel::internal_forces`] adds.
    pub fn damping(&self, nu: [f64; 3]) -> [[f64; 3]; 3] {
        let mut d = self.spec.linear_damping;
        let n = &self.spec.nonlinear;
        let [u, v, r] = nu;
        let (au, av, ar) = (u.abs(), v.abs(), r.abs());
        d[0][0] += -n.x_abs_u_u * au - n.x_uuu * u * u;
        d[1][1] += -n.y_abs_v_v * av - n.y_abs_r_v * ar;
        d[1][2] += -n.y_abs_v_r * av - n.y_abs_r_r * ar;
        d[2][1] += -n.n_abs_v_v * av - n.n_abs_r_v * ar;
        d[2][2] += -n.n_abs_v_r * av - n.n_abs_r_r * ar;
        d
    }

    /// The known internal forces `−C(ν) ν − D(ν) ν + τ_cf(ν)` (N, N, N·m), `τ_cf` the hull's
    /// cross-flow drag when it has one (BOATS §1.2), at the velocity `nu` given (the plant
    /// passes the velocity through the water, `ν_r`, in a current).
    ///
    /// For diagonal data: `(m22 v r − d11 u, −m11 u r − d22 v, (m11 − m22) u v − d33 r)`,
    /// the right-hand sides of (1d)–(1f). Otherwise `−C(ν)ν` is evaluated as
    /// `(a r, −b r, (m11 − m22) u v + m12 (v² − u²) + (m13 v − m23 u) r)` (the same expression
    /// expanded), `D(ν) ν` as the matrix product, and `τ_cf` as its strip sums.
    #[inline(always)]
    pub fn internal_forces(&self, nu: [f64; 3]) -> [f64; 3] {
        if self.coupled {
            return self.coupled_internal_forces(nu);
        }
        let m = &self.spec.mass;
        let d = &self.spec.linear_damping;
        let [u, v, r] = nu;
        [
            m[1][1] * v * r - d[0][0] * u,             // (1d)
            -m[0][0] * u * r - d[1][1] * v,            // (1e)
            (m[0][0] - m[1][1]) * u * v - d[2][2] * r, // (1f)
        ]
    }

    /// [`Vessel::internal_forces`] in the general Fossen form (kept out of line, so that the
    /// diagonal path inlined into every RK4 stage stays small).
    #[inline(never)]
    fn coupled_internal_forces(&self, nu: [f64; 3]) -> [f64; 3] {
        let m = &self.spec.mass;
        let [u, v, r] = nu;
        let a = m[1][0] * u + m[1][1] * v + m[1][2] * r;
        let b = m[0][0] * u + m[0][1] * v + m[0][2] * r;
        let coriolis = [
            a * r,
            -b * r,
            (m[0][0] - m[1][1]) * u * v
                + m[0][1] * (v * v - u * u)
                + (m[0][2] * v - m[1][2] * u) * r,
        ];
        let d = self.damping(nu);
        let mut out = coriolis;
        for (o, row) in out.iter_mut().zip(&d) {
            *o -= row[0] * u + row[1] * v + row[2] * r;
        }
        if let Some(cf) = &self.crossflow {
            let f = cf.forces(nu);
            out[1] += f[1];
            out[2] += f[2];
        }
        out
    }

    /// `ν̇ = M⁻¹ rhs` for the body force `rhs` (N, N, N·m).
    #[inline(always)]
    pub fn accelerations(&self, rhs: [f64; 3]) -> [f64; 3] {
        match &self.inverse {
            None => {
                // Divisions, not a multiplication by 1/m_ii: that was measured at about 1 %
                // of a step, and it moves the plant's trajectory in its last bits, which
                // flipped a borderline MPC run of the realistic study.
                let m = &self.spec.mass;
                [rhs[0] / m[0][0], rhs[1] / m[1][1], rhs[2] / m[2][2]]
            }
            Some(inv) => inv.map(|row| row[0] * rhs[0] + row[1] * rhs[1] + row[2] * rhs[2]),
        }
    }

    /// The time derivative of the state for the external body force
    /// `forces = τ + τ_e + f` (N, N, N·m): `η̇ = R(φ) ν`, `ν̇ = M⁻¹ (forces − C(ν)ν − D(ν)ν)`.
    pub fn derivative(&self, s: &VesselState, forces: [f64; 3]) -> [f64; 6] {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.derivative_with_heading_trig(s, forces, sin_phi, cos_phi)
    }

    /// [`Vessel::derivative`] with `sin φ`, `cos φ` of the state's heading already computed.
    #[inline(always)]
    pub fn derivative_with_heading_trig(
        &self,
        s: &VesselState,
        forces: [f64; 3],
        sin_phi: f64,
        cos_phi: f64,
    ) -> [f64; 6] {
        let n = self.internal_forces(s.nu());
        let a = self.accelerations([n[0] + forces[0], n[1] + forces[1], n[2] + forces[2]]);
        [
            s.u * cos_phi - s.v * sin_phi, // (1a)
            s.u * sin_phi + s.v * cos_phi, // (1b)
            s.r,                           // (1c)
            a[0],                          // (1d)
            a[1],                          // (1e)
            a[2],                          // (1f)
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coupled_spec() -> VesselSpec {
        // A CyberShip-II-like coupled hull (WORLD §1.2's inertia; damping at rest).
        VesselSpec {
            mass: [[25.8, 0.0, 0.0], [0.0, 33.8, 1.0948], [0.0, 1.0948, 2.76]],
            linear_damping: [
                [0.72253, 0.0, 0.0],
                [0.0, 0.88965, 7.25],
                [0.0, -0.0313, 1.9],
            ],
            nonlinear: NonlinearDamping {
                x_abs_u_u: -1.32742,
                x_uuu: -5.86643,
                y_abs_v_v: -36.47287,
                y_abs_r_v: -0.805,
                y_abs_v_r: -0.845,
                y_abs_r_r: -3.45,
                n_abs_v_v: 3.95645,
                n_abs_r_v: 0.13,
                n_abs_v_r: 0.08,
                n_abs_r_r: -0.75,
            },
            crossflow: None,
        }
    }

    /// A deterministic spread of velocities (no RNG needed for a handful of points).
    fn velocities() -> impl Iterator<Item = [f64; 3]> {
        (0..200).map(|i| {
            let x = i as f64;
            [
                (0.37 * x).sin() * 2.0,
                (0.91 * x).cos() * 0.7,
                (0.53 * x).sin() * 0.4,
            ]
        })
    }

    #[test]
    fn coriolis_does_no_work_and_internal_forces_match_the_matrices() {
        let vessel = coupled_spec().check().unwrap();
        for nu in velocities() {
            let c = vessel.coriolis(nu);
            let d = vessel.damping(nu);
            let prod =
                |m: [[f64; 3]; 3]| m.map(|row| row[0] * nu[0] + row[1] * nu[1] + row[2] * nu[2]);
            let (cn, dn) = (prod(c), prod(d));
            let work: f64 = (0..3).map(|i| nu[i] * cn[i]).sum();
            let scale: f64 = (0..3).map(|i| (nu[i] * cn[i]).abs()).sum::<f64>() + 1e-300;
            assert!(work.abs() <= 1e-14 * scale.max(1.0), "ν·Cν = {work:e}");
            let f = vessel.internal_forces(nu);
            for i in 0..3 {
                let want = -cn[i] - dn[i];
                assert!(
                    (f[i] - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{i}: {} vs {want}",
                    f[i]
                );
            }
        }
    }

    #[test]
    fn accelerations_invert_the_mass_matrix() {
        let vessel = coupled_spec().check().unwrap();
        let m = vessel.mass();
        let rhs = [2.0, -0.3, 0.1];
        let a = vessel.accelerations(rhs);
        for i in 0..3 {
            let back: f64 = (0..3).map(|j| m[i][j] * a[j]).sum();
            assert!((back - rhs[i]).abs() < 1e-14, "{i}: {back} vs {}", rhs[i]);
        }
    }

    /// The diagonal fast path is the general Fossen form: equal to the last few ulps.
    #[test]
    fn diagonal_fast_path_equals_the_general_form() {
        let fast = Vessel::supply();
        let general = fast.general();
        for nu in velocities() {
            let nu = [nu[0] * 3.0, nu[1], nu[2] * 0.1];
            let (a, b) = (fast.internal_forces(nu), general.internal_forces(nu));
            for i in 0..3 {
                assert!(
                    (a[i] - b[i]).abs() <= 4.0 * f64::EPSILON * a[i].abs().max(1e-9),
                    "{i}: {} vs {}",
                    a[i],
                    b[i]
                );
            }
            let (x, y) = (fast.accelerations(a), general.accelerations(a));
            for i in 0..3 {
                assert!(
                    (x[i] - y[i]).abs() <= 4.0 * f64::EPSILON * x[i].abs(),
                    "{i}"
                );
            }
        }
    }

    /// Cross-flow drag joins the general form as a force beside `−C(ν)ν − D(ν)ν`; the same
    /// vessel without it keeps the diagonal fast path.
    #[test]
    fn crossflow_is_added_to_the_general_form() {
        use crate::vessel::crossflow::DragCoefficient;
        let cf = CrossFlowSpec::new(32.0, 7.0, 1.1, DragCoefficient::Hoerner);
        let with = VesselSpec::supply().with_crossflow(cf).check().unwrap();
        let plain = Vessel::supply();
        assert!(plain.is_diagonal() && plain.crossflow().is_none());
        assert!(!with.is_diagonal());
        let strips = cf.check().unwrap();
        for nu in velocities() {
            let nu = [nu[0] * 3.0, nu[1] * 4.0, nu[2] * 0.2];
            let (a, b, c) = (
                with.internal_forces(nu),
                plain.general().internal_forces(nu),
                strips.forces(nu),
            );
            assert_eq!(a[0], b[0], "{nu:?}: no surge force");
            for i in 1..3 {
                assert_eq!(a[i], b[i] + c[i], "{i}: {nu:?}");
            }
        }
        let mut bad = cf;
        bad.draft = -1.0;
        let err = VesselSpec::supply()
            .with_crossflow(bad)
            .check()
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("crossflow.T = -1: must be finite and > 0"),
            "{err}"
        );
    }

    #[test]
    fn bad_inertia_is_refused_with_every_problem_named() {
        let mut spec = coupled_spec();
        spec.mass[2][1] = 2.0;
        let err = spec.check().unwrap_err().to_string();
        assert!(err.contains("m32 = 2: must equal m23 = 1.0948"), "{err}");
        let mut spec = coupled_spec();
        spec.mass[1][2] = 20.0;
        spec.mass[2][1] = 20.0;
        let err = spec.check().unwrap_err().to_string();
        // Pivot 3 of LDLᵀ: m33 − m23² / m22 = 2.76 − 400 / 33.8 < 0.
        assert!(
            err.contains("positive definite") && err.contains("pivot 3"),
            "{err}"
        );
        let mut spec = coupled_spec();
        spec.mass[0][0] = f64::NAN;
        assert!(
            spec.check()
                .unwrap_err()
                .to_string()
                .contains("m11 = NaN: must be finite")
        );
    }
}

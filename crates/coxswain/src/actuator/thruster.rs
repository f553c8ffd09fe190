//! One thruster of BOATS §2 (docs/spec-boats.md): where it sits, which way it pushes, its
//! thrust curve and its shaft dynamics.
//!
//! A thruster at `(l_x, l_y)` in the body frame produces the force `f` along its axis, whose
//! column of the configuration matrix `B` (rows surge `X`, sway `Y`, yaw `N`) is
//!
//! ```text
//! fixed propeller (axis x):   (1, 0, −l_y)
//! tunnel thruster (axis y):   (0, 1, l_x)
//! azimuth at angle α:         (cos α, sin α, l_x sin α − l_y cos α)
//! ```
//!
//! Its thrust from the shaft speed `n` (rad/s), saturated first to `[n_min, n_max]`, is
//! `f = k_pos n |n|` for `n > 0` and `f = k_neg n |n|` for `n ≤ 0`. The shaft follows its
//! command `n_c` as SIMotter's does: `n` is held over the controller period `h`, and after it
//! `n ← sat(n + (h / T_n)(n_c − n))` (`h / T_n ≤ 1`; `T_n = 0`: the command at once). An
//! azimuth's angle follows its command at a rate limit within its sector, held over the
//! period in the same way.

use crate::params::Violation;

/// What kind of thruster, and for an azimuth its sector and rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThrusterKind {
    /// A fixed propeller pushing along the body's x axis.
    Propeller,
    /// A tunnel thruster pushing along the body's y axis.
    Tunnel,
    /// An azimuth thruster at an angle `α` from the x axis (towards y).
    Azimuth {
        /// The sector `[α_min, α_max]` (rad) the angle stays in.
        sector: [f64; 2],
        /// The angle's rate limit (rad/s; `inf` for none).
        rate: f64,
        /// The angle at `t = 0` (rad), inside the sector.
        initial: f64,
    },
}

impl ThrusterKind {
    /// The name in files: `"propeller"`, `"tunnel"` or `"azimuth"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Propeller => "propeller",
            Self::Tunnel => "tunnel",
            Self::Azimuth { .. } => "azimuth",
        }
    }
}

/// One thruster's data, unchecked (the set's check, [`crate::actuator::ThrusterSet::check`],
/// makes the ones that run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrusterSpec {
    /// Its name, which its columns and metric carry (`n_left`, `time_saturated_left`).
    pub name: &'static str,
    /// Its kind.
    pub kind: ThrusterKind,
    /// Its position along the body's x axis, forward of the origin (m).
    pub l_x: f64,
    /// Its position along the body's y axis, to starboard of the origin (m).
    pub l_y: f64,
    /// The thrust coefficient ahead, `f = k_pos n²` for `n > 0` (N·s²).
    pub k_pos: f64,
    /// The thrust coefficient astern, `f = −k_neg n²` for `n ≤ 0` (N·s²).
    pub k_neg: f64,
    /// The lowest shaft speed (rad/s, < `n_max`).
    pub n_min: f64,
    /// The highest shaft speed (rad/s, > `n_min`).
    pub n_max: f64,
    /// The shaft's time constant `T_n` (s, 0 for none).
    pub time_constant: f64,
}

impl ThrusterSpec {
    /// The column of `B` at azimuth angle `alpha` (ignored unless an azimuth).
    #[inline]
    pub fn column(&self, alpha: f64) -> [f64; 3] {
        match self.kind {
            ThrusterKind::Propeller => [1.0, 0.0, -self.l_y],
            ThrusterKind::Tunnel => [0.0, 1.0, self.l_x],
            ThrusterKind::Azimuth { .. } => {
                let (s, c) = alpha.sin_cos();
                [c, s, self.l_x * s - self.l_y * c]
            }
        }
    }

    /// Whether the thruster pushes sideways at some angle (a tunnel thruster or an azimuth).
    pub fn has_sway(&self) -> bool {
        !matches!(self.kind, ThrusterKind::Propeller)
    }

    /// `n` saturated to `[n_min, n_max]`.
    #[inline]
    pub fn saturate(&self, n: f64) -> f64 {
        // max then min, not clamp: a check may ask before the rules hold (n_min > n_max).
        n.max(self.n_min).min(self.n_max)
    }

    /// The thrust of shaft speed `n` (saturated first): `k_pos n|n|` ahead, `k_neg n|n|`
    /// astern.
    #[inline]
    pub fn thrust(&self, n: f64) -> f64 {
        let n = self.saturate(n);
        let k = if n > 0.0 { self.k_pos } else { self.k_neg };
        k * n * n.abs()
    }

    /// The speed that gives the thrust `f` by the coefficient of its sign, unsaturated:
    /// `sign(f) √(|f| / k±)`.
    #[inline]
    pub fn speed_for(&self, f: f64) -> f64 {
        let k = if f > 0.0 { self.k_pos } else { self.k_neg };
        (f.abs() / k).sqrt().copysign(f)
    }

    /// The greatest thrust ahead, `k_pos n_max²` (0 when `n_max ≤ 0`).
    pub fn f_max(&self) -> f64 {
        self.thrust(self.n_max).max(0.0)
    }

    /// The greatest thrust astern, `−k_neg n_min²` (0 when `n_min ≥ 0`).
    pub fn f_min(&self) -> f64 {
        self.thrust(self.n_min).min(0.0)
    }

    /// The shaft speed one controller period after `n` under the command `n_c`:
    /// `sat(n + z (n_c − n))` with `z = h / T_n` (1 without a time constant).
    #[inline]
    pub fn shaft_step(&self, n: f64, n_c: f64, z: f64) -> f64 {
        self.saturate(n + z * (n_c - n))
    }

    /// Every rule the thruster's data break, for controller period `step`, each under its
    /// key (`k_pos`, `n_min`, …): `k_pos`, `k_neg` finite and > 0; `n_min < n_max`, both
    /// finite; `T_n` finite and ≥ 0 with `h / T_n ≤ 1`; the position finite; an azimuth's
    /// sector of positive width, its rate > 0 and its initial angle inside it.
    // `!(a > b)`: a NaN must break the rules.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn violations(&self, step: f64) -> Vec<Violation> {
        let mut out = Vec::new();
        for (field, value) in [("k_pos", self.k_pos), ("k_neg", self.k_neg)] {
            if !(value > 0.0 && value.is_finite()) {
                out.push(Violation::new(field, value, "must be finite and > 0"));
            }
        }
        for (field, value) in [
            ("n_min", self.n_min),
            ("n_max", self.n_max),
            ("l_x", self.l_x),
            ("l_y", self.l_y),
        ] {
            if !value.is_finite() {
                out.push(Violation::new(field, value, "must be finite"));
            }
        }
        if self.n_min.is_finite() && self.n_max.is_finite() && !(self.n_min < self.n_max) {
            out.push(Violation::new(
                "n_min",
                self.n_min,
                format!("must be < n_max = {}", self.n_max),
            ));
        }
        let t = self.time_constant;
        if !(t.is_finite() && t >= 0.0) {
            out.push(Violation::new(
                "T_n",
                t,
                "must be finite and >= 0 (0 for none)",
            ));
        } else if t > 0.0 && !(step / t <= 1.0) {
            out.push(Violation::new(
                "T_n",
                t,
                format!(
                    "must be 0 or at least the controller period {step} s (h / T_n <= 1, BOATS §2)"
                ),
            ));
        }
        if let ThrusterKind::Azimuth {
            sector,
            rate,
            initial,
        } = self.kind
        {
            if !(sector[0].is_finite() && sector[1].is_finite() && sector[0] < sector[1]) {
                out.push(Violation::new(
                    "sector",
                    sector[1] - sector[0],
                    format!(
                        "must be [alpha_min, alpha_max] with alpha_min < alpha_max, both finite (here [{}, {}])",
                        sector[0], sector[1]
                    ),
                ));
            } else if !(initial >= sector[0] && initial <= sector[1]) {
                out.push(Violation::new(
                    "initial_angle",
                    initial,
                    format!("must lie inside the sector [{}, {}]", sector[0], sector[1]),
                ));
            }
            if !(rate > 0.0) {
                out.push(Violation::new(
                    "rate",
                    rate,
                    "must be > 0 (inf for no rate limit)",
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Otter's left propeller (BOATS §2).
    pub(crate) fn otter_left() -> ThrusterSpec {
        ThrusterSpec {
            name: "left",
            kind: ThrusterKind::Propeller,
            l_x: 0.0,
            l_y: -0.395,
            k_pos: 0.01108,
            k_neg: 0.006445,
            n_min: -101.73666550381692,
            n_max: 103.93086427398005,
            time_constant: 0.1,
        }
    }

    /// f_max = k_pos n_max² = 0.5 · 24.4 · 9.81 = 119.682 N and f_min = −k_neg n_min² =
    /// −0.5 · 13.6 · 9.81 = −66.708 N, by the definition of n_max and n_min (BOATS §2): half
    /// the 24.4 kgf and 13.6 kgf of the two propellers together.
    #[test]
    fn the_otters_propeller_gives_119_7_n_ahead_and_66_7_n_astern() {
        let p = otter_left();
        assert!((p.f_max() - 0.5 * 24.4 * 9.81).abs() < 1e-10);
        assert!((p.f_min() + 0.5 * 13.6 * 9.81).abs() < 1e-10);
        assert_eq!(format!("{:.1}", p.f_max()), "119.7");
        assert_eq!(format!("{:.1}", p.f_min()), "-66.7");
        // Beyond the limits the thrust is the limit's.
        assert_eq!(p.thrust(1e3), p.f_max());
        assert_eq!(p.thrust(-1e3), p.f_min());
        // The speed for a thrust inverts the curve on each side.
        for f in [100.0, 1.0, -0.5, -60.0] {
            assert!((p.thrust(p.speed_for(f)) - f).abs() < 1e-12 * f.abs().max(1.0));
        }
    }

    #[test]
    fn the_columns_are_boats_section_2() {
        let p = otter_left();
        // A propeller to port (l_y < 0) turns the bow to starboard: N = −l_y f > 0.
        assert_eq!(p.column(0.0), [1.0, 0.0, 0.395]);
        let t = ThrusterSpec {
            kind: ThrusterKind::Tunnel,
            l_x: 2.0,
            ..p
        };
        assert_eq!(t.column(0.0), [0.0, 1.0, 2.0]);
        let a = ThrusterSpec {
            kind: ThrusterKind::Azimuth {
                sector: [-1.0, 1.0],
                rate: 1.0,
                initial: 0.0,
            },
            l_x: -1.0,
            l_y: 0.5,
            ..p
        };
        // At α = 0 an azimuth is a propeller, at α = π/2 a tunnel thruster.
        assert_eq!(a.column(0.0), [1.0, 0.0, -0.5]);
        let c = a.column(std::f64::consts::FRAC_PI_2);
        assert!(c[0].abs() < 1e-16 && (c[1] - 1.0).abs() < 1e-16 && (c[2] + 1.0).abs() < 1e-16);
    }

    /// With z = h / T_n = 0.5 the shaft goes half-way to its command each period.
    #[test]
    fn the_shaft_moves_a_fraction_h_over_t_n_and_stays_in_its_limits() {
        let p = otter_left();
        assert_eq!(p.shaft_step(0.0, 50.0, 0.5), 25.0);
        assert_eq!(p.shaft_step(100.0, 200.0, 1.0), p.n_max);
        assert_eq!(p.shaft_step(10.0, -10.0, 1.0), -10.0);
    }

    #[test]
    fn bad_data_are_named() {
        let bad = ThrusterSpec {
            k_pos: 0.0,
            k_neg: -1.0,
            n_min: 10.0,
            n_max: 10.0,
            time_constant: 0.01,
            ..otter_left()
        };
        let fields: Vec<String> = bad.violations(0.05).into_iter().map(|v| v.field).collect();
        assert_eq!(fields, ["k_pos", "k_neg", "n_min", "T_n"]);
        let azimuth = ThrusterSpec {
            kind: ThrusterKind::Azimuth {
                sector: [0.3, 0.3],
                rate: 0.0,
                initial: 0.3,
            },
            ..otter_left()
        };
        let fields: Vec<String> = azimuth
            .violations(0.05)
            .into_iter()
            .map(|v| v.field)
            .collect();
        assert_eq!(fields, ["sector", "rate"]);
        // h = T_n is allowed (z = 1), and so is no time constant.
        assert!(otter_left().violations(0.1).is_empty());
        let instant = ThrusterSpec {
            time_constant: 0.0,
            ..otter_left()
        };
        assert!(instant.violations(1.0).is_empty());
    }
}

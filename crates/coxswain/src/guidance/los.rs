//! Path following along a route of waypoints (BOATS §4): the line-of-sight family LOS, ILOS
//! and ALOS, with MSS's discretisation in the order its m-files compute it, and the LOS
//! observer that turns the commanded heading `ψ_ref` into a smooth desired heading `ψ_d` and
//! rate `r_d` for a heading autopilot (BOATS §5).
//!
//! At each step, from the measured position `(x, y)`, on the active leg
//! `(x_k, y_k) → (x_{k+1}, y_{k+1})` of bearing `π_h`:
//!
//! ```text
//! x_e =  (x − x_k) cos π_h + (y − y_k) sin π_h,   y_e = −(x − x_k) sin π_h + (y − y_k) cos π_h
//! if d − x_e < R_switch and k < n: k ← k + 1        (π_h, y_e stay this step's)
//! LOS:   ψ_ref = π_h − atan(y_e / Δ)
//! ILOS:  ψ_ref = π_h − atan((y_e + κ y_int)/Δ);  y_int ← y_int + h Δ y_e / (Δ² + (y_e + κ y_int)²)
//! ALOS:  ψ_ref = π_h − β̂ − atan(y_e/Δ);         β̂ ← β̂ + h γ Δ y_e / √(Δ² + y_e²)
//! ```
//!
//! After the last waypoint the last leg's bearing is continued for 10¹⁰ m.
//!
//! The simulator owns a [`LosGuidance`] as it owns the tracking task: it steps it once per
//! control period from the measurement and hands its [`PathSample`] to the controller.

use std::f64::consts::{PI, TAU};

use crate::params::Violation;

/// The length the last leg's bearing is continued for after the last waypoint (m), as MSS.
pub const BEYOND_LAST: f64 = 1e10;

/// `ssa(a)`: the angle `a` mapped to `[−π, π)`, as MSS's `ssa.m` (`mod(a + π, 2π) − π`).
#[inline]
pub fn ssa(angle: f64) -> f64 {
    let t = angle + PI;
    t - (t / TAU).floor() * TAU - PI
}

/// The route with `multiplier − 1` evenly spaced points inserted on each leg, as MSS's
/// `addIntermediateWaypoints` (`multiplier` 1: the route itself).
pub fn densify(waypoints: &[[f64; 2]], multiplier: usize) -> Vec<[f64; 2]> {
    let Some(last) = waypoints.last() else {
        return Vec::new();
    };
    let mut out = Vec::with_capacity((waypoints.len() - 1) * multiplier.max(1) + 1);
    for w in waypoints.windows(2) {
        out.push(w[0]);
        for j in 1..multiplier {
            let t = j as f64 / multiplier as f64;
            out.push([
                w[0][0] * (1.0 - t) + w[1][0] * t,
                w[0][1] * (1.0 - t) + w[1][1] * t,
            ]);
        }
    }
    out.push(*last);
    out
}

/// Which law of the LOS family, with its gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LosLaw {
    /// Proportional LOS: `ψ_ref = π_h − atan(y_e/Δ)`.
    Los,
    /// Integral LOS (`ILOSpsi.m`) with the integral gain `κ ≥ 0`.
    Ilos {
        /// `κ` (1).
        kappa: f64,
    },
    /// Adaptive LOS (`ALOSpsi.m`) with the adaptation gain `γ ≥ 0`, estimating the crab
    /// angle `β̂`.
    Alos {
        /// `γ` (1/(m·s)).
        gamma: f64,
    },
}

impl LosLaw {
    /// The name in files: `los`, `ilos`, `alos`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Los => "los",
            Self::Ilos { .. } => "ilos",
            Self::Alos { .. } => "alos",
        }
    }
}

/// Path-following guidance before it is checked: the route, the law, the look-ahead
/// distance `Δ`, the switching radius `R_switch` and the LOS observer's gain `K_f`.
#[derive(Debug, Clone, PartialEq)]
pub struct LosSpec {
    /// The waypoints `(x_k, y_k)` (m), before densifying.
    pub waypoints: Vec<[f64; 2]>,
    /// `addIntermediateWaypoints`'s multiplier (≥ 1; 1 keeps the route).
    pub densify: usize,
    /// The law and its gain.
    pub law: LosLaw,
    /// The look-ahead distance `Δ > 0` (m).
    pub delta: f64,
    /// The radius of the circle of acceptance `R_switch > 0` (m), at most the shortest leg.
    pub r_switch: f64,
    /// The LOS observer's gain `K_f > 0` (1/s).
    pub k_f: f64,
}

/// The error of checking guidance data that breaks rules.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid path following: {}", crate::params::join_violations(.0))]
pub struct InvalidLos(pub Vec<Violation>);

impl LosSpec {
    /// The densified route the guidance follows.
    pub fn route(&self) -> Vec<[f64; 2]> {
        densify(&self.waypoints, self.densify)
    }

    /// Every rule broken, each naming its key (`waypoints`, `densify`, `delta`, `kappa`,
    /// `gamma`, `r_switch`, `k_f`): at least two finite waypoints, `densify ≥ 1`, `Δ > 0`,
    /// `K_f > 0`, `R_switch > 0` and no longer than the densified route's shortest leg (a
    /// repeated waypoint is a leg of length 0), the gain finite and ≥ 0.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        if self.waypoints.len() < 2 {
            out.push(Violation::new(
                "waypoints",
                self.waypoints.len() as f64,
                "a route needs at least two waypoints",
            ));
        }
        if let Some(k) = self
            .waypoints
            .iter()
            .position(|w| !(w[0].is_finite() && w[1].is_finite()))
        {
            let w = self.waypoints[k];
            let bad = if w[0].is_finite() { w[1] } else { w[0] };
            out.push(Violation::new(
                "waypoints",
                bad,
                format!("waypoint {} must have finite coordinates", k + 1),
            ));
        }
        if self.densify < 1 {
            out.push(Violation::new("densify", 0.0, "must be an integer ≥ 1"));
        }
        Violation::check_positive(&mut out, "delta", self.delta);
        Violation::check_positive(&mut out, "k_f", self.k_f);
        Violation::check_positive(&mut out, "r_switch", self.r_switch);
        match self.law {
            LosLaw::Los => {}
            LosLaw::Ilos { kappa } => Violation::check_non_negative(&mut out, "kappa", kappa),
            LosLaw::Alos { gamma } => Violation::check_non_negative(&mut out, "gamma", gamma),
        }
        if out.is_empty() {
            let route = self.route();
            let (shortest, leg) = route
                .windows(2)
                .enumerate()
                .map(|(i, w)| ((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]), i))
                .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
            if self.r_switch > shortest {
                out.push(Violation::new(
                    "r_switch",
                    self.r_switch,
                    format!(
                        "must not exceed the shortest leg of the route: leg {} (waypoint {} to {} \
                         after densifying) is {} m",
                        leg + 1,
                        leg + 1,
                        leg + 2,
                        crate::params::show_number(shortest)
                    ),
                ));
            }
        }
        out
    }

    /// Checks the data; the only way to make a [`LosGuidance`].
    pub fn check(&self) -> Result<LosGuidance, InvalidLos> {
        let violations = self.violations();
        if !violations.is_empty() {
            return Err(InvalidLos(violations));
        }
        Ok(LosGuidance::new(self.route(), self.law, self))
    }
}

/// What the guidance gives for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathSample {
    /// The commanded heading `ψ_ref` of the LOS law (rad).
    pub psi_ref: f64,
    /// The along-track error `x_e` on this step's leg (m).
    pub x_e: f64,
    /// The cross-track error `y_e` on this step's leg (m).
    pub y_e: f64,
    /// The leg's bearing `π_h` (rad).
    pub pi_h: f64,
    /// The law's own state as `ψ_ref` used it: ALOS's `β̂` (rad), ILOS's `y_int` (m·s), 0
    /// for LOS.
    pub adaptive: f64,
    /// The desired heading `ψ_d` of the LOS observer, after this step's update (rad).
    pub psi_d: f64,
    /// The desired rate `r_d` of the LOS observer, after this step's update (rad/s).
    pub r_d: f64,
    /// The active waypoint after this step's switch, counted from 1 as MSS counts it: the
    /// leg from it to the next is the one followed.
    pub waypoint: usize,
}

/// The LOS observer (`LOSobserver.m`, BOATS §4): `ψ_d`, `r_d` from `ψ_ref`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LosObserver {
    k_f: f64,
    t_f: f64,
    psi_d: f64,
    r_d: f64,
}

impl LosObserver {
    /// The observer of gain `k_f > 0` starting at `ψ_d = psi_d`, `r_d = 0`.
    pub fn new(k_f: f64, psi_d: f64) -> Self {
        Self {
            k_f,
            t_f: 1.0 / (k_f + 2.0 * k_f.sqrt() + 1.0),
            psi_d,
            r_d: 0.0,
        }
    }

    /// One step of length `h` toward `psi_ref`: the new `(ψ_d, r_d)`.
    pub fn step(&mut self, psi_ref: f64, h: f64) -> (f64, f64) {
        let a = self.psi_d;
        let xi = a - self.r_d;
        self.psi_d = a + h * (self.r_d + self.k_f * ssa(psi_ref - a));
        let phi = (-h / self.t_f).exp();
        let xi = phi * xi + (1.0 - phi) * a;
        self.r_d = self.psi_d - xi;
        (self.psi_d, self.r_d)
    }
}

/// Checked path-following guidance and its state: the active waypoint, the law's integrator
/// or estimate, and the LOS observer.
#[derive(Debug, Clone, PartialEq)]
pub struct LosGuidance {
    route: Vec<[f64; 2]>,
    law: LosLaw,
    delta: f64,
    r_switch: f64,
    k_f: f64,
    /// The active waypoint (from 0).
    k: usize,
    /// `β̂` or `y_int`.
    adaptive: f64,
    observer: LosObserver,
}

impl LosGuidance {
    fn new(route: Vec<[f64; 2]>, law: LosLaw, spec: &LosSpec) -> Self {
        let bearing = (route[1][1] - route[0][1]).atan2(route[1][0] - route[0][0]);
        Self {
            route,
            law,
            delta: spec.delta,
            r_switch: spec.r_switch,
            k_f: spec.k_f,
            k: 0,
            adaptive: 0.0,
            observer: LosObserver::new(spec.k_f, bearing),
        }
    }

    /// The route followed (densified).
    pub fn route(&self) -> &[[f64; 2]] {
        &self.route
    }

    /// The law.
    pub fn law(&self) -> LosLaw {
        self.law
    }

    /// The first leg's bearing (rad): the observer's initial `ψ_d`.
    pub fn initial_bearing(&self) -> f64 {
        let r = &self.route;
        (r[1][1] - r[0][1]).atan2(r[1][0] - r[0][0])
    }

    /// The state at the start of a run: the first waypoint active, `β̂ = y_int = 0`,
    /// `ψ_d` the first leg's bearing, `r_d = 0`.
    pub fn reset(&mut self) {
        self.k = 0;
        self.adaptive = 0.0;
        self.observer = LosObserver::new(self.k_f, self.initial_bearing());
    }

    /// The waypoints reached so far: the number of switches (the last waypoint counts once
    /// the vessel is within `R_switch` of its along-track end, as every other).
    pub fn reached(&self) -> usize {
        self.k
    }

    /// One control step of length `h` from the measured position `(x, y)`, in BOATS §4's
    /// order: the leg, the errors, the switch, the law, its state's update, the observer.
    pub fn step(&mut self, x: f64, y: f64, h: f64) -> PathSample {
        let n = self.route.len();
        let [xk, yk] = self.route[self.k];
        let [x_next, y_next] = if self.k + 1 < n {
            self.route[self.k + 1]
        } else {
            let [xp, yp] = self.route[n - 2];
            let bearing = (yk - yp).atan2(xk - xp);
            [
                xk + BEYOND_LAST * bearing.cos(),
                yk + BEYOND_LAST * bearing.sin(),
            ]
        };
        let pi_h = (y_next - yk).atan2(x_next - xk);
        let (s, c) = pi_h.sin_cos();
        let x_e = (x - xk) * c + (y - yk) * s;
        let y_e = -(x - xk) * s + (y - yk) * c;
        let d = (x_next - xk).hypot(y_next - yk);
        if d - x_e < self.r_switch && self.k + 1 < n {
            self.k += 1;
        }
        let delta = self.delta;
        let adaptive = self.adaptive;
        let psi_ref = match self.law {
            LosLaw::Los => pi_h - (y_e / delta).atan(),
            LosLaw::Ilos { kappa } => {
                let e = y_e + kappa * adaptive;
                self.adaptive = adaptive + h * delta * y_e / (delta * delta + e * e);
                pi_h - (e / delta).atan()
            }
            LosLaw::Alos { gamma } => {
                self.adaptive =
                    adaptive + h * gamma * delta * y_e / (delta * delta + y_e * y_e).sqrt();
                pi_h - adaptive - (y_e / delta).atan()
            }
        };
        let (psi_d, r_d) = self.observer.step(psi_ref, h);
        PathSample {
            psi_ref,
            x_e,
            y_e,
            pi_h,
            adaptive,
            psi_d,
            r_d,
            waypoint: self.k + 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(law: LosLaw) -> LosSpec {
        LosSpec {
            waypoints: vec![[0.0, 0.0], [0.0, 200.0], [150.0, 200.0]],
            densify: 2,
            law,
            delta: 10.0,
            r_switch: 5.0,
            k_f: 0.3,
        }
    }

    #[test]
    fn ssa_maps_to_the_half_open_interval() {
        assert_eq!(ssa(PI), -PI);
        assert_eq!(ssa(-PI), -PI);
        assert_eq!(ssa(0.25), 0.25);
        // 3π/2 is −π/2 a turn later; 7 is 7 − 2π.
        assert!((ssa(1.5 * PI) + 0.5 * PI).abs() < 1e-15);
        assert!((ssa(7.0) - (7.0 - TAU)).abs() < 1e-15);
    }

    #[test]
    fn densify_inserts_evenly_spaced_points() {
        let r = densify(&[[0.0, 0.0], [0.0, 200.0], [150.0, 200.0]], 2);
        assert_eq!(
            r,
            vec![
                [0.0, 0.0],
                [0.0, 100.0],
                [0.0, 200.0],
                [75.0, 200.0],
                [150.0, 200.0]
            ]
        );
        let three = densify(&[[0.0, 0.0], [3.0, 0.0]], 3);
        assert_eq!(three, vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]]);
        assert_eq!(
            densify(&[[1.0, 2.0], [3.0, 4.0]], 1),
            vec![[1.0, 2.0], [3.0, 4.0]]
        );
    }

    /// On the first leg (bearing π/2, along y), a vessel 4 m to the leg's right (x = 4)
    /// has `y_e = −4 sin(π/2)·… = −x = −4`; LOS steers back by `atan(4/10)`.
    #[test]
    fn los_errors_and_heading_on_a_leg() {
        let mut g = spec(LosLaw::Los).check().unwrap();
        let s = g.step(4.0, 30.0, 0.05);
        let half_pi = std::f64::consts::FRAC_PI_2;
        assert_eq!(s.pi_h, half_pi);
        assert!((s.x_e - 30.0).abs() < 1e-12 && (s.y_e + 4.0).abs() < 1e-12);
        assert!((s.psi_ref - (half_pi + 0.4f64.atan())).abs() < 1e-15);
        assert_eq!(s.waypoint, 1);
        assert_eq!(s.adaptive, 0.0);
    }

    /// The switch happens inside the circle of acceptance (d − x_e < R_switch), and the
    /// step's errors are still those of the leg it left.
    #[test]
    fn waypoints_switch_inside_r_switch_keeping_the_steps_errors() {
        let mut g = spec(LosLaw::Los).check().unwrap();
        // First leg (0,0) → (0,100): at y = 95.5, d − x_e = 4.5 < 5.
        let before = g.step(0.0, 94.0, 0.05);
        assert_eq!(before.waypoint, 1);
        let s = g.step(1.0, 95.5, 0.05);
        assert_eq!(s.waypoint, 2);
        assert!((s.x_e - 95.5).abs() < 1e-12 && (s.y_e + 1.0).abs() < 1e-12);
        // The next step is on leg 2, from (0, 100): x_e = 96 − 100 = −4.
        let next = g.step(1.0, 96.0, 0.05);
        assert!((next.x_e + 4.0).abs() < 1e-12);
        assert_eq!(g.reached(), 1);
    }

    /// After the last waypoint the last leg's bearing continues: no further switch.
    #[test]
    fn the_last_bearing_continues() {
        let mut g = LosSpec {
            waypoints: vec![[0.0, 0.0], [10.0, 0.0]],
            densify: 1,
            ..spec(LosLaw::Los)
        }
        .check()
        .unwrap();
        let s = g.step(7.0, 0.0, 0.05);
        assert_eq!(s.waypoint, 2);
        for x in [12.0, 500.0, 1e6] {
            let s = g.step(x, 3.0, 0.05);
            assert_eq!(s.waypoint, 2);
            assert!((s.x_e - (x - 10.0)).abs() < 1e-9 && (s.y_e - 3.0).abs() < 1e-9);
        }
    }

    /// ALOS uses β̂ before its update and then integrates h γ Δ y_e / √(Δ² + y_e²); ILOS
    /// the y_int before its update on both sides.
    #[test]
    fn alos_and_ilos_update_after_use() {
        let h = 0.05;
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut a = spec(LosLaw::Alos { gamma: 0.001 }).check().unwrap();
        let s1 = a.step(-3.0, 20.0, h); // y_e = 3
        assert_eq!(s1.adaptive, 0.0);
        assert!((s1.psi_ref - (half_pi - 0.3f64.atan())).abs() < 1e-15);
        let beta = h * 0.001 * 10.0 * 3.0 / (100.0f64 + 9.0).sqrt();
        let s2 = a.step(-3.0, 21.0, h);
        assert!((s2.adaptive - beta).abs() < 1e-18);
        assert!((s2.psi_ref - (half_pi - beta - 0.3f64.atan())).abs() < 1e-15);

        let kappa = 0.5;
        let mut i = spec(LosLaw::Ilos { kappa }).check().unwrap();
        i.step(-3.0, 20.0, h);
        let y_int = h * 10.0 * 3.0 / (100.0 + 9.0);
        let s = i.step(-2.0, 21.0, h); // y_e = 2
        assert!((s.adaptive - y_int).abs() < 1e-15);
        let e = 2.0 + kappa * y_int;
        assert!((s.psi_ref - (half_pi - (e / 10.0).atan())).abs() < 1e-15);
        let s3 = i.step(-2.0, 22.0, h);
        let want = y_int + h * 10.0 * 2.0 / (100.0 + e * e);
        assert!((s3.adaptive - want).abs() < 1e-15);
    }

    /// The observer settles on a constant ψ_ref with r_d → 0, and its first step is
    /// LOSobserver.m's by hand.
    #[test]
    fn the_observer_follows_a_constant_command() {
        let (k_f, h) = (0.3, 0.05);
        let mut o = LosObserver::new(k_f, 0.0);
        let (psi, r) = o.step(1.0, h);
        let t_f = 1.0 / (k_f + 2.0 * k_f.sqrt() + 1.0);
        let phi = (-h / t_f).exp();
        // ψ_d = 0 + h (0 + K_f·1); ξ = Φ·0 + (1 − Φ)·0 = 0; r_d = ψ_d − ξ.
        assert_eq!(psi, h * k_f);
        assert_eq!(r, h * k_f - (phi * 0.0 + (1.0 - phi) * 0.0));
        for _ in 0..20_000 {
            o.step(1.0, h);
        }
        let (psi, r) = o.step(1.0, h);
        assert!((psi - 1.0).abs() < 1e-9 && r.abs() < 1e-9, "{psi} {r}");
    }

    #[test]
    fn bad_routes_and_gains_are_named() {
        let err = |s: LosSpec| s.check().unwrap_err().to_string();
        let one = LosSpec {
            waypoints: vec![[0.0, 0.0]],
            ..spec(LosLaw::Los)
        };
        assert!(err(one).contains("waypoints = 1: a route needs at least two waypoints"));
        let e = err(LosSpec {
            delta: 0.0,
            k_f: -1.0,
            ..spec(LosLaw::Los)
        });
        assert!(e.contains("delta = 0") && e.contains("k_f = -1"), "{e}");
        // Densified by 2, the 150 m leg has 75 m halves: R_switch 80 m is too large.
        let e = err(LosSpec {
            r_switch: 80.0,
            ..spec(LosLaw::Los)
        });
        assert!(e.contains("r_switch = 80") && e.contains("is 75 m"), "{e}");
        let e = err(LosSpec {
            r_switch: 0.0,
            ..spec(LosLaw::Los)
        });
        assert!(e.contains("r_switch = 0"), "{e}");
        let e = err(spec(LosLaw::Alos { gamma: -1.0 }));
        assert!(e.contains("gamma = -1"), "{e}");
    }
}

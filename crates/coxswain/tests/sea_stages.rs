//! The waves' stage loads (WORLD §8; docs/world.md, "How the stages are evaluated"): the
//! loads at nodes a few steps apart, advanced by rotations, and each RK4 stage's load by the
//! cubic through the nodes, against the direct sums (a `sin_cos` per component at the stage's
//! own time and place), within the derived bound [`Waves::stage_error_bound`].

use coxswain::environment::wave_bounds::PathBounds;
use coxswain::environment::{ForceTerm, StagePoint, Waves};
use coxswain::integrate::{RK4_STAGE_TIME, rk4_distinct_times};
use coxswain::prelude::*;

#[path = "common/test_waves.rs"]
mod test_waves;

use test_waves::{HULL, spec};

/// A vessel on a circle of radius `R` at rate `W` plus a steady drift `(1, 0.5)` m/s, its
/// heading fixed: position and ground velocity at `t`, and the bounds on its derivatives
/// (`|·_x| + |·_y| ≤ √2` times the circle's magnitude `R Wⁿ`, plus the drift's 1.5 m/s).
struct Path {
    radius: f64,
    rate: f64,
}

impl Path {
    fn at(&self, t: f64) -> ((f64, f64), (f64, f64)) {
        let (r, w) = (self.radius, self.rate);
        let (s, c) = (w * t).sin_cos();
        (
            (r * s + t, r * (1.0 - c) + 0.5 * t),
            (r * w * c + 1.0, r * w * s + 0.5),
        )
    }

    fn bounds(&self) -> PathBounds {
        let m = |n: i32| std::f64::consts::SQRT_2 * self.radius * self.rate.powi(n);
        PathBounds {
            speed: m(1) + 1.5,
            accel: m(2),
            jerk: m(3),
            snap: m(4),
        }
    }
}

fn point(stage: usize, t: f64, path: &Path, phi: f64) -> StagePoint {
    let ((x, y), (xd, yd)) = path.at(t);
    let (sin_phi, cos_phi) = phi.sin_cos();
    StagePoint {
        stage,
        t,
        state: VesselState {
            x,
            y,
            phi,
            u: xd * cos_phi + yd * sin_phi,
            v: -xd * sin_phi + yd * cos_phi,
            r: 0.0,
        },
        sin_phi,
        cos_phi,
    }
}

/// Every stage of `steps` steps of `h` along `path` within the bound; returns the worst error
/// over the bound and the steps per node.
fn worst_ratio(h: f64, steps: usize, path: &Path, fraction: f64) -> (f64, usize) {
    let mut waves = Waves::new(&spec(5), &HULL);
    waves.start(h);
    let phi = 0.7;
    // The bounds need the RAOs at the heading: one stage evaluates them.
    waves.load(&point(0, 0.0, path, phi));
    let [first_bound, drift_bound] = waves.stage_error_bound(&path.bounds(), false);
    let [first_fresh, drift_fresh] = waves.stage_error_bound(&path.bounds(), true);
    let (bound, fresh) = (first_bound + drift_bound, first_fresh + drift_fresh);
    let m = waves.steps_per_node();
    // The bound constrains: below `fraction` of the largest first-order load the components
    // can sum to (every one at its peak, Σ A |F|), ten times that just after the fresh start.
    let peak: f64 = (0..3)
        .map(|o| {
            waves
                .components()
                .iter()
                .map(|c| {
                    let f = HULL.froude_krylov(c.omega, c.direction - phi)[o];
                    c.amplitude * f.0.hypot(f.1)
                })
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    eprintln!(
        "bound: first order {first_bound:e}, drift {drift_bound:e} ({first_fresh:e}, \
         {drift_fresh:e} fresh), peak {peak:e}"
    );
    assert!(bound < fraction * peak, "bound {bound:e} against {peak:e}");
    // The fresh start's nodes (extrapolated linearly from its state) are up to `2 Δ² a` off
    // the path, against `5/12 Δ³ j` after: a looser bound over the first four intervals.
    assert!(
        fresh < 10.0 * fraction * peak,
        "bound {fresh:e} against {peak:e}"
    );
    waves.start(h);
    let mut worst = 0.0_f64;
    for k in 0..steps {
        let t = k as f64 * h;
        // The first four node intervals interpolate the fresh start's extrapolated nodes.
        let bound = if k < 4 * m { fresh } else { bound };
        for (stage, &slot) in RK4_STAGE_TIME.iter().enumerate() {
            let time = rk4_distinct_times(t, h)[slot];
            let got = waves.load(&point(stage, time, path, phi));
            let ((x, y), _) = path.at(time);
            let (first, drift) = waves.direct_loads(time, x, y, phi);
            for o in 0..3 {
                let err = (got[o] - first[o] - drift[o]).abs();
                worst = worst.max(err / bound);
                assert!(
                    err <= bound,
                    "h {h} k {k} stage {stage} load {o}: {err:e} > {bound:e}"
                );
            }
        }
    }
    (worst, m)
}

/// A vessel at 4 m/s on a circle of 20 m (0.8 m/s²) in a T_p = 9 s sea, steps of 0.01 s:
/// nodes every 14 steps (`0.3 / (ω_max h) = 14.3`), over 3000 steps (more than one
/// period of fresh evaluations, 128 nodes, and the fresh start).
#[test]
fn stage_loads_are_within_the_node_bound() {
    let path = Path {
        radius: 20.0,
        rate: 0.2,
    };
    let (worst, m) = worst_ratio(0.01, 3000, &path, 2e-3);
    eprintln!("h = 0.01: {m} steps per node, worst error / bound = {worst:.3}");
    assert_eq!(m, 14);
}

/// Steps of 0.05 s (two per node, `0.3 / (ω_max h) = 2.9`) on a tighter circle (10 m at
/// 3 m/s, 0.9 m/s²).
#[test]
fn stage_loads_are_within_the_bound_with_two_steps_per_node() {
    let path = Path {
        radius: 10.0,
        rate: 0.3,
    };
    let (worst, m) = worst_ratio(0.05, 1000, &path, 1e-2);
    eprintln!("h = 0.05: {m} steps per node, worst error / bound = {worst:.3}");
    assert_eq!(m, 2);
}

/// Steps of 0.2 s (a node at every step) on the tighter circle.
#[test]
fn stage_loads_are_within_the_bound_with_a_node_per_step() {
    let path = Path {
        radius: 10.0,
        rate: 0.3,
    };
    let (worst, m) = worst_ratio(0.2, 500, &path, 1e-2);
    eprintln!("h = 0.2: {m} steps per node, worst error / bound = {worst:.3}");
    assert_eq!(m, 1);
}

//! WORLD §5's paths: the analytic velocity and acceleration of the lemniscate and of the
//! waypoint spline against central finite differences of their positions, and the spline's
//! defining properties (through the waypoints, C² across knots and the periodic join).

use coxswain::reference::{Lemniscate, Reference, Waypoints};

/// The largest disagreement of the analytic derivatives with central differences of step
/// `dt` over `times`, relative to the derivative's scale. The central difference of a smooth
/// path errs by `dt²/6 |x'''|`; `dt = 1e-4` s keeps that and the rounding (`ε |x| / dt`) below
/// 1e-7 for these paths' scales.
fn worst_fd_error(path: &dyn Reference, times: impl Iterator<Item = f64>, dt: f64) -> f64 {
    let mut worst = 0.0_f64;
    for t in times {
        let (a, m, p) = (path.sample(t), path.sample(t - dt), path.sample(t + dt));
        let checks = [
            (a.x_d_dot, (p.x_d - m.x_d) / (2.0 * dt)),
            (a.y_d_dot, (p.y_d - m.y_d) / (2.0 * dt)),
            (a.x_d_ddot, (p.x_d_dot - m.x_d_dot) / (2.0 * dt)),
            (a.y_d_ddot, (p.y_d_dot - m.y_d_dot) / (2.0 * dt)),
        ];
        for (analytic, fd) in checks {
            worst = worst.max((analytic - fd).abs() / analytic.abs().max(1e-3));
        }
    }
    worst
}

#[test]
fn lemniscate_derivatives_match_finite_differences() {
    let path = Lemniscate {
        centre: [3.0, -2.0],
        amplitude: 8.0,
        angular_rate: 0.11,
    };
    let worst = worst_fd_error(&path, (0..2_000).map(|k| k as f64 * 0.037), 1e-4);
    assert!(worst < 1e-6, "{worst:e}");
    // The crossing at t = 0 is the centre, at √2 A ω.
    let s = path.sample(0.0);
    assert_eq!((s.x_d, s.y_d), (3.0, -2.0));
    let speed = s.x_d_dot.hypot(s.y_d_dot);
    assert!((speed - path.speed_range().1).abs() < 1e-12);
}

fn route(closed: bool) -> Waypoints {
    Waypoints::new(
        vec![
            [0.0, 0.0],
            [10.0, 1.0],
            [14.0, 8.0],
            [4.0, 12.0],
            [-3.0, 6.0],
        ],
        0.7,
        closed,
    )
}

/// Times that avoid the knots by more than `dt` (at a knot the third derivative jumps, so a
/// central difference of the acceleration straddling it errs by O(1)).
fn away_from_knots(w: &Waypoints, steps: usize, dt: f64) -> Vec<f64> {
    let mut knots = vec![0.0];
    let mut pts = w.points().to_vec();
    if w.closed() {
        pts.push(pts[0]);
    }
    for p in pts.windows(2) {
        let last = knots[knots.len() - 1];
        knots.push(last + (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]));
    }
    let end = knots[knots.len() - 1] / w.speed();
    (1..steps)
        .map(|k| k as f64 * end / steps as f64)
        .filter(|t| knots.iter().all(|s| (s / w.speed() - t).abs() > 10.0 * dt))
        .collect()
}

#[test]
fn waypoint_spline_derivatives_match_finite_differences() {
    for closed in [false, true] {
        let w = route(closed);
        assert!(w.violations().is_empty());
        let times = away_from_knots(&w, 3_000, 1e-4);
        let worst = worst_fd_error(&w, times.into_iter(), 1e-4);
        assert!(worst < 1e-6, "closed = {closed}: {worst:e}");
    }
}

#[test]
fn waypoint_spline_passes_through_the_points_and_is_c2_at_knots() {
    for closed in [false, true] {
        let w = route(closed);
        let u = w.speed();
        let mut s = 0.0;
        let pts = w.points().to_vec();
        for (i, p) in pts.iter().enumerate() {
            if i > 0 {
                s += (p[0] - pts[i - 1][0]).hypot(p[1] - pts[i - 1][1]);
            }
            let t = s / u;
            let at = w.sample(t);
            assert!(
                (at.x_d - p[0]).abs() < 1e-9 && (at.y_d - p[1]).abs() < 1e-9,
                "{i}"
            );
            if i > 0 && i + 1 < pts.len() {
                // C²: velocity and acceleration continuous across the knot.
                let (l, r) = (w.sample(t - 1e-9), w.sample(t + 1e-9));
                for (a, b) in [
                    (l.x_d_dot, r.x_d_dot),
                    (l.y_d_dot, r.y_d_dot),
                    (l.x_d_ddot, r.x_d_ddot),
                    (l.y_d_ddot, r.y_d_ddot),
                ] {
                    assert!((a - b).abs() < 1e-6, "{i}: {a} vs {b}");
                }
            }
        }
        let length = w.length().unwrap();
        let period = length / u;
        if closed {
            // Periodic: the join is as smooth as a knot, and the route repeats.
            let (l, r) = (w.sample(period - 1e-9), w.sample(period + 1e-9));
            for (a, b) in [
                (l.x_d, r.x_d),
                (l.x_d_dot, r.x_d_dot),
                (l.y_d_ddot, r.y_d_ddot),
            ] {
                assert!((a - b).abs() < 1e-6, "join: {a} vs {b}");
            }
            let (a, b) = (w.sample(3.3), w.sample(3.3 + 2.0 * period));
            assert!((a.x_d - b.x_d).abs() < 1e-9 && (a.y_d_dot - b.y_d_dot).abs() < 1e-9);
        } else {
            // Natural ends: no curvature at the start; after the end the last point, at rest.
            let a = w.sample(0.0);
            assert!(a.x_d_ddot.abs() < 1e-12 && a.y_d_ddot.abs() < 1e-12);
            let after = w.sample(period + 5.0);
            assert_eq!((after.x_d, after.y_d), (-3.0, 6.0));
            assert_eq!((after.x_d_dot, after.y_d_ddot), (0.0, 0.0));
        }
    }
}

#[test]
fn bad_routes_name_every_problem() {
    let text = |w: Waypoints| {
        w.violations()
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
    };
    let one = text(Waypoints::new(vec![[1.0, 2.0]], 0.0, false));
    assert!(
        one.contains("points = 1: must hold at least 2 waypoints"),
        "{one}"
    );
    assert!(one.contains("speed = 0: must be finite and > 0"), "{one}");
    let repeated = text(Waypoints::new(
        vec![[0.0, 0.0], [5.0, 0.0], [5.0, 0.0], [5.0, 5.0], [5.0, 5.0]],
        1.0,
        false,
    ));
    assert!(
        repeated.contains("waypoint 3 repeats waypoint 2"),
        "{repeated}"
    );
    assert!(
        repeated.contains("waypoint 5 repeats waypoint 4"),
        "{repeated}"
    );
    let closing = text(Waypoints::new(
        vec![[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 0.0]],
        1.0,
        true,
    ));
    assert!(closing.contains("repeats the first"), "{closing}");
    // An invalid route samples as the origin at rest, never NaN.
    let s = Waypoints::new(vec![[1.0, 1.0]], 1.0, false).sample(3.0);
    assert_eq!((s.x_d, s.x_d_dot), (0.0, 0.0));
}

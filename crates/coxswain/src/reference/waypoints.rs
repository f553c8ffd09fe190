//! A route through waypoints (WORLD §5): a C² cubic spline by cumulative chord length,
//! traversed at a constant rate.

use super::sample::{PathParams, Reference, ReferenceSample};
use super::spline::CubicSpline;
use crate::params::{Field, Param, Parameters, Rule, Violation};

/// WORLD §5: the cubic spline `(x(s), y(s))` through the waypoints `(x_i, y_i)`, parametrised
/// by the cumulative chord length `s` (`s_0 = 0`, `s_i+1 = s_i + |p_i+1 − p_i|`), traversed at
/// `s(t) = U t`: `ẋ_d = U x'(s)`, `ẍ_d = U² x''(s)` (and the same for y).
///
/// - open (`closed = false`): natural end conditions (`x'' = y'' = 0` at both ends); after the
///   end, at `t ≥ s_n / U`, the desired point holds the last waypoint (velocity and
///   acceleration zero);
/// - closed: the route returns from the last waypoint to the first and repeats, periodic
///   (value, slope and curvature continuous across the join), with period `s_n / U`.
///
/// Since `s` is the chord length, not the arc length, the speed along the route is
/// `U |p'(s)|`, which is `U` on straight runs and departs from it a little in the bends.
///
/// The rules ([`Waypoints::violations`]): at least 2 waypoints (3 for a closed route), no two
/// consecutive ones equal (for a closed route, nor the last and the first), all finite,
/// `U > 0`. Setting the points, the closure or `U` through its keys rebuilds the spline.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    points: Vec<[f64; 2]>,
    speed: f64,
    closed: bool,
    /// The splines `x(s)`, `y(s)`, when the points are valid.
    curve: Option<[CubicSpline; 2]>,
}

impl Default for Waypoints {
    /// A 200 m × 100 m rectangle from the origin, open (the last point is the first one's
    /// neighbour, not the first), at 4 m/s (the paper's speed).
    fn default() -> Self {
        Self::new(
            vec![[0.0, 0.0], [200.0, 0.0], [200.0, 100.0], [0.0, 100.0]],
            4.0,
            false,
        )
    }
}

impl Waypoints {
    /// The route through `points` at rate `speed` (m/s), open or `closed`. Check it with
    /// [`Waypoints::violations`]: a route that breaks a rule has no curve, and samples as
    /// the origin at rest.
    pub fn new(points: Vec<[f64; 2]>, speed: f64, closed: bool) -> Self {
        let mut w = Self {
            points,
            speed,
            closed,
            curve: None,
        };
        w.rebuild();
        w
    }

    /// The waypoints.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// The rate `U` (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Whether the route is closed.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// The route's chord length `s_n` (m; for a closed route, with the closing chord), when
    /// the points are valid.
    pub fn length(&self) -> Option<f64> {
        self.curve.as_ref().map(|c| c[0].end())
    }

    fn point_violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        let n = self.points.len();
        let min = if self.closed { 3 } else { 2 };
        if n < min {
            out.push(Violation::new(
                "points",
                n as f64,
                format!(
                    "must hold at least {min} waypoints{} (it holds {n})",
                    if self.closed {
                        " for a closed route"
                    } else {
                        ""
                    }
                ),
            ));
        }
        for (i, p) in self.points.iter().enumerate() {
            if let Some(&bad) = p.iter().find(|c| !c.is_finite()) {
                out.push(Violation::new(
                    "points",
                    bad,
                    format!("waypoint {} must be finite", i + 1),
                ));
            }
        }
        for i in 1..n {
            if self.points[i] == self.points[i - 1] {
                out.push(Violation::new(
                    "points",
                    (i + 1) as f64,
                    format!(
                        "waypoint {} repeats waypoint {} at {:?}: consecutive waypoints must differ",
                        i + 1,
                        i,
                        self.points[i]
                    ),
                ));
            }
        }
        if self.closed && n >= 2 && self.points[n - 1] == self.points[0] {
            out.push(Violation::new(
                "points",
                n as f64,
                format!(
                    "waypoint {n}, the last, repeats the first at {:?}: a closed route joins them itself; remove the last",
                    self.points[0]
                ),
            ));
        }
        out
    }

    /// Every rule broken: the points' rules, then `speed` finite and > 0.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = self.point_violations();
        Violation::check_positive(&mut out, "speed", self.speed);
        out
    }

    /// Rebuilds the splines from the points (none when the points break a rule).
    fn rebuild(&mut self) {
        self.curve = None;
        if !self.point_violations().is_empty() {
            return;
        }
        let mut pts = self.points.clone();
        if self.closed {
            pts.push(pts[0]);
        }
        let mut knots = Vec::with_capacity(pts.len());
        let mut s = 0.0;
        knots.push(s);
        for w in pts.windows(2) {
            s += (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            knots.push(s);
        }
        let xs: Vec<f64> = pts.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = pts.iter().map(|p| p[1]).collect();
        let build = |values| {
            if self.closed {
                CubicSpline::periodic(knots.clone(), values)
            } else {
                CubicSpline::natural(knots.clone(), values)
            }
        };
        self.curve = Some([build(xs), build(ys)]);
    }
}

impl Parameters for Waypoints {
    const GROUPS: &'static [&'static [Param<Self>]] = &[&[
        Param {
            key: "points",
            unit: "m",
            doc: "The waypoints [[x1, y1], [x2, y2], …] (WORLD §5): at least 2 (3 when closed), consecutive ones different; the route is the C² cubic spline through them by cumulative chord length.",
            rule: Rule::Finite,
            field: Field::Rows {
                width: 2,
                get: |w| w.points.iter().map(|p| p.to_vec()).collect(),
                set: |w, rows| {
                    w.points = rows.iter().map(|r| [r[0], r[1]]).collect();
                    w.rebuild();
                },
            },
        },
        Param {
            key: "speed",
            unit: "m/s",
            doc: "The rate U of s(t) = U t along the chord length (the speed on straight runs).",
            rule: Rule::Positive,
            field: Field::Number {
                get: |w| w.speed,
                set: |w, v| w.speed = v,
            },
        },
        Param {
            key: "closed",
            unit: "",
            doc: "true: the route returns to the first waypoint and repeats (periodic spline); false: natural ends, holding the last waypoint after the end.",
            rule: Rule::Any,
            field: Field::Flag {
                get: |w| w.closed,
                set: |w, v| {
                    w.closed = v;
                    w.rebuild();
                },
            },
        },
    ]];
}

impl Reference for Waypoints {
    fn sample(&self, t: f64) -> ReferenceSample {
        let Some([x, y]) = &self.curve else {
            return ReferenceSample::default();
        };
        let end = x.end();
        let s = self.speed * t;
        let s = if self.closed {
            s.rem_euclid(end)
        } else if s >= end {
            let [xn, yn] = self.points[self.points.len() - 1];
            return ReferenceSample {
                x_d: xn,
                y_d: yn,
                ..ReferenceSample::default()
            };
        } else {
            s.max(0.0)
        };
        let (px, py) = (x.at(s), y.at(s));
        let (u, uu) = (self.speed, self.speed * self.speed);
        ReferenceSample {
            x_d: px.value,
            y_d: py.value,
            x_d_dot: u * px.first,
            y_d_dot: u * py.first,
            x_d_ddot: uu * px.second,
            y_d_ddot: uu * py.second,
        }
    }
}

impl PathParams for Waypoints {
    /// [`Waypoints::violations`]: the points' rules (which include their finiteness) and `U`.
    fn violations(&self) -> Vec<Violation> {
        Waypoints::violations(self)
    }
}

//! The first release's paths: SPEC §3's circle and a straight line.

use super::sample::{PathParams, Reference, ReferenceSample};
use crate::params::Violation;
use crate::params::{Field, Param, Parameters, Rule};

/// SPEC §3: `x_d = R sin(ω t)`, `y_d = R cos(ω t)`: a circle about the origin travelled
/// clockwise (for ω > 0) at speed `R ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Radius `R` (m).
    pub radius: f64,
    /// Angular rate `ω` (rad/s).
    pub angular_rate: f64,
}

impl Circle {
    /// The paper's circle: R = 200 m, ω = 0.02 rad/s (4 m/s).
    pub const PAPER: Self = Self {
        radius: 200.0,
        angular_rate: 0.02,
    };

    /// Every rule broken: the radius must be positive, the rate finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        Violation::check_positive(&mut out, "radius", self.radius);
        Violation::check_finite(&mut out, "angular_rate", self.angular_rate);
        out
    }
}

impl Parameters for Circle {
    const GROUPS: &'static [&'static [Param<Self>]] = &[&[
        Param {
            key: "radius",
            unit: "m",
            doc: "Radius R of the circle x_d = R sin(ω t), y_d = R cos(ω t) (SPEC §3).",
            rule: Rule::Positive,
            field: Field::Number {
                get: |c| c.radius,
                set: |c, v| c.radius = v,
            },
        },
        Param {
            key: "angular_rate",
            unit: "rad/s",
            doc: "Angular rate ω (> 0: clockwise; speed R ω).",
            rule: Rule::Finite,
            field: Field::Number {
                get: |c| c.angular_rate,
                set: |c, v| c.angular_rate = v,
            },
        },
    ]];
}

impl Default for Circle {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Reference for Circle {
    fn sample(&self, t: f64) -> ReferenceSample {
        let (s, c) = (self.angular_rate * t).sin_cos();
        let rw = self.radius * self.angular_rate;
        let rww = rw * self.angular_rate;
        ReferenceSample {
            x_d: self.radius * s,
            y_d: self.radius * c,
            x_d_dot: rw * c,
            y_d_dot: -rw * s,
            x_d_ddot: -rww * s,
            y_d_ddot: -rww * c,
        }
    }
}

/// A straight line at constant velocity: `x_d = x0 + vx t`, `y_d = y0 + vy t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    /// Start point `(x0, y0)` (m).
    pub start: [f64; 2],
    /// Velocity `(vx, vy)` (m/s).
    pub velocity: [f64; 2],
}

impl Default for StraightLine {
    /// From the origin along x at 4 m/s (the paper's speed).
    fn default() -> Self {
        Self {
            start: [0.0, 0.0],
            velocity: [4.0, 0.0],
        }
    }
}

/// A number key of [`StraightLine`].
macro_rules! line_key {
    ($key:literal, $unit:literal, $doc:literal, $($place:tt)+) => {
        Param {
            key: $key,
            unit: $unit,
            doc: $doc,
            rule: Rule::Finite,
            field: Field::Number {
                get: |l: &StraightLine| l.$($place)+,
                set: |l: &mut StraightLine, v| l.$($place)+ = v,
            },
        }
    };
}

impl Parameters for StraightLine {
    const GROUPS: &'static [&'static [Param<Self>]] = &[&[
        line_key!("x0", "m", "Start x_d(0).", start[0]),
        line_key!("y0", "m", "Start y_d(0).", start[1]),
        line_key!("vx", "m/s", "Velocity ẋ_d.", velocity[0]),
        line_key!("vy", "m/s", "Velocity ẏ_d.", velocity[1]),
    ]];
}

impl StraightLine {
    /// Every rule broken: all values must be finite.
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (name, value) in [
            ("x0", self.start[0]),
            ("y0", self.start[1]),
            ("vx", self.velocity[0]),
            ("vy", self.velocity[1]),
        ] {
            Violation::check_finite(&mut out, name, value);
        }
        out
    }
}

impl Reference for StraightLine {
    fn sample(&self, t: f64) -> ReferenceSample {
        ReferenceSample {
            x_d: self.start[0] + self.velocity[0] * t,
            y_d: self.start[1] + self.velocity[1] * t,
            x_d_dot: self.velocity[0],
            y_d_dot: self.velocity[1],
            x_d_ddot: 0.0,
            y_d_ddot: 0.0,
        }
    }
}

impl PathParams for Circle {}

impl PathParams for StraightLine {}

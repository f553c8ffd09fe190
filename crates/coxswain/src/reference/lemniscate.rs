//! The lemniscate of Gerono (WORLD §5): a figure eight.

use super::sample::{PathParams, Reference, ReferenceSample};
use crate::params::{Field, Param, Parameters, Rule};

/// WORLD §5: `x_d = x0 + A sin(ω t)`, `y_d = y0 + A sin(ω t) cos(ω t)`: a figure eight about
/// `(x0, y0)`, `2A` long along x and `A` wide along y, one loop every `2π/ω` seconds, crossing
/// itself at the centre. Its speed varies between `√(7/16) A |ω|` and `√2 A |ω|` (at the
/// crossing; see [`Lemniscate::speed_range`]).
///
/// With `s = sin ωt`, `c = cos ωt`: `ẋ_d = A ω c`, `ẍ_d = −A ω² s`; `y_d = y0 + (A/2) sin 2ωt`,
/// so `ẏ_d = A ω cos 2ωt = A ω (c² − s²)`, `ÿ_d = −2 A ω² sin 2ωt = −4 A ω² s c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lemniscate {
    /// Centre `(x0, y0)` (m).
    pub centre: [f64; 2],
    /// Half-length `A` along x (m).
    pub amplitude: f64,
    /// Angular rate `ω` (rad/s).
    pub angular_rate: f64,
}

impl Default for Lemniscate {
    /// A = 200 m (the paper's circle radius) at ω = 0.02 rad/s (the paper's rate): 4 m/s at
    /// the ends, between 2.6 and 5.7 m/s over the loop.
    fn default() -> Self {
        Self {
            centre: [0.0, 0.0],
            amplitude: 200.0,
            angular_rate: 0.02,
        }
    }
}

impl Lemniscate {
    /// The smallest and largest speed along the path (m/s): with `q = cos² ωt`,
    /// `|v|² = A² ω² (q + (2q − 1)²) = A² ω² (4q² − 3q + 1)`, smallest at `q = 3/8`
    /// (`√(7/16) A |ω|`), largest at the crossing, `q = 1` (`√2 A |ω|`).
    pub fn speed_range(&self) -> (f64, f64) {
        let aw = (self.amplitude * self.angular_rate).abs();
        (aw * (7.0_f64 / 16.0).sqrt(), aw * 2.0_f64.sqrt())
    }
}

/// A number key of [`Lemniscate`].
macro_rules! key {
    ($key:literal, $unit:literal, $rule:expr, $doc:literal, $($place:tt)+) => {
        Param {
            key: $key,
            unit: $unit,
            doc: $doc,
            rule: $rule,
            field: Field::Number {
                get: |l: &Lemniscate| l.$($place)+,
                set: |l: &mut Lemniscate, v| l.$($place)+ = v,
            },
        }
    };
}

impl Parameters for Lemniscate {
    const GROUPS: &'static [&'static [Param<Self>]] = &[&[
        key!(
            "x0",
            "m",
            Rule::Finite,
            "Centre x of the figure eight x_d = x0 + A sin(ω t), y_d = y0 + A sin(ω t) cos(ω t) (WORLD §5).",
            centre[0]
        ),
        key!("y0", "m", Rule::Finite, "Centre y.", centre[1]),
        key!(
            "amplitude",
            "m",
            Rule::Positive,
            "Half-length A along x (the eight is A wide along y).",
            amplitude
        ),
        key!(
            "angular_rate",
            "rad/s",
            Rule::Finite,
            "Angular rate ω: one loop every 2π/ω s; the speed is √2 A|ω| at the crossing and √(7/16) A|ω| at its slowest.",
            angular_rate
        ),
    ]];
}

impl Reference for Lemniscate {
    fn sample(&self, t: f64) -> ReferenceSample {
        let (s, c) = (self.angular_rate * t).sin_cos();
        let aw = self.amplitude * self.angular_rate;
        let aww = aw * self.angular_rate;
        ReferenceSample {
            x_d: self.centre[0] + self.amplitude * s,
            y_d: self.centre[1] + self.amplitude * s * c,
            x_d_dot: aw * c,
            y_d_dot: aw * (c * c - s * s),
            x_d_ddot: -aww * s,
            y_d_ddot: -4.0 * aww * s * c,
        }
    }
}

impl PathParams for Lemniscate {}

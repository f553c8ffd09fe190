//! What a path gives: the desired point and its first two time derivatives.

use crate::params::{Parameters, Violation, rule_violations};

/// The desired point and its first two time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceSample {
    /// `x_d` (m).
    pub x_d: f64,
    /// `y_d` (m).
    pub y_d: f64,
    /// `ẋ_d` (m/s).
    pub x_d_dot: f64,
    /// `ẏ_d` (m/s).
    pub y_d_dot: f64,
    /// `ẍ_d` (m/s²).
    pub x_d_ddot: f64,
    /// `ÿ_d` (m/s²).
    pub y_d_ddot: f64,
}

/// A desired trajectory.
pub trait Reference {
    /// The desired point and its derivatives at time `t`.
    fn sample(&self, t: f64) -> ReferenceSample;
}

impl<R: Reference + ?Sized> Reference for &R {
    #[inline(always)]
    fn sample(&self, t: f64) -> ReferenceSample {
        (**self).sample(t)
    }
}

impl<R: Reference + ?Sized> Reference for Box<R> {
    #[inline(always)]
    fn sample(&self, t: f64) -> ReferenceSample {
        (**self).sample(t)
    }
}

/// A path's parameter set: its keys and every rule it breaks (a scenario reader needs nothing
/// else to offer a path by name).
pub trait PathParams: Parameters + Reference {
    /// Every rule broken. The default: the range rule of every key; a path with rules between
    /// its keys (such as [`Waypoints`](super::Waypoints)) adds them.
    fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for group in Self::GROUPS {
            rule_violations(group, self, &mut out);
        }
        out
    }
}

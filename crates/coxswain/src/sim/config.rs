//! The timing and the divergence bounds of a run.

use crate::guidance::tracking::TrackingTask;

/// Bounds beyond which a run is declared divergent before it overflows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivergenceLimits {
    /// Bound on `|u|` and `|v|` (m/s).
    pub max_speed: f64,
    /// Bound on `|r|` (rad/s).
    pub max_yaw_rate: f64,
    /// Bound on the distance from the desired point `√((x − x_d)² + (y − y_d)²)` (m).
    pub max_distance: f64,
    /// Bound on `|τ_u|` (N).
    pub max_tau_u: f64,
    /// Bound on `|τ_r|` (N·m).
    pub max_tau_r: f64,
}

/// Which bound of [`DivergenceLimits`] a quantity passed (a [`SimError::Divergence`]'s
/// quantity).
///
/// [`SimError::Divergence`]: super::SimError::Divergence
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bound {
    /// `|u|` past [`DivergenceLimits::max_speed`].
    Surge,
    /// `|v|` past [`DivergenceLimits::max_speed`].
    Sway,
    /// `|r|` past [`DivergenceLimits::max_yaw_rate`].
    YawRate,
    /// The distance from the desired point past [`DivergenceLimits::max_distance`].
    Distance,
    /// `|τ_u|` past [`DivergenceLimits::max_tau_u`].
    TauU,
    /// `|τ_r|` past [`DivergenceLimits::max_tau_r`].
    TauR,
}

impl Bound {
    /// The quantity's name, as fault messages print it: `u`, `v`, `r`, `distance to the
    /// desired point`, `tau_u`, `tau_r`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Surge => "u",
            Self::Sway => "v",
            Self::YawRate => "r",
            Self::Distance => "distance to the desired point",
            Self::TauU => "tau_u",
            Self::TauR => "tau_r",
        }
    }
}

impl std::fmt::Display for Bound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Default for DivergenceLimits {
    /// 100 m/s, 10 rad/s, 100 km, 10⁹ N, 10¹² N·m: far beyond anything a surface vessel
    /// does (the reference runs stay below 10 m/s, 0.1 rad/s, 200 m, 10⁷ N and 10⁹ N·m).
    fn default() -> Self {
        Self {
            max_speed: 100.0,
            max_yaw_rate: 10.0,
            max_distance: 1e5,
            max_tau_u: 1e9,
            max_tau_r: 1e12,
        }
    }
}

/// The timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig {
    /// Step `h` (s): the controller period (and the RK4 step when `plant_substeps` is 1).
    pub step: f64,
    /// Number of steps `N`: samples `k = 0..=N`, horizon `N h`.
    pub steps: usize,
    /// RK4 steps of `h / n` per controller period, the inputs held over all of them
    /// (SPEC §9's reference: 1, one RK4 step per period).
    pub plant_substeps: usize,
    /// Divergence bounds.
    pub limits: DivergenceLimits,
    /// The tracking task every controller is scored on.
    pub task: TrackingTask,
    /// The controller's nominal inertia `(m̂11, m̂33)` for the logged lumped unknowns
    /// `D_u = m̂11 u̇ − τ_u`, `D_r = m̂33 ṙ − τ_r` (WORLD §1; see
    /// [`Plant::lumped_unknowns_for`](super::Plant::lumped_unknowns_for)); `None`: the plant's
    /// own `M11`, `M33`.
    pub nominal_inertia: Option<[f64; 2]>,
}

impl SimConfig {
    /// `N = round(duration / step)` steps of `step`, the paper's task, default limits.
    pub fn new(duration: f64, step: f64) -> Self {
        Self {
            step,
            steps: (duration / step).round() as usize,
            plant_substeps: 1,
            limits: DivergenceLimits::default(),
            task: TrackingTask::PAPER,
            nominal_inertia: None,
        }
    }

    /// The time of step `k`: `k h`.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.step
    }

    /// The horizon `N h` (s).
    pub fn horizon(&self) -> f64 {
        self.time(self.steps)
    }
}

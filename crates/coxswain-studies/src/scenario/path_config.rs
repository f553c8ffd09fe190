//! What a scenario's `[route]` and `[guidance]` tables give (BOATS §4), apart from their keys
//! (`path_following.rs`), so that the scenario's model holds it without depending on the
//! key definitions.

use coxswain::guidance::{LosLaw, LosSpec};

/// The law names `guidance.kind` accepts.
pub const KINDS: [&str; 3] = ["los", "ilos", "alos"];

/// A scenario's path following: the route and the law, as the file gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFollowingConfig {
    /// `route.waypoints`: rows `[x, y]` (m).
    pub waypoints: Vec<[f64; 2]>,
    /// `route.densify`: the multiplier of `addIntermediateWaypoints`.
    pub densify: i64,
    /// `guidance.kind`: `los`, `ilos` or `alos`.
    pub kind: String,
    /// `guidance.delta`: `Δ` (m).
    pub delta: f64,
    /// `guidance.kappa`: ILOS's `κ`.
    pub kappa: f64,
    /// `guidance.gamma`: ALOS's `γ`.
    pub gamma: f64,
    /// `guidance.r_switch`: `R_switch` (m).
    pub r_switch: f64,
    /// `guidance.k_f`: the LOS observer's `K_f` (1/s).
    pub k_f: f64,
    /// Whether the file has a `[route]` table (a `[guidance]` alone is an error).
    pub route_given: bool,
}

impl Default for PathFollowingConfig {
    /// SIMotter's ALOS parameters (BOATS §5), no waypoints.
    fn default() -> Self {
        Self {
            waypoints: Vec::new(),
            densify: 1,
            kind: "alos".into(),
            delta: 10.0,
            kappa: 0.001,
            gamma: 0.001,
            r_switch: 5.0,
            k_f: 0.3,
            route_given: false,
        }
    }
}

impl PathFollowingConfig {
    /// The law `kind` names, with its gain; `None` for an unknown name.
    pub fn law(&self) -> Option<LosLaw> {
        match self.kind.as_str() {
            "los" => Some(LosLaw::Los),
            "ilos" => Some(LosLaw::Ilos { kappa: self.kappa }),
            "alos" => Some(LosLaw::Alos { gamma: self.gamma }),
            _ => None,
        }
    }

    /// The library's guidance data (the law of an unknown `kind` taken as LOS: that name is
    /// reported by the rules).
    pub fn spec(&self) -> LosSpec {
        LosSpec {
            waypoints: self.waypoints.clone(),
            densify: usize::try_from(self.densify).unwrap_or(0),
            law: self.law().unwrap_or(LosLaw::Los),
            delta: self.delta,
            r_switch: self.r_switch,
            k_f: self.k_f,
        }
    }
}

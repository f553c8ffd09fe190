//! The sea's settings as a scenario holds them (`[wind]`, `[waves]`, `[sea]`, and the vessel's
//! wind geometry and hull), and the named vessel models' own (see [`super::sea`]).

use coxswain::environment::WaveSpec;
use coxswain::environment::rao::HullDimensions;
use coxswain::environment::rao_table::ForceRaoSpec;
use coxswain::environment::spectrum::{Spectrum, dnv_gamma};
use coxswain::environment::wind::VESSEL_TYPES;

/// `[wind]` as a scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindConfig {
    /// Mean speed at 10 m (m/s).
    pub speed: f64,
    /// The direction it blows to (rad).
    pub direction: f64,
    /// NORSOK gusts on.
    pub gust: bool,
    /// The gusts' seed.
    pub seed: i64,
}

/// `[waves]` as a scenario gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveConfig {
    /// Pierson–Moskowitz (`"pm"`) instead of JONSWAP.
    pub pm: bool,
    /// `H_s` (m).
    pub hs: f64,
    /// `T_p` (s).
    pub tp: f64,
    /// JONSWAP's `γ`.
    pub gamma: f64,
    /// `γ` by DNV's rule instead.
    pub dnv_gamma: bool,
    /// The direction the waves travel to (rad).
    pub direction: f64,
    /// Frequencies per direction.
    pub components: i64,
    /// Directions (1: long-crested).
    pub spreading: i64,
    /// The realisation's seed.
    pub seed: i64,
}

impl Default for WaveConfig {
    fn default() -> Self {
        Self {
            pm: false,
            hs: 0.0,
            tp: 8.0,
            gamma: 3.3,
            dnv_gamma: false,
            direction: 0.0,
            components: 64,
            spreading: 1,
            seed: 0,
        }
    }
}

impl WaveConfig {
    /// The library's spec.
    pub fn spec(&self) -> WaveSpec {
        let spectrum = if self.pm {
            Spectrum::PiersonMoskowitz
        } else if self.dnv_gamma {
            Spectrum::Jonswap {
                gamma: dnv_gamma(self.hs, self.tp),
            }
        } else {
            Spectrum::Jonswap { gamma: self.gamma }
        };
        WaveSpec {
            spectrum,
            hs: self.hs,
            tp: self.tp,
            direction: self.direction,
            components: self.components.max(1) as usize,
            spreading: self.spreading.max(1) as usize,
            seed: self.seed.max(0) as u64,
        }
    }
}

/// `[sea]`: the presets a scenario names.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SeaPreset {
    /// The WMO sea-state code.
    pub state: Option<i64>,
    /// The Beaufort number.
    pub beaufort: Option<i64>,
}

/// The vessel's wind geometry as its file gives it (`[wind]` of the vessel file).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindGeometryConfig {
    /// Index into WORLD §7's table ([`VESSEL_TYPES`]); `None` until `type` is given.
    pub vessel_type: Option<usize>,
    /// `A_F` (m²).
    pub a_f: f64,
    /// `A_L` (m²).
    pub a_l: f64,
    /// `L_oa` (m).
    pub l_oa: f64,
    /// `s_L` (m).
    pub s_l: f64,
}

/// What the vessel brings to the sea: its wind geometry, main dimensions and force-RAO table,
/// when its file (or `[vessel]`) gives them; the named models bring their own wind geometry
/// and dimensions ([`builtin`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VesselSea {
    /// `[vessel.wind]`.
    pub wind: Option<WindGeometryConfig>,
    /// `[vessel.hull]`.
    pub hull: Option<HullDimensions>,
    /// `[vessel.force_rao]`.
    pub force_rao: Option<ForceRaoSpec>,
}

/// The sea geometry of the named vessel models (the same values as their vessel files, which
/// justify them): the supply vessel of Do and Pan (32 m) and CyberShip II (1:70).
pub fn builtin(model: &str) -> VesselSea {
    let osv = VESSEL_TYPES
        .iter()
        .position(|t| t.name == "offshore supply vessel");
    match model {
        "supply" => VesselSea {
            wind: Some(WindGeometryConfig {
                vessel_type: osv,
                a_f: 38.0,
                a_l: 110.0,
                l_oa: 32.0,
                s_l: 3.2,
            }),
            hull: Some(HullDimensions {
                length: 32.0,
                beam: 7.0,
                draft: 1.1,
            }),
            force_rao: None,
        },
        "cybership2" => VesselSea {
            wind: Some(WindGeometryConfig {
                vessel_type: osv,
                a_f: 0.050,
                a_l: 0.153,
                l_oa: 1.255,
                s_l: 0.126,
            }),
            hull: Some(HullDimensions {
                length: 1.255,
                beam: 0.29,
                draft: 0.08,
            }),
            force_rao: None,
        },
        _ => VesselSea::default(),
    }
}

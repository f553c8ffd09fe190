//! The sea (WORLD §7, §8): `[wind]`, `[waves]` and the presets of `[sea]`, the vessel's wind
//! geometry and hull dimensions (its vessel file's `[wind]` and `[hull]` tables), their rules,
//! and the library's [`Sea`] they build. Each table's presence configures its model; without
//! them a run is the calm one, bit for bit.
//!
//! The registry [`SEA_TERMS`] lists the force terms a scenario may configure, one line each
//! (as [`super::paths::PATHS`] lists the paths): its table, what it is, and how it joins the
//! sea.

use coxswain::environment::presets::{BEAUFORT, SEA_STATES};
use coxswain::environment::rao::HullDimensions;
use coxswain::environment::waves::BYTES_PER_COMPONENT;
use coxswain::environment::wind::{VESSEL_TYPES, WindGeometry};
use coxswain::environment::{Sea, Waves, Wind, WindSpec};
use coxswain::params::{Field, Param, Rule};
use toml::Table;

use super::key_kind::{How, Key};
use super::model::Scenario;
use super::problem::{Problem, number};
use super::sea_config::{SeaPreset, WaveConfig, WindConfig, WindGeometryConfig, builtin};
use super::table_reader::Reader;

impl Scenario {
    /// The vessel's wind geometry: its file's, else its named model's.
    pub fn wind_geometry(&self) -> Option<WindGeometry> {
        let g = self.vessel_sea.wind.or(builtin(&self.vessel.model).wind)?;
        Some(WindGeometry {
            coefficients: VESSEL_TYPES[g.vessel_type?].coefficients,
            a_f: g.a_f,
            a_l: g.a_l,
            l_oa: g.l_oa,
            s_l: g.s_l,
        })
    }

    /// The vessel's main dimensions: its file's, else its named model's.
    pub fn hull(&self) -> Option<HullDimensions> {
        self.vessel_sea.hull.or(builtin(&self.vessel.model).hull)
    }

    /// The sea of this scenario (empty without `[wind]` and `[waves]`).
    pub fn sea(&self) -> Sea {
        SEA_TERMS
            .iter()
            .fold(Sea::new(), |sea, term| (term.add)(self, sea))
    }
}

/// One force term a scenario may configure.
pub struct SeaTerm {
    /// Its table.
    pub table: &'static str,
    /// One sentence on what it is.
    pub doc: &'static str,
    /// Adds it to the sea when the scenario has its table (a checked scenario's data).
    pub add: fn(&Scenario, Sea) -> Sea,
}

fn add_wind(s: &Scenario, sea: Sea) -> Sea {
    match (s.wind, s.wind_geometry()) {
        (Some(w), Some(g)) => {
            let spec = WindSpec {
                speed: w.speed,
                direction: w.direction,
                gust_seed: w.gust.then_some(w.seed.max(0) as u64),
            };
            sea.with_wind(Wind::new(&spec, g))
        }
        _ => sea,
    }
}

fn add_waves(s: &Scenario, sea: Sea) -> Sea {
    match (s.waves, s.force_rao(), s.hull()) {
        (Some(w), Some(table), _) => sea.with_waves(Waves::new(&w.spec(), &table)),
        (Some(w), None, Some(hull)) => sea.with_waves(Waves::new(&w.spec(), &hull)),
        _ => sea,
    }
}

/// Every force term a scenario may configure, in the sea's order (one line each).
#[rustfmt::skip]
pub static SEA_TERMS: &[SeaTerm] = &[
    SeaTerm { table: "wind", doc: "WORLD §7: Blendermann's wind loads on the vessel's wind geometry, with optional NORSOK gusts.", add: add_wind },
    SeaTerm { table: "waves", doc: "WORLD §8: a seeded JONSWAP or Pierson–Moskowitz sea, first-order loads (the vessel file's force-RAO table, else box Froude–Krylov RAOs) and Newman drift.", add: add_waves },
];

/// A number key of an optional table at `s.<path>` (`Option<T>`, `T: Copy + Default`).
macro_rules! opt_number {
    ($($path:ident).+ : $ty:ty, $key:literal, $unit:literal, $rule:expr, $vary:expr, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: $unit,
                doc: $doc,
                rule: $rule,
                field: Field::Number {
                    get: |s: &Scenario| s.$($path).+.unwrap_or_default().$field,
                    set: |s: &mut Scenario, v| s.$($path).+.get_or_insert_with(<$ty>::default).$field = v,
                },
            },
            vary: $vary,
        }
    };
}

/// An integer key of an optional table.
macro_rules! opt_integer {
    ($($path:ident).+ : $ty:ty, $key:literal, $rule:expr, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: "",
                doc: $doc,
                rule: $rule,
                field: Field::Integer {
                    get: |s: &Scenario| s.$($path).+.unwrap_or_default().$field,
                    set: |s: &mut Scenario, v| s.$($path).+.get_or_insert_with(<$ty>::default).$field = v,
                },
            },
            vary: None,
        }
    };
}

const SEED: Rule = Rule::IntegerRange {
    min: 0,
    max: i64::MAX,
};

/// `wind.speed`'s range: calm to above the strongest sustained wind measured at sea.
pub const WIND_SPEED: Rule = Rule::Range {
    min: 0.0,
    max: 100.0,
    source: "the strongest sustained wind measured at sea is about 95 m/s, Hurricane Patricia in 2015; Beaufort 12 begins at 32.7 m/s",
};

/// `waves.hs`'s range: calm to above the largest significant wave height recorded.
pub const WAVE_HS: Rule = Rule::Range {
    min: 0.0,
    max: 20.0,
    source: "the largest significant wave height recorded is 19 m, a North Atlantic buoy in 2013; WMO sea state 9 begins at 14 m",
};

/// `waves.tp`'s range: from the shortest gravity wave to the longest swell.
pub const WAVE_TP: Rule = Rule::Range {
    min: 0.1,
    max: 30.0,
    source: "a 0.1-s wave is 1.6 cm long (g T² / 2π), the capillary limit of gravity waves; the longest swells recorded peak at 25-30 s",
};

/// The most wave components a sea may have, `components × spreading`: each takes
/// [`BYTES_PER_COMPONENT`] of tables (about 180 MiB at the limit).
pub const MAX_WAVE_COMPONENTS: i64 = 16_384;

/// The `[wind]` keys (besides `gust`, a string).
pub static WIND_KEYS: &[Key] = &[
    opt_number!(wind: WindConfig, "speed", "m/s", WIND_SPEED, Some(("wind_speed", How::Replace)), "Mean wind speed V_w at 10 m (WORLD §7); a [sea] beaufort preset sets it unless given.", speed),
    opt_number!(wind: WindConfig, "direction", "rad", Rule::Finite, Some(("wind_direction", How::Replace)), "Direction β_w the wind blows to, from the x axis towards y (as the current's).", direction),
    opt_integer!(wind: WindConfig, "seed", SEED, "Seed of the gusts' realisation (ChaCha8, stream 1): the same seed gives the same run, bit for bit.", seed),
];

/// The `[waves]` keys (besides `spectrum`, a string).
pub static WAVE_KEYS: &[Key] = &[
    opt_number!(waves: WaveConfig, "hs", "m", WAVE_HS, Some(("wave_hs", How::Replace)), "Significant wave height H_s (WORLD §8); a [sea] state preset sets it unless given.", hs),
    opt_number!(waves: WaveConfig, "tp", "s", WAVE_TP, Some(("wave_tp", How::Replace)), "Peak period T_p; a [sea] state preset sets it unless given.", tp),
    opt_number!(waves: WaveConfig, "gamma", "", Rule::Finite, None, "JONSWAP's peak enhancement γ, in [1, 7] (WORLD §8).", gamma),
    Key {
        param: Param {
            key: "dnv_gamma",
            unit: "",
            doc: "JONSWAP's γ by DNV's rule from H_s and T_p (WORLD §8) instead of gamma.",
            rule: Rule::Any,
            field: Field::Flag {
                get: |s| s.waves.unwrap_or_default().dnv_gamma,
                set: |s, v| s.waves.get_or_insert_with(WaveConfig::default).dnv_gamma = v,
            },
        },
        vary: None,
    },
    opt_number!(waves: WaveConfig, "direction", "rad", Rule::Finite, Some(("wave_direction", How::Replace)), "Direction β_wave the waves travel to, from the x axis towards y.", direction),
    opt_integer!(waves: WaveConfig, "components", Rule::IntegerRange { min: 1, max: 4096 }, "Frequencies per direction N: one drawn in each of N equal bins over [0.5, 3] ω_p.", components),
    opt_integer!(waves: WaveConfig, "spreading", Rule::IntegerRange { min: 1, max: 64 }, "Directions M: 1 long-crested, else M bins over β_wave ± π/2 weighted by cos² (N M components).", spreading),
    opt_integer!(waves: WaveConfig, "seed", SEED, "Seed of the realisation's frequencies and phases (ChaCha8, stream 2).", seed),
];

/// The `[sea]` preset keys.
pub static SEA_KEYS: &[Key] = &[
    Key {
        param: Param {
            key: "state",
            unit: "",
            doc: "WMO sea-state code 0–9: sets waves.hs and waves.tp (docs/world.md's table) unless [waves] gives them; creates [waves].",
            rule: Rule::IntegerRange { min: 0, max: 9 },
            field: Field::Integer {
                get: |s| s.sea_preset.unwrap_or_default().state.unwrap_or(0),
                set: |s, v| {
                    s.sea_preset.get_or_insert_with(SeaPreset::default).state = Some(v);
                    if let Some(p) = usize::try_from(v).ok().and_then(|i| SEA_STATES.get(i)) {
                        let w = s.waves.get_or_insert_with(WaveConfig::default);
                        w.hs = p.hs;
                        w.tp = p.tp;
                    }
                },
            },
        },
        vary: None,
    },
    Key {
        param: Param {
            key: "beaufort",
            unit: "",
            doc: "Beaufort number 0–12: sets wind.speed (docs/world.md's table) unless [wind] gives it; creates [wind].",
            rule: Rule::IntegerRange { min: 0, max: 12 },
            field: Field::Integer {
                get: |s| s.sea_preset.unwrap_or_default().beaufort.unwrap_or(0),
                set: |s, v| {
                    s.sea_preset.get_or_insert_with(SeaPreset::default).beaufort = Some(v);
                    if let Some(b) = usize::try_from(v).ok().and_then(|i| BEAUFORT.get(i)) {
                        s.wind.get_or_insert_with(WindConfig::default).speed = b.speed;
                    }
                },
            },
        },
        vary: None,
    },
];

/// The vessel file's `[wind]` keys (besides `type`, a string).
pub static VESSEL_WIND_KEYS: &[Key] = &[
    opt_number!(vessel_sea.wind: WindGeometryConfig, "A_F", "m²", Rule::Finite, None, "Frontal projected area above water (WORLD §7).", a_f),
    opt_number!(vessel_sea.wind: WindGeometryConfig, "A_L", "m²", Rule::Finite, None, "Lateral projected area above water.", a_l),
    opt_number!(vessel_sea.wind: WindGeometryConfig, "L_oa", "m", Rule::Finite, None, "Length overall.", l_oa),
    opt_number!(vessel_sea.wind: WindGeometryConfig, "s_L", "m", Rule::Finite, None, "The lateral area's centroid ahead of the main section.", s_l),
];

/// A number key of the vessel file's `[hull]`.
macro_rules! hull {
    ($key:literal, $doc:literal, $field:ident) => {
        Key {
            param: Param {
                key: $key,
                unit: "m",
                doc: $doc,
                rule: Rule::Finite,
                field: Field::Number {
                    get: |s| s.vessel_sea.hull.map_or(0.0, |h| h.$field),
                    set: |s, v| {
                        s.vessel_sea
                            .hull
                            .get_or_insert(HullDimensions {
                                length: 0.0,
                                beam: 0.0,
                                draft: 0.0,
                            })
                            .$field = v
                    },
                },
            },
            vary: None,
        }
    };
}

/// The vessel file's `[hull]` keys: the main dimensions the wave loads are approximated from.
pub static VESSEL_HULL_KEYS: &[Key] = &[
    hull!(
        "L",
        "Waterline length (WORLD §8's box approximations).",
        length
    ),
    hull!("B", "Beam.", beam),
    hull!("T", "Draft.", draft),
];

/// The rule text of `vessel.wind.type`.
pub fn vessel_type_rule() -> String {
    let names: Vec<String> = VESSEL_TYPES
        .iter()
        .map(|t| format!("{:?}", t.name))
        .collect();
    format!("must be one of {} (WORLD §7)", names.join(", "))
}

impl Scenario {
    /// Reads the string keys of `[wind]` (`gust`) and `[waves]` (`spectrum`) out of `t`.
    pub(super) fn apply_sea_strings(&mut self, r: &mut Reader, section: &str, t: &mut Table) {
        match section {
            "wind" => {
                if let Some(g) = r.string(t, "wind", "gust") {
                    match g.as_str() {
                        "norsok" | "none" => {
                            self.wind.get_or_insert_with(WindConfig::default).gust = g == "norsok"
                        }
                        _ => r.problem(
                            "wind.gust".into(),
                            format!("{g:?}"),
                            "must be \"norsok\" or \"none\"",
                        ),
                    }
                }
            }
            "waves" => {
                if let Some(name) = r.string(t, "waves", "spectrum") {
                    match name.as_str() {
                        "jonswap" | "pm" => {
                            self.waves.get_or_insert_with(WaveConfig::default).pm = name == "pm"
                        }
                        _ => r.problem(
                            "waves.spectrum".into(),
                            format!("{name:?}"),
                            "must be \"jonswap\" or \"pm\" (WORLD §8)",
                        ),
                    }
                }
            }
            _ => {}
        }
    }

    /// Reads the vessel table's `[wind]` and `[hull]` sub-tables out of `t`.
    pub(super) fn apply_vessel_sea(&mut self, r: &mut Reader, t: &mut Table) {
        if t.contains_key("wind") {
            let mut sub = r.table(t, "vessel", "wind");
            let g = self.vessel_sea.wind.get_or_insert_with(Default::default);
            if let Some(name) = r.string(&mut sub, "vessel.wind", "type") {
                match VESSEL_TYPES.iter().position(|v| v.name == name) {
                    Some(i) => g.vessel_type = Some(i),
                    None => r.problem(
                        "vessel.wind.type".into(),
                        format!("{name:?}"),
                        vessel_type_rule(),
                    ),
                }
            }
            let params: Vec<_> = VESSEL_WIND_KEYS.iter().map(|k| &k.param).collect();
            r.apply(&mut sub, "vessel.wind", params, self);
            let mut known = vec!["type"];
            known.extend(VESSEL_WIND_KEYS.iter().map(|k| k.param.key));
            r.unknown(sub, "vessel.wind", &known);
        }
        if t.contains_key("hull") {
            let mut sub = r.table(t, "vessel", "hull");
            self.vessel_sea.hull.get_or_insert(HullDimensions {
                length: 0.0,
                beam: 0.0,
                draft: 0.0,
            });
            let params: Vec<_> = VESSEL_HULL_KEYS.iter().map(|k| &k.param).collect();
            r.apply(&mut sub, "vessel.hull", params, self);
            let known: Vec<_> = VESSEL_HULL_KEYS.iter().map(|k| k.param.key).collect();
            r.unknown(sub, "vessel.hull", &known);
        }
    }

    /// The sea's rules between keys and tables: γ in [1, 7]; the vessel's wind geometry (with
    /// its type) present and positive when there is wind; its hull's dimensions when there are
    /// waves.
    pub(super) fn sea_violations(&self, out: &mut Vec<Problem>) {
        let problem = |out: &mut Vec<Problem>, key: &str, value: String, rule: &str| {
            out.push(Problem {
                key: key.into(),
                value,
                rule: rule.into(),
            })
        };
        if let Some(w) = &self.waves
            && !w.pm
            && !w.dnv_gamma
            && !(1.0..=7.0).contains(&w.gamma)
            && w.gamma.is_finite()
        {
            problem(
                out,
                "waves.gamma",
                number(w.gamma),
                "must be in [1, 7] (WORLD §8)",
            );
        }
        if let Some(w) = &self.waves
            && (1..=4096).contains(&w.components)
            && (1..=64).contains(&w.spreading)
            && w.components * w.spreading > MAX_WAVE_COMPONENTS
        {
            let n = w.components * w.spreading;
            let mib = |n: i64| (n as f64 * BYTES_PER_COMPONENT as f64 / (1 << 20) as f64).round();
            problem(
                out,
                "waves.components",
                w.components.to_string(),
                &format!(
                    "times waves.spreading = {} is {n} wave components, which would take {} MiB ({BYTES_PER_COMPONENT} B each); components × spreading must be at most {MAX_WAVE_COMPONENTS} ({} MiB)",
                    w.spreading,
                    mib(n),
                    mib(MAX_WAVE_COMPONENTS)
                ),
            );
        }
        if let Some(g) = &self.vessel_sea.wind {
            if g.vessel_type.is_none() && !out.iter().any(|p| p.key == "vessel.wind.type") {
                problem(
                    out,
                    "vessel.wind.type",
                    "(missing)".into(),
                    &vessel_type_rule(),
                );
            }
            for (key, v) in [("A_F", g.a_f), ("A_L", g.a_l), ("L_oa", g.l_oa)] {
                if !(v.is_finite() && v > 0.0) {
                    problem(
                        out,
                        &format!("vessel.wind.{key}"),
                        number(v),
                        "must be finite and > 0",
                    );
                }
            }
        }
        if let Some(h) = &self.vessel_sea.hull {
            for (key, v) in [("L", h.length), ("B", h.beam), ("T", h.draft)] {
                if !(v.is_finite() && v > 0.0) {
                    problem(
                        out,
                        &format!("vessel.hull.{key}"),
                        number(v),
                        "must be finite and > 0",
                    );
                }
            }
        }
        if self.wind.is_some() && self.wind_geometry().is_none() && self.vessel_sea.wind.is_none() {
            problem(
                out,
                "vessel.wind",
                "(missing)".into(),
                "is required with [wind]: the vessel file's [wind] table (type, A_F, A_L, L_oa, s_L; WORLD §7)",
            );
        }
        self.force_rao_violations(out);
        if self.waves.is_some() && self.hull().is_none() && !self.force_rao_has_drift() {
            problem(
                out,
                "vessel.hull",
                "(missing)".into(),
                "is required with [waves]: the vessel file's [hull] table (L, B, T; WORLD §8), unless its [force_rao] table gives the RAOs and both drift grids",
            );
        }
    }
}

/// What `docs/scenario.md` says under `[vessel]` of the vessel's sea tables.
pub const VESSEL_SEA_DOC: &str = "\nFor wind and waves (WORLD §7, §8) the vessel brings its wind geometry, a `[wind]` \
table of its file (or `[vessel.wind]`): `type` (a vessel type of WORLD §7's table, e.g. \
`\"offshore supply vessel\"`), `A_F`, `A_L` (m², > 0), `L_oa` (m, > 0), `s_L` (m); and its \
main dimensions, a `[hull]` table (`[vessel.hull]`): `L`, `B`, `T` (m, > 0). The models \
`supply` and `cybership2` have both built in (the values of `vessels/supply.toml` and \
`vessels/cybership2.toml`); a custom vessel in `[wind]` or `[waves]` without them is an \
error naming `vessel.wind` or `vessel.hull`.\n";

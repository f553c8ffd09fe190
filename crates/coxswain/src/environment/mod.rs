//! What the plant adds to the vessel model that the controller does not know.
//!
//! - [`sinusoidal`]: the paper's environment (SPEC §2), uncertain dynamics `f(ν)` and the
//!   disturbance `τ_e(t)`, with its own fast path ([`Environment`], [`StageDisturbances`]):
//!   a run without a sea is evaluated exactly as before the sea existed.
//! - [`force`] and [`sea`]: state-aware loads, force terms of `(t, η, ν)` ([`ForceTerm`]) evaluated at each
//!   RK4 stage's own time and state and summed by the simulator ([`Sea`]: wind, waves and a
//!   user's own terms, each with its named log channels).
//! - [`wind`] (WORLD §7: Blendermann's loads) with [`gust`] (the NORSOK spectrum);
//!   [`spectrum`], [`rao`], [`rao_table`] and [`waves`] (WORLD §8: JONSWAP and
//!   Pierson–Moskowitz spectra, a seeded realisation, first-order loads and drift from the box
//!   approximations or a vessel's own force-RAO table); [`presets`] (the WMO sea-state code and
//!   the Beaufort scale); [`phasor`] (the rotations the wave and gust sums advance by).

pub mod force;
pub mod gust;
pub mod phasor;
pub mod presets;
pub mod rao;
pub mod rao_table;
pub mod sea;
pub mod sinusoidal;
pub mod spectrum;
pub mod wave_bounds;
pub mod waves;
pub mod wind;
mod wind_expansion;

pub use force::{ForceTerm, LoadChannel, StagePoint};
pub use sea::{MAX_SEA_CHANNELS, Sea, SeaSample};
pub use sinusoidal::{
    AxisDisturbance, EachStageTime, Environment, PaperCase, REANCHOR_PERIOD, Sinusoid,
    SinusoidalEnvironment, SinusoidalStages, StageDisturbances, Wave,
};
pub use waves::{WaveSpec, Waves};
pub use wind::{Wind, WindGeometry, WindSpec};

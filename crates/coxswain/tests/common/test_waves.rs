//! The wave tests' sea, shared by `tests/sea.rs` and `tests/sea_stages.rs`: a hull of
//! 32 m × 7 m × 1.1 m (its box approximation gives the force RAOs) in a JONSWAP sea of 64
//! long-crested components.

use coxswain::environment::WaveSpec;
use coxswain::environment::rao::HullDimensions;
use coxswain::environment::spectrum::Spectrum;

/// The hull whose box approximation gives the force RAOs.
pub const HULL: HullDimensions = HullDimensions {
    length: 32.0,
    beam: 7.0,
    draft: 1.1,
};

/// H_s = 2.5 m, T_p = 9 s, γ = 3.3, 64 components travelling towards 0.3 rad, drawn from
/// `seed`.
pub fn spec(seed: u64) -> WaveSpec {
    WaveSpec {
        spectrum: Spectrum::Jonswap { gamma: 3.3 },
        hs: 2.5,
        tp: 9.0,
        direction: 0.3,
        components: 64,
        spreading: 1,
        seed,
    }
}

//! The benchmark sea, defined once for the benchmarks and the allocation test: a Beaufort-5
//! wind (9.35 m/s) with NORSOK gusts on the supply vessel's geometry, and sea state 4
//! (H_s = 1.875 m, T_p = 8.8 s) JONSWAP waves of 64 long-crested components.

use coxswain::environment::rao::HullDimensions;
use coxswain::environment::spectrum::Spectrum;
use coxswain::environment::wind::{WindGeometry, vessel_type};
use coxswain::environment::{Sea, WaveSpec, Waves, Wind, WindSpec};

/// The supply vessel's wind geometry (an offshore supply vessel of WORLD §7's table).
pub fn geometry() -> WindGeometry {
    WindGeometry {
        coefficients: vessel_type("offshore supply vessel")
            .expect("a table type")
            .coefficients,
        a_f: 38.0,
        a_l: 110.0,
        l_oa: 32.0,
        s_l: 3.2,
    }
}

/// The wind: 9.35 m/s blowing to 1 rad, gusts seeded.
pub fn wind() -> WindSpec {
    WindSpec {
        speed: 9.35,
        direction: 1.0,
        gust_seed: Some(1),
    }
}

/// The waves: sea state 4, 64 long-crested JONSWAP components towards 0.5 rad.
pub fn waves() -> WaveSpec {
    WaveSpec {
        spectrum: Spectrum::Jonswap { gamma: 3.3 },
        hs: 1.875,
        tp: 8.8,
        direction: 0.5,
        components: 64,
        spreading: 1,
        seed: 1,
    }
}

/// The hull's main dimensions, for the box approximation of the RAOs.
pub fn hull() -> HullDimensions {
    HullDimensions {
        length: 32.0,
        beam: 7.0,
        draft: 1.1,
    }
}

/// The whole sea: the wind and the waves above.
#[allow(dead_code)]
pub fn sea() -> Sea {
    Sea::new()
        .with_wind(Wind::new(&wind(), geometry()))
        .with_waves(Waves::new(&waves(), &hull()))
}

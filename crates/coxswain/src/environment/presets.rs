//! Sea-state presets (WORLD §8): the WMO sea-state code to a significant wave height and a
//! peak period, and the Beaufort number to a mean wind speed at 10 m.
//!
//! **Sea state** (WMO sea-state code, WMO-No. 306 code table 3700, for `H_s`; the most
//! probable modal period for the North Atlantic of Price and Bishop 1974 as tabulated in
//! Fossen 2021, Table 10.2, for `T_p`): `H_s` the middle of the code's range, and for code 1,
//! which the period table does not list, the fully developed Pierson–Moskowitz relation
//! `T_p ≈ 5.0 √H_s` (m, s); code 9 ("over 14 m") is taken at 16 m.
//!
//! **Beaufort** (WMO-No. 8, Annex 4.B, the Beaufort scale of wind force): the middle of each
//! number's range of the mean speed at 10 m; force 12 ("32.7 m/s and over") at its lower bound.

/// One WMO sea-state code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaState {
    /// The code, 0–9.
    pub code: u8,
    /// Its description.
    pub description: &'static str,
    /// The code's range of `H_s` (m).
    pub hs_range: (f64, f64),
    /// The preset `H_s` (m).
    pub hs: f64,
    /// The preset `T_p` (s).
    pub tp: f64,
}

/// The WMO sea-state codes 0–9 with their presets.
#[rustfmt::skip]
pub static SEA_STATES: [SeaState; 10] = [
    SeaState { code: 0, description: "calm (glassy)", hs_range: (0.0, 0.0), hs: 0.0, tp: 1.0 },
    SeaState { code: 1, description: "calm (rippled)", hs_range: (0.0, 0.1), hs: 0.05, tp: 1.1 },
    SeaState { code: 2, description: "smooth (wavelets)", hs_range: (0.1, 0.5), hs: 0.3, tp: 7.5 },
    SeaState { code: 3, description: "slight", hs_range: (0.5, 1.25), hs: 0.875, tp: 7.5 },
    SeaState { code: 4, description: "moderate", hs_range: (1.25, 2.5), hs: 1.875, tp: 8.8 },
    SeaState { code: 5, description: "rough", hs_range: (2.5, 4.0), hs: 3.25, tp: 9.7 },
    SeaState { code: 6, description: "very rough", hs_range: (4.0, 6.0), hs: 5.0, tp: 12.4 },
    SeaState { code: 7, description: "high", hs_range: (6.0, 9.0), hs: 7.5, tp: 15.0 },
    SeaState { code: 8, description: "very high", hs_range: (9.0, 14.0), hs: 11.5, tp: 16.4 },
    SeaState { code: 9, description: "phenomenal", hs_range: (14.0, f64::INFINITY), hs: 16.0, tp: 20.0 },
];

/// One Beaufort number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beaufort {
    /// The number, 0–12.
    pub number: u8,
    /// Its description.
    pub description: &'static str,
    /// Its range of the mean speed at 10 m (m/s).
    pub range: (f64, f64),
    /// The preset speed (m/s).
    pub speed: f64,
}

/// The Beaufort numbers 0–12 with their presets.
#[rustfmt::skip]
pub static BEAUFORT: [Beaufort; 13] = [
    Beaufort { number: 0, description: "calm", range: (0.0, 0.2), speed: 0.1 },
    Beaufort { number: 1, description: "light air", range: (0.3, 1.5), speed: 0.9 },
    Beaufort { number: 2, description: "light breeze", range: (1.6, 3.3), speed: 2.45 },
    Beaufort { number: 3, description: "gentle breeze", range: (3.4, 5.4), speed: 4.4 },
    Beaufort { number: 4, description: "moderate breeze", range: (5.5, 7.9), speed: 6.7 },
    Beaufort { number: 5, description: "fresh breeze", range: (8.0, 10.7), speed: 9.35 },
    Beaufort { number: 6, description: "strong breeze", range: (10.8, 13.8), speed: 12.3 },
    Beaufort { number: 7, description: "near gale", range: (13.9, 17.1), speed: 15.5 },
    Beaufort { number: 8, description: "gale", range: (17.2, 20.7), speed: 18.95 },
    Beaufort { number: 9, description: "strong gale", range: (20.8, 24.4), speed: 22.6 },
    Beaufort { number: 10, description: "storm", range: (24.5, 28.4), speed: 26.45 },
    Beaufort { number: 11, description: "violent storm", range: (28.5, 32.6), speed: 30.55 },
    Beaufort { number: 12, description: "hurricane force", range: (32.7, f64::INFINITY), speed: 32.7 },
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Each preset lies in its own range, and the tables rise with the code.
    #[test]
    fn presets_lie_in_their_ranges_and_rise() {
        for (i, s) in SEA_STATES.iter().enumerate() {
            assert_eq!(s.code as usize, i);
            assert!(s.hs >= s.hs_range.0 && s.hs <= s.hs_range.1);
        }
        for w in SEA_STATES.windows(2) {
            assert!(w[1].hs > w[0].hs && w[1].tp >= w[0].tp);
        }
        for (i, b) in BEAUFORT.iter().enumerate() {
            assert_eq!(b.number as usize, i);
            assert!(b.speed >= b.range.0 && b.speed <= b.range.1);
        }
    }
}

//! Settling at several bands and the time to a fraction of the initial error: measures of
//! convergence that do not rest on one threshold.

use crate::theory::convergence::time_within;

/// The settling bands of `|z_e|` that `reproduce` reports by default (m), `--bands`.
pub const DEFAULT_BANDS: [f64; 4] = [0.5, 0.2, 0.1, 0.05];

/// The fractions of `|z_e(0)|` whose reaching time `reproduce` reports.
pub const FRACTIONS: [f64; 2] = [0.1, 0.01];

/// Why a `--bands` list was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BandsError {
    /// No band given.
    #[error(
        "--bands: the list {0:?} is empty: give one or more positive bands in metres, e.g. 0.5,0.2,0.1,0.05"
    )]
    Empty(String),
    /// A band that is not a number.
    #[error("--bands: {0:?} is not a number: give positive bands in metres, e.g. 0.5,0.2,0.1,0.05")]
    NotANumber(String),
    /// A band that is not positive and finite.
    #[error("--bands: {0} is not a positive, finite band: every band must be above 0 m")]
    NotPositive(f64),
}

/// The bands of a `--bands` value: comma-separated positive numbers (m), in the order given.
pub fn parse_bands(text: &str) -> Result<Vec<f64>, BandsError> {
    if text.trim().is_empty() {
        return Err(BandsError::Empty(text.to_owned()));
    }
    text.split(',')
        .map(|part| {
            let part = part.trim();
            let value: f64 = part
                .parse()
                .map_err(|_| BandsError::NotANumber(part.to_owned()))?;
            if value > 0.0 && value.is_finite() {
                Ok(value)
            } else {
                Err(BandsError::NotPositive(value))
            }
        })
        .collect()
}

/// When an error settles: at each band, and at each fraction of its initial value. An error
/// settles when it stays within the band from then on, and at the latest at the start of the
/// run's last third: an error that enters a band only in the last third has not been seen to
/// stay there (a ripple that dips inside just before the horizon), and does not settle.
#[derive(Debug, Clone, PartialEq)]
pub struct Settling {
    /// `(band, the first time after which |e| stays within it)`; `None`: it does not settle.
    pub bands: Vec<(f64, Option<f64>)>,
    /// `(fraction, the first time after which |e| stays within fraction · |e(0)|)`.
    pub fractions: Vec<(f64, Option<f64>)>,
}

/// The settling of `e` sampled at `t`, at `bands` and [`FRACTIONS`].
pub fn settling(t: &[f64], e: &[f64], bands: &[f64]) -> Settling {
    let initial = e.first().map_or(0.0, |v| v.abs());
    let (first, last) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    );
    let latest = first + (last - first) * 2.0 / 3.0;
    let settles = |level: f64| time_within(t, e, level).filter(|at| *at <= latest);
    Settling {
        bands: bands.iter().map(|&b| (b, settles(b))).collect(),
        fractions: FRACTIONS
            .iter()
            .map(|&f| (f, settles(f * initial)))
            .collect(),
    }
}

/// Whether `a` comes before `b`, a time that exists before one that does not.
pub fn earlier(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a < b,
        (Some(_), None) => true,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_positive_numbers() {
        assert_eq!(parse_bands("0.5, 0.2,0.1"), Ok(vec![0.5, 0.2, 0.1]));
        assert_eq!(parse_bands(""), Err(BandsError::Empty(String::new())));
        assert_eq!(parse_bands("0.5,0"), Err(BandsError::NotPositive(0.0)));
        assert_eq!(parse_bands("-1"), Err(BandsError::NotPositive(-1.0)));
        assert_eq!(
            parse_bands("0.5,,0.1"),
            Err(BandsError::NotANumber(String::new()))
        );
        assert!(matches!(
            parse_bands("inf"),
            Err(BandsError::NotPositive(_))
        ));
        assert!(
            BandsError::Empty(String::new())
                .to_string()
                .starts_with("--bands")
        );
    }

    #[test]
    fn settling_reads_every_band_and_fraction() {
        // |e| = 10 e^(−t) at t = 0, 1, …, 6: 10, 3.68, 1.35, 0.50, 0.18, 0.067, 0.025.
        let t: Vec<f64> = (0..7).map(f64::from).collect();
        let e: Vec<f64> = t.iter().map(|t| 10.0 * (-t).exp()).collect();
        let s = settling(&t, &e, &[1.0, 0.2, 0.1]);
        // Within 0.2 from t = 4, the start of the last third; within 0.1 only from t = 5, in
        // the last third: not settled.
        assert_eq!(
            s.bands,
            vec![(1.0, Some(3.0)), (0.2, Some(4.0)), (0.1, None)]
        );
        // 10 % of 10 is 1 (from t = 3); 1 % is 0.1 (from t = 5, after t = 4: not settled).
        assert_eq!(s.fractions, vec![(0.1, Some(3.0)), (0.01, None)]);
        assert!(earlier(Some(1.0), Some(2.0)) && earlier(Some(9.0), None));
        assert!(!earlier(None, Some(1.0)) && !earlier(None, None));
    }
}

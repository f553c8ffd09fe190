//! The convergence type of a logged error: finite-time against exponential, from the local
//! decay rate `λ = −d ln|e| / dt` as a function of `|e|`.
//!
//! An error that obeys `d|e|/dt = −c |e|^p` decays at `λ = c |e|^(p−1)`: constant for
//! exponential convergence (`p = 1`), growing without bound as `e → 0` for finite-time
//! convergence (`p < 1`). The rate is measured between levels of `|e|` a factor `√2` apart, by
//! the first time after which `|e|` stays below each level (a measure that a ripple or a zero
//! crossing of `e` does not upset), from 30 % of the largest error of the run down to twice the
//! steady ripple (the largest `|e|` over the last third of the run). A least-squares fit of `ln λ`
//! against `ln|e|` gives the slope `β = p − 1`:
//!
//! - `β ≤ −0.25` (the rate at least 1.8 times larger for each tenfold smaller error):
//!   finite-time;
//! - `|β| < 0.25`: exponential, at the fitted rate;
//! - `β ≥ 0.25`: slower than exponential;
//! - a window that spans less than a factor of 10 in `|e|` (the error stalls at its ripple
//!   within a decade of 30 % of its largest value), or fewer than three rates: not converged,
//!   too little decay to tell what happens as `e → 0`.

use serde_json::{Value, json};

use crate::output::json_number;

/// The slope `|β|` of `ln λ` against `ln|e|` that separates the verdicts.
pub const SLOPE_LIMIT: f64 = 0.25;

/// The least factor by which `|e|` must fall across the window for a verdict.
pub const MIN_SPAN: f64 = 10.0;

/// The convergence type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The decay rate grows as the error shrinks (`β ≤ −0.25`).
    FiniteTime,
    /// The decay rate is constant (`|β| < 0.25`).
    Exponential,
    /// The decay rate falls as the error shrinks (`β ≥ 0.25`).
    SlowerThanExponential,
    /// Too little decay to tell.
    NotConverged,
}

impl Verdict {
    /// The verdict in words, as the report and `metrics.json` give it.
    pub fn name(self) -> &'static str {
        match self {
            Self::FiniteTime => "finite-time",
            Self::Exponential => "exponential",
            Self::SlowerThanExponential => "slower than exponential",
            Self::NotConverged => "not converged",
        }
    }
}

/// The convergence of one error signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// The largest `|e|` of the run.
    pub peak: f64,
    /// The steady ripple: the largest `|e|` over the last third of the run.
    pub ripple: f64,
    /// The levels of `|e|` and the times after which `|e|` stays below each.
    pub levels: Vec<(f64, f64)>,
    /// The mean decay rate over the window, `ln(L_first / L_last) / (t_last − t_first)` (1/s).
    pub rate: Option<f64>,
    /// The fitted slope `β` of `ln λ` against `ln|e|`.
    pub slope: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
}

/// The first time after which `|e|` stays at or below `level` (`None`: it ends above).
pub fn time_within(t: &[f64], e: &[f64], level: f64) -> Option<f64> {
    match e.iter().rposition(|v| v.abs() > level) {
        None => t.first().copied(),
        Some(i) if i + 1 < t.len() => Some(t[i + 1]),
        Some(_) => None,
    }
}

/// The convergence type of the error `e` sampled at times `t`.
pub fn classify(t: &[f64], e: &[f64]) -> Convergence {
    let peak = e.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let tail = e.len() - e.len() / 3;
    let ripple = e[tail.min(e.len())..]
        .iter()
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    let (top, bottom) = (0.3 * peak, 2.0 * ripple);
    let mut levels = Vec::new();
    let mut level = top;
    while level >= bottom && level > 0.0 {
        if let Some(at) = time_within(t, e, level) {
            levels.push((level, at));
        }
        level /= std::f64::consts::SQRT_2;
    }
    // The rates between consecutive levels, at their geometric mean.
    let points: Vec<(f64, f64)> = levels
        .windows(2)
        .filter(|w| w[1].1 > w[0].1)
        .map(|w| {
            let rate = (w[0].0 / w[1].0).ln() / (w[1].1 - w[0].1);
            ((w[0].0 * w[1].0).sqrt().ln(), rate.ln())
        })
        .collect();
    let span = match (levels.first(), levels.last()) {
        (Some(first), Some(last)) => first.0 / last.0,
        _ => 1.0,
    };
    if points.len() < 3 || span < MIN_SPAN {
        return Convergence {
            peak,
            ripple,
            levels,
            rate: None,
            slope: None,
            verdict: Verdict::NotConverged,
        };
    }
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let slope = sxy / sxx;
    let (first, last) = (levels[0], levels[levels.len() - 1]);
    let rate = (first.0 / last.0).ln() / (last.1 - first.1);
    let verdict = if slope <= -SLOPE_LIMIT {
        Verdict::FiniteTime
    } else if slope < SLOPE_LIMIT {
        Verdict::Exponential
    } else {
        Verdict::SlowerThanExponential
    };
    Convergence {
        peak,
        ripple,
        levels,
        rate: Some(rate),
        slope: Some(slope),
        verdict,
    }
}

impl Convergence {
    /// The window of the fit: the times after which `|e|` stays below the first and the last
    /// level.
    pub fn window(&self) -> Option<(f64, f64)> {
        Some((self.levels.first()?.1, self.levels.last()?.1))
    }

    /// The convergence as `metrics.json` holds it.
    pub fn to_json(&self) -> Value {
        json!({
            "verdict": self.verdict.name(),
            "peak": json_number(Some(self.peak)),
            "ripple": json_number(Some(self.ripple)),
            "rate": json_number(self.rate),
            "slope": json_number(self.slope),
            "window": self.window().map(|(a, b)| json!([a, b])),
            "levels": self.levels.iter().map(|(l, t)| json!([l, t])).collect::<Vec<_>>(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=30_000).map(|k| k as f64 * 0.01).collect();
        let e = t.iter().map(|&t| f(t)).collect();
        (t, e)
    }

    #[test]
    fn an_exponential_decay_is_exponential_at_its_rate() {
        // e = 10 e^(−0.05 t) + a ripple of 1e-4: the fit recovers 0.05 /s.
        let (t, e) = series(|t| 10.0 * (-0.05 * t).exp() + 1e-4 * (0.3 * t).sin());
        let c = classify(&t, &e);
        assert_eq!(c.verdict, Verdict::Exponential, "{c:?}");
        let rate = c.rate.unwrap();
        assert!((rate - 0.05).abs() < 0.002, "{rate}");
        assert!(c.slope.unwrap().abs() < 0.05);
    }

    #[test]
    fn a_finite_time_decay_is_finite_time() {
        // d|e|/dt = −c|e|^½ from e(0) = 10: √e = √10 − c t/2, zero at t = 2√10/c = 100 s
        // for c = 0.0632; β = −½. The floor 1e-3 keeps the last levels' times (≥ 0.3 s apart)
        // well above the step of 0.01 s.
        let c = 2.0 * 10f64.sqrt() / 100.0;
        let (t, e) = series(|t| (10f64.sqrt() - c * t / 2.0).max(0.0).powi(2) + 1e-3);
        let conv = classify(&t, &e);
        assert_eq!(conv.verdict, Verdict::FiniteTime, "{conv:?}");
        assert!((conv.slope.unwrap() + 0.5).abs() < 0.1);
    }

    #[test]
    fn an_error_that_does_not_fall_is_not_converged() {
        let (t, e) = series(|t| 1.0 + 0.5 * (0.1 * t).sin());
        assert_eq!(classify(&t, &e).verdict, Verdict::NotConverged);
        // A decay that stalls at a ripple of 0.24 from 12.4: the window runs from 3.7 down to
        // 0.48, a factor of 7.7, less than a decade.
        let (t, e) = series(|t| 12.4 * (-0.1 * t).exp() + 0.24 * (0.3 * t).sin());
        let c = classify(&t, &e);
        assert_eq!(c.verdict, Verdict::NotConverged, "{c:?}");
        assert!(
            c.levels.len() >= 4,
            "rates exist, but over less than a decade"
        );
    }

    #[test]
    fn time_within_is_the_first_time_after_which_the_error_stays_inside() {
        let t = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(time_within(&t, &[5.0, 0.1, 2.0, 0.1], 1.0), Some(3.0));
        assert_eq!(time_within(&t, &[0.5, 0.1, 0.2, 0.1], 1.0), Some(0.0));
        assert_eq!(time_within(&t, &[5.0, 0.1, 2.0, 3.0], 1.0), None);
    }
}

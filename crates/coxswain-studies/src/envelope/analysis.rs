//! From the failures at every (level, draw) to each variant's envelope: the counts with their
//! exact intervals, the logistic fit, the critical value where it crosses p* (inside the
//! range only), its bootstrap interval, the monotone check and the curve's band.

use super::file::Envelope;
use super::fit::{
    CONFIDENCE, Crossing, Fit, bootstrap, clopper_pearson, crossing, fit_logistic,
    monotone_crossing, quantile, solve, weighted_counts,
};

/// Points along the range at which the fitted curve and its band are given.
pub const BAND_POINTS: usize = 101;

/// One level of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    /// The key's value.
    pub value: f64,
    /// Runs.
    pub runs: usize,
    /// Failed runs.
    pub failures: usize,
    /// The exact 95 % interval of the failure rate.
    pub ci: (f64, f64),
}

/// A 95 % percentile interval of the critical value; an end the bootstrap put beyond the
/// studied range is that end of the range, marked open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The lower end.
    pub lo: f64,
    /// The upper end.
    pub hi: f64,
    /// Whether the lower end is the range's (the interval reaches below it).
    pub lo_open: bool,
    /// Whether the upper end is the range's (the interval reaches above it).
    pub hi_open: bool,
}

impl Interval {
    /// The width relative to the critical value `x`.
    pub fn relative_width(&self, x: f64) -> f64 {
        (self.hi - self.lo) / x.abs()
    }
}

/// One variant's envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantEnvelope {
    /// The variant's name.
    pub name: String,
    /// Its levels, in increasing value.
    pub levels: Vec<Level>,
    /// The fit.
    pub fit: Fit,
    /// Where the fitted curve meets p* (with a fit).
    pub crossing: Option<Crossing>,
    /// The critical value: the key's value where the fitted curve crosses p*, inside the range.
    pub critical: Option<f64>,
    /// Its bootstrap interval (with a critical value, when enough refits converged).
    pub interval: Option<Interval>,
    /// Bootstrap refits that did not converge or gave a flat curve.
    pub refits_failed: usize,
    /// The crossing of the monotone (pool-adjacent-violators) rates, interpolated between
    /// levels: a check of the fit that assumes no curve shape.
    pub monotone: Option<f64>,
    /// The fitted curve and its pointwise 95 % bootstrap band: (value, p, lo, hi).
    pub band: Vec<(f64, f64, f64, f64)>,
}

/// Every variant's envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The variants, in the envelope file's order.
    pub variants: Vec<VariantEnvelope>,
    /// Bootstrap resamples.
    pub replicates: usize,
}

/// The share of refits that may fail before an interval is withheld: more would leave the
/// percentile's tails unknown.
const MAX_FAILED_REFITS: f64 = (1.0 - CONFIDENCE) / 2.0;

/// The envelope of every variant from `fails[variant][level][draw]` (true: the run failed).
pub fn analyse(env: &Envelope, fails: &[Vec<Vec<bool>>]) -> Analysis {
    let t = env.transform;
    let zs: Vec<f64> = env.levels.iter().map(|&x| t.z(x)).collect();
    let ones = vec![1u32; env.draws];
    let refits = bootstrap(fails, &zs, env.bootstrap, env.sweep.seed);
    let names = env.variant_names();
    let variants = fails
        .iter()
        .zip(refits)
        .zip(names)
        .map(|((variant, refits), name)| {
            let counts = weighted_counts(variant, &zs, &ones);
            let levels = counts
                .iter()
                .zip(&env.levels)
                .map(|(c, &value)| {
                    let (runs, failures) = (c.runs as usize, c.failures as usize);
                    Level {
                        value,
                        runs,
                        failures,
                        ci: clopper_pearson(failures, runs),
                    }
                })
                .collect();
            let fit = fit_logistic(&counts);
            let curve = match fit {
                Fit::Converged { curve, .. } => Some(curve),
                _ => None,
            };
            let crossing = curve.map(|c| crossing(&c, env.p_star));
            let critical = match crossing {
                Some(Crossing::At(z)) => Some(t.x(z)),
                _ => None,
            };
            let mut zb: Vec<f64> = refits
                .iter()
                .flatten()
                .filter_map(|c| solve(c, env.p_star))
                .collect();
            zb.sort_by(f64::total_cmp);
            let refits_failed = refits.len() - zb.len();
            let alpha = (1.0 - CONFIDENCE) / 2.0;
            let interval = (critical.is_some()
                && !zb.is_empty()
                && refits_failed as f64 <= MAX_FAILED_REFITS * refits.len() as f64)
                .then(|| {
                    let (lo, hi) = (quantile(&zb, alpha), quantile(&zb, 1.0 - alpha));
                    Interval {
                        lo: t.x(lo.max(-1.0)),
                        hi: t.x(hi.min(1.0)),
                        lo_open: lo < -1.0,
                        hi_open: hi > 1.0,
                    }
                });
            let monotone = curve
                .and_then(|c| monotone_crossing(&counts, env.p_star, c.b < 0.0))
                .map(|z| t.x(z));
            let band = curve.map_or_else(Vec::new, |c| {
                let converged: Vec<_> = refits.iter().flatten().collect();
                (0..BAND_POINTS)
                    .map(|i| {
                        let z = -1.0 + 2.0 * i as f64 / (BAND_POINTS - 1) as f64;
                        let mut ps: Vec<f64> = converged.iter().map(|r| r.p(z)).collect();
                        ps.sort_by(f64::total_cmp);
                        let (lo, hi) = if ps.is_empty() {
                            (c.p(z), c.p(z))
                        } else {
                            (quantile(&ps, alpha), quantile(&ps, 1.0 - alpha))
                        };
                        (t.x(z), c.p(z), lo, hi)
                    })
                    .collect()
            });
            VariantEnvelope {
                name,
                levels,
                fit,
                crossing,
                critical,
                interval,
                refits_failed,
                monotone,
                band,
            }
        })
        .collect();
    Analysis {
        variants,
        replicates: env.bootstrap,
    }
}

//! A survivorship-free summary of a lower-is-better metric: the median over every run of a
//! variant, its failed runs ranked worst (as `+∞`), so that a variant cannot look better by
//! failing on its hard draws. Completed runs that do not define the metric are left out.
//! The median is the same linear interpolation between order statistics as every quantile
//! of the sweep (type 7); it is [`Ranked::Failed`] when it falls among the failures, or
//! between the last completed value and the first failure.

/// The median with the failures ranked worst.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ranked {
    /// A number: more than half the runs completed with the metric defined.
    Value(f64),
    /// The median falls among the failed runs.
    Failed,
}

/// What the median of `completed` values and `failed` failures ranked above them needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Needs {
    /// Nothing more: no run at all (`None`), or the median is among the failures.
    Nothing(Option<Ranked>),
    /// The completed values' order statistics of ranks `lo` and `hi` (0-based, ascending,
    /// both below `completed`): the median is `v_lo + w (v_hi − v_lo)`.
    Ranks(usize, usize, f64),
}

impl Needs {
    /// The median from the two order statistics [`Needs::Ranks`] asked for.
    pub fn value(self, v_lo: f64, v_hi: f64) -> Option<Ranked> {
        match self {
            Self::Nothing(r) => r,
            Self::Ranks(_, _, w) => Some(Ranked::Value(v_lo + w * (v_hi - v_lo))),
        }
    }
}

/// What the median over `completed` values and `failed` failures ranked worst needs.
pub fn ranked_median_needs(completed: usize, failed: usize) -> Needs {
    let total = completed + failed;
    if total == 0 {
        return Needs::Nothing(None);
    }
    let h = (total - 1) as f64 * 0.5;
    let lo = h.floor() as usize;
    let w = h - h.floor();
    let hi = if w == 0.0 { lo } else { lo + 1 };
    if hi < completed {
        Needs::Ranks(lo, hi, w)
    } else {
        Needs::Nothing(Some(Ranked::Failed))
    }
}

/// The median over the completed values `sorted` (ascending) and `failed` failures ranked
/// worst (`None` when there is no run at all).
pub fn ranked_median(sorted: &[f64], failed: usize) -> Option<Ranked> {
    match ranked_median_needs(sorted.len(), failed) {
        Needs::Ranks(lo, hi, w) => Needs::Ranks(lo, hi, w).value(sorted[lo], sorted[hi]),
        other => other.value(0.0, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_push_the_median_up_then_past_the_values() {
        let v = [1.0, 2.0, 3.0, 4.0];
        // No failure: the plain median, (2 + 3)/2.
        assert_eq!(ranked_median(&v, 0), Some(Ranked::Value(2.5)));
        // One failure (5 runs): the third smallest.
        assert_eq!(ranked_median(&v, 1), Some(Ranked::Value(3.0)));
        // Two (6 runs): between the third and fourth, (3 + 4)/2.
        assert_eq!(ranked_median(&v, 2), Some(Ranked::Value(3.5)));
        // Three (7 runs): the fourth smallest is the last completed value.
        assert_eq!(ranked_median(&v, 3), Some(Ranked::Value(4.0)));
        // Four (8 runs): between the last value and a failure.
        assert_eq!(ranked_median(&v, 4), Some(Ranked::Failed));
        assert_eq!(ranked_median(&[], 3), Some(Ranked::Failed));
        assert_eq!(ranked_median(&[], 0), None);
    }
}

//! The numbers the captions quote, computed from the runs drawn (never written into the text
//! by hand): the largest |value| over a window, an RMS difference, a peak and its time, a mean,
//! an RMS and a standard deviation;
//! and the sentence that lists them per run with each run's ratio to the first.

use super::axes::{engineering_exponent, quantity_scaled, times};
use super::data::{Run, Runs};

/// The samples of columns `a` and `b` of `run` at the times within `window`, both finite.
fn pairs<'r>(
    run: &'r Run<'_>,
    a: &str,
    b: &str,
    window: (f64, f64),
) -> Option<impl Iterator<Item = (f64, f64, f64)> + 'r> {
    let (t, x, y) = (run.get("t")?, run.get(a)?, run.get(b)?);
    Some(
        t.iter()
            .zip(x)
            .zip(y)
            .map(|((&t, &x), &y)| (t, x, y))
            .filter(move |&(t, x, y)| {
                t >= window.0 && t <= window.1 && x.is_finite() && y.is_finite()
            }),
    )
}

/// The largest |`column`| over `window` and its time.
pub(crate) fn peak(run: &Run<'_>, column: &str, window: (f64, f64)) -> Option<(f64, f64)> {
    pairs(run, column, column, window)?
        .map(|(t, v, _)| (v.abs(), t))
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// The root mean square of `a − b` over the samples within `window`.
pub(crate) fn rms_difference(run: &Run<'_>, a: &str, b: &str, window: (f64, f64)) -> Option<f64> {
    let (n, sum) = pairs(run, a, b, window)?.fold((0usize, 0.0), |(n, s), (_, x, y)| {
        (n + 1, s + (x - y) * (x - y))
    });
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// The mean of `column` over the samples within `window`.
pub(crate) fn mean(run: &Run<'_>, column: &str, window: (f64, f64)) -> Option<f64> {
    let (n, sum) =
        pairs(run, column, column, window)?.fold((0usize, 0.0), |(n, s), (_, v, _)| (n + 1, s + v));
    (n > 0).then(|| sum / n as f64)
}

/// The root mean square of `column` over the samples within `window`.
pub(crate) fn rms(run: &Run<'_>, column: &str, window: (f64, f64)) -> Option<f64> {
    let (n, sum) = pairs(run, column, column, window)?
        .fold((0usize, 0.0), |(n, s), (_, v, _)| (n + 1, s + v * v));
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// The standard deviation of `column` over the samples within `window` (about their mean,
/// divided by their number).
pub(crate) fn std_dev(run: &Run<'_>, column: &str, window: (f64, f64)) -> Option<f64> {
    let m = mean(run, column, window)?;
    let (n, sum) = pairs(run, column, column, window)?.fold((0usize, 0.0), |(n, s), (_, v, _)| {
        (n + 1, s + (v - m) * (v - m))
    });
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// "FT-ORDCL 2.21 mm and FT-NN 242 mm (109× FT-ORDCL's)": `value` of every run that has one,
/// in `unit`, each after the first with its ratio to the first (when both are positive);
/// `None` if no run has a value.
pub(crate) fn per_run(
    runs: &Runs<'_>,
    unit: &str,
    value: impl Fn(&Run<'_>) -> Option<f64>,
) -> Option<String> {
    let values: Vec<(&str, f64)> = runs
        .runs
        .iter()
        .filter_map(|r| Some((r.label, value(r).filter(|v| v.is_finite())?)))
        .collect();
    let &(first_label, first) = values.first()?;
    // One scale for the sentence, the first run's, so that the values read side by side.
    let exp = engineering_exponent(first.abs());
    let items: Vec<String> = values
        .iter()
        .enumerate()
        .map(|(i, &(label, v))| {
            let ratio = if i > 0 && first > 0.0 && v > 0.0 {
                format!(" ({} {first_label}'s)", times(v / first))
            } else {
                String::new()
            };
            format!("{label} {}{ratio}", quantity_scaled(v, unit, exp))
        })
        .collect();
    let mut items = items;
    let last = items.pop()?;
    Some(if items.is_empty() {
        last
    } else {
        format!("{} and {last}", items.join(", "))
    })
}

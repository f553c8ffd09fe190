//! The navigation filter's figure (CONTROL §2): the NIS of each sensor sample against the 95 %
//! interval of χ² with the measured channels' degrees of freedom, for runs that log it (`nis`,
//! `nis_dof`); the caption quotes each run's mean NIS over the last part of the run with the
//! interval a consistent filter's mean falls in.

use super::data::Run;
use super::panels::{reference_stroke, time_panel};
use super::setting::{Body, Setting};

/// The 2.5 % and 97.5 % quantiles of χ² with 1 to 6 degrees of freedom (the standard tables):
/// the two-sided 95 % interval of one sample's NIS for a consistent filter.
const CHI_SQUARE_95: [(f64, f64); 6] = [
    (0.000982, 5.0239),
    (0.0506, 7.3778),
    (0.2158, 9.3484),
    (0.4844, 11.1433),
    (0.8312, 12.8325),
    (1.2373, 14.4494),
];

/// The mean NIS of `run`'s samples (rows with `nis_dof > 0`) in `window`, their number and
/// their degrees of freedom.
fn mean_nis(run: &Run<'_>, window: (f64, f64)) -> Option<(f64, usize, f64)> {
    let (t, nis, dof) = (run.get("t")?, run.get("nis")?, run.get("nis_dof")?);
    let (mut sum, mut n, mut m) = (0.0, 0, 0.0);
    for ((t, v), d) in t.iter().zip(nis).zip(dof) {
        if *d > 0.0 && *t >= window.0 && *t <= window.1 {
            sum += v;
            n += 1;
            m = *d;
        }
    }
    (n > 0).then(|| (sum / n as f64, n, m))
}

/// The NIS figure, or `None` if no run has a navigation filter (no sample with `nis_dof` ≥ 1).
pub(crate) fn nis(s: &Setting<'_, '_>) -> Option<Body> {
    let (runs, full, zoom, zoom_len, wide) = (s.runs, s.full, s.zoom, &s.zoom_len, s.wide);
    let runs_with = runs.runs.iter().filter(|r| r.get("nis").is_some());
    let dof = runs_with
        .filter_map(|r| r.get("nis_dof"))
        .flat_map(|d| d.iter().copied())
        .fold(0.0_f64, f64::max);
    if dof < 1.0 {
        return None;
    }
    let m = dof.min(6.0) as usize;
    let (low, high) = CHI_SQUARE_95[m - 1];
    let mut panel = time_panel(
        runs,
        "nis",
        full,
        wide,
        format!(
            "(a) NIS of each sample (held between samples); dashed: the 95 % interval \
             of χ²({m}), [{low}, {high}]"
        ),
        "NIS",
    );
    for bound in [low, high] {
        panel.series.insert(
            0,
            super::draw::Series {
                segments: vec![vec![(full.0, bound), (full.1, bound)]],
                stroke: reference_stroke(),
                class: super::draw::REFERENCE,
            },
        );
    }
    let mut caption = format!(
        "The normalised innovation squared NIS = eᵀ S⁻¹ e of the navigation filter \
         (CONTROL §2) at each new sensor sample, over the whole run, with the two-sided \
         95 % interval of χ² with m = {m} degrees of freedom (the measured channels): a \
         consistent filter's samples fall inside it 95 % of the time, and their mean is m."
    );
    for run in &runs.runs {
        if let Some((mean, n, m)) = mean_nis(run, zoom) {
            // N · mean is χ²(N m): its 95 % interval over N (Wilson–Hilferty).
            let k = n as f64 * m;
            let c = 2.0 / (9.0 * k);
            let q = |z: f64| k * (1.0 - c + z * c.sqrt()).powi(3) / n as f64;
            caption.push_str(&format!(
                " {}: mean NIS over the last {zoom_len} {mean:.3} ({n} samples; the 95 % \
                 interval of a consistent filter's mean [{:.3}, {:.3}]).",
                run.label,
                q(-1.959964),
                q(1.959964)
            ));
        }
    }
    Some(Body {
        caption,
        rows: 1,
        col_fracs: vec![1.0],
        panels: vec![panel],
        extras: Vec::new(),
    })
}

//! Axes: ranges, "nice" tick positions (major ticks with labels, minor ticks for light grid
//! lines), tick labels, logarithmic decades, and equal scales for a map-like panel.

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Scale {
    Linear {
        step: f64,
    },
    /// The panel's values are log10 of the quantity; ticks sit at integer exponents.
    Log,
}

/// One axis of a panel: its range, ticks and label.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub ticks: Vec<f64>,
    pub minor: Vec<f64>,
    pub label: String,
    pub scale: Scale,
}

/// A "nice" step (1, 2 or 5 × 10^k) for about `target` intervals over `span`.
pub(crate) fn nice_step(span: f64, target: f64) -> f64 {
    let raw = (span / target).abs();
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let m = if norm < 1.5 {
        1.0
    } else if norm < 3.0 {
        2.0
    } else if norm < 7.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last.max(first - 1))
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < step * 1e-9 { 0.0 } else { v }
        })
        .collect()
}

impl Axis {
    /// A linear axis over exactly [lo, hi] with about `target` major intervals.
    pub(crate) fn linear(lo: f64, hi: f64, target: f64, label: &str) -> Self {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 1.0, lo + 1.0)
        };
        let step = nice_step(hi - lo, target);
        let minor_step = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        Self {
            lo,
            hi,
            ticks: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor_step),
            label: label.to_owned(),
            scale: Scale::Linear { step },
        }
    }

    /// A linear axis enclosing [lo, hi] with a 5 % margin, ends rounded to minor ticks.
    /// The span is at least 2 % of the largest magnitude (1 if both are zero), so that a nearly
    /// constant signal is drawn flat with short tick labels rather than magnified to noise.
    pub(crate) fn padded(lo: f64, hi: f64, label: &str) -> Self {
        let magnitude = lo.abs().max(hi.abs());
        let min_span = if magnitude > 0.0 {
            magnitude * 0.02
        } else {
            1.0
        };
        let (lo, hi) = if hi - lo >= min_span {
            (lo, hi)
        } else {
            let mid = (lo + hi) / 2.0;
            (mid - min_span / 2.0, mid + min_span / 2.0)
        };
        let pad = (hi - lo) * 0.05;
        let (plo, phi) = (lo - pad, hi + pad);
        let step = nice_step(phi - plo, 6.0);
        let minor = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        let (rlo, rhi) = ((plo / minor).floor() * minor, (phi / minor).ceil() * minor);
        Self::linear(rlo, rhi, 6.0, label)
    }

    /// A log axis over the decades [lo_exp, hi_exp] (values are log10 of the quantity).
    pub(crate) fn log(lo_exp: i32, hi_exp: i32, label: &str) -> Self {
        let hi_exp = hi_exp.max(lo_exp + 1);
        let every = ((hi_exp - lo_exp) as f64 / 7.0).ceil().max(1.0) as i32;
        let ticks = (lo_exp..=hi_exp)
            .filter(|e| (e - lo_exp) % every == 0)
            .map(f64::from)
            .collect();
        let minor = if every == 1 {
            (lo_exp..hi_exp)
                .flat_map(|e| (2..10).map(move |k| e as f64 + (k as f64).log10()))
                .collect()
        } else {
            (lo_exp..=hi_exp).map(f64::from).collect()
        };
        Self {
            lo: lo_exp as f64,
            hi: hi_exp as f64,
            ticks,
            minor,
            label: label.to_owned(),
            scale: Scale::Log,
        }
    }

    /// Where `v` lies on the axis: 0 at `lo`, 1 at `hi` (0.5 for an empty range or a
    /// non-finite value).
    pub(crate) fn fraction(&self, v: f64) -> f64 {
        let span = self.hi - self.lo;
        let f = if span > 0.0 {
            (v - self.lo) / span
        } else {
            0.5
        };
        if f.is_finite() { f } else { 0.5 }
    }

    /// The tick label of `v`.
    pub(crate) fn format(&self, v: f64) -> String {
        match self.scale {
            Scale::Log => format!("10{}", superscript(&format!("{}", v.round() as i64))),
            Scale::Linear { step } => {
                let max = self.ticks.iter().fold(0f64, |m, t| m.max(t.abs()));
                format_tick(v, step, max)
            }
        }
    }
}

fn mantissa(step: f64) -> f64 {
    (step / 10f64.powf(step.log10().floor())).round()
}

pub(crate) fn superscript(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            '-' => '⁻',
            other => other,
        })
        .collect()
}

/// A tick label: fixed notation with as many decimals as the step needs, or `m×10ᵉ` with one
/// exponent for the whole axis when its largest tick is ≥ 10⁶ or < 10⁻³.
pub(crate) fn format_tick(v: f64, step: f64, max_abs_tick: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".to_owned();
    }
    let step_exp = step.log10().floor() as i32;
    let text = if !(1e-3..1e6).contains(&max_abs_tick) {
        let e = max_abs_tick.log10().floor() as i32;
        let decimals = (e - step_exp).max(0) as usize;
        let m = v / 10f64.powi(e);
        format!("{m:.decimals$}×10{}", superscript(&e.to_string()))
    } else {
        let decimals = (-step_exp).max(0) as usize;
        format!("{v:.decimals$}")
    };
    text.replace('-', "−")
}

/// Widens the smaller span of a data box so that one unit is as long on both axes.
pub(crate) fn equalize(x: &Axis, y: &Axis, plot: (f64, f64)) -> (Axis, Axis) {
    let (pw, ph) = (plot.0.max(1.0), plot.1.max(1.0));
    let scale = ((x.hi - x.lo) / pw).max((y.hi - y.lo) / ph);
    let (cx, cy) = ((x.lo + x.hi) / 2.0, (y.lo + y.hi) / 2.0);
    let (hx, hy) = (scale * pw / 2.0, scale * ph / 2.0);
    let target = 6.0 * (hx.max(hy) / hx.min(hy)).min(2.5);
    let step = nice_step(2.0 * hx.max(hy), target);
    let make = |lo: f64, hi: f64, label: &str| {
        let minor = step / if mantissa(step) == 2.0 { 4.0 } else { 5.0 };
        Axis {
            lo,
            hi,
            ticks: multiples(lo, hi, step),
            minor: multiples(lo, hi, minor),
            label: label.to_owned(),
            scale: Scale::Linear { step },
        }
    };
    (
        make(cx - hx, cx + hx, &x.label),
        make(cy - hy, cy + hy, &y.label),
    )
}

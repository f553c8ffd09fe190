//! Axes: ranges, "nice" tick positions (major ticks with labels, minor ticks for light grid
//! lines), tick labels, logarithmic decades, and equal scales for a map-like panel.
//!
//! **One tick format, everywhere** (figures and sweep plots): a linear axis labels its ticks
//! with plain decimals, never an exponent. When its largest tick is 1000 or more, or below 0.01,
//! the axis is scaled by a power of 1000 and says so in its unit: an SI prefix (`[N]` becomes
//! `[kN]`, `[N·m]` `[MN·m]`, `[m]` `[mm]`), or, for a unit that takes no prefix (one starting
//! with a power such as `m²·s`, or none), a factor (`[×10³ m²·s]`). A logarithmic axis labels
//! its decades 10ⁿ in the plain unit. Numbers quoted in captions use the same prefixes
//! ([`quantity`]).
//!
//! **Robust ranges**: a linear axis of time series leaves out a brief transient (see
//! [`robust_limits`]); the panel marks what it left out.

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
    /// The quantity and its plain unit, e.g. `D_u [N]`.
    pub label: String,
    pub scale: Scale,
}

/// The SI prefixes of the powers of 1000 from 10⁻¹² to 10¹².
const PREFIXES: [(i32, &str); 8] = [
    (-12, "p"),
    (-9, "n"),
    (-6, "µ"),
    (-3, "m"),
    (3, "k"),
    (6, "M"),
    (9, "G"),
    (12, "T"),
];

/// The units an SI prefix may go before (as their first factor, with no power after it).
const PREFIXABLE: [&str; 4] = ["N", "m", "s", "rad"];

/// The power of 1000 (as an exponent of 10) that brings `max_abs` into [1, 1000), or 0 when it
/// lies in [0.01, 1000) already (or is zero or not finite).
pub(crate) fn engineering_exponent(max_abs: f64) -> i32 {
    if !(max_abs.is_finite() && max_abs > 0.0) || (0.01..1000.0).contains(&max_abs) {
        return 0;
    }
    // A hair of tolerance so that 1000 (computed as 999.9999…) counts as 10³.
    3 * ((max_abs.log10() + 1e-9) / 3.0).floor() as i32
}

/// `unit` scaled by 10^`exp`: with an SI prefix where one applies (`N` → `kN`, `N·m` → `MN·m`,
/// `m/s` → `mm/s`), otherwise with a factor (`×10³ m²·s`, `×10³` for no unit).
pub(crate) fn scaled_unit(unit: &str, exp: i32) -> String {
    if exp == 0 {
        return unit.to_owned();
    }
    let first = unit.split(['·', '/']).next().unwrap_or("");
    let prefix = PREFIXES.iter().find(|(e, _)| *e == exp).map(|(_, p)| *p);
    match prefix {
        Some(p) if PREFIXABLE.contains(&first) => format!("{p}{unit}"),
        _ if unit.is_empty() => format!("×10{}", superscript(&exp.to_string())),
        _ => format!("×10{} {unit}", superscript(&exp.to_string())),
    }
}

/// Splits `"D_u [N]"` into `("D_u", "N")`; a label without a bracketed unit has none.
pub(crate) fn split_unit(label: &str) -> (&str, &str) {
    match (label.rfind(" ["), label.strip_suffix(']')) {
        (Some(i), Some(_)) => (&label[..i], &label[i + 2..label.len() - 1]),
        _ => (label, ""),
    }
}

/// A value with its unit for a caption or note: three significant digits, scaled as an axis
/// would scale it (`2.8e5` N is `280 kN`, `0.00221` m is `2.21 mm`), the minus sign U+2212.
pub(crate) fn quantity(v: f64, unit: &str) -> String {
    quantity_scaled(v, unit, engineering_exponent(v.abs()))
}

/// `v` in `unit` scaled by 10^`exp` (a multiple of 3), with three significant digits (more
/// where the scale needs them to show the value's integer part).
pub(crate) fn quantity_scaled(v: f64, unit: &str, exp: i32) -> String {
    if !v.is_finite() {
        return "undefined".to_owned();
    }
    let m = v / 10f64.powi(exp);
    let digits = if m == 0.0 {
        0
    } else {
        (2 - m.abs().log10().floor() as i32).max(0) as usize
    };
    let number = format!("{m:.digits$}").replace('-', "−");
    let unit = scaled_unit(unit, exp);
    if unit.is_empty() {
        number
    } else {
        format!("{number} {unit}")
    }
}

/// A ratio for a caption, to two significant digits (three from 100 on): `109×`, `13×`,
/// `0.68×`, `0.024×`.
pub(crate) fn times(ratio: f64) -> String {
    if !(ratio.is_finite() && ratio > 0.0) {
        return "undefined".to_owned();
    }
    let digits = (1 - ratio.log10().floor() as i32).max(0) as usize;
    format!("{ratio:.digits$}×")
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

    /// The same range with fewer major ticks: the next coarser step (1, 2, 5 × 10ⁿ; on a log
    /// axis every second, fifth, tenth … decade), or `None` if that would leave fewer than two.
    pub(crate) fn coarser(&self) -> Option<Axis> {
        match self.scale {
            Scale::Linear { step } => {
                // 1 → 2, 2 → 5, 5 → 10 (× the power of ten).
                let next = step * if mantissa(step) == 2.0 { 2.5 } else { 2.0 };
                let ticks = multiples(self.lo, self.hi, next);
                (ticks.len() >= 2).then(|| {
                    let minor_step = next / if mantissa(next) == 2.0 { 4.0 } else { 5.0 };
                    Axis {
                        ticks,
                        minor: multiples(self.lo, self.hi, minor_step),
                        scale: Scale::Linear { step: next },
                        ..self.clone()
                    }
                })
            }
            Scale::Log => {
                let every = match self.ticks.as_slice() {
                    [a, b, ..] => (b - a).round() as i32,
                    _ => return None,
                };
                let next = every * 2;
                let (lo, hi) = (self.lo.round() as i32, self.hi.round() as i32);
                let ticks: Vec<f64> = (lo..=hi)
                    .filter(|e| (e - lo) % next == 0)
                    .map(f64::from)
                    .collect();
                (ticks.len() >= 2).then(|| Axis {
                    ticks,
                    minor: (lo..=hi).map(f64::from).collect(),
                    ..self.clone()
                })
            }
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

    /// The power of ten the tick labels are scaled by (see the module's documentation).
    pub(crate) fn exponent(&self) -> i32 {
        match self.scale {
            Scale::Log => 0,
            Scale::Linear { .. } => {
                engineering_exponent(self.ticks.iter().fold(0f64, |m, t| m.max(t.abs())))
            }
        }
    }

    /// The tick label of `v`.
    pub(crate) fn format(&self, v: f64) -> String {
        match self.scale {
            Scale::Log => format!("10{}", superscript(&format!("{}", v.round() as i64))),
            Scale::Linear { step } => format_tick(v, step, self.exponent()),
        }
    }

    /// The label as drawn: the quantity and its unit, scaled as the tick labels are.
    pub(crate) fn title(&self) -> String {
        let (quantity, unit) = split_unit(&self.label);
        let unit = scaled_unit(unit, self.exponent());
        if unit.is_empty() {
            quantity.to_owned()
        } else {
            format!("{quantity} [{unit}]")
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

/// A tick label: `v` / 10^`exp` in fixed notation with as many decimals as the step needs.
pub(crate) fn format_tick(v: f64, step: f64, exp: i32) -> String {
    if v.abs() < step * 1e-6 {
        return "0".to_owned();
    }
    let scale = 10f64.powi(exp);
    let step_exp = (step / scale).log10().floor() as i32;
    let decimals = (-step_exp).max(0) as usize;
    format!("{:.decimals$}", v / scale).replace('-', "−")
}

/// The range a linear axis shows of some values, robust to brief transients: see
/// [`robust_limits`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    pub lo: f64,
    pub hi: f64,
    /// Whether values below `lo` are left off the axis (and marked as off scale).
    pub clipped_lo: bool,
    /// Whether values above `hi` are left off the axis.
    pub clipped_hi: bool,
}

/// The fraction of the samples at each end that the core of an axis's range leaves out: 1 %.
const TAIL: f64 = 0.01;
/// How far beyond the core an axis always reaches, as a fraction of the core's span.
const REACH: f64 = 0.5;
/// The most samples, as a fraction of all, that an axis may leave off at one end: 0.2 % (0.6 s
/// of a 300-s run at h = 0.01 s), so that only a brief transient (fig 3a's D̂_u drop to −134 kN
/// over t = 0.03–0.09 s, 6 samples) is left off, never a decay from the initial state.
const BRIEF: f64 = 0.002;
/// A side is clipped only if that hides more than this fraction of the range kept.
const WORTH_CLIPPING: f64 = 0.25;

/// The range of `values` (finite; reordered) an axis should show. The core is the 1st–99th
/// percentile; every value within half the core's span of it is shown. A side is clipped only if
/// the values further out are few (at most 0.2 % of them: a brief excursion) and showing them
/// would add more than a quarter to the range; otherwise the range is the values' full range.
/// `None` if there are no values.
pub(crate) fn robust_limits(values: &mut [f64]) -> Option<Limits> {
    if values.is_empty() {
        return None;
    }
    values.sort_unstable_by(f64::total_cmp);
    let n = values.len();
    let tail = (n as f64 * TAIL) as usize;
    let (min, max) = (values[0], values[n - 1]);
    let (q_lo, q_hi) = (values[tail], values[n - 1 - tail]);
    let reach = (q_hi - q_lo) * REACH;
    // The first value within reach below, one past the last within reach above.
    let first = values.partition_point(|&v| v < q_lo - reach);
    let end = values.partition_point(|&v| v <= q_hi + reach);
    let (lo, hi) = (values[first], values[end - 1]);
    let kept = (hi - lo).max(f64::MIN_POSITIVE);
    let brief = n as f64 * BRIEF;
    let clipped_lo = (first as f64) <= brief && lo - min > WORTH_CLIPPING * kept;
    let clipped_hi = ((n - end) as f64) <= brief && max - hi > WORTH_CLIPPING * kept;
    Some(Limits {
        lo: if clipped_lo { lo } else { min },
        hi: if clipped_hi { hi } else { max },
        clipped_lo,
        clipped_hi,
    })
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

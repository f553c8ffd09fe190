//! The sea's figure (WORLD §7, §8; docs/world.md, "Sea"): the wave elevation at the vessel and
//! the wind and wave loads in surge, sway and yaw, for runs that log them (`wave_zeta`,
//! `wind_X wind_Y wind_N`, `wave_X wave_Y wave_N`), then the elevation's realised spectrum
//! against the target (`sea_spectrum`) and the sway velocity. A run without a sea has none of
//! these columns, and a set of such runs gets no sea figure.

use coxswain::environment::WaveSpec;
use coxswain::environment::spectrum::Spectrum;

use super::axes::Axis;
use super::data::{Run, Runs, windowed};
use super::draw::{LegendEntry, Panel, REFERENCE, RUN, Series, Symbol};
use super::numbers::{per_run, rms, std_dev};
use super::panels::{reference_stroke, time_panel, zoom_caption};
use super::scene::Markup;
use super::sea_spectrum::{Periodogram, periodogram, record};

/// Every column the figure draws: a run with none of them is not at sea.
pub(crate) const SEA_COLUMNS: [&str; 7] = [
    "wave_zeta",
    "wind_X",
    "wind_Y",
    "wind_N",
    "wave_X",
    "wave_Y",
    "wave_N",
];

/// The loads, one row each: the wind's column, the waves' column, the symbol, the unit and the
/// degree of freedom.
const LOADS: [(&str, &str, &str, &str, &str); 3] = [
    ("wind_X", "wave_X", "X", "N", "surge force"),
    ("wind_Y", "wave_Y", "Y", "N", "sway force"),
    ("wind_N", "wave_N", "N", "N·m", "yaw moment"),
];

/// The spectrum panel's upper frequency, in peak frequencies ω_p: the realisation's band ends
/// at 3 ω_p, and the vessel's speed moves the encounter frequencies up or down.
const UPPER: f64 = 4.0;

/// The width of the spectrum panel's bands, in ω_p (the JONSWAP peak is about 0.15 ω_p wide at
/// half height).
const BAND: f64 = 0.1;

/// Without a target (a run that does not record its sea's spec): the upper frequency and the
/// band width (rad/s), those of a 9-s peak period.
const UPPER_PLAIN: (f64, f64) = (2.8, 0.07);

/// The caption, the ten panels (five rows of two) and the legend entries beyond the runs' of
/// the sea figure of `runs`, or `None` if no run logs any of the sea's columns. `full` and
/// `zoom` are the whole run and its last part; `left` and `right` the pixel columns of the two
/// columns of panels.
pub(crate) fn sea_panels(
    runs: &Runs<'_>,
    (full, zoom): ((f64, f64), (f64, f64)),
    (left, right): (usize, usize),
) -> Option<(String, Vec<Panel>, Vec<LegendEntry>)> {
    let at_sea = |r: &Run<'_>| SEA_COLUMNS.iter().any(|c| r.get(c).is_some());
    if !runs.runs.iter().any(at_sea) {
        return None;
    }
    let zoom_len = format!("{:.0} s", zoom.1 - zoom.0);
    let mut panels = vec![
        time_panel(
            runs,
            "wave_zeta",
            full,
            left,
            "(a) wave elevation ζ at the vessel, whole run".into(),
            "ζ [m]",
        ),
        time_panel(
            runs,
            "wave_zeta",
            zoom,
            right,
            zoom_caption('b', "ζ", zoom),
            "ζ [m]",
        ),
    ];
    let letters = ['c', 'd', 'e', 'f', 'g', 'h'];
    for (i, (wind, wave, symbol, unit, _)) in LOADS.iter().enumerate() {
        panels.push(time_panel(
            runs,
            wind,
            full,
            left,
            format!("({}) {symbol}_wind, whole run", letters[2 * i]),
            &format!("{symbol}_wind [{unit}]"),
        ));
        panels.push(time_panel(
            runs,
            wave,
            zoom,
            right,
            zoom_caption(letters[2 * i + 1], &format!("{symbol}_wave"), zoom),
            &format!("{symbol}_wave [{unit}]"),
        ));
    }
    let mut caption = format!(
        "Top: the wave elevation ζ at the vessel (column wave_zeta) over the whole run and the \
         last {zoom_len}. Below, one row per degree of freedom (surge force X, sway force Y, yaw \
         moment N; body frame, X forward, Y to starboard, N turning x towards y): left, the \
         wind's Blendermann loads (wind_X, wind_Y, wind_N) over the whole run, where the gusts \
         and the turning relative wind show; right, the waves' first-order loads plus drift \
         (wave_X, wave_Y, wave_N) over the last {zoom_len}, where their oscillation at the \
         encounter frequency is readable (over the whole run it is a band). Every load is \
         logged at t_k."
    );
    let target = runs.runs.iter().find_map(|r| r.trace.wave_spec());
    let (spectrum, spectrum_text) = spectrum_panel(runs, target, full);
    panels.push(spectrum);
    panels.push(time_panel(
        runs,
        "v",
        full,
        right,
        "(j) sway velocity v, whole run".into(),
        "v [m/s]",
    ));
    caption.push_str(&spectrum_text);
    if let Some(hs) = per_run(runs, "m", |r| {
        std_dev(r, "wave_zeta", full).map(|s| 4.0 * s)
    }) {
        caption.push_str(&format!(
            " 4·std(ζ) over the whole run (this record's estimate of the significant wave height \
             H_s met at the vessel): {hs}."
        ));
        if let Some(spec) = target.filter(|s| s.hs > 0.0) {
            caption.push_str(&hs_sentence(spec, full.1 - full.0));
        }
    }
    for (wind, wave, symbol, unit, dof) in LOADS {
        let wind_rms = per_run(runs, unit, |r| rms(r, wind, full));
        let wave_rms = per_run(runs, unit, |r| rms(r, wave, zoom));
        if let (Some(a), Some(b)) = (wind_rms, wave_rms) {
            caption.push_str(&format!(
                " RMS {dof} {symbol}: wind {a}, waves (last {zoom_len}) {b}."
            ));
        }
    }
    let extras = target
        .map(|_| LegendEntry {
            label: "target spectrum".into(),
            markup: Markup::Plain,
            symbol: Symbol::Line(reference_stroke()),
        })
        .into_iter()
        .collect();
    Some((caption, panels, extras))
}

/// The spectrum's name as the caption gives it.
fn spectrum_name(spectrum: &Spectrum) -> String {
    match spectrum {
        Spectrum::Jonswap { gamma } => format!("JONSWAP, γ = {gamma}"),
        Spectrum::PiersonMoskowitz => "Pierson–Moskowitz".into(),
    }
}

/// The record of `run`'s elevation over `window` (its first finite piece) and its
/// periodogram up to `upper` in bands `band` wide.
fn run_periodogram(
    run: &Run<'_>,
    window: (f64, f64),
    (upper, band): (f64, f64),
) -> Option<Periodogram> {
    let pieces = windowed(run.get("t")?, run.get("wave_zeta")?, window, |v| v);
    let first = pieces.first()?;
    let (t, z): (Vec<f64>, Vec<f64>) = first.iter().copied().unzip();
    periodogram(&t, &z, upper, band)
}

/// Panel (i), the elevation's spectrum: the target's density (the reference curve) and each
/// run's band-averaged periodogram as steps, each band's area its share of the record's
/// variance; and the caption's sentence on it.
fn spectrum_panel(runs: &Runs<'_>, target: Option<&WaveSpec>, full: (f64, f64)) -> (Panel, String) {
    let wp = target.map(|s| std::f64::consts::TAU / s.tp);
    let (upper, band) = wp.map_or(UPPER_PLAIN, |w| (UPPER * w, BAND * w));
    let mut series = Vec::new();
    let mut missing = Vec::new();
    let mut top: f64 = 0.0;
    let mut held = Vec::new();
    let mut bins = None;
    for run in runs.drawing_order() {
        let Some(p) = run_periodogram(run, full, (upper, band)) else {
            missing.insert(0, run.label.to_owned());
            continue;
        };
        let mut steps = Vec::with_capacity(2 * p.bands.len());
        for &(lo, hi, s) in &p.bands {
            steps.push((lo, s));
            steps.push((hi, s));
            top = top.max(s);
        }
        if p.variance > 0.0 {
            held.insert(
                0,
                format!("{} {:.1} %", run.label, 100.0 * p.area() / p.variance),
            );
        }
        bins = Some((p.bins_per_band, p.bins_per_band as f64 * p.bin));
        series.push(Series {
            segments: vec![steps],
            stroke: run.stroke.clone(),
            class: RUN,
        });
    }
    let mut text = String::new();
    if let Some(spec) = target {
        let points: Vec<(f64, f64)> = (1..=400)
            .map(|i| {
                let w = upper * f64::from(i) / 400.0;
                (w, spec.spectrum.density(w, spec.hs, spec.tp))
            })
            .collect();
        top = top.max(points.iter().map(|p| p.1).fold(0.0, f64::max));
        // Under the runs.
        series.insert(
            0,
            Series {
                segments: vec![points],
                stroke: reference_stroke(),
                class: REFERENCE,
            },
        );
        text.push_str(&format!(
            " Bottom left (i): the elevation's spectrum, the target S(ω) the scenario asks for \
             (dashed: {}, H_s = {} m, T_p = {} s, realised by {} components over [0.5, 3] ω_p, \
             ω_p = {:.3} rad/s)",
            spectrum_name(&spec.spectrum),
            spec.hs,
            spec.tp,
            spec.components * spec.spreading,
            std::f64::consts::TAU / spec.tp,
        ));
        if bins.is_some() {
            text.push_str(" and each run's realised one:");
        }
    } else if bins.is_some() {
        text.push_str(" Bottom left (i): each run's realised spectrum of the elevation:");
    }
    if let Some((k, width)) = bins {
        text.push_str(&format!(
            " the periodogram of wave_zeta over the whole run, \
             averaged over bands of {k} bins ({width:.3} rad/s; {} degrees of freedom each). \
             The elevation is met at the moving vessel, so the realised spectrum lies at the \
             encounter frequency ω − (ω²/g) U cos(β_wave − χ) (U the speed over ground, χ the \
             course): moved and spread by the vessel's speed and heading.",
            2 * k,
        ));
        if !held.is_empty() {
            let held: Vec<&str> = held.iter().map(String::as_str).collect();
            text.push_str(&format!(
                " The area under a realised curve is the record's variance below \
                 ω = {upper:.2} rad/s: {} of each record's variance.",
                super::setting::join_labels(&held),
            ));
        }
    } else if target.is_some() {
        text.push('.');
    }
    text.push_str(" Bottom right (j): the sway velocity v over the whole run.");
    let y = Axis::padded(0.0, top.max(f64::MIN_POSITIVE), "S(ω) [m²·s]");
    let panel = Panel {
        caption: "(i) spectrum of ζ: target and realised".into(),
        x: Axis::linear(0.0, upper, 6.0, "ω [rad/s]"),
        y: Axis::linear(0.0, y.hi, 5.0, "S(ω) [m²·s]"),
        overflow: Vec::new(),
        series,
        marks: Vec::new(),
        equal_aspect: false,
        missing,
    };
    (panel, text)
}

/// The caption's sentence relating 4·std(ζ) to the target H_s (`sea_spectrum`): the band's and
/// the realisation's H_s, and a record of `duration`'s standard error.
fn hs_sentence(spec: &WaveSpec, duration: f64) -> String {
    let r = record(spec, duration);
    format!(
        " The target H_s = {} m holds 4√m₀ = {:.3} m in the band [0.5, 3] ω_p the realisation \
         draws from, and its {} components 4√(Σ A²/2) = {:.3} m. A record T = {:.0} s long \
         estimates H_s with a standard error of {:.3} m ({:.1} %) in a Gaussian sea of the \
         target spectrum, H_s √(τ_c / (2T)) with the correlation time τ_c = π ∫S² dω / m₀² = \
         {:.2} s (T/τ_c = {:.0} independent samples); a 5 % standard error needs a record of \
         200 τ_c = {:.0} s.",
        spec.hs,
        r.band_hs,
        spec.components * spec.spreading,
        r.realised_hs,
        duration,
        r.standard_error,
        100.0 * r.standard_error / r.band_hs,
        r.tau_c,
        duration / r.tau_c,
        r.five_percent,
    )
}

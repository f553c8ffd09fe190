//! The sea's figure (WORLD §7, §8; docs/world.md, "Sea"): the wave elevation at the vessel and
//! the wind and wave loads in surge, sway and yaw, for runs that log them (`wave_zeta`,
//! `wind_X wind_Y wind_N`, `wave_X wave_Y wave_N`). A run without a sea has none of these
//! columns, and a set of such runs gets no sea figure.

use super::data::{Run, Runs};
use super::draw::Panel;
use super::numbers::{per_run, rms, std_dev};
use super::panels::{time_panel, zoom_caption};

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

/// The caption and the eight panels (four rows of two) of the sea figure of `runs`, or `None`
/// if no run logs any of the sea's columns. `full` and `zoom` are the whole run and its last
/// part; `left` and `right` the pixel columns of the two columns of panels.
pub(crate) fn sea_panels(
    runs: &Runs<'_>,
    (full, zoom): ((f64, f64), (f64, f64)),
    (left, right): (usize, usize),
) -> Option<(String, Vec<Panel>)> {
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
    if let Some(hs) = per_run(runs, "m", |r| {
        std_dev(r, "wave_zeta", full).map(|s| 4.0 * s)
    }) {
        caption.push_str(&format!(
            " 4·std(ζ) over the whole run (this record's estimate of the significant wave height \
             H_s met at the vessel): {hs}."
        ));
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
    Some((caption, panels))
}

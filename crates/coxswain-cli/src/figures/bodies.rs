//! The bodies of the figures of every run (paths, tracking errors, D_u, D_r, control inputs,
//! body velocities) and of those a controller declares of its own channels: each one's
//! caption, panels and legend entries, one function per kind. `build` adds what every figure shares.

use coxswain::control::ChannelFigure;

use super::data::Run;
use super::draw::{LegendEntry, Symbol};
use super::numbers::{mean, peak, per_run, rms_difference};
use super::panels::{
    OUTLINE_TIMES, estimate_panel, input_panel, log_panel, paths_panel, reference_stroke,
    time_panel, zoom_caption,
};
use super::scene::Markup;
use super::setting::{Body, Setting};

/// The map: the desired path and every run's, vessel outlines and the desired point at [`OUTLINE_TIMES`].
pub(crate) fn paths(s: &Setting<'_, '_>) -> Body {
    let (runs, all, first, paper) = (s.runs, &s.all, s.first, s.paper);
    let mut extras = Vec::new();
    let (panel, ship_length) = paths_panel(runs);
    let times: Vec<String> = OUTLINE_TIMES.iter().map(|t| format!("{t:.0}")).collect();
    let desired = if paper {
        "the circle x_d = 200 sin 0.02t, y_d = 200 cos 0.02t, travelled clockwise"
    } else {
        "as the first run logged it"
    };
    let mut caption = format!(
        "The desired path (dashed: {desired}) and the paths of {all} from the same \
         initial state, on axes of equal scale. Vessel outlines ({ship_length:.0} m long, \
         not to scale, bow pointed) show position and heading φ at t = {} and {} s \
         ({first}'s drawn over the others'); the black dots mark the desired point at \
         those instants.",
        times[..times.len() - 1].join(", "),
        times[times.len() - 1],
    );
    if paper {
        caption.push_str(
            " Look for: both paths converge onto the circle within the first tens of \
             seconds; in steady state the vessel sails astern (its bow points against the \
             direction of travel) with the desired point about z0 = 10 m behind it on its \
             centre line (SPEC §11), which is what the published equations do.",
        );
    }
    extras.push(LegendEntry {
        label: "desired path".to_owned(),
        markup: Markup::Math,
        symbol: Symbol::Line(reference_stroke()),
    });
    if let Some(run) = runs.runs.first() {
        extras.push(LegendEntry {
            label: "vessel outline".to_owned(),
            markup: Markup::Math,
            symbol: Symbol::Ship(run.stroke.color),
        });
    }
    extras.push(LegendEntry {
        label: "desired point".to_owned(),
        markup: Markup::Math,
        symbol: Symbol::Dot,
    });
    Body {
        caption,
        rows: 1,
        col_fracs: vec![1.0],
        panels: vec![panel],
        extras,
    }
}

/// The tracking errors z_e and θ_e: the whole run, and their magnitudes over the last part on a
/// logarithmic scale.
pub(crate) fn errors(s: &Setting<'_, '_>) -> Body {
    let (runs, full, zoom, zoom_len, left, right, paper) = (
        s.runs,
        s.full,
        s.zoom,
        &s.zoom_len,
        s.left,
        s.right,
        s.paper,
    );
    let mut caption = format!(
        "Left: the distance error z_e = z_s − z0 and the angle error θ_e over the whole \
         run, showing the transient from the initial state. Right: |z_e| and |θ_e| over \
         the last {zoom_len} on a logarithmic scale, so that the steady state of every run \
         is readable although the curves overlap at full scale (dips to the lower edge are \
         zero crossings)."
    );
    let window = |column: &'static str| move |r: &Run<'_>| peak(r, column, zoom).map(|p| p.0);
    if let (Some(z), Some(theta)) = (
        per_run(runs, "m", window("z_e")),
        per_run(runs, "rad", window("theta_e")),
    ) {
        caption.push_str(&format!(
            " Over the last {zoom_len}, max |z_e| is {z}, and max |θ_e| is {theta}."
        ));
    }
    if paper {
        caption.push_str(
            " Look for: both errors converge for both schemes; FT-ORDCL converges \
             faster, and SPEC §11 expects its steady-state |z_e| to be about two orders \
             of magnitude below FT-NN's.",
        );
    }
    let column =
        |name: &'static str| move |run: &super::data::Run<'_>| run.get(name).map(<[f64]>::to_vec);
    let panels = vec![
        time_panel(
            runs,
            "z_e",
            full,
            left,
            "(a) z_e, whole run".into(),
            "z_e [m]",
        ),
        log_panel(
            runs,
            column("z_e"),
            zoom,
            right,
            zoom_caption('b', "|z_e|, log scale", zoom),
            "|z_e| [m]",
        ),
        time_panel(
            runs,
            "theta_e",
            full,
            left,
            "(c) θ_e, whole run".into(),
            "θ_e [rad]",
        ),
        log_panel(
            runs,
            column("theta_e"),
            zoom,
            right,
            zoom_caption('d', "|θ_e|, log scale", zoom),
            "|θ_e| [rad]",
        ),
    ];
    Body {
        caption,
        rows: 2,
        col_fracs: s.two_cols.clone(),
        panels,
        extras: Vec::new(),
    }
}

/// The lumped uncertainty D_u (`surge`) or D_r and the runs' estimates of it: the whole run, and
/// the estimation error over the last part on a logarithmic scale.
pub(crate) fn estimates(s: &Setting<'_, '_>, surge: bool) -> Body {
    let (runs, full, zoom, zoom_len, wide, paper) =
        (s.runs, s.full, s.zoom, &s.zoom_len, s.wide, s.paper);
    let mut extras = Vec::new();
    let (d, d_hat, column, unit, channel) = if surge {
        ("D_u", "D\u{302}_u", "D_u_hat", "N", "surge")
    } else {
        ("D_r", "D\u{302}_r", "D_r_hat", "N·m", "yaw")
    };
    let y_label = format!("{d} [{unit}]");
    let (top, truth_run) = estimate_panel(
        runs,
        (d, column),
        full,
        wide,
        format!("(a) {d} (dashed: true value) and the estimates {d_hat}, whole run"),
        &y_label,
    );
    let bottom = log_panel(
        runs,
        move |run| {
            let (truth, estimate) = (run.get(d)?, run.get(column)?);
            Some(truth.iter().zip(estimate).map(|(a, b)| a - b).collect())
        },
        zoom,
        wide,
        zoom_caption(
            'b',
            &format!("estimation error |{d} − {d_hat}|, log scale"),
            zoom,
        ),
        &format!("|{d} − {d_hat}| [{unit}]"),
    );
    let truth = truth_run.as_ref().map_or_else(String::new, |r| {
        format!(" (dashed black: its true value in the {r} run)")
    });
    let mut caption = format!(
        "Top: the lumped {channel} uncertainty {d}{truth} and each run's estimate {d_hat} \
         = Ŵᵀ Φ + d̂ (network plus disturbance observer) over the whole run. Bottom: the \
         estimation error |{d} − {d_hat}| over the last {zoom_len} on a logarithmic scale."
    );
    if let Some(rms) = per_run(runs, unit, |r| rms_difference(r, d, column, zoom)) {
        caption.push_str(&format!(
            " RMS of {d} − {d_hat} over the last {zoom_len} (each run against its own \
             {d}): {rms}."
        ));
    }
    if paper {
        caption.push_str(&format!(
            " The FT-NN run's true {d} is nearly the same as FT-ORDCL's. Look for: both \
             estimates follow {d} after the transient; FT-ORDCL's estimation error is \
             the smaller, the effect of the recorded-data term."
        ));
    }
    if truth_run.is_some() {
        extras.push(LegendEntry {
            label: format!("true {d}"),
            markup: Markup::Math,
            symbol: Symbol::Line(reference_stroke()),
        });
    }
    Body {
        caption,
        rows: 2,
        col_fracs: vec![1.0],
        panels: vec![top, bottom],
        extras,
    }
}

/// A figure a controller declares ([`ChannelFigure`]): one panel per declared channel over the
/// whole run, the caption the declaration's, then the largest |value| of each channel for each
/// run, and, among the paper's figures, the declaration's note on what to look for.
pub(crate) fn declared(s: &Setting<'_, '_>, figure: &ChannelFigure) -> Body {
    let (runs, full, wide) = (s.runs, s.full, s.wide);
    let mut caption = figure.caption.to_owned();
    let largest: Option<Vec<String>> = figure
        .panels
        .iter()
        .map(|p| {
            let value = per_run(runs, p.channel.unit, |r| {
                peak(r, p.channel.name, full).map(|v| v.0)
            })?;
            Some(format!("largest {}: {value}", p.symbol))
        })
        .collect();
    if let Some(sentence) = largest.filter(|l| !l.is_empty()).map(|l| l.join("; ")) {
        let mut chars = sentence.chars();
        if let Some(c) = chars.next() {
            caption.push(' ');
            caption.extend(c.to_uppercase().chain(chars));
            caption.push('.');
        }
    }
    if s.paper && !figure.comparison_note.is_empty() {
        caption.push(' ');
        caption.push_str(figure.comparison_note);
    }
    let panels: Vec<_> = figure
        .panels
        .iter()
        .zip('a'..='z')
        .map(|(p, letter)| {
            time_panel(
                runs,
                p.channel.name,
                full,
                wide,
                format!("({letter}) {}, {}", p.symbol, p.what),
                &format!("{} [{}]", p.symbol, p.channel.unit),
            )
        })
        .collect();
    Body {
        caption,
        rows: panels.len(),
        col_fracs: vec![1.0],
        panels,
        extras: Vec::new(),
    }
}

/// The control inputs τ_u and τ_r (and what the actuator applied): the whole run and its last
/// part.
pub(crate) fn inputs(s: &Setting<'_, '_>) -> Body {
    let (runs, full, zoom, zoom_len, left, right, paper) = (
        s.runs,
        s.full,
        s.zoom,
        &s.zoom_len,
        s.left,
        s.right,
        s.paper,
    );
    let mut extras = Vec::new();
    let mut caption = format!(
        "Left: the surge force τ_u and the yaw moment τ_r over the whole run, with the \
         transient. Right: the same over the last {zoom_len}, where the runs' inputs \
         overlap at full scale."
    );
    let largest = |column: &'static str| move |r: &Run<'_>| peak(r, column, full).map(|p| p.0);
    if let (Some(u), Some(r)) = (
        per_run(runs, "N", largest("tau_u")),
        per_run(runs, "N·m", largest("tau_r")),
    ) {
        caption.push_str(&format!(" Peak |τ_u|: {u}; peak |τ_r|: {r}."));
    }
    if runs.runs.iter().any(|r| r.get("tau_u_applied").is_some()) {
        caption.push_str(
            " Light thin curves: the input the actuator applied (WORLD §3: saturated, \
             rate-limited), beneath the command; dashed black: the actuator's limits.",
        );
        extras.push(LegendEntry {
            label: "applied (light)".to_owned(),
            markup: Markup::Plain,
            symbol: Symbol::Line(super::scene::Stroke::solid(
                super::scene::Rgb::hex(0x999999),
                1.0,
            )),
        });
    }
    if paper {
        caption.push_str(
            " Look for: both inputs stay bounded and are of similar size for the two \
             schemes; they oscillate with the periodic disturbances in steady state.",
        );
    }
    let panels = vec![
        input_panel(
            runs,
            ("tau_u", "tau_u_applied", 0),
            full,
            left,
            "(a) τ_u, whole run".into(),
            "τ_u [N]",
        ),
        input_panel(
            runs,
            ("tau_u", "tau_u_applied", 0),
            zoom,
            right,
            zoom_caption('b', "τ_u", zoom),
            "τ_u [N]",
        ),
        input_panel(
            runs,
            ("tau_r", "tau_r_applied", 1),
            full,
            left,
            "(c) τ_r, whole run".into(),
            "τ_r [N·m]",
        ),
        input_panel(
            runs,
            ("tau_r", "tau_r_applied", 1),
            zoom,
            right,
            zoom_caption('d', "τ_r", zoom),
            "τ_r [N·m]",
        ),
    ];
    Body {
        caption,
        rows: 2,
        col_fracs: s.two_cols.clone(),
        panels,
        extras,
    }
}

/// The body-frame velocities u, v and r: the whole run and its last part.
pub(crate) fn velocities(s: &Setting<'_, '_>) -> Body {
    let (runs, full, zoom, zoom_len, left, right, paper) = (
        s.runs,
        s.full,
        s.zoom,
        &s.zoom_len,
        s.left,
        s.right,
        s.paper,
    );
    let mut caption = format!(
        "Surge velocity u, sway velocity v and yaw rate r over the whole run (left) and \
         over the last {zoom_len} (right)."
    );
    if let Some(u) = per_run(runs, "m/s", |r| mean(r, "u", zoom)) {
        caption.push_str(&format!(" Mean u over the last {zoom_len}: {u}."));
    }
    if paper {
        caption.push_str(
            " Not one of the paper's figures. Look for: u settles near −4 m/s, i.e. the \
             vessel sails astern along the 200 m circle at the desired 4 m/s (SPEC §11), r \
             near ±0.02 rad/s (the circle's turn rate), and the unactuated sway v stays \
             small and bounded.",
        );
    }
    let panels = vec![
        time_panel(runs, "u", full, left, "(a) u, whole run".into(), "u [m/s]"),
        time_panel(
            runs,
            "u",
            zoom,
            right,
            zoom_caption('b', "u", zoom),
            "u [m/s]",
        ),
        time_panel(runs, "v", full, left, "(c) v, whole run".into(), "v [m/s]"),
        time_panel(
            runs,
            "v",
            zoom,
            right,
            zoom_caption('d', "v", zoom),
            "v [m/s]",
        ),
        time_panel(
            runs,
            "r",
            full,
            left,
            "(e) r, whole run".into(),
            "r [rad/s]",
        ),
        time_panel(
            runs,
            "r",
            zoom,
            right,
            zoom_caption('f', "r", zoom),
            "r [rad/s]",
        ),
    ];
    Body {
        caption,
        rows: 3,
        col_fracs: s.two_cols.clone(),
        panels,
        extras: Vec::new(),
    }
}

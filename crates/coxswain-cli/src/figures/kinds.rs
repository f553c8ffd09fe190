//! The seven figures (paths, tracking errors, D_u, D_r, weight norms, control inputs, body
//! velocities), and those of runs with a navigation filter (NIS) or at sea (the wind and wave
//! loads): their panels, titles, captions and legends, and how they are named.

use super::data::{Run, Runs};
use super::draw::{
    Figure, LegendEntry, Panel, Symbol, figure_height, layout_columns, plot_columns,
};
use super::numbers::{mean, peak, per_run, rms_difference};
use super::panels::{
    OUTLINE_TIMES, estimate_panel, input_panel, log_panel, paths_panel, reference_stroke,
    time_panel, zoom_caption,
};
use super::scene::Markup;
use super::scene::UNITS_PER_PX;
use super::sea::sea_panels;
use super::size::FigureWidth;

/// How the figures of a set of runs are named and numbered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Naming {
    /// The paper's numbering, as `coxswain reproduce` writes it: stems
    /// `fig{NN}-case{case}-{paths,errors,D_u,D_r,weights,inputs,velocities}`, the first six
    /// numbered from `first_number` on and the velocities `velocity_number`, titles starting
    /// `Case {case}:` and drawn after `Fig. {number}`. The captions say what to look for in
    /// the comparison of FT-ORDCL (the first run) with FT-NN (the second).
    Paper {
        /// The case (1 or 2).
        case: u32,
        /// The number of the paths figure; the next five follow it.
        first_number: u32,
        /// The number of the body-velocity figure.
        velocity_number: u32,
    },
    /// Stems `paths`, `errors`, `D_u`, `D_r`, `weights`, `inputs`, `velocities`, numbered 1–7
    /// in that order, with titles that start with `subject` if given (e.g. a scenario name;
    /// a long one shortened as messages quote a long key, `problem::shorten`).
    Plain {
        /// What the runs have in common, shown before each title.
        subject: Option<String>,
    },
}

/// The kinds of figure, in the order they are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Paths,
    Errors,
    Du,
    Dr,
    Weights,
    Inputs,
    Velocities,
    /// The navigation filter's NIS (CONTROL §2), drawn only for runs with the filter.
    Nis,
    /// The wave elevation and the wind and wave loads (WORLD §7, §8), drawn only for runs at
    /// sea.
    Sea,
}

/// Every kind, in order.
pub(crate) const KINDS: [Kind; 9] = [
    Kind::Paths,
    Kind::Errors,
    Kind::Du,
    Kind::Dr,
    Kind::Weights,
    Kind::Inputs,
    Kind::Velocities,
    Kind::Nis,
    Kind::Sea,
];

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

impl Kind {
    /// The end of the file stem.
    pub(crate) fn slug(self) -> &'static str {
        match self {
            Kind::Paths => "paths",
            Kind::Errors => "errors",
            Kind::Du => "D_u",
            Kind::Dr => "D_r",
            Kind::Weights => "weights",
            Kind::Inputs => "inputs",
            Kind::Velocities => "velocities",
            Kind::Nis => "nis",
            Kind::Sea => "sea",
        }
    }

    /// The width the figure takes by default: one column for the map, two for the figures of
    /// time series (side-by-side panels, long panel captions, or a long title).
    pub(crate) fn default_width(self) -> FigureWidth {
        match self {
            Kind::Paths => FigureWidth::SINGLE_COLUMN,
            _ => FigureWidth::DOUBLE_COLUMN,
        }
    }

    /// The columns of panels, as fractions of the width (the figures of a whole run beside its
    /// last part have two).
    pub(crate) fn columns(self) -> &'static [f64] {
        match self {
            Kind::Errors | Kind::Inputs | Kind::Velocities => &[0.58, 0.42],
            Kind::Sea => &[0.5, 0.5],
            _ => &[1.0],
        }
    }

    /// The rows of panels, and the height of a plotting area as a fraction of the width.
    fn grid(self) -> (usize, f64) {
        match self {
            Kind::Paths => (1, 0.72),
            Kind::Velocities => (3, 0.21),
            Kind::Nis => (1, 0.3),
            Kind::Sea => (4, 0.18),
            _ => (2, 0.26),
        }
    }

    /// The legend a figure of the paper's two runs shows (for its height: a legend with more
    /// entries than this takes room from the panels).
    fn nominal_legend(self) -> Vec<&'static str> {
        let mut labels = vec!["FT-ORDCL", "FT-NN"];
        match self {
            Kind::Paths => labels.extend(["desired path", "vessel outline", "desired point"]),
            Kind::Du => labels.push("true D_u"),
            Kind::Dr => labels.push("true D_r"),
            _ => {}
        }
        labels
    }

    /// The size (drawing units, CSS pixels) of the figure `width` wide (default: its own).
    pub(crate) fn size(self, width: Option<FigureWidth>) -> ((u32, u32), (u32, u32)) {
        let px_w = width.unwrap_or(self.default_width()).px();
        let units_w = f64::from(px_w) * UNITS_PER_PX;
        let (rows, ratio) = self.grid();
        let units_h = figure_height(
            units_w,
            &self.nominal_legend(),
            (rows, self.columns()),
            self != Kind::Paths,
            ratio,
        );
        // Even pixel counts, so that the drawing units (1.5 per pixel) are whole.
        let px_h = 2 * (units_h / UNITS_PER_PX / 2.0).round() as u32;
        let units = |px: u32| (f64::from(px) * UNITS_PER_PX).round() as u32;
        ((units(px_w), units(px_h)), (px_w, px_h))
    }

    /// Whether the figure has panels of the last part of the run, the steady-state window
    /// (the errors, estimates, inputs and velocities beside or below the whole run).
    pub(crate) fn plots_steady_window(self) -> bool {
        matches!(
            self,
            Kind::Errors | Kind::Du | Kind::Dr | Kind::Inputs | Kind::Velocities
        )
    }

    fn position(self) -> u32 {
        KINDS.iter().position(|&k| k == self).unwrap_or(0) as u32
    }

    /// The title, without the case or subject.
    fn title(self) -> &'static str {
        match self {
            Kind::Paths => "desired and actual paths in the x–y plane",
            Kind::Errors => "tracking errors z_e and θ_e",
            Kind::Du => "lumped surge uncertainty D_u and its estimates",
            Kind::Dr => "lumped yaw uncertainty D_r and its estimates",
            Kind::Weights => "norms of the neural-network weights ‖Ŵ_u‖ and ‖Ŵ_r‖",
            Kind::Inputs => "control inputs τ_u and τ_r",
            Kind::Velocities => "body-frame velocities u, v and r",
            Kind::Nis => "navigation filter consistency: NIS and its 95 % χ² bounds",
            Kind::Sea => "wave elevation ζ and the wind and wave loads X, Y, N",
        }
    }
}

impl Naming {
    /// The number of the figure of `kind`.
    pub(crate) fn number(&self, kind: Kind) -> u32 {
        match self {
            Naming::Paper {
                first_number,
                velocity_number,
                ..
            } => match kind {
                Kind::Velocities => *velocity_number,
                k => first_number + k.position(),
            },
            Naming::Plain { .. } => kind.position() + 1,
        }
    }

    pub(crate) fn stem(&self, kind: Kind) -> String {
        match self {
            Naming::Paper { case, .. } => {
                format!("fig{:02}-case{case}-{}", self.number(kind), kind.slug())
            }
            Naming::Plain { .. } => kind.slug().to_owned(),
        }
    }

    fn title(&self, kind: Kind) -> String {
        match self {
            Naming::Paper { case, .. } => format!("Case {case}: {}", kind.title()),
            Naming::Plain {
                subject: Some(subject),
            } => format!(
                "{}: {}",
                crate::scenario::problem::shorten(subject),
                kind.title()
            ),
            Naming::Plain { subject: None } => {
                let t = kind.title();
                let mut chars = t.chars();
                chars.next().map_or_else(String::new, |c| {
                    c.to_uppercase().chain(chars).collect::<String>()
                })
            }
        }
    }

    fn heading(&self, kind: Kind, title: &str) -> String {
        match self {
            // En spaces: SVG keeps them (it collapses runs of ordinary spaces).
            Naming::Paper { .. } => format!("Fig. {}\u{2002}·\u{2002}{title}", self.number(kind)),
            Naming::Plain { .. } => title.to_owned(),
        }
    }

    fn is_paper(&self) -> bool {
        matches!(self, Naming::Paper { .. })
    }
}

/// "A", "A and B", "A, B and C".
fn join_labels(labels: &[&str]) -> String {
    match labels {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Keeps the panels of the whole run of a figure laid out in `rows` rows of `columns`: the
/// left column of a figure of two, the top panel of one of a column (D_u, D_r), lettered
/// again (a), (b), …; the figure's rows and columns after.
fn whole_run_only(panels: &mut Vec<Panel>, rows: usize, columns: usize) -> (usize, Vec<f64>) {
    let kept: Vec<Panel> = std::mem::take(panels)
        .into_iter()
        .step_by(columns.max(1))
        .take(if columns == 1 { 1 } else { rows })
        .collect();
    *panels = kept;
    for (panel, letter) in panels.iter_mut().zip('a'..='z') {
        if panel.caption.starts_with('(') && panel.caption[1..].chars().nth(1) == Some(')') {
            let rest = &panel.caption[panel.caption.char_indices().nth(3).map_or(0, |(i, _)| i)..];
            panel.caption = format!("({letter}){rest}");
        }
    }
    (panels.len(), vec![1.0])
}

/// Builds the figure of `kind`, or `None` if no run has any of its signals.
pub(crate) fn build(
    kind: Kind,
    runs: &Runs<'_>,
    naming: &Naming,
    width: Option<FigureWidth>,
) -> Option<Figure> {
    let (size, px) = kind.size(width);
    let full = runs.full_window();
    let zoom = runs.zoom_window();
    let zoom_len = format!("{:.0} s", zoom.1 - zoom.0);
    let wide = plot_columns(size.0, 1.0);
    let two_cols = kind.columns().to_vec();
    // The decimation follows the columns as laid out (one, if stacked).
    let laid_out = layout_columns(f64::from(size.0), &two_cols);
    let left = plot_columns(size.0, laid_out[0]);
    let right = plot_columns(size.0, laid_out[laid_out.len() - 1]);
    let labels = runs.labels();
    let all = join_labels(&labels);
    let first = labels.first().copied().unwrap_or("");
    let paper = naming.is_paper();
    let mut extras = Vec::new();
    let (mut caption, rows, col_fracs, mut panels) = match kind {
        Kind::Paths => {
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
            (caption, 1, vec![1.0], vec![panel])
        }
        Kind::Errors => {
            let mut caption = format!(
                "Left: the distance error z_e = z_s − z0 and the angle error θ_e over the whole \
                 run, showing the transient from the initial state. Right: |z_e| and |θ_e| over \
                 the last {zoom_len} on a logarithmic scale, so that the steady state of every run \
                 is readable although the curves overlap at full scale (dips to the lower edge are \
                 zero crossings)."
            );
            let window =
                |column: &'static str| move |r: &Run<'_>| peak(r, column, zoom).map(|p| p.0);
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
            let column = |name: &'static str| {
                move |run: &super::data::Run<'_>| run.get(name).map(<[f64]>::to_vec)
            };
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
            (caption, 2, two_cols, panels)
        }
        Kind::Du | Kind::Dr => {
            let (d, d_hat, column, unit, channel) = if kind == Kind::Du {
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
            (caption, 2, vec![1.0], vec![top, bottom])
        }
        Kind::Weights => {
            let mut caption = "The Euclidean norms of the weight vectors of the surge and yaw \
                               networks over the whole run."
                .to_owned();
            let largest =
                |column: &'static str| move |r: &Run<'_>| peak(r, column, full).map(|p| p.0);
            if let (Some(u), Some(r)) = (
                per_run(runs, "N", largest("W_u_norm")),
                per_run(runs, "N·m", largest("W_r_norm")),
            ) {
                caption.push_str(&format!(" Largest ‖Ŵ_u‖: {u}; largest ‖Ŵ_r‖: {r}."));
            }
            if paper {
                caption.push_str(
                    " Both start at zero. Look for: the weights stay bounded for both schemes; \
                     with the recorded-data term FT-ORDCL's weights settle to values that explain \
                     the recorded data, whereas FT-NN's are driven by the tracking errors alone.",
                );
            }
            let panels = vec![
                time_panel(
                    runs,
                    "W_u_norm",
                    full,
                    wide,
                    "(a) ‖Ŵ_u‖, surge network".into(),
                    "‖Ŵ_u‖ [N]",
                ),
                time_panel(
                    runs,
                    "W_r_norm",
                    full,
                    wide,
                    "(b) ‖Ŵ_r‖, yaw network".into(),
                    "‖Ŵ_r‖ [N·m]",
                ),
            ];
            (caption, 2, vec![1.0], panels)
        }
        Kind::Inputs => {
            let mut caption = format!(
                "Left: the surge force τ_u and the yaw moment τ_r over the whole run, with the \
                 transient. Right: the same over the last {zoom_len}, where the runs' inputs \
                 overlap at full scale."
            );
            let largest =
                |column: &'static str| move |r: &Run<'_>| peak(r, column, full).map(|p| p.0);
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
            (caption, 2, two_cols, panels)
        }
        Kind::Velocities => {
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
            (caption, 3, two_cols, panels)
        }
        Kind::Nis => {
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
            (caption, 1, vec![1.0], vec![panel])
        }
        Kind::Sea => {
            let (caption, panels) = sea_panels(runs, (full, zoom), (left, right))?;
            (caption, 4, two_cols, panels)
        }
    };
    if !panels.iter().any(Panel::has_runs) {
        return None;
    }
    // The runs left out of every panel, for want of the figure's signals.
    let absent: Vec<&str> = labels
        .iter()
        .copied()
        .filter(|label| panels.iter().all(|p| p.missing.iter().any(|m| m == label)))
        .collect();
    for panel in &mut panels {
        panel.missing.retain(|m| !absent.contains(&m.as_str()));
    }
    if !absent.is_empty() {
        caption.push_str(&format!(
            " Not shown: {} (the run does not record these signals).",
            join_labels(&absent)
        ));
    }
    let failed: Vec<String> = runs
        .runs
        .iter()
        .filter_map(|r| {
            let t = r.trace.failed_at()?;
            Some(format!("{} failed after t = {t:.3} s", r.label))
        })
        .collect();
    if !failed.is_empty() {
        caption.push_str(&format!(
            " ×: where {} (its last good step); a run that diverged does not set the axes, \
             its values beyond them are marked off scale.",
            join_labels(&failed.iter().map(String::as_str).collect::<Vec<_>>())
        ));
    }
    let mut legend: Vec<LegendEntry> = runs
        .runs
        .iter()
        .map(|run| LegendEntry {
            label: if absent.contains(&run.label) {
                format!("{} (not recorded)", run.label)
            } else {
                run.label.to_owned()
            },
            markup: Markup::Plain,
            symbol: Symbol::Line(run.stroke.clone()),
        })
        .collect();
    legend.extend(extras);
    debug_assert_eq!(
        col_fracs,
        kind.columns(),
        "Kind::columns lists {kind:?}'s columns"
    );
    let (mut rows, mut col_fracs) = (rows, col_fracs);
    if !runs.steady && kind.plots_steady_window() {
        (rows, col_fracs) = whole_run_only(&mut panels, rows, col_fracs.len());
        caption.push_str(&format!(
            " Without the panels of the last {zoom_len}: every run failed before the \
             steady-state window began."
        ));
    }
    let title = naming.title(kind);
    Some(Figure {
        stem: naming.stem(kind),
        heading: naming.heading(kind, &title),
        title,
        caption,
        size,
        px,
        legend,
        rows,
        col_fracs,
        panels,
    })
}

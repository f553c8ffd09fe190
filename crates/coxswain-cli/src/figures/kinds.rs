//! The kinds of figure (paths, tracking errors, D_u, D_r, the figures the registered
//! controllers declare of their own channels, control inputs, body velocities, and those of
//! runs with a navigation filter (NIS) or at sea (the wind and wave loads)): their order,
//! sizes, grids, titles, and how they are named and numbered. `build` draws them.

use std::sync::LazyLock;

use coxswain::control::ChannelFigure;

use super::draw::figure_height;
use super::scene::UNITS_PER_PX;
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
    /// Stems `paths`, `errors`, `D_u`, `D_r`, then those of the figures the controllers declare
    /// (FT-ORDCL's `weights`), then `inputs`, `velocities`, numbered 1–7 in that order (with
    /// the one declared figure of today's registry), with titles that start with `subject` if given (e.g. a scenario name;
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
    /// A figure a registered controller declares of its own channels: the index in
    /// [`declared`].
    Declared(usize),
    Inputs,
    Velocities,
    /// The navigation filter's NIS (CONTROL §2), drawn only for runs with the filter.
    Nis,
    /// The wave elevation and the wind and wave loads (WORLD §7, §8), drawn only for runs at
    /// sea.
    Sea,
    /// The route and the track on a north-east map (BOATS §4), drawn only for runs that
    /// follow a route.
    Route,
    /// The cross-track error y_e and the heading against ψ_d (BOATS §4), drawn only for runs
    /// that follow a route.
    RouteErrors,
    /// The thrusters' shaft speeds with their limits (BOATS §2), drawn only for runs of a
    /// vessel with thrusters.
    Thrusters,
}

/// The figures the registered controllers declare, each once, in registry order.
static DECLARED: LazyLock<Vec<&'static ChannelFigure>> =
    LazyLock::new(coxswain_studies::scenario::controllers::declared_figures);

/// Every kind, in order: the declared figures after D_r.
static KINDS: LazyLock<Vec<Kind>> = LazyLock::new(|| {
    let mut kinds = vec![Kind::Paths, Kind::Errors, Kind::Du, Kind::Dr];
    kinds.extend((0..DECLARED.len()).map(Kind::Declared));
    kinds.extend([Kind::Inputs, Kind::Velocities, Kind::Nis, Kind::Sea]);
    kinds.extend([Kind::Route, Kind::RouteErrors, Kind::Thrusters]);
    kinds
});

/// Every kind, in the order the figures are written and numbered.
pub(crate) fn kinds() -> &'static [Kind] {
    &KINDS
}

/// The declared figure `i` ([`Kind::Declared`]).
pub(crate) fn declared(i: usize) -> &'static ChannelFigure {
    DECLARED[i]
}

impl Kind {
    /// The end of the file stem.
    pub(crate) fn slug(self) -> &'static str {
        match self {
            Kind::Paths => "paths",
            Kind::Errors => "errors",
            Kind::Du => "D_u",
            Kind::Dr => "D_r",
            Kind::Declared(i) => declared(i).slug,
            Kind::Inputs => "inputs",
            Kind::Velocities => "velocities",
            Kind::Nis => "nis",
            Kind::Sea => "sea",
            Kind::Route => "route",
            Kind::RouteErrors => "route-errors",
            Kind::Thrusters => "thrusters",
        }
    }

    /// The width the figure takes by default: one column for the map, two for the figures of
    /// time series (side-by-side panels, long panel captions, or a long title).
    pub(crate) fn default_width(self) -> FigureWidth {
        match self {
            Kind::Paths | Kind::Route => FigureWidth::SINGLE_COLUMN,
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
            Kind::Route => (1, 1.0),
            // The Otter's two propellers; a vessel with more gets lower panels.
            Kind::Thrusters => (2, 0.22),
            Kind::Velocities => (3, 0.21),
            Kind::Nis => (1, 0.3),
            Kind::Sea => (5, 0.18),
            Kind::Declared(i) => (declared(i).panels.len(), 0.26),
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
            Kind::Sea => labels.push("target spectrum"),
            Kind::Route => labels.extend(["route", "waypoint"]),
            Kind::Thrusters => labels.push("n_min, n_max"),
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
            !matches!(self, Kind::Paths | Kind::Route),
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
        kinds().iter().position(|&k| k == self).unwrap_or(0) as u32
    }

    /// The title, without the case or subject.
    fn title(self) -> &'static str {
        match self {
            Kind::Paths => "desired and actual paths in the x–y plane",
            Kind::Errors => "tracking errors z_e and θ_e",
            Kind::Du => "lumped surge uncertainty D_u and its estimates",
            Kind::Dr => "lumped yaw uncertainty D_r and its estimates",
            Kind::Declared(i) => declared(i).title,
            Kind::Inputs => "control inputs τ_u and τ_r",
            Kind::Velocities => "body-frame velocities u, v and r",
            Kind::Nis => "navigation filter consistency: NIS and its 95 % χ² bounds",
            Kind::Sea => {
                "wave elevation ζ, the wind and wave loads X, Y, N, the spectrum of ζ and the sway v"
            }
            Kind::Route => "route and track, north-east",
            Kind::RouteErrors => "cross-track error y_e and heading ψ against ψ_d",
            Kind::Thrusters => "thruster shaft speeds and their limits",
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

    pub(crate) fn title(&self, kind: Kind) -> String {
        match self {
            Naming::Paper { case, .. } => format!("Case {case}: {}", kind.title()),
            Naming::Plain {
                subject: Some(subject),
            } => format!(
                "{}: {}",
                coxswain_studies::scenario::problem::shorten(subject),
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

    pub(crate) fn heading(&self, kind: Kind, title: &str) -> String {
        match self {
            // En spaces: SVG keeps them (it collapses runs of ordinary spaces).
            Naming::Paper { .. } => format!("Fig. {}\u{2002}·\u{2002}{title}", self.number(kind)),
            Naming::Plain { .. } => title.to_owned(),
        }
    }

    pub(crate) fn is_paper(&self) -> bool {
        matches!(self, Naming::Paper { .. })
    }
}

//! The path registry: every `reference.kind` a scenario may name, one line each.

use std::fmt::Debug;

use coxswain::Violation;
use coxswain::reference::{
    Circle, Lemniscate, PathParams, Reference, ReferenceSample, StraightLine, Waypoints,
};

use super::erased::{DynKeys, KeyDoc, Typed};

/// A path's parameters behind a trait object.
pub trait DynPath: DynKeys {
    /// Every rule broken.
    fn violations(&self) -> Vec<Violation>;
    /// The desired point and its derivatives at `t`.
    fn sample(&self, t: f64) -> ReferenceSample;
    /// A copy.
    fn clone_box(&self) -> Box<dyn DynPath>;
}

impl<P> DynPath for Typed<P>
where
    P: PathParams + Clone + Default + Debug + Send + Sync,
{
    fn violations(&self) -> Vec<Violation> {
        PathParams::violations(&self.0)
    }

    fn sample(&self, t: f64) -> ReferenceSample {
        self.0.sample(t)
    }

    fn clone_box(&self) -> Box<dyn DynPath> {
        Box::new(self.clone())
    }
}

/// One kind of path a scenario may name in `reference.kind`.
pub struct PathKind {
    /// The name in files.
    pub name: &'static str,
    /// One sentence on what it is.
    pub doc: &'static str,
    /// Its default parameters.
    pub defaults: fn() -> Box<dyn DynPath>,
}

fn defaults_of<P>() -> Box<dyn DynPath>
where
    P: PathParams + Clone + Default + Debug + Send + Sync,
{
    Box::new(Typed(P::default()))
}

/// Every registered path kind, in documentation order (one line each).
#[rustfmt::skip]
pub static PATHS: &[PathKind] = &[
    PathKind {
        name: "circle",
        doc: "SPEC §3's circle about the origin: x_d = R sin(ω t), y_d = R cos(ω t).",
        defaults: defaults_of::<Circle>,
    },
    PathKind {
        name: "line",
        doc: "A straight line at constant velocity: x_d = x0 + vx t, y_d = y0 + vy t.",
        defaults: defaults_of::<StraightLine>,
    },
    PathKind {
        name: "lemniscate",
        doc: "WORLD §5's figure eight of Gerono: x_d = x0 + A sin(ω t), y_d = y0 + A sin(ω t) cos(ω t).",
        defaults: defaults_of::<Lemniscate>,
    },
    PathKind {
        name: "waypoints",
        doc: "WORLD §5's route: the C² cubic spline through the waypoints by cumulative chord length s, traversed at s = U t (natural ends, holding the last point after the end; periodic when closed).",
        defaults: defaults_of::<Waypoints>,
    },
];

/// The path kind called `name`.
pub fn kind(name: &str) -> Option<&'static PathKind> {
    PATHS.iter().find(|k| k.name == name)
}

/// The rule text for an unknown kind: `must be "circle" or "line"`.
pub fn kind_rule() -> String {
    let names: Vec<String> = PATHS.iter().map(|k| format!("{:?}", k.name)).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("must be {} or {last}", rest.join(", ")),
        _ => format!("must be {}", names.join("")),
    }
}

/// The desired trajectory of a scenario: its kind and parameters.
pub struct PathConfig {
    kind: &'static PathKind,
    params: Box<dyn DynPath>,
}

impl PathConfig {
    /// The kind's defaults.
    pub fn new(kind: &'static PathKind) -> Self {
        Self {
            kind,
            params: (kind.defaults)(),
        }
    }

    /// The kind.
    pub fn kind(&self) -> &'static PathKind {
        self.kind
    }

    /// The parameters.
    pub fn params(&self) -> &dyn DynPath {
        &*self.params
    }

    /// The parameters, to change.
    pub fn params_mut(&mut self) -> &mut dyn DynPath {
        &mut *self.params
    }

    /// Every key of `kind`, documented.
    pub fn docs(kind: &'static PathKind) -> Vec<KeyDoc> {
        (kind.defaults)().docs()
    }
}

impl Clone for PathConfig {
    fn clone(&self) -> Self {
        Self {
            kind: self.kind,
            params: self.params.clone_box(),
        }
    }
}

impl Debug for PathConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PathConfig")
            .field("kind", &self.kind.name)
            .field("params", &self.params)
            .finish()
    }
}

impl Reference for PathConfig {
    fn sample(&self, t: f64) -> ReferenceSample {
        self.params.sample(t)
    }
}

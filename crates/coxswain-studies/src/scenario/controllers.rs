//! The controller registry: every scheme a scenario may name, one line each, and the
//! `[controller]` table's rules.
//!
//! A scheme is a controller family's parameter type with a preset: FT-ORDCL and FT-NN share
//! [`FtOrdclParams`] (FT-NN fixes `k_wu = k_wr = 0`), the PID baseline has its own. Adding a
//! controller to the CLI is one line in [`CONTROLLERS`]: its keys, channels and the figures
//! of its channels ([`ControllerParams::FIGURES`]) come with its parameter type.

use std::any::Any;
use std::fmt::Debug;

use coxswain::Violation;
use coxswain::actuator::ActuatorSpec;
use coxswain::control::anti_windup::AntiWindupParams;
use coxswain::control::heading_autopilot::HeadingAutopilotParams;
use coxswain::control::mpc::MpcParams;
use coxswain::control::open_loop::OpenLoopParams;
use coxswain::control::pid::PidParams;
use coxswain::control::{
    Channel, ChannelFigure, ControllerParams, FtOrdclParams, InvalidParams, Scheme,
};
use toml::Table;

pub use super::built::BuiltController;
pub(crate) use super::built::with_controller;

use super::erased::{DynKeys, KeyDoc, Typed};
use super::table_reader::Reader;

/// A controller's parameters behind a trait object.
pub trait DynController: DynKeys {
    /// Every rule broken for controller period `step`.
    fn violations(&self, step: f64) -> Vec<Violation>;
    /// The controller ([`BuiltController`]: FT-ORDCL by value).
    fn build(&self, step: f64) -> Result<BuiltController, InvalidParams>;
    /// Its diagnostic channels.
    fn channels(&self) -> &'static [Channel];
    /// Whether it estimates the lumped unknowns.
    fn estimates(&self) -> bool;
    /// A copy.
    fn clone_box(&self) -> Box<dyn DynController>;
}

impl<P: ControllerParams> DynController for Typed<P> {
    fn violations(&self, step: f64) -> Vec<Violation> {
        self.0.violations(step)
    }

    fn build(&self, step: f64) -> Result<BuiltController, InvalidParams> {
        Ok(BuiltController::of(self.0.build(step)?))
    }

    fn channels(&self) -> &'static [Channel] {
        self.0.channels()
    }

    fn estimates(&self) -> bool {
        P::ESTIMATES_UNKNOWNS
    }

    fn clone_box(&self) -> Box<dyn DynController> {
        Box::new(self.clone())
    }
}

/// One scheme a scenario may name in `controller.scheme`.
pub struct ControllerKind {
    /// The name in files and on the command line.
    pub scheme: &'static str,
    /// The display label.
    pub label: &'static str,
    /// One sentence on what it is.
    pub doc: &'static str,
    /// Keys the scheme fixes (FT-NN: `k_wu`, `k_wr`): a table that names the scheme and sets
    /// one of them to another value is an error naming both keys.
    pub fixed: &'static [&'static str],
    /// The scheme's default parameters.
    pub defaults: fn() -> Box<dyn DynController>,
    /// The figures of its own channels the controller asks for
    /// ([`ControllerParams::FIGURES`]): the figures of a comparison draw them from this
    /// declaration for the runs that log the channels.
    pub figures: &'static [ChannelFigure],
}

impl Debug for ControllerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.scheme)
    }
}

fn defaults_of<P: ControllerParams>() -> Box<dyn DynController> {
    Box::new(Typed(P::default()))
}

/// Every registered scheme, in documentation order (one line each).
#[rustfmt::skip]
pub static CONTROLLERS: &[ControllerKind] = &[
    ControllerKind::of::<FtOrdclParams>("ft-ordcl", "FT-ORDCL", "Finite-time composite neural control from online recorded data (SPEC §5–9)."),
    ControllerKind { fixed: &["k_wu", "k_wr"], defaults: || Box::new(Typed(FtOrdclParams::reference(Scheme::FtNn))), ..ControllerKind::of::<FtOrdclParams>("ft-nn", "FT-NN", "The paper's baseline: FT-ORDCL without the recorded-data term (k_wu = k_wr = 0).",) },
    ControllerKind::of::<PidParams>("pid", "PID", "The virtual controls (13), (28) with PI velocity loops and anti-windup: what the network and observer buy.",),
    ControllerKind::of::<MpcParams>("mpc", "MPC", "Tracking MPC on the nominal model with input limits and rates, solved by clarabel (CONTROL §3).",),
    ControllerKind::of::<HeadingAutopilotParams>("heading-autopilot", "heading autopilot", "SIMotter's PID heading autopilot toward the path-following guidance's ψ_d, r_d (BOATS §5), with a constant surge force or a speed loop.",),
    ControllerKind::of::<OpenLoopParams>("open-loop", "open loop", "Piecewise-constant inputs from a schedule (WORLD §6), for manoeuvring tests; it ignores the measurement.",),
];

impl ControllerKind {
    /// The scheme `scheme` of the parameter type `P`, with `P::default()` as its defaults,
    /// no fixed keys and `P::FIGURES` as its figures: one line registers a controller.
    pub const fn of<P: ControllerParams>(
        scheme: &'static str,
        label: &'static str,
        doc: &'static str,
    ) -> Self {
        Self {
            scheme,
            label,
            doc,
            fixed: &[],
            defaults: defaults_of::<P>,
            figures: P::FIGURES,
        }
    }
}

/// The scheme called `name`.
pub fn kind(name: &str) -> Option<&'static ControllerKind> {
    CONTROLLERS.iter().find(|k| k.scheme == name)
}

/// The figures the registered controllers ask for, each once (schemes of one family share
/// theirs; a figure is known by its slug), in the order of [`CONTROLLERS`].
pub fn declared_figures() -> Vec<&'static ChannelFigure> {
    let mut out: Vec<&'static ChannelFigure> = Vec::new();
    for figure in CONTROLLERS.iter().flat_map(|k| k.figures) {
        if !out.iter().any(|f| f.slug == figure.slug) {
            out.push(figure);
        }
    }
    out
}

/// The rule text for an unknown scheme: `must be "A", "B" or "C"`, the registered schemes in
/// [`CONTROLLERS`]' order.
pub fn scheme_rule() -> String {
    let names: Vec<String> = CONTROLLERS
        .iter()
        .map(|k| format!("{:?}", k.scheme))
        .collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("must be {} or {last}", rest.join(", ")),
        _ => format!("must be {}", names.join("")),
    }
}

/// The controller of a scenario: its scheme, its parameters, and which keys a file set.
pub struct ControllerConfig {
    kind: &'static ControllerKind,
    params: Box<dyn DynController>,
    explicit: Vec<&'static str>,
}

impl Clone for ControllerConfig {
    fn clone(&self) -> Self {
        Self {
            kind: self.kind,
            params: self.params.clone_box(),
            explicit: self.explicit.clone(),
        }
    }
}

impl Debug for ControllerConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ControllerConfig")
            .field("scheme", &self.kind.scheme)
            .field("params", &self.params)
            .finish()
    }
}

/// The controller keys that default to the plant's `[vessel]` values: the nominal inertia.
pub const INHERITED: [&str; 2] = ["m11", "m33"];

/// The controller keys that, with `anti_windup = true`, default to the scenario's
/// `[actuator]` values (CONTROL §1): the limits the controller believes in. A key the file
/// sets is kept; without an `[actuator]` table nothing is filled.
pub const FROM_ACTUATOR: [&str; 5] = AntiWindupParams::LIMIT_KEYS;

impl ControllerConfig {
    /// The scheme's defaults, the nominal inertia `(m11, m33)` taken from the plant.
    pub fn new(kind: &'static ControllerKind, plant_inertia: [f64; 2]) -> Self {
        let mut c = Self {
            kind,
            params: (kind.defaults)(),
            explicit: Vec::new(),
        };
        c.inherit(plant_inertia);
        c
    }

    /// The scheme.
    pub fn kind(&self) -> &'static ControllerKind {
        self.kind
    }

    /// The parameters.
    pub fn params(&self) -> &dyn DynController {
        &*self.params
    }

    /// The parameters as their own type, if they are of type `P`.
    pub fn params_as<P: Any>(&self) -> Option<&P> {
        self.params.as_any().downcast_ref()
    }

    /// Sets the number `key` (as a file would); false when there is no such number key.
    pub fn set_number(&mut self, key: &str, value: f64) -> bool {
        let known = self.params.set_number(key, value);
        if known && let Some(k) = self.params.names().into_iter().find(|k| *k == key) {
            self.explicit.push(k);
        }
        known
    }

    /// Makes the nominal inertia follow the plant's, for every inherited key no file set.
    pub fn inherit(&mut self, plant_inertia: [f64; 2]) {
        for (key, value) in INHERITED.into_iter().zip(plant_inertia) {
            if !self.explicit.contains(&key) {
                self.params.set_number(key, value);
            }
        }
    }

    /// With `anti_windup = true`, sets every limit key of [`FROM_ACTUATOR`] that no file set
    /// to the value of the same key of `actuator` (the one place the controller's limits
    /// come from the actuator's). Nothing changes with anti-windup off, without an actuator,
    /// or for a controller without the keys.
    pub fn take_actuator_limits(&mut self, actuator: Option<&ActuatorSpec>) {
        let (Some(a), Some(true)) = (actuator, self.params.flag("anti_windup")) else {
            return;
        };
        let values = [a.tau_u_min, a.tau_u_max, a.tau_r_max, a.rate_u, a.rate_r];
        for (key, value) in FROM_ACTUATOR.into_iter().zip(values) {
            if !self.explicit.contains(&key) {
                self.params.set_number(key, value);
            }
        }
    }

    /// Sets each `(key, value)` the controller has and no file set, when `value` is finite:
    /// the world-following keys ([`Scenario::world_defaults`](super::model::Scenario::world_defaults)).
    pub fn follow(&mut self, values: &[(&'static str, f64)]) {
        for &(key, value) in values {
            if value.is_finite() && !self.explicit.contains(&key) {
                self.params.set_number(key, value);
            }
        }
    }

    /// Whether the file set the inherited key `key` itself.
    pub fn is_explicit(&self, key: &str) -> bool {
        self.explicit.contains(&key)
    }

    /// Switches to scheme `kind`: within a family the parameters are kept and the scheme's
    /// fixed keys take its values; across families the new scheme starts from its defaults.
    pub fn switch(&mut self, kind: &'static ControllerKind, plant_inertia: [f64; 2]) {
        let fresh = (kind.defaults)();
        if fresh.as_any().type_id() == self.params.as_any().type_id() {
            for key in kind.fixed {
                if let Some(v) = fresh.number(key) {
                    self.params.set_number(key, v);
                }
            }
        } else {
            self.params = fresh;
            self.explicit.clear();
            self.inherit(plant_inertia);
        }
        self.kind = kind;
    }

    /// Applies one `[controller]` table (of a file, a sweep variant, a controller file):
    /// `scheme` first, then the family's keys; `z0` and anything unknown stay in `t`. A key
    /// the table's scheme fixes, set here to another value, is a problem naming both keys.
    pub fn apply_layer(
        &mut self,
        r: &mut Reader,
        t: &mut Table,
        prefix: &str,
        plant_inertia: [f64; 2],
    ) {
        let named = r.string(t, prefix, "scheme");
        if let Some(name) = &named {
            match kind(name) {
                Some(k) => self.switch(k, plant_inertia),
                None => r.problem(
                    super::table_reader::join(prefix, "scheme"),
                    format!("{name:?}"),
                    scheme_rule(),
                ),
            }
        }
        let set = self.params.apply(r, t, prefix);
        for key in &set {
            if !self.explicit.contains(key) {
                self.explicit.push(key);
            }
        }
        if named.is_some() {
            let fresh = (self.kind.defaults)();
            for key in self.kind.fixed {
                let (want, got) = (fresh.number(key), self.params.number(key));
                if set.contains(key) && want.is_some() && want != got {
                    r.problem(
                        super::table_reader::join(prefix, key),
                        got.unwrap_or(f64::NAN).to_string(),
                        format!(
                            "must be {} with {} = {:?} (the scheme fixes it); remove it, or choose another scheme",
                            want.unwrap_or(f64::NAN),
                            super::table_reader::join(prefix, "scheme"),
                            self.kind.scheme,
                        ),
                    );
                    if let Some(v) = want {
                        self.params.set_number(key, v);
                    }
                }
            }
        }
    }

    /// The documentation of every key of the scheme.
    pub fn docs(kind: &'static ControllerKind) -> Vec<KeyDoc> {
        (kind.defaults)().docs()
    }
}

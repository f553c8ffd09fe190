//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod independent;

use std::ops::ControlFlow;

use coxswain::actuator::{ActuatorSpec, ThrusterKind, ThrusterSpec};
use coxswain::control::anti_windup::AntiWindupParams;
use coxswain::control::{ControlOutput, Controller};
use coxswain::environment::{PaperCase, SinusoidalEnvironment};
use coxswain::guidance::TrackingError;
use coxswain::log::LogSchema;
use coxswain::reference::ReferenceSample;
use coxswain::sim::{Plant, StepObserver, StepRecord};
use coxswain::vessel::{Vessel, VesselParams, VesselState};

/// Anti-windup on, the controller believing in the limits and rates of `spec`.
pub fn anti_windup_on(spec: &ActuatorSpec) -> AntiWindupParams {
    AntiWindupParams {
        enabled: true,
        tau_u_min: spec.tau_u_min,
        tau_u_max: spec.tau_u_max,
        tau_r_max: spec.tau_r_max,
        rate_u: spec.rate_u,
        rate_r: spec.rate_r,
        ..AntiWindupParams::OFF
    }
}

/// The supply vessel in one of the paper's cases.
pub fn supply_plant(case: PaperCase) -> Plant<SinusoidalEnvironment> {
    let vessel = Vessel::supply();
    Plant::new(vessel, SinusoidalEnvironment::paper(case, vessel.spec()))
}

/// The index of FT-ORDCL's diagnostic channel `name` in [`coxswain::control::ftordcl::CHANNELS`]
/// (the order `Controller::step` writes them in; panics when there is none).
pub fn ftordcl_channel(name: &str) -> usize {
    coxswain::control::ftordcl::CHANNELS
        .iter()
        .position(|c| c.name == name)
        .unwrap_or_else(|| panic!("FT-ORDCL has no channel {name:?}"))
}

/// An observer that keeps every step's log row (`schema.values(record)`).
#[derive(Debug, Clone)]
pub struct Rows {
    /// The columns of the rows.
    pub schema: LogSchema,
    /// One row per observed step, in column order.
    pub rows: Vec<Vec<f64>>,
}

impl Rows {
    /// No rows yet, with the log schema of `controller`.
    pub fn for_controller<C: Controller + ?Sized>(controller: &C) -> Self {
        Self {
            schema: LogSchema::for_controller(controller),
            rows: Vec::new(),
        }
    }

    /// The index of the column called `name` (panics when there is none).
    pub fn col(&self, name: &str) -> usize {
        self.schema
            .index(name)
            .unwrap_or_else(|| panic!("no column {name:?} in {:?}", self.names()))
    }

    /// The column names, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.schema.names().collect()
    }
}

impl StepObserver for Rows {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.rows.push(self.schema.values(record).collect());
        ControlFlow::Continue(())
    }
}

/// A [`StepRecord`] with its diagnostics owned, to keep after the step.
#[derive(Debug, Clone, PartialEq)]
pub struct KeptRecord {
    /// Step index `k`.
    pub k: usize,
    /// Time `t_k` (s).
    pub t: f64,
    /// The true state at `t_k`.
    pub state: VesselState,
    /// The reference at `t_k`.
    pub reference: ReferenceSample,
    /// The tracking task's errors at `t_k`.
    pub tracking: TrackingError,
    /// The controller's output at `t_k`.
    pub output: ControlOutput,
    /// The true lumped unknowns at `t_k`.
    pub lumped: [f64; 2],
    /// The controller's diagnostics, in the order of its channels.
    pub diagnostics: Vec<f64>,
}

/// An observer that keeps every step record, with the controller's channel names.
#[derive(Debug, Clone)]
pub struct Keep {
    /// The names of the controller's diagnostic channels, in order.
    pub channels: Vec<&'static str>,
    /// The records, in order.
    pub records: Vec<KeptRecord>,
}

impl Keep {
    /// No records yet, for `controller`'s channels.
    pub fn for_controller<C: Controller + ?Sized>(controller: &C) -> Self {
        Self {
            channels: controller.channels().iter().map(|c| c.name).collect(),
            records: Vec::new(),
        }
    }

    /// The index of the diagnostic channel called `name` (panics when there is none).
    pub fn channel(&self, name: &str) -> usize {
        self.channels
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no channel {name:?} in {:?}", self.channels))
    }
}

impl StepObserver for Keep {
    fn observe(&mut self, r: &StepRecord<'_>) -> ControlFlow<()> {
        assert_eq!(r.diagnostics.len(), self.channels.len());
        self.records.push(KeptRecord {
            k: r.k,
            t: r.t,
            state: r.state,
            reference: r.reference,
            tracking: r.tracking,
            output: r.output,
            lumped: r.lumped,
            diagnostics: r.diagnostics.to_vec(),
        });
        ControlFlow::Continue(())
    }
}

/// The Otter's propeller (BOATS §2) named `name` at `l_y` (m, starboard positive).
pub fn otter_propeller(name: &'static str, l_y: f64) -> ThrusterSpec {
    ThrusterSpec {
        name,
        kind: ThrusterKind::Propeller,
        l_x: 0.0,
        l_y,
        k_pos: 0.01108,
        k_neg: 0.006445,
        n_min: -101.73666550381692,
        n_max: 103.93086427398005,
        time_constant: 0.1,
    }
}

/// The Otter's inertia (vessels/otter.toml) on a diagonal hull: the test vessel of the path
/// following tests.
pub fn otter_inertia() -> VesselParams {
    VesselParams {
        m11: 85.2815210095764,
        m22: 162.5,
        m33: 40.044921875,
        d11: 77.55443234836703,
        d22: 162.5,
        d33: 40.044921875,
    }
}

//! Theorem 1's certificate of a scenario's run (SPEC §13), and the run without the finite-time
//! terms: what `reproduce` and `compare --certificate` report.
//!
//! The certificate needs the ideal weights `W*`, which no run knows: the weights at the run's
//! end stand for them. So the scenario runs twice, bit for bit the same run: the first gives
//! `Ŵ(T)` (or the caller gives them, from the run it has made already), the second evaluates
//! the Lyapunov function (43) at every step against them ([`LyapunovMonitor`]) and measures
//! the bounds of the certificate. The runs are the scenario's own; neither writes anything.

use std::ops::ControlFlow;

use anyhow::Context;
use coxswain::control::FtOrdcl;
use coxswain::control::certificate::{Certificate, LyapunovMonitor, StepValues, certificate};
use coxswain::control::ftordcl::FtOrdclParams;
use coxswain::sim::{Discard, StepObserver, StepRecord};

use crate::assemble;
use crate::runner::{RunOutcome, execute_with};
use crate::scenario::CheckedScenario;

/// `V(t)` is kept every this many steps (0.1 s at the reference step).
pub const V_EVERY: usize = 10;

/// A run's certificate and its Lyapunov function.
#[derive(Debug, Clone)]
pub struct CertificateRun {
    /// The constants, premises and bound.
    pub certificate: Certificate,
    /// The times of the kept samples of `V` (s).
    pub t: Vec<f64>,
    /// `V(t)` (43).
    pub v: Vec<f64>,
    /// Its tracking part `½(z_e² + θ_e² + m11 u_e² + m33 r_e²)`.
    pub v_tracking: Vec<f64>,
    /// The fault that ended the run early, if any (the certificate then covers its steps).
    pub error: Option<String>,
}

/// The FT-ORDCL parameters of `scenario`'s controller, `None` for a controller without
/// Theorem 1 (any other scheme).
pub fn ftordcl_params(scenario: &CheckedScenario) -> Option<&FtOrdclParams> {
    scenario.controller.params_as::<FtOrdclParams>()
}

/// Theorem 1's certificate of `scenario`'s run; `None` when its controller is not FT-ORDCL or
/// FT-NN. `final_weights`: `[Ŵ_u, Ŵ_r]` at the end of the same run, made already (`None`: it
/// is made here first).
pub fn certify(
    scenario: &CheckedScenario,
    final_weights: Option<&[Vec<f64>; 2]>,
) -> anyhow::Result<Option<CertificateRun>> {
    let Some(params) = ftordcl_params(scenario) else {
        return Ok(None);
    };
    let step = scenario.sim_config().step;
    let controller = FtOrdcl::from_params(params.clone(), step).context("the certificate's run")?;
    // The first run: the weights at its end stand for W*.
    let [w_star_u, w_star_r] = match final_weights {
        Some(w) => w.clone(),
        None => {
            let mut first = assemble::simulation(scenario, &scenario.reference, controller.clone())
                .context("the certificate's run")?;
            let _ = first.run(Discard);
            let c = first.controller();
            [c.weights_u().collect(), c.weights_r().collect()]
        }
    };
    let mut monitor = LyapunovMonitor::new(&controller, &w_star_u, &w_star_r);
    let mut sim = assemble::simulation(scenario, &scenario.reference, controller)
        .context("the certificate's run")?;
    let capacity = scenario.sim_config().steps / V_EVERY + 1;
    let (mut t, mut v, mut v_tracking) = (
        Vec::with_capacity(capacity),
        Vec::with_capacity(capacity),
        Vec::with_capacity(capacity),
    );
    let mut error = None;
    while !sim.is_finished() && !crate::stop::stop_requested() {
        monitor.start(sim.controller());
        let (k, time, values) = match sim.step() {
            Ok(r) => (r.k, r.t, step_values(&r)),
            Err(e) => {
                error = Some(e.to_string());
                break;
            }
        };
        let value = monitor.finish(sim.controller(), &values);
        if k.is_multiple_of(V_EVERY) {
            t.push(time);
            v.push(value.total());
            v_tracking.push(value.tracking);
        }
    }
    Ok(Some(CertificateRun {
        certificate: certificate(params, &monitor.bounds()),
        t,
        v,
        v_tracking,
        error,
    }))
}

fn step_values(r: &StepRecord<'_>) -> StepValues {
    StepValues {
        z_e: r.tracking.z_e,
        theta_e: r.tracking.theta_e,
        // FT-ORDCL's first two channels are u_e and r_e (VIRTUAL_CONTROL_CHANNELS).
        u_e: r.diagnostics.first().copied().unwrap_or(0.0),
        r_e: r.diagnostics.get(1).copied().unwrap_or(0.0),
        lumped: r.lumped,
        estimate: r.output.estimate.unwrap_or([0.0; 2]),
    }
}

/// The tracking errors of a run, every step.
#[derive(Debug, Clone, Default)]
pub struct Errors {
    /// Time (s).
    pub t: Vec<f64>,
    /// `z_e` (m).
    pub z_e: Vec<f64>,
    /// `θ_e` (rad).
    pub theta_e: Vec<f64>,
}

impl StepObserver for Errors {
    fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
        self.t.push(record.t);
        self.z_e.push(record.tracking.z_e);
        self.theta_e.push(record.tracking.theta_e);
        if crate::stop::stop_requested() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// `params` with the finite-time terms off: `k_z1 = k_θ1 = k_u1 = k_r1 = 0`.
pub fn without_finite_time(params: &FtOrdclParams) -> FtOrdclParams {
    let mut p = params.clone();
    p.guidance.k_z1 = 0.0;
    p.guidance.k_theta1 = 0.0;
    p.k_u1 = 0.0;
    p.k_r1 = 0.0;
    p
}

/// `scenario`'s run with its FT-ORDCL controller's finite-time terms off
/// ([`without_finite_time`]): its outcome and its errors; `None` for another controller.
pub fn ablation(scenario: &CheckedScenario) -> anyhow::Result<Option<(RunOutcome, Errors)>> {
    let Some(params) = ftordcl_params(scenario) else {
        return Ok(None);
    };
    let mut controller =
        FtOrdcl::from_params(without_finite_time(params), scenario.sim_config().step)
            .context("the run without the finite-time terms")?;
    let mut errors = Errors::default();
    let outcome = execute_with(scenario, &mut controller, &mut errors)
        .context("the run without the finite-time terms")?;
    Ok(Some((outcome, errors)))
}

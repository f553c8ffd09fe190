//! The auxiliary anti-windup system of CONTROL §1 in closed loop: with no limit reached it
//! changes no bit of any logged value (ξ ≡ 0); with the limits of `case1-saturated` reached,
//! ξ ≠ 0 and FT-ORDCL stays bounded for the whole 300 s where without it the command diverges.

mod common;

use common::{Rows, anti_windup_on, supply_plant};
use coxswain::actuator::ActuatorSpec;
use coxswain::control::anti_windup::AntiWindupParams;
use coxswain::control::pid::PidParams;
use coxswain::control::{Controller, ControllerParams};
use coxswain::log::{LogSchema, WorldColumns};
use coxswain::prelude::*;
use coxswain::sim::{SimError, Simulation, StepObserver};

const STEP: f64 = 0.01;

/// The saturation of `scenarios/case1-saturated.toml`: ±1.5e5 N, ±3e6 N·m (about half and two
/// thirds of FT-ORDCL's unsaturated peaks 2.80e5 N and 4.70e6 N·m).
fn saturated() -> ActuatorSpec {
    ActuatorSpec {
        tau_u_min: -1.5e5,
        tau_u_max: 1.5e5,
        tau_r_max: 3.0e6,
        ..ActuatorSpec::default()
    }
}

/// Every row of a Case-1 run of `controller` for `duration` s (with the actuator `actuator`
/// when given), and how it ended.
fn run<C: Controller>(
    controller: C,
    actuator: Option<ActuatorSpec>,
    duration: f64,
) -> (Rows, Result<(), SimError>) {
    let mut sim = Simulation::new(
        supply_plant(PaperCase::Case1),
        Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, STEP),
    );
    if let Some(a) = actuator {
        sim = sim.with_actuator(a.check(STEP).unwrap());
    }
    let world = WorldColumns {
        actuator: actuator.is_some(),
        sensor: false,
        ..WorldColumns::default()
    };
    let mut rows = Rows {
        schema: LogSchema::with_world(sim.controller().channels(), true, world),
        rows: Vec::new(),
    };
    while !sim.is_finished() {
        match sim.step() {
            Ok(record) => {
                let _ = rows.observe(&record);
            }
            Err(e) => return (rows, Err(e)),
        }
    }
    (rows, Ok(()))
}

/// Limits the closed loop never reaches: 10⁹ N and 10¹⁰ N·m, above FT-ORDCL's and the PID's
/// peaks (2.8·10⁵ N, 1.29·10⁷ N·m) by more than 700 ×; a rate limit of 10¹² N/s likewise.
fn unreachable_limits() -> AntiWindupParams {
    anti_windup_on(&ActuatorSpec {
        tau_u_min: -1e9,
        tau_u_max: 1e9,
        tau_r_max: 1e10,
        rate_u: 1e12,
        rate_r: 1e13,
        ..ActuatorSpec::default()
    })
}

/// Runs `off` and `on` (the same parameters with anti-windup on) and compares every logged
/// value bit for bit; the added `xi_u`, `xi_r` are exactly 0 throughout.
fn assert_bit_identical<P: ControllerParams>(off: P, on: P) {
    assert_eq!(off.channels().len() + 2, on.channels().len());
    let (a, end_a) = run(off.build(STEP).unwrap(), None, 100.0);
    let (b, end_b) = run(on.build(STEP).unwrap(), None, 100.0);
    end_a.unwrap();
    end_b.unwrap();
    assert_eq!(a.rows.len(), 10_001);
    assert_eq!(a.rows.len(), b.rows.len());
    assert_eq!(b.names()[..a.names().len()], a.names()[..]);
    for name in a.names() {
        let (i, j) = (a.col(name), b.col(name));
        for (k, (ra, rb)) in a.rows.iter().zip(&b.rows).enumerate() {
            assert_eq!(ra[i].to_bits(), rb[j].to_bits(), "column {name}, k = {k}");
        }
    }
    for name in ["xi_u", "xi_r"] {
        let j = b.col(name);
        assert!(b.rows.iter().all(|r| r[j].to_bits() == 0), "{name}");
    }
}

#[test]
fn with_no_limit_reached_anti_windup_changes_no_bit() {
    for scheme in Scheme::ALL {
        let off = FtOrdclParams::reference(scheme);
        let on = FtOrdclParams {
            anti_windup: unreachable_limits(),
            ..off.clone()
        };
        assert_bit_identical(off, on);
    }
    let off = PidParams::default();
    let on = PidParams {
        anti_windup: unreachable_limits(),
        ..off
    };
    assert_bit_identical(off, on);
}

/// `case1-saturated`: without anti-windup FT-ORDCL's command passes the divergence bound
/// (10⁹ N) at t = 32.45 s; with it (the limits it believes in = the actuator's) the run
/// completes 300 s with the command within 10 × the limits, ξ_u and ξ_r nonzero while the
/// actuator saturates, and the tracking settled (steady |z_e| below the paper's 0.1 m band in
/// the last 100 s).
#[test]
fn with_the_limits_reached_ftordcl_stays_bounded_where_it_diverged() {
    let off = FtOrdclParams::reference(Scheme::FtOrdcl);
    let (rows, end) = run(
        FtOrdcl::from_params(off.clone(), STEP).unwrap(),
        Some(saturated()),
        300.0,
    );
    let err = end.expect_err("diverges without anti-windup");
    assert!((err.time() - 32.45).abs() < 1e-9, "{err}");
    assert!(rows.rows.len() < 3_300);

    let params = FtOrdclParams {
        anti_windup: anti_windup_on(&saturated()),
        ..off
    };
    let (rows, end) = run(
        FtOrdcl::from_params(params, STEP).unwrap(),
        Some(saturated()),
        300.0,
    );
    end.expect("completes with anti-windup");
    assert_eq!(rows.rows.len(), 30_001);
    let col = |name| rows.col(name);
    let (tau_u, tau_r, xi_u, xi_r, z_e) = (
        col("tau_u"),
        col("tau_r"),
        col("xi_u"),
        col("xi_r"),
        col("z_e"),
    );
    let max = |c: usize| rows.rows.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
    assert!(max(tau_u) < 1.5e6, "max |tau_u| = {}", max(tau_u));
    assert!(max(tau_r) < 3.0e7, "max |tau_r| = {}", max(tau_r));
    assert!(max(xi_u) > 0.0 && max(xi_r) > 0.0);
    let steady = rows.rows[20_000..]
        .iter()
        .map(|r| r[z_e].abs())
        .fold(0.0, f64::max);
    assert!(steady < 0.1, "steady max |z_e| = {steady}");
}

/// The PID with the surge limit of `case1-saturated` alone (±1.5·10⁵ N; with the yaw limit too
/// the PID turns about and diverges with or without anti-windup, through the heading loop:
/// docs/control.md), with anti-windup: it completes, ξ_u ≠ 0 (its surge command at the start,
/// 3.4·10⁵ N, is beyond 1.5·10⁵ N) and ξ_r = 0 (no yaw limit).
#[test]
fn the_pid_with_anti_windup_under_saturation_completes_with_nonzero_xi() {
    let surge_only = ActuatorSpec {
        tau_r_max: f64::INFINITY,
        ..saturated()
    };
    let params = PidParams {
        anti_windup: anti_windup_on(&surge_only),
        ..PidParams::default()
    };
    let (rows, end) = run(params.build(STEP).unwrap(), Some(surge_only), 100.0);
    end.expect("completes");
    let (xi_u, xi_r) = (rows.col("xi_u"), rows.col("xi_r"));
    assert!(rows.rows.iter().any(|r| r[xi_u] != 0.0));
    assert!(
        rows.rows
            .iter()
            .all(|r| r[xi_u].is_finite() && r[xi_r] == 0.0)
    );
}

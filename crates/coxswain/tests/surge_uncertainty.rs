//! SPEC §2's surge uncertainty f_u = +0.2·d11|u|u adds thrust: the supply vessel's net surge
//! drag d11·u·(1 − 0.2|u|) peaks at u = 2.5 m/s and vanishes at 5 m/s, so a constant thrust has
//! a stable equilibrium and an unstable one above it (docs/sweeps.md, "Results of the shipped sweeps"). These
//! tests hold the plant to that arithmetic.

use coxswain::environment::SinusoidalEnvironment;
use coxswain::sim::Plant;
use coxswain::vessel::{Vessel, VesselParams, VesselState};

/// The Case-1 plant with its uncertainty and without its disturbance.
fn plant() -> Plant<SinusoidalEnvironment> {
    let vessel = Vessel::supply();
    let env = SinusoidalEnvironment::case1(vessel.spec()).with_disturbance_scale([0.0; 3]);
    Plant::new(vessel, env)
}

/// The surge speed after `seconds` of thrust `tau_u` from surge speed `u0` (straight ahead:
/// no sway, no yaw, so the surge equation is m11 u̇ = −d11 u + 0.2 d11 |u| u + τ_u alone).
fn surge_after(tau_u: f64, u0: f64, seconds: f64) -> f64 {
    let plant = plant();
    let h = 0.01;
    let mut s = VesselState {
        u: u0,
        ..VesselState::default()
    };
    for k in 0..(seconds / h) as usize {
        s = plant.rk4_step(k as f64 * h, &s, [tau_u, 0.0], h);
        if !s.u.is_finite() || s.u > 1e3 {
            break;
        }
    }
    s.u
}

/// The roots of 0.2 u² − u + T/d11 = 0: where the net drag d11 u (1 − 0.2 u) equals T.
fn equilibria(tau_u: f64) -> (f64, f64) {
    let d11 = VesselParams::SUPPLY_VESSEL.d11;
    let c = tau_u / d11;
    let disc = (1.0 - 0.8 * c).sqrt();
    ((1.0 - disc) / 0.4, (1.0 + disc) / 0.4)
}

#[test]
fn ten_kilonewtons_settle_at_the_stable_equilibrium_from_rest() {
    let (stable, unstable) = equilibria(1e4);
    // 0.519 and 4.481 m/s for d11 = 2.15e4 kg/s.
    assert!((stable - 0.519).abs() < 1e-3 && (unstable - 4.481).abs() < 1e-3);
    // The time constant near the stable point is m11 / (d11 (1 − 0.4 u)) ≈ 7 s: after 200 s
    // the speed is the equilibrium to well below 1e-6 m/s.
    let u = surge_after(1e4, 0.0, 200.0);
    assert!((u - stable).abs() < 1e-6, "u = {u}, equilibrium {stable}");
}

#[test]
fn ten_kilonewtons_run_away_from_above_the_unstable_equilibrium() {
    let (_, unstable) = equilibria(1e4);
    // Just below the unstable point the speed falls back to the stable one; just above, it
    // grows without bound (net drag negative and growing like 0.2 d11 u²).
    let below = surge_after(1e4, unstable - 0.05, 300.0);
    let above = surge_after(1e4, unstable + 0.05, 300.0);
    assert!(below < 1.0, "from {} m/s: u = {below}", unstable - 0.05);
    assert!(above > 100.0, "from {} m/s: u = {above}", unstable + 0.05);
}

#[test]
fn a_thrust_above_the_drag_peak_has_no_equilibrium() {
    let d11 = VesselParams::SUPPLY_VESSEL.d11;
    // The net drag's peak: 1.25 d11 = 26.9 kN at 2.5 m/s.
    assert!((1.25 * d11 - 26_875.0).abs() < 1e-9);
    let u = surge_after(1.1 * 1.25 * d11, 0.0, 600.0);
    assert!(u > 100.0, "u = {u}");
}

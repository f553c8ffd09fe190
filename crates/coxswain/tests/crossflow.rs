//! Why the robustness studies run on the supply vessel with its hull's cross-flow drag
//! (BOATS §1.2) instead of SPEC §2's uncertain dynamics: with the paper's `f_v = 0.2 d22 |v| v`
//! the net sway damping `d22 v (1 − 0.2 |v|)` changes sign at 5 m/s and sway from 6 m/s
//! escapes in finite time; with `f` off and the cross-flow drag on, the same sway decays. Both
//! are held to the closed forms of their sway equations.

use coxswain::current::Current;
use coxswain::environment::SinusoidalEnvironment;
use coxswain::sim::Plant;
use coxswain::vessel::{
    CrossFlowSpec, DragCoefficient, Vessel, VesselParams, VesselSpec, VesselState,
};

/// The supply vessel's hull (vessels/supply.toml's `[hull]`) with Hoerner's C_d.
fn hull() -> CrossFlowSpec {
    CrossFlowSpec::new(32.0, 7.0, 1.1, DragCoefficient::Hoerner)
}

/// Pure sway at 6 m/s: no surge, no yaw, at the origin.
fn sway(v: f64) -> VesselState {
    VesselState {
        v,
        ..VesselState::default()
    }
}

/// `a = d22 / m22` (1/s), the linear sway decay rate of the supply vessel.
fn sway_rate() -> f64 {
    let p = VesselParams::SUPPLY_VESSEL;
    p.d22 / p.m22
}

#[test]
fn with_the_papers_f_sway_from_6_m_s_escapes_as_its_closed_form_says() {
    // m22 v̇ = −d22 v + 0.2 d22 |v| v (u = r = 0 stay 0: f_u, f_r and every disturbance vanish
    // there, the latter scaled to zero). For v > 5, with w = 1/v: ẇ = a (w − 0.2), so
    // v(t) = 1 / (0.2 − (0.2 − 1/v0) e^{a t}), which is infinite at t* = ln(1 / (1 − 5/v0)) / a,
    // ln 6 / a = 2.168 s from v0 = 6 m/s.
    let vessel = Vessel::supply();
    let env = SinusoidalEnvironment::case1(vessel.spec()).with_disturbance_scale([0.0; 3]);
    let plant = Plant::new(vessel, env);
    let a = sway_rate();
    let (v0, h): (f64, f64) = (6.0, 1e-3);
    let escape = (1.0f64 / (1.0 - 5.0 / v0)).ln() / a;
    let closed = |t: f64| 1.0 / (0.2 - (0.2 - 1.0 / v0) * (a * t).exp());
    let mut s = sway(v0);
    let mut k = 0;
    while s.v < 100.0 {
        assert!(k < 10_000, "no escape within 10 s: v = {}", s.v);
        s = plant.rk4_step(k as f64 * h, &s, [0.0, 0.0], h);
        k += 1;
        let t = k as f64 * h;
        let want = closed(t);
        // RK4's local error at h = 1 ms is far below 1e-6 while v̇/v stays below 40 /s.
        assert!(
            (s.v - want).abs() <= 1e-6 * want,
            "t = {t}: v = {} vs {want}",
            s.v
        );
        assert_eq!((s.u, s.r), (0.0, 0.0));
    }
    // v = 100 m/s is reached at ln(30 (0.2 − 1/100)) / a = 2.106 s, before the escape time.
    let t100 = (30.0f64 * (0.2 - 0.01)).ln() / a;
    let t = k as f64 * h;
    assert!((t - t100).abs() <= h, "v = 100 m/s at {t} s, not {t100} s");
    assert!(t < escape && escape < 2.2, "t* = {escape}");
}

#[test]
fn with_f_off_and_crossflow_on_sway_from_6_m_s_decays_faster_than_linear_damping() {
    // m22 v̇ = −d22 v − c |v| v with c = ½ ρ T C_d (21 L/20) (every strip sees v when r = 0).
    // For v > 0, with w = 1/v, b = c/m22: ẇ = a w + b, so
    // v(t) = 1 / ((1/v0 + b/a) e^{a t} − b/a) < v0 e^{−a t}, the linear damping's decay.
    let spec = VesselSpec::supply().with_crossflow(hull());
    let vessel = spec.check().unwrap();
    let c_d = vessel.crossflow().unwrap().drag_coefficient();
    let plant = Plant::new(vessel, SinusoidalEnvironment::NONE);
    let a = sway_rate();
    let b = 0.5 * 1025.0 * 1.1 * c_d * 1.05 * 32.0 / VesselParams::SUPPLY_VESSEL.m22;
    let (v0, h) = (6.0, 0.01);
    let closed = |t: f64| 1.0 / ((1.0 / v0 + b / a) * (a * t).exp() - b / a);
    let mut s = sway(v0);
    let mut previous = v0;
    for k in 1..=3000 {
        s = plant.rk4_step((k - 1) as f64 * h, &s, [0.0, 0.0], h);
        let t = k as f64 * h;
        let want = closed(t);
        assert!(
            (s.v - want).abs() <= 1e-7 * want,
            "t = {t}: v = {} vs {want}",
            s.v
        );
        assert!(s.v < previous && s.v > 0.0, "t = {t}: v = {}", s.v);
        assert!(s.v < v0 * (-a * t).exp(), "t = {t}");
        // The yaw moment of straight sway cancels over the symmetric stations: r stays at
        // rounding level.
        assert!(s.r.abs() < 1e-12, "t = {t}: r = {:e}", s.r);
        previous = s.v;
    }
    // After 30 s: below 1 % of its start, and the linear decay's v0 e^{−30 a} divided by
    // 1 + (b v0 / a)(1 − e^{−30 a}) ≈ 1.45 (b v0 / a = 0.45).
    assert!(s.v < 0.01 * v0, "v(30) = {}", s.v);
}

#[test]
fn a_vessel_drifting_with_the_current_feels_no_crossflow() {
    // The drag acts on the velocity through the water ν_r = ν − ν_c: a hull moving with a
    // cross current has ν_r = 0 and no acceleration; the same velocity in still water is
    // braked.
    let vessel = VesselSpec::supply().with_crossflow(hull()).check().unwrap();
    let current = Current::new(1.5, std::f64::consts::FRAC_PI_2);
    let [u_c, v_c] = current.velocity();
    let s = VesselState {
        u: u_c,
        v: v_c,
        ..VesselState::default()
    };
    let drifting = Plant::new(vessel, SinusoidalEnvironment::NONE).with_current(current);
    let d = drifting.derivative(0.0, &s, [0.0, 0.0]);
    assert_eq!([d[3], d[4], d[5]], [0.0; 3]);
    let still = Plant::new(vessel, SinusoidalEnvironment::NONE);
    let d = still.derivative(0.0, &s, [0.0, 0.0]);
    assert!(d[4] < 0.0, "v̇ = {}", d[4]);
}

//! Thrusters and thrust allocation (BOATS §2, §3): the QP against an exact active-set
//! enumeration, the Otter's propellers under both allocators, the shaft dynamics in a run, and
//! every anti-windup fed what the plant received.

mod common;

use common::otter_propeller;
use coxswain::actuator::allocation::ThrustQp;
use coxswain::actuator::{
    AllocationKind, AllocationSpec, ThrusterKind, ThrusterSet, ThrusterSpec, Thrusters,
};
use coxswain::control::{Channel, ControlError, ControlInput, ControlOutput, Controller};
use coxswain::environment::SinusoidalEnvironment;
use coxswain::reference::Circle;
use coxswain::sim::{Plant, ShaftSpeedError, SimConfig, SimError, Simulation};
use coxswain::vessel::{Vessel, VesselState};
use proptest::prelude::*;

/// The Otter's two propellers, left at l_y = −0.395 m and right at +0.395 m.
fn otter(allocation: AllocationSpec, step: f64) -> Thrusters {
    ThrusterSet {
        thrusters: vec![
            otter_propeller("left", -0.395),
            otter_propeller("right", 0.395),
        ],
        allocation,
    }
    .check(step)
    .expect("the Otter's propellers are valid")
}

/// Steps the thrusters with a constant command until the shafts settle (z = h/T_n = 1 here,
/// so two periods suffice: one to command, one to hold), returning what they produce.
fn settled(thrusters: &mut Thrusters, tau_c: [f64; 2]) -> [f64; 3] {
    for _ in 0..4 {
        thrusters.step(tau_c);
    }
    thrusters.step(tau_c)
}

/// BOATS §3: the pseudo-inverse asks f = B⁺ τ_c. For τ_c = (300 N, 20 N·m) and arms ∓0.395 m,
/// f_left = 300/2 + 20/(2 · 0.395) = 175.3 N and f_right = 124.7 N, both beyond the 119.68 N a
/// propeller gives ahead: both clip to n_max, the thrusters push 2 · 119.68 = 239.4 N and no yaw
/// at all, the τ_X : τ_N ratio gone from 15 to infinity. The QP, weighting yaw 100 to 1 over
/// surge, keeps τ_N near 20 N·m: with f_left at its bound F = 119.68 N and a = 0.395 m, the
/// optimum's condition on f_right, (τ_X − 300) − 10⁴ a (τ_N − 20) + ε f_right = 0 with
/// τ_X = F + f_right and τ_N = a (F − f_right), gives f_right = 69.1 N, τ_X = 188.8 N and
/// τ_N = 20 − 0.028 N·m: a 0.14 % yaw error against the pseudo-inverse's 100 %.
#[test]
fn under_saturation_the_pseudo_inverse_loses_the_yaw_and_the_qp_keeps_it() {
    let f_max = 0.01108 * 103.93086427398005_f64.powi(2);
    let tau_c = [300.0, 20.0];
    let mut pinv = otter(AllocationSpec::PSEUDO_INVERSE, 0.1);
    let produced = settled(&mut pinv, tau_c);
    assert!((produced[0] - 2.0 * f_max).abs() < 1e-9, "{produced:?}");
    assert!(produced[2].abs() < 1e-12, "{produced:?}");
    assert!(pinv.record().samples.iter().all(|s| s.saturated));

    let mut qp = otter(AllocationSpec::QP, 0.1);
    let produced = settled(&mut qp, tau_c);
    let (a, w, eps) = (0.395, 1e4, 1e-6);
    let f_right = (300.0 - f_max + w * a * a * f_max - 20.0 * w * a) / (1.0 + w * a * a + eps);
    let (tau_x, tau_n) = (f_max + f_right, a * (f_max - f_right));
    assert!(
        (produced[0] - tau_x).abs() < 1e-9 * tau_x,
        "{produced:?} vs {tau_x}"
    );
    assert!(
        (produced[2] - tau_n).abs() < 1e-9 * tau_x,
        "{produced:?} vs {tau_n}"
    );
    assert!((tau_n - 20.0).abs() < 0.03);
    let s = &qp.record().samples;
    assert!(s[0].saturated && !s[1].saturated, "{s:?}");
}

/// Within the limits both allocators give the command: τ_c = (100 N, 5 N·m) asks
/// f = 50 ± 6.33 N, both ahead and within 119.68 N.
#[test]
fn within_the_limits_both_allocators_deliver_the_command() {
    for spec in [AllocationSpec::PSEUDO_INVERSE, AllocationSpec::QP] {
        let mut t = otter(spec, 0.1);
        let produced = settled(&mut t, [100.0, 5.0]);
        // The pseudo-inverse is exact to rounding; the QP to its tolerance and ε = 1e-6.
        let tol = if spec.kind == AllocationKind::Qp {
            1e-3
        } else {
            1e-12
        };
        assert!((produced[0] - 100.0).abs() < tol * 100.0, "{produced:?}");
        assert!((produced[2] - 5.0).abs() < tol * 100.0, "{produced:?}");
        assert_eq!(produced[1], 0.0);
    }
}

/// MSS's pseudo-inverse commands n = −√(|f| / k_pos) astern too, so a propeller asked for −25 N
/// gives k_neg / k_pos = 0.5817 of it, −14.54 N; the QP uses k_neg astern and gives −25 N.
#[test]
fn the_pseudo_inverse_scales_reverse_thrust_by_k_neg_over_k_pos() {
    let mut pinv = otter(AllocationSpec::PSEUDO_INVERSE, 0.1);
    let produced = settled(&mut pinv, [-50.0, 0.0]);
    assert!(
        (produced[0] + 50.0 * 0.006445 / 0.01108).abs() < 1e-12,
        "{produced:?}"
    );
    let mut qp = otter(AllocationSpec::QP, 0.1);
    let produced = settled(&mut qp, [-50.0, 0.0]);
    assert!((produced[0] + 50.0).abs() < 0.05, "{produced:?}");
}

/// The shaft of BOATS §2 with z = h / T_n = 0.5 (h = 0.05 s, T_n = 0.1 s): the speed held over
/// period k is n_c (1 − 0.5^k) from rest, and the thrust each period is that speed's.
#[test]
fn the_shaft_follows_its_command_by_h_over_t_n_each_period() {
    let mut t = otter(AllocationSpec::PSEUDO_INVERSE, 0.05);
    let tau_c = [100.0, 0.0];
    // f = 50 N per propeller: n_c = √(50 / k_pos).
    let n_c = (50.0_f64 / 0.01108).sqrt();
    for k in 0..6 {
        let applied = t.step(tau_c);
        let expected = n_c * (1.0 - 0.5_f64.powi(k));
        let s = t.record().samples[0];
        assert!(
            (s.n - expected).abs() < 1e-12 * n_c,
            "k = {k}: {} vs {expected}",
            s.n
        );
        assert!((s.n_c - n_c).abs() < 1e-12 * n_c);
        assert!((applied[0] - 2.0 * 0.01108 * expected * expected).abs() < 1e-9);
    }
}

/// An azimuth with the pseudo-inverse turns towards the commanded direction at its rate, held
/// within its sector: asked for astern thrust, the extended form gives the azimuth
/// (f_x, f_y) = (f < 0, 0), whose direction atan2(0, f) = π lies beyond its sector [−1, 1] rad;
/// from α = 0 at 0.5 rad/s it turns 0.05 rad per 0.1-s period and stops at 1 rad.
#[test]
fn an_azimuth_turns_at_its_rate_within_its_sector() {
    let azimuth = ThrusterSpec {
        name: "aft",
        kind: ThrusterKind::Azimuth {
            sector: [-1.0, 1.0],
            rate: 0.5,
            initial: 0.0,
        },
        l_x: -1.0,
        l_y: 0.0,
        ..otter_propeller("aft", 0.0)
    };
    let mut t = ThrusterSet {
        thrusters: vec![
            otter_propeller("left", -0.4),
            otter_propeller("right", 0.4),
            azimuth,
        ],
        allocation: AllocationSpec::PSEUDO_INVERSE,
    }
    .check(0.1)
    .unwrap();
    for k in 0..30 {
        t.step([-50.0, 0.0]);
        let alpha = t.record().samples[2].alpha;
        let expected = (0.05 * k as f64).min(1.0);
        assert!((alpha - expected).abs() < 1e-12, "k = {k}: {alpha}");
    }
}

/// The enumeration oracle: the minimum of `J(f) = fᵀ H f + 2 gᵀ f` over the box, by trying
/// every active set (each variable free, at its lower or at its upper bound), solving for the
/// free ones and keeping the best feasible point. Every candidate is feasible and the optimum's
/// own active set is among them, so the minimum is exact (to the rounding of a 2 × 2 solve).
fn oracle(h: [[f64; 2]; 2], g: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> [f64; 2] {
    let cost = |f: [f64; 2]| {
        let mut j = 0.0;
        for a in 0..2 {
            j += 2.0 * g[a] * f[a];
            for b in 0..2 {
                j += f[a] * h[a][b] * f[b];
            }
        }
        j
    };
    let mut best: Option<([f64; 2], f64)> = None;
    for set in 0..9 {
        let state = [set % 3, set / 3];
        let mut f = [0.0; 2];
        let free: Vec<usize> = (0..2).filter(|&i| state[i] == 0).collect();
        for i in 0..2 {
            f[i] = match state[i] {
                1 => lo[i],
                2 => hi[i],
                _ => 0.0,
            };
        }
        match free.as_slice() {
            [] => {}
            [i] => {
                let o = 1 - i;
                f[*i] = -(g[*i] + h[*i][o] * f[o]) / h[*i][*i];
            }
            _ => {
                let det = h[0][0] * h[1][1] - h[0][1] * h[1][0];
                f = [
                    -(h[1][1] * g[0] - h[0][1] * g[1]) / det,
                    -(-h[1][0] * g[0] + h[0][0] * g[1]) / det,
                ];
            }
        }
        let feasible = (0..2).all(|i| f[i] >= lo[i] - 1e-12 && f[i] <= hi[i] + 1e-12);
        if feasible && best.is_none_or(|(_, c)| cost(f) < c) {
            best = Some((f, cost(f)));
        }
    }
    best.expect("the box's corners are always feasible").0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Two propellers, two degrees of freedom (surge, yaw): clarabel's solution, polished on
    /// its active set, is the enumeration's to 1e-9 of the thrust scale (both then solve the
    /// same 2 × 2 or 1 × 1 system; rounding is some 1e-13 of it).
    #[test]
    fn the_qp_is_the_exact_active_set_solution(
        l_left in -2.0..-0.1_f64,
        l_right in 0.1..2.0_f64,
        f_max in 10.0..200.0_f64,
        f_min in -150.0..-5.0_f64,
        tau_x in -500.0..500.0_f64,
        tau_n in -300.0..300.0_f64,
        w_x in 0.1..10.0_f64,
        w_n in 0.1..100.0_f64,
        epsilon in 1e-4..1e-1_f64,
        rho in 0.0..1.0_f64,
        prev in -50.0..50.0_f64,
    ) {
        let columns = [[1.0, 0.0, -l_left], [1.0, 0.0, -l_right]];
        let weights = [w_x, 1.0, w_n];
        let mut qp = ThrustQp::new(&columns, weights, epsilon, rho);
        let (lo, hi) = ([f_min, f_min], [f_max, f_max]);
        let f_prev = [prev, -prev];
        let tau = [tau_x, 0.0, tau_n];
        let mut f = [0.0; 2];
        prop_assert!(qp.solve(tau, &f_prev, &lo, &hi, &mut f));
        // H = BᵀW²B + (ε + ρ) I, g = −(BᵀW²τ + ρ f_prev).
        let w2 = weights.map(|w| w * w);
        let mut h = [[0.0; 2]; 2];
        let mut g = [0.0; 2];
        for a in 0..2 {
            for b in 0..2 {
                h[a][b] = (0..3).map(|d| columns[a][d] * w2[d] * columns[b][d]).sum();
            }
            h[a][a] += epsilon + rho;
            g[a] = -((0..3).map(|d| columns[a][d] * w2[d] * tau[d]).sum::<f64>() + rho * f_prev[a]);
        }
        let exact = oracle(h, g, lo, hi);
        let scale = f_max.max(-f_min);
        for i in 0..2 {
            prop_assert!((f[i] - exact[i]).abs() < 1e-9 * scale, "{f:?} vs {exact:?}");
        }
    }
}

/// A controller that asks for a constant input and remembers what it was told it received.
struct Constant {
    tau: [f64; 2],
    heard: Vec<([f64; 2], [f64; 2])>,
}

impl Controller for Constant {
    fn channels(&self) -> &[Channel] {
        &[]
    }

    fn step(&mut self, _: &ControlInput, _: &mut [f64]) -> Result<ControlOutput, ControlError> {
        Ok(ControlOutput {
            tau_u: self.tau[0],
            tau_r: self.tau[1],
            estimate: None,
        })
    }

    fn reset(&mut self) {
        self.heard.clear();
    }

    fn applied(&mut self, tau_c: [f64; 2], tau_applied: [f64; 2]) {
        self.heard.push((tau_c, tau_applied));
    }
}

/// In a run the plant receives what the held speeds produce, the record logs it, and the
/// controller hears `(τ_c, τ_applied)` at every step: CyberShip II with the Otter's
/// propellers (a test vessel), a saturating command so that the two differ.
#[test]
fn a_run_applies_what_the_thrusters_produce_and_tells_the_controller() {
    let vessel = Vessel::cybership2();
    let plant = Plant::new(vessel, SinusoidalEnvironment::NONE);
    let config = SimConfig::new(2.0, 0.05);
    let controller = Constant {
        tau: [300.0, 20.0],
        heard: Vec::new(),
    };
    let mut sim = Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        VesselState::default(),
        config,
    )
    .with_thrusters(otter(AllocationSpec::PSEUDO_INVERSE, 0.05));
    let mut applied = Vec::new();
    while !sim.is_finished() {
        let r = sim.step().unwrap();
        let t = r.thrusters.expect("a record with thrusters");
        assert_eq!(r.applied(), [t.applied[0], t.applied[2]]);
        applied.push(r.applied());
    }
    let heard = &sim.controller().heard;
    assert_eq!(heard.len(), applied.len());
    for ((tau_c, got), logged) in heard.iter().zip(&applied) {
        assert_eq!(*tau_c, [300.0, 20.0]);
        assert_eq!(got, logged);
    }
    // From rest the first period applies nothing; the shafts reach n_max (z = 0.5: within
    // 2^-40 of it after 40 periods), where the pseudo-inverse's clipping leaves no yaw.
    assert_eq!(applied[0], [0.0, 0.0]);
    let f_max = 0.01108 * 103.93086427398005_f64.powi(2);
    let last = applied.last().unwrap();
    assert!((last[0] - 2.0 * f_max).abs() < 1e-6 * f_max, "{last:?}");
    assert!(last[1].abs() < 1e-9, "{last:?}");
}

/// The Otter's propeller constants of BOATS §2, as [`otter_propeller`] has them.
const K_POS: f64 = 0.01108;
const K_NEG: f64 = 0.006445;
const N_MIN: f64 = -101.73666550381692;
const N_MAX: f64 = 103.93086427398005;

/// BOATS §2's thrust `k± n |n|`.
fn thrust(n: f64) -> f64 {
    if n > 0.0 {
        K_POS * n * n
    } else {
        K_NEG * n * n.abs()
    }
}

/// CyberShip II with the Otter's propellers (as above) and a controller that must not act.
fn commanded_sim() -> Simulation<SinusoidalEnvironment, Circle, Constant> {
    let plant = Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE);
    let controller = Constant {
        tau: [300.0, 20.0],
        heard: Vec::new(),
    };
    Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        VesselState::default(),
        SimConfig::new(10.0, 0.05),
    )
    .with_thrusters(otter(AllocationSpec::QP, 0.05))
}

/// Commanded shaft speeds take the place of the controller and of the allocation (here the
/// QP, which would ask for other speeds): the shaft step `n ← n + z (n_c − n)` with
/// z = h / T_n = 0.05 / 0.1 = 0.5 gives, from `n_0`, the speed `n_k = n_c + (n_0 − n_c) 0.5^k`
/// held over period k, and the plant receives that speed's thrust `k± n|n|` on each arm
/// (τ_X = f_l + f_r, τ_N = −l_y,l f_l − l_y,r f_r = 0.395 (f_l − f_r)). Two phases: from rest
/// towards (60, −40) rad/s, inside the limits, for 40 periods (0.5^40 ≈ 1e-12 from them),
/// then from there towards (−30, 80) rad/s: the closed form with n_0 ≠ 0.
#[test]
fn commanded_shaft_speeds_follow_the_shaft_lag_and_produce_their_thrust() {
    let mut sim = commanded_sim();
    let mut start = [0.0, 0.0];
    for n_c in [[60.0, -40.0], [-30.0, 80.0]] {
        for k in 0..40 {
            let r = sim.step_with_shaft_speeds(&n_c).unwrap();
            let t = r.thrusters.expect("a record with thrusters");
            let mut f = [0.0; 2];
            for i in 0..2 {
                let n_k = n_c[i] + (start[i] - n_c[i]) * 0.5_f64.powi(k);
                let s = t.samples[i];
                assert!(
                    (s.n - n_k).abs() < 1e-12 * 100.0,
                    "k = {k}, {i}: {} vs {n_k}",
                    s.n
                );
                assert_eq!(s.n_c, n_c[i]);
                assert!(!s.saturated);
                // k± n|n| ≤ 120 N: the speed's error of 1e-10 gives < 1e-9 N.
                f[i] = thrust(n_k);
                assert!(
                    (s.f - f[i]).abs() < 1e-9,
                    "k = {k}, {i}: {} vs {}",
                    s.f,
                    f[i]
                );
            }
            let tau = [f[0] + f[1], 0.395 * (f[0] - f[1])];
            assert!(
                (r.output.tau_u - tau[0]).abs() < 1e-9,
                "{:?} vs {tau:?}",
                r.output
            );
            assert!(
                (r.output.tau_r - tau[1]).abs() < 1e-9,
                "{:?} vs {tau:?}",
                r.output
            );
            assert_eq!(r.applied(), [r.output.tau_u, r.output.tau_r]);
            assert!(r.output.estimate.is_none() && r.diagnostics.is_empty());
        }
        // After 40 periods the speed is n_c to 0.5^40 · 140 rad/s ≈ 1.3e-10 rad/s.
        let held = sim.thrusters().unwrap().speeds().to_vec();
        for i in 0..2 {
            assert!((held[i] - n_c[i]).abs() < 1e-9, "{held:?} vs {n_c:?}");
            assert!((thrust(held[i]) - thrust(n_c[i])).abs() < 1e-8);
        }
        start = n_c;
    }
    // The controller neither acted nor heard of an applied input.
    assert!(sim.controller().heard.is_empty());
    assert_eq!(sim.k(), 80);
}

/// A command beyond the speed limits is clipped to them, as an allocation's is, and marked
/// saturated: held long enough, each shaft sits at its limit and gives f_max = k_pos n_max²
/// ahead (119.7 N) or f_min = −k_neg n_min² astern (−66.7 N).
#[test]
fn commanded_shaft_speeds_beyond_the_limits_are_clipped_and_saturated() {
    let mut sim = commanded_sim();
    let n_c = [1000.0, -1000.0];
    for _ in 0..60 {
        let r = sim.step_with_shaft_speeds(&n_c).unwrap();
        let t = r.thrusters.unwrap();
        assert_eq!([t.samples[0].n_c, t.samples[1].n_c], [N_MAX, N_MIN]);
        assert!(t.samples.iter().all(|s| s.saturated));
    }
    let r = sim.step_with_shaft_speeds(&n_c).unwrap();
    let t = r.thrusters.unwrap();
    let (f_max, f_min) = (K_POS * N_MAX * N_MAX, -K_NEG * N_MIN * N_MIN);
    assert!(
        (t.samples[0].f - f_max).abs() < 1e-9 * f_max,
        "{:?}",
        t.samples
    );
    assert!(
        (t.samples[1].f - f_min).abs() < 1e-9 * f_max,
        "{:?}",
        t.samples
    );
}

/// Without thrusters, with not one speed per thruster, or with a NaN, the step is refused with
/// its typed error and nothing moves (k stays 0); the fault of a step is its own variant.
#[test]
fn a_step_with_shaft_speeds_refuses_what_it_cannot_command() {
    let plant = Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE);
    let controller = Constant {
        tau: [0.0, 0.0],
        heard: Vec::new(),
    };
    let config = SimConfig::new(1.0, 0.05);
    let mut bare = Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        VesselState::default(),
        config,
    );
    assert_eq!(
        bare.step_with_shaft_speeds(&[10.0, 10.0]).unwrap_err(),
        ShaftSpeedError::NoThrusters
    );
    assert_eq!(bare.k(), 0);
    let mut sim = commanded_sim();
    assert_eq!(
        sim.step_with_shaft_speeds(&[10.0]).unwrap_err(),
        ShaftSpeedError::Length {
            expected: 2,
            got: 1
        }
    );
    let e = sim.step_with_shaft_speeds(&[10.0, f64::NAN]).unwrap_err();
    assert!(matches!(e, ShaftSpeedError::NonFinite { index: 1, value } if value.is_nan()));
    assert!(e.to_string().starts_with("n_c[1] = NaN"), "{e}");
    assert_eq!(sim.k(), 0);
    assert_eq!(sim.thrusters().unwrap().speeds(), &[0.0, 0.0]);
    // The produced τ is checked against the input bounds as a controller's output is: with
    // max_tau_u = 50 N and both shafts commanded 100 rad/s, period 0 holds n = 0 (τ_X = 0)
    // and period 1 n = 50 rad/s, τ_X = 2 k_pos 50² = 55.4 N > 50 N: a divergence at t = h,
    // returned again by the next step.
    let probe = commanded_sim();
    let mut config = *probe.config();
    config.limits.max_tau_u = 50.0;
    let mut tight = Simulation::new(
        *probe.plant(),
        Circle::PAPER,
        Constant {
            tau: [0.0, 0.0],
            heard: Vec::new(),
        },
        VesselState::default(),
        config,
    )
    .with_thrusters(otter(AllocationSpec::QP, 0.05));
    tight.step_with_shaft_speeds(&[100.0, 100.0]).unwrap();
    let fault = tight.step_with_shaft_speeds(&[100.0, 100.0]).unwrap_err();
    let ShaftSpeedError::Fault(SimError::Divergence { t, value, .. }) = &fault else {
        panic!("{fault:?}");
    };
    assert_eq!(*t, 0.05);
    assert!((value - 2.0 * K_POS * 2500.0).abs() < 1e-9, "{value}");
    assert_eq!(
        tight.step_with_shaft_speeds(&[0.0, 0.0]).unwrap_err(),
        fault
    );
}

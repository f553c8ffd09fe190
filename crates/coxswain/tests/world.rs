//! The vessel's world beyond the paper (WORLD §1.2, §2, §6): CyberShip II's steady turn
//! against an independent Newton solve of its equilibrium, the energy identities of its
//! model, and the current's relative-velocity model.

use std::ops::ControlFlow;

use coxswain::control::open_loop::OpenLoopParams;
use coxswain::current::Current;
use coxswain::prelude::*;

/// WORLD §1.2's equations written out from the table (not through the library): the body
/// force `C(ν)ν + D(ν)ν` of CyberShip II.
fn cs2_internal(nu: [f64; 3]) -> [f64; 3] {
    let [u, v, r] = nu;
    let (au, av, ar) = (u.abs(), v.abs(), r.abs());
    let (m11, m22, m23) = (23.8 + 2.0, 23.8 + 10.0, 23.8 * 0.046);
    let d11 = 0.72253 + 1.32742 * au + 5.86643 * u * u;
    let d22 = 0.88965 + 36.47287 * av + 0.805 * ar;
    let d23 = 7.250 + 0.845 * av + 3.450 * ar;
    let d32 = -0.03130 - 3.95645 * av - 0.130 * ar;
    let d33 = 1.900 - 0.080 * av + 0.750 * ar;
    // C(ν)ν = (−(m22 v + m23 r) r, m11 u r, (m22 v + m23 r) u − m11 u v).
    let a = m22 * v + m23 * r;
    [
        -a * r + d11 * u,
        m11 * u * r + d22 * v + d23 * r,
        a * u - m11 * u * v + d32 * v + d33 * r,
    ]
}

/// Newton's method on `g(ν) = C(ν)ν + D(ν)ν − τ = 0` with a central-difference Jacobian.
fn newton_equilibrium(tau: [f64; 3], mut nu: [f64; 3]) -> [f64; 3] {
    for _ in 0..100 {
        let f = cs2_internal(nu);
        let g = [f[0] - tau[0], f[1] - tau[1], f[2] - tau[2]];
        let mut j = [[0.0; 3]; 3];
        for (col, e) in [1e-7; 3].into_iter().enumerate() {
            let (mut p, mut m) = (nu, nu);
            p[col] += e;
            m[col] -= e;
            let (fp, fm) = (cs2_internal(p), cs2_internal(m));
            for row in 0..3 {
                j[row][col] = (fp[row] - fm[row]) / (2.0 * e);
            }
        }
        // Solve J δ = g by Cramer's rule.
        let det = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det(&j);
        let mut delta = [0.0; 3];
        for (col, x) in delta.iter_mut().enumerate() {
            let mut jc = j;
            for row in 0..3 {
                jc[row][col] = g[row];
            }
            *x = det(&jc) / d;
        }
        for i in 0..3 {
            nu[i] -= delta[i];
        }
        if delta.iter().all(|d| d.abs() < 1e-15) {
            break;
        }
    }
    nu
}

/// The last state of an open-loop run of `plant` under a constant `τ` from `initial`.
fn open_loop_end<E: Environment + Clone>(
    plant: &Plant<E>,
    tau: [f64; 2],
    initial: VesselState,
    duration: f64,
) -> VesselState {
    let mut controller = OpenLoopParams::new(vec![[0.0, tau[0], tau[1]]])
        .check()
        .unwrap()
        .controller();
    let config = SimConfig::new(duration, 0.01);
    let mut last = initial;
    let observer = |r: &StepRecord<'_>| {
        last = r.state;
        ControlFlow::<()>::Continue(())
    };
    struct Last<F>(F);
    impl<F: FnMut(&StepRecord<'_>) -> ControlFlow<()>> StepObserver for Last<F> {
        fn observe(&mut self, record: &StepRecord<'_>) -> ControlFlow<()> {
            (self.0)(record)
        }
    }
    let far = Circle {
        radius: 1e3,
        angular_rate: 0.0,
    };
    let end = simulate(
        plant,
        &far,
        &mut controller,
        initial,
        &config,
        Last(observer),
    )
    .unwrap();
    assert!(end.is_completed());
    last
}

/// Acceptance: under τ = (2 N, 0, 0.1 N·m) from rest CyberShip II settles into a steady turn
/// whose (u, v, r) solve WORLD §1.2's equilibrium `C(ν)ν + D(ν)ν = τ`, to 1e-6.
#[test]
fn cybership2_steady_turn_is_the_equilibrium_of_its_equations() {
    let plant = Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE);
    let end = open_loop_end(&plant, [2.0, 0.1], VesselState::default(), 600.0);
    // Newton from a rough guess of a port turn (u > 0, drifting to starboard, r > 0).
    let want = newton_equilibrium([2.0, 0.0, 0.1], [0.3, -0.3, 0.2]);
    let residual = cs2_internal(want);
    assert!((residual[0] - 2.0).abs() < 1e-12 && residual[1].abs() < 1e-12);
    assert!(
        (residual[2] - 0.1).abs() < 1e-12,
        "Newton did not converge: {residual:?}"
    );
    for (got, want) in end.nu().into_iter().zip(want) {
        assert!((got - want).abs() < 1e-6, "{:?} vs {want:?}", end.nu());
    }
    // A real turn, not the trivial state.
    assert!(want[2] > 0.1 && want[0] > 0.2, "{want:?}");
}

/// A deterministic stream of uniform numbers in [−1, 1) (splitmix64).
fn uniform(seed: u64) -> impl Iterator<Item = f64> {
    let mut state = seed;
    std::iter::repeat_with(move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// Acceptance: `νᵀ C(ν) ν = 0` for CyberShip II over random ν; `νᵀ D(ν) ν ≥ 0` wherever the
/// published data make it so.
///
/// The published linear damping is not dissipative near rest: its symmetric part
/// `[[0.88965, 3.6094], [3.6094, 1.9]]` (sway–yaw) has determinant 1.69 − 13.03 < 0. So with
/// sway and yaw of opposite signs and small, `νᵀ D ν < 0`; e.g. at ν = (0, 0.1, −0.2) it is
/// 0.1² · 4.697937 − 0.02 · 7.571555 + 0.2² · 2.042 = −0.0228 W (the entries of D(ν) at
/// |v| = 0.1, |r| = 0.2, by hand from the table). A dense scan of WORLD §1.2's coefficients
/// finds that region inside |v| < 0.163 m/s, |r| < 0.36 rad/s (v r < 0), with a least value
/// of −0.0233 W; the quadratic sway damping `−Y_|v|v |v|` dominates beyond. The test checks
/// exactly that: dissipation everywhere outside the box, the counter-example inside.
#[test]
fn cybership2_coriolis_does_no_work_and_damping_dissipates_outside_a_box_near_rest() {
    let vessel = Vessel::cybership2();
    let prod = |m: [[f64; 3]; 3], nu: [f64; 3]| -> f64 {
        (0..3)
            .map(|i| nu[i] * (m[i][0] * nu[0] + m[i][1] * nu[1] + m[i][2] * nu[2]))
            .sum()
    };
    let mut draws = uniform(7);
    let mut outside = 0;
    for _ in 0..100_000 {
        // Within the model's realistic envelope (WORLD §1.2: speeds up to about 1 m/s).
        let nu = [
            2.0 * draws.next().unwrap(),
            draws.next().unwrap(),
            1.5 * draws.next().unwrap(),
        ];
        let c = prod(vessel.coriolis(nu), nu);
        let scale = nu.iter().map(|x| x * x).sum::<f64>() * 34.0;
        assert!(
            c.abs() <= 1e-14 * scale.max(1e-300),
            "νᵀCν = {c:e} at {nu:?}"
        );
        let d = prod(vessel.damping(nu), nu);
        // The same power from the table, independently.
        let f = cs2_internal(nu);
        let independent: f64 = (0..3).map(|i| nu[i] * f[i]).sum::<f64>() - c;
        assert!(
            (d - independent).abs() <= 1e-12 * scale.max(1.0),
            "{d} vs {independent}"
        );
        let near_rest = nu[1].abs() < 0.163 && nu[2].abs() < 0.36 && nu[1] * nu[2] < 0.0;
        if !near_rest {
            outside += 1;
            assert!(d >= 0.0, "νᵀDν = {d:e} < 0 at {nu:?}");
        } else {
            assert!(d >= -0.0234, "νᵀDν = {d:e} at {nu:?}");
        }
    }
    assert!(outside > 90_000);
    let counter = prod(vessel.damping([0.0, 0.1, -0.2]), [0.0, 0.1, -0.2]);
    assert!((counter + 0.022774).abs() < 1e-5, "{counter}");
}

/// The Case-1 closed loop, every logged value's bits, for a plant.
fn case1_bits(plant: &Plant<SinusoidalEnvironment>) -> Vec<u64> {
    struct Bits(Vec<u64>);
    impl StepObserver for Bits {
        fn observe(&mut self, r: &StepRecord<'_>) -> ControlFlow<()> {
            let s = r.state.to_array();
            let out = [r.output.tau_u, r.output.tau_r, r.lumped[0], r.lumped[1]];
            let e = r.output.estimate.unwrap_or([0.0; 2]);
            for v in s.iter().chain(&out).chain(&e).chain(r.diagnostics) {
                self.0.push(v.to_bits());
            }
            ControlFlow::Continue(())
        }
    }
    let config = SimConfig::new(30.0, 0.01);
    let mut c =
        FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), config.step).unwrap();
    let mut bits = Bits(Vec::new());
    simulate(
        plant,
        &Circle::PAPER,
        &mut c,
        PAPER_INITIAL_STATE,
        &config,
        &mut bits,
    )
    .unwrap();
    bits.0
}

/// Acceptance: the relative-velocity model with V = 0 is the plain model, bit for bit (the
/// Case-1 closed loop: states, inputs, lumped unknowns, estimates and diagnostics), whatever
/// the direction.
#[test]
fn a_current_of_speed_zero_is_the_plain_model_bit_for_bit() {
    let vessel = Vessel::supply();
    let plain = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let want = case1_bits(&plain);
    for direction in [0.0, 0.7, -2.5, std::f64::consts::PI] {
        let still = plain.with_current(Current::new(0.0, direction));
        assert!(case1_bits(&still) == want, "direction {direction}");
    }
    // And a real current changes the run.
    assert!(case1_bits(&plain.with_current(Current::new(0.5, 0.7))) != want);
}

/// Acceptance: in a pure current with τ = 0, a vessel starting at rest drifts to the current's
/// velocity over ground (ν_r → 0), for both shipped vessels.
#[test]
fn a_vessel_at_rest_drifts_with_the_current() {
    let current = Current::new(0.4, 2.2);
    let [vx, vy] = current.velocity();
    for (vessel, duration) in [(Vessel::supply(), 200.0), (Vessel::cybership2(), 900.0)] {
        let plant = Plant::new(vessel, SinusoidalEnvironment::NONE).with_current(current);
        let start = VesselState {
            x: 5.0,
            y: -3.0,
            phi: 0.3,
            ..VesselState::default()
        };
        let end = open_loop_end(&plant, [0.0, 0.0], start, duration);
        let (s, c) = end.phi.sin_cos();
        let ground = [end.u * c - end.v * s, end.u * s + end.v * c];
        assert!(
            (ground[0] - vx).abs() < 1e-7 && (ground[1] - vy).abs() < 1e-7,
            "{ground:?} vs {:?}",
            [vx, vy]
        );
        assert!(end.r.abs() < 1e-7, "r = {}", end.r);
    }
}

/// The open-loop scheme runs in the simulator like any controller and applies its schedule.
#[test]
fn the_open_loop_schedule_is_what_the_simulator_applies() {
    let plant = Plant::new(Vessel::cybership2(), SinusoidalEnvironment::NONE);
    let mut c = OpenLoopParams::new(vec![[0.0, 1.0, 0.0], [0.5, -1.0, 0.25]])
        .check()
        .unwrap()
        .controller();
    struct Inputs(Vec<(f64, f64, f64)>);
    impl StepObserver for Inputs {
        fn observe(&mut self, r: &StepRecord<'_>) -> ControlFlow<()> {
            self.0.push((r.t, r.output.tau_u, r.output.tau_r));
            ControlFlow::Continue(())
        }
    }
    let mut inputs = Inputs(Vec::new());
    let config = SimConfig::new(1.0, 0.1);
    simulate(
        &plant,
        &Circle::PAPER,
        &mut c,
        VesselState::default(),
        &config,
        &mut inputs,
    )
    .unwrap();
    for (t, tau_u, tau_r) in inputs.0 {
        let want = if t < 0.5 { (1.0, 0.0) } else { (-1.0, 0.25) };
        assert_eq!((tau_u, tau_r), want, "t = {t}");
    }
}

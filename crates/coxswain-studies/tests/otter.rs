//! The Otter USV (BOATS §1): `vessels/otter.toml`, read by the scenario reader, gives the
//! forces of otter.m at BOATS §1.3's two test states to 1e-12 relative.
//!
//! The test values are otter.m's `F = τ_prop + τ_damp + τ_cf − C_RB ν_r − C_A ν_r`, with
//! `τ_prop` from the propeller speeds. The propellers themselves are not a vessel-file model
//! here, so `τ_prop` is computed in this file from BOATS §2's law: each speed saturated to
//! `[n_min, n_max]`, `f = k± n |n|`, two fixed propellers at `l_y = ∓0.395 m`, so
//! `τ_X = f1 + f2`, `τ_Y = 0`, `τ_N = −l_y1 f1 − l_y2 f2`.

use std::path::Path;

use coxswain::current::Current;
use coxswain::sim::Plant;
use coxswain::vessel::{Vessel, VesselState};
use coxswain_studies::scenario;

/// The repository's `vessels/otter.toml`, read as a scenario names it, checked.
fn otter() -> (Vessel, scenario::CheckedScenario) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../vessels/otter.toml");
    let text = format!(
        "name = \"otter\"\nduration = 1.0\nstep = 0.05\nvessel = {:?}\n\n\
         [disturbance]\ncase = 0\n\n\
         [reference]\nkind = \"line\"\nx0 = 0.0\ny0 = 0.0\nvx = 1.0\nvy = 0.0\n\n\
         [controller]\nscheme = \"open-loop\"\nschedule = [[0, 0, 0]]\n",
        file.display().to_string()
    );
    let checked = scenario::from_str(&text, "otter-test.toml", "otter").unwrap();
    let vessel = checked.vessel_spec().check().unwrap();
    (vessel, checked)
}

/// BOATS §2's propeller law for the Otter: `(τ_X, τ_N)` from the shaft speeds (rad/s).
fn propeller_forces(n: [f64; 2]) -> [f64; 2] {
    let g: f64 = 9.81;
    let (k_pos, k_neg): (f64, f64) = (0.01108, 0.006445);
    // 24.4 kgf ahead and 13.6 kgf astern for the two propellers together.
    let n_max = (0.5 * 24.4 * g / k_pos).sqrt();
    let n_min = -(0.5 * 13.6 * g / k_neg).sqrt();
    let l_y = [-0.395, 0.395];
    let f = n.map(|n| {
        let n = n.clamp(n_min, n_max);
        if n > 0.0 {
            k_pos * n * n.abs()
        } else {
            k_neg * n * n.abs()
        }
    });
    [f[0] + f[1], -l_y[0] * f[0] - l_y[1] * f[1]]
}

/// One of BOATS §1.3's test values: `(u, v, r, ψ)`, `(n1, n2)`, `(V_c, β_c)` → `F`.
struct TestValue {
    state: [f64; 4],
    n: [f64; 2],
    current: [f64; 2],
    forces: [f64; 3],
}

const TEST_VALUES: [TestValue; 2] = [
    TestValue {
        state: [
            -0.093362212181091309,
            -0.57702541351318359,
            -0.19577894210815427,
            -2.7888387490023177,
        ],
        n: [44.717409610748291, -17.422061562538147],
        current: [0.0, 0.0],
        forces: [46.267566260576018, 165.38722932548256, 45.799978534754722],
    },
    TestValue {
        state: [
            0.7499077320098877,
            0.88675069808959961,
            -0.24603824615478515,
            1.83728316939583,
        ],
        n: [-125.72060786187649, 14.698636531829834],
        current: [0.068523116409778595, 5.7010141316990612],
        forces: [
            -162.98332681580595,
            -322.52029619251942,
            -12.994948562480911,
        ],
    },
];

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_otter_gives_otter_m_forces_at_the_test_values() {
    let (vessel, _) = otter();
    for (k, tv) in TEST_VALUES.iter().enumerate() {
        let [u, v, r, psi] = tv.state;
        let current = Current::new(tv.current[0], tv.current[1]);
        let (s, c) = psi.sin_cos();
        let [u_c, v_c, _] = current.body_velocity(s, c);
        let nu_r = [u - u_c, v - v_c, r];
        let tau = propeller_forces(tv.n);
        let internal = vessel.internal_forces(nu_r);
        let f = [internal[0] + tau[0], internal[1], internal[2] + tau[1]];
        for i in 0..3 {
            let e = relative(f[i], tv.forces[i]);
            assert!(
                e <= 1e-12,
                "test value {k}, row {i}: {} vs {} ({e:e})",
                f[i],
                tv.forces[i]
            );
        }
    }
}

/// The plant's state derivative in the current is otter.m's: `ν̇ = M₃⁻¹ F + (r v_c, −r u_c, 0)`
/// (the current's acceleration), with `M₃⁻¹ F` solved here by Cramer's rule from the
/// numbers of BOATS §1.1, and `η̇ = R(ψ) ν` over ground.
#[test]
fn the_otter_plant_accelerates_as_otter_m_in_the_current() {
    let (vessel, checked) = otter();
    let scenario = checked.into_inner();
    let env = scenario.disturbance.environment(&scenario.vessel.spec);
    let m = [
        [85.2815210095764, 0.0, 0.0],
        [0.0, 162.5, 12.25],
        [0.0, 12.25, 40.044921875],
    ];
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]);
    for (k, tv) in TEST_VALUES.iter().enumerate() {
        let [u, v, r, psi] = tv.state;
        let current = Current::new(tv.current[0], tv.current[1]);
        let plant = Plant::new(vessel, env).with_current(current);
        let state = VesselState {
            x: 3.0,
            y: -2.0,
            phi: psi,
            u,
            v,
            r,
        };
        let d = plant.derivative(0.0, &state, propeller_forces(tv.n));
        let f = tv.forces;
        let a_r = [
            f[0] / m[0][0],
            m[0][0] * (f[1] * m[2][2] - m[1][2] * f[2]) / det,
            m[0][0] * (m[1][1] * f[2] - f[1] * m[2][1]) / det,
        ];
        let (s, c) = psi.sin_cos();
        let [u_c, v_c, _] = current.body_velocity(s, c);
        let want = [
            u * c - v * s,
            u * s + v * c,
            r,
            a_r[0] + r * v_c,
            a_r[1] - r * u_c,
            a_r[2],
        ];
        for i in 0..6 {
            let e = relative(d[i], want[i]);
            assert!(
                e <= 1e-12,
                "test value {k}, component {i}: {} vs {} ({e:e})",
                d[i],
                want[i]
            );
        }
    }
}

//! The Otter USV (BOATS §1): `vessels/otter.toml`, read by the scenario reader, gives the
//! forces of otter.m at BOATS §1.3's two test states to 1e-12 relative.
//!
//! The test values are otter.m's `F = τ_prop + τ_damp + τ_cf − C_RB ν_r − C_A ν_r`, with
//! `τ_prop` from the propeller speeds. The propellers themselves are not a vessel-file model
//! here, so `τ_prop` is computed in this file from the propeller law: each speed saturated to
//! `[n_min, n_max]`, `f = k± n |n|`, two fixed propellers at `l_y = ∓0.395 m`, so
//! `τ_X = f1 + f2`, `τ_Y = 0`, `τ_N = −l_y1 f1 − l_y2 f2`.

// The test values keep BOATS §1.3's seventeen digits as printed (each the nearest double).
#![allow(clippy::excessive_precision)]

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

/// The Otter's propeller law (MSS's otter.m): `(τ_X, τ_N)` from the shaft speeds (rad/s).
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
        for (i, (got, want)) in f.iter().zip(tv.forces).enumerate() {
            let e = relative(*got, want);
            assert!(
                e <= 1e-12,
                "test value {k}, row {i}: {got} vs {want} ({e:e})"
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
        for (i, (got, want)) in d.iter().zip(want).enumerate() {
            let e = relative(*got, want);
            assert!(
                e <= 1e-12,
                "test value {k}, component {i}: {got} vs {want} ({e:e})"
            );
        }
    }
}

/// A number of the MSS reference file `tests/data/mss_simotter_alos.toml`.
fn mss(table: &toml::Table, key: &str) -> f64 {
    table[key]
        .as_float()
        .unwrap_or_else(|| panic!("{key} is not a number"))
}

/// `scenarios/otter-alos.toml` against MSS's own SIMotter run of the same case (Octave, the
/// numbers kept as data). Both fly the Otter through its two propellers (MSS's pseudo-inverse,
/// the speed limits, the 0.1 s shaft lag); MSS integrates the 6-DOF otter.m, coxswain its
/// surge, sway and yaw rows, so the two tracks differ by heave, roll and pitch alone. The
/// targets: RMS |y_e| after 50 s within 2 % of MSS's (the issue's; measured 0.05 %), the same
/// waypoints reached at the same step, no propeller saturated, and the position at 600 s
/// within 0.1 m (measured 1.4 cm).
#[test]
fn otter_alos_follows_the_route_as_mss_does() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let data: toml::Table = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mss_simotter_alos.toml"),
    )
    .unwrap()
    .parse()
    .unwrap();
    let checked = scenario::load(&root.join("scenarios/otter-alos.toml")).unwrap();
    let outcome = coxswain_studies::runner::execute(&checked, coxswain::sim::Discard).unwrap();
    assert!(outcome.error.is_none(), "{:?}", outcome.error);
    let m = &outcome.metrics;
    // coxswain's RMS is the trapezoid rule over [50, 600] s: compared with MSS's samples by
    // the same rule.
    let rms = m.rms_y_e.unwrap();
    let want = mss(&data, "rms_y_e_after_50_trapezoid");
    assert!(
        relative(rms, want) < 0.02,
        "RMS |y_e| after 50 s: {rms} m against MSS's {want} m"
    );
    let max = m.max_abs_y_e.unwrap();
    let want_max = mss(&data, "max_abs_y_e_after_50");
    assert!(
        relative(max, want_max) < 0.05,
        "max |y_e| after 50 s: {max} m against MSS's {want_max} m"
    );
    // Waypoint 8 of the densified route is active at 600 s in both: 7 reached.
    let final_waypoint = data["final_waypoint"].as_integer().unwrap() as f64;
    assert_eq!(m.waypoints_reached, Some(final_waypoint - 1.0));
    // The last switch at MSS's step (half a step of slack for the times' rounding).
    let switches = data["switch_times"].as_array().unwrap();
    let last = switches.last().unwrap().as_float().unwrap();
    let t_last = m.time_last_waypoint.unwrap();
    assert!((t_last - last).abs() < 0.025, "{t_last} s against {last} s");
    // On this route neither propeller reaches its speed limits.
    let saturated: Vec<_> = m.time_saturated_thrusters.iter().flatten().collect();
    assert_eq!(saturated.len(), 2, "{saturated:?}");
    assert!(saturated.iter().all(|(_, t)| *t == 0.0), "{saturated:?}");
    // And the final position within 0.1 m of MSS's.
    let (_, s) = outcome.last.unwrap();
    let p = data["final_position"].as_array().unwrap();
    let (x, y) = (p[0].as_float().unwrap(), p[1].as_float().unwrap());
    let d = (s.x - x).hypot(s.y - y);
    assert!(
        d < 0.1,
        "final position ({}, {}) is {d} m from MSS's",
        s.x,
        s.y
    );
    // docs/path-following.md quotes these numbers at the digits it shows.
    let page = std::fs::read_to_string(root.join("docs/path-following.md")).unwrap();
    for (what, shown) in [
        ("RMS", format!("| {rms:.6} m |")),
        ("MSS's RMS", format!("| {want:.6} m |")),
        ("max", format!("| {max:.3} m |")),
        ("MSS's max", format!("| {want_max:.3} m |")),
        ("last switch", format!("| {t_last:.1} s |")),
    ] {
        assert!(
            page.contains(&shown),
            "docs/path-following.md does not show the {what} {shown}"
        );
    }
}

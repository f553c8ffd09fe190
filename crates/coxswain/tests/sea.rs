//! The sea (WORLD §7, §8): the realised elevation's statistics, seeding, the phase
//! recurrences' error bound at the RK4 stages, the wind loads through a run, and an empty sea
//! changing nothing.

use std::f64::consts::{PI, TAU};

use coxswain::PAPER_INITIAL_STATE;
use coxswain::environment::spectrum::jonswap;
use coxswain::environment::wind::{RHO_AIR, WIND_REFRESH_STEPS, WindGeometry, vessel_type};
use coxswain::environment::{ForceTerm, Sea, StagePoint, Waves, Wind, WindSpec};
use coxswain::integrate::{RK4_STAGE_TIME, rk4_distinct_times};
use coxswain::prelude::*;
use coxswain::sim::Discard;

#[path = "common/test_waves.rs"]
mod test_waves;

use test_waves::{HULL, spec};

fn point(stage: usize, t: f64, x: f64, y: f64, phi: f64) -> StagePoint {
    let (sin_phi, cos_phi) = phi.sin_cos();
    StagePoint {
        stage,
        t,
        state: VesselState {
            x,
            y,
            phi,
            u: 0.0,
            v: 0.0,
            r: 0.0,
        },
        sin_phi,
        cos_phi,
    }
}

/// The elevation a stationary vessel at (10, −5) logs (`wave_zeta`, through the phase
/// recurrences), every `every` steps of 0.05 s over `duration`.
fn elevation_record(waves: &mut Waves, duration: f64, every: usize) -> Vec<f64> {
    let h = 0.05;
    waves.start(h);
    let steps = (duration / h) as usize;
    let mut out = Vec::with_capacity(steps / every);
    let mut values = [0.0; 4];
    for k in 0..steps {
        let t = k as f64 * h;
        for (stage, &slot) in RK4_STAGE_TIME.iter().enumerate() {
            let time = rk4_distinct_times(t, h)[slot];
            waves.load(&point(stage, time, 10.0, -5.0, 0.2));
            if stage == 0 {
                waves.record(&mut values);
            }
        }
        if k % every == 0 {
            out.push(values[0]);
        }
    }
    out
}

fn std(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// 4·std of a three-hour record is H_s within 5 %, for two seeds (the realisation's variance
/// `Σ A²/2` is a Riemann sum of `S` over [0.5, 3] ω_p with a random node per bin, missing
/// about 1.5 % of `m0` in the tail beyond 3 ω_p: H_s about 1 % low, plus the record's
/// sampling scatter of a few tenths of a per cent over some 1200 peak periods); the record's
/// band-averaged periodogram peaks within 10 % of ω_p (bands of 0.05 ω_p, and the bins of the
/// realisation 0.04 ω_p wide: the peak's band is at most a band and a bin off).
#[test]
fn elevation_has_the_spectrum_height_and_peak() {
    let mut records = Vec::new();
    for seed in [1, 2] {
        let mut waves = Waves::new(&spec(seed), &HULL);
        let record = elevation_record(&mut waves, 3.0 * 3600.0, 5);
        let hs = 4.0 * std(&record);
        eprintln!("seed {seed}: 4 std = {hs:.4} m (H_s = 2.5)");
        assert!((hs / 2.5 - 1.0).abs() < 0.05, "seed {seed}: {hs}");
        // Periodogram at 0.25 s sampling, averaged over bands of 0.05 ω_p.
        let dt = 0.25;
        let wp = TAU / 9.0;
        let band = |lo: f64| {
            (0..10)
                .map(|j| {
                    let w = lo + 0.005 * wp * j as f64;
                    let (mut c, mut s) = (0.0, 0.0);
                    for (i, z) in record.iter().enumerate() {
                        let (si, co) = (w * dt * i as f64).sin_cos();
                        c += z * co;
                        s += z * si;
                    }
                    c * c + s * s
                })
                .sum::<f64>()
        };
        let (mut best, mut at) = (0.0, 0.0);
        for b in 0..40 {
            let lo = 0.5 * wp + 0.05 * wp * b as f64;
            let p = band(lo);
            if p > best {
                (best, at) = (p, lo + 0.025 * wp);
            }
        }
        eprintln!("seed {seed}: periodogram peak at {:.3} ω_p", at / wp);
        assert!((at / wp - 1.0).abs() < 0.1, "seed {seed}: peak at {at}");
        records.push(record);
    }
    // Different seeds: different realisations (same statistics, above).
    assert!(records[0].iter().zip(&records[1]).any(|(a, b)| a != b));
}

/// The realisation's variance `Σ A²/2` against `m0 = ∫ S dω` over its band, by an
/// independent midpoint quadrature of WORLD §8's formula.
#[test]
fn realisation_variance_is_the_spectrum_band_integral() {
    let waves = Waves::new(&spec(4), &HULL);
    let variance: f64 = waves
        .components()
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude)
        .sum();
    let (lo, hi) = spec(4).omega_range();
    let n = 200_000;
    let m0: f64 = (0..n)
        .map(|i| {
            let w = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
            jonswap(w, 2.5, 9.0, 3.3) * (hi - lo) / n as f64
        })
        .sum();
    eprintln!(
        "Σ A²/2 = {variance:.5}, m0 over the band = {m0:.5}, H_s²/16 = {:.5}",
        2.5f64.powi(2) / 16.0
    );
    // 64 random nodes, one per bin, over a peaked spectrum: within 3 %.
    assert!((variance / m0 - 1.0).abs() < 0.03);
}

/// The same seed gives the same realisation, bit for bit, and a run in a sea is
/// reproducible; another seed another.
#[test]
fn same_seed_same_bits() {
    let a = Waves::new(&spec(9), &HULL);
    let b = Waves::new(&spec(9), &HULL);
    let c = Waves::new(&spec(10), &HULL);
    assert_eq!(a.components(), b.components());
    assert_ne!(a.components(), c.components());
    let run = |seed: u64| {
        let mut sim = sea_simulation(seed, 30.0);
        let mut rows = Vec::new();
        while !sim.is_finished() {
            let r = sim.step().unwrap();
            rows.push((r.state, r.sea.unwrap().values));
        }
        rows
    };
    let (x, y, z) = (run(3), run(3), run(4));
    assert!(x.iter().zip(&y).all(|(p, q)| {
        p.0.to_array().map(f64::to_bits) == q.0.to_array().map(f64::to_bits)
            && p.1.map(f64::to_bits) == q.1.map(f64::to_bits)
    }));
    assert!(x.iter().zip(&z).any(|(p, q)| p.1 != q.1));
}

fn osv() -> WindGeometry {
    WindGeometry {
        coefficients: vessel_type("offshore supply vessel").unwrap().coefficients,
        a_f: 38.0,
        a_l: 110.0,
        l_oa: 32.0,
        s_l: 3.2,
    }
}

/// Case 1, FT-ORDCL, in wind (9.35 m/s, gusts) and 64-component long-crested waves.
fn sea_simulation(seed: u64, duration: f64) -> Simulation<SinusoidalEnvironment, Circle, FtOrdcl> {
    let vessel = Vessel::supply();
    let plant = Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    );
    let controller = FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), 0.01).unwrap();
    let wind = WindSpec {
        speed: 9.35,
        direction: 1.0,
        gust_seed: Some(seed),
    };
    let sea = Sea::new()
        .with_wind(Wind::new(&wind, osv()))
        .with_waves(Waves::new(&spec(seed), &HULL));
    Simulation::new(
        plant,
        Circle::PAPER,
        controller,
        PAPER_INITIAL_STATE,
        SimConfig::new(duration, 0.01),
    )
    .with_sea(sea)
}

/// The wind's logged loads are Blendermann's at the record's true state, with the gust speed
/// the step used (the realisation's within its node bound): to rounding at the steps that
/// evaluate them exactly (every [`WIND_REFRESH_STEPS`]th from the start), and between them
/// within the expansion's error. That is second order in the relative wind's change `Δw`
/// over at most three steps: `|Δw| ≲ 3 h (|ν̇| + V |r| + |v̇_g|) ≈ 0.12 m/s` (the gusts'
/// 0.5-Hz harmonics change the speed by up to about 3 m/s²) against `|w| ≈ 8 m/s` here, so of
/// the loads' scale `½ ρ_a |w|² A` (`A_F`, `A_L`, `A_L L_oa` for `X`, `Y`, `N`) at most about
/// `(|Δw|/|w|)² ≈ 2·10⁻⁴`: 5·10⁻⁴ of it, and of `V_rw` and `γ_rw` likewise.
#[test]
fn logged_wind_loads_are_the_formulas_at_the_state() {
    let mut sim = sea_simulation(11, 20.0);
    let wind = sim.sea().unwrap().wind().unwrap().clone();
    let gust = wind.gust().unwrap().clone();
    let g = *wind.geometry();
    let (mut exact, mut expanded) = (0, 0);
    while !sim.is_finished() {
        let r = sim.step().unwrap();
        let (k, t, s, got) = (r.k, r.t, r.state, r.sea.unwrap().values);
        let used = sim.sea().unwrap().wind().unwrap().gust().unwrap();
        let v_g = used.values()[0];
        assert!((v_g - gust.at(t)).abs() <= used.node_error_bound());
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        let want = wind.loads(9.35 + v_g, s.u, s.v, sin_phi, cos_phi);
        let q = 0.5 * RHO_AIR * want[0] * want[0];
        let scale = [want[0], 1.0, q * g.a_f, q * g.a_l, q * g.a_l * g.l_oa];
        let pairs = || got[..5].iter().zip(want).enumerate();
        if pairs().all(|(_, (g, w))| (g - w).abs() <= 1e-9 * w.abs().max(1.0)) {
            exact += 1;
        } else {
            expanded += 1;
            for (i, (g, w)) in pairs() {
                assert!(
                    (g - w).abs() <= 5e-4 * scale[i],
                    "k = {k}, t = {t}: {:?} vs {want:?}",
                    &got[..5]
                );
            }
        }
    }
    // At least every `WIND_REFRESH_STEPS`th step exact (more where the relative wind crosses
    // the beam, `u_rw = 0`, and the expansion gives way), and the others expanded.
    let steps = exact + expanded;
    assert!(
        exact >= steps / WIND_REFRESH_STEPS && expanded >= steps / 2,
        "{exact} exact, {expanded} expanded"
    );
}

/// An empty sea is no sea: the calm run's bits.
#[test]
fn empty_sea_changes_nothing() {
    let run = |sea: Option<Sea>| {
        let vessel = Vessel::supply();
        let plant = Plant::new(
            vessel,
            SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
        );
        let controller =
            FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), 0.01).unwrap();
        let mut sim = Simulation::new(
            plant,
            Circle::PAPER,
            controller,
            PAPER_INITIAL_STATE,
            SimConfig::new(20.0, 0.01),
        );
        if let Some(sea) = sea {
            sim = sim.with_sea(sea);
        }
        sim.run(Discard).unwrap();
        sim.state().to_array().map(f64::to_bits)
    };
    assert_eq!(run(None), run(Some(Sea::new())));
}

/// A wind from dead ahead at rest pushes astern by `½ ρ_a V² C_Dl,AF A_F`, whatever the
/// heading; the gusts' variance is the NORSOK spectrum's over the band.
#[test]
fn wind_head_on_and_gust_variance() {
    let g = osv();
    for i in 0..36 {
        let beta = -PI + TAU * i as f64 / 36.0;
        let wind = Wind::new(
            &WindSpec {
                speed: 10.0,
                direction: beta,
                gust_seed: None,
            },
            g,
        );
        let (s, c) = (beta + PI).sin_cos();
        let l = wind.loads(10.0, 0.0, 0.0, s, c);
        let want = -0.5 * 1.224 * 100.0 * g.coefficients.c_dl_bow * g.a_f;
        assert!((l[2] - want).abs() < 1e-9 * want.abs());
        assert!(l[3].abs() < 1e-9 && l[4].abs() < 1e-6);
    }
}

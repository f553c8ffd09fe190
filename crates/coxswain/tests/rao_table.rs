//! A vessel's own force-RAO table (WORLD §8, MSS's `forceRAO` layout): a table of the box
//! approximation's own values gives the box's loads to within the interpolation error, a half
//! table is mirrored, and bad tables are rejected naming their field.

use std::f64::consts::{PI, TAU};

use coxswain::environment::rao::{HEADING_BINS, HullDimensions, RaoSource, bin_heading};
use coxswain::environment::rao_table::ForceRaoSpec;
use coxswain::environment::spectrum::Spectrum;
use coxswain::environment::{WaveSpec, Waves};

/// The supply vessel's hull (vessels/supply.toml).
const HULL: HullDimensions = HullDimensions {
    length: 32.0,
    beam: 7.0,
    draft: 1.1,
};

/// Sea state 4 (docs/world.md): its components span [0.5, 3] ω₀ = [0.357, 2.14] rad/s.
fn sea() -> WaveSpec {
    WaveSpec {
        spectrum: Spectrum::Jonswap { gamma: 3.3 },
        hs: 1.875,
        tp: 8.8,
        direction: 0.5,
        components: 64,
        spreading: 1,
        seed: 7,
    }
}

/// The frequency grid of the tables: 0.1 to 4 rad/s every 0.05 rad/s (79 points), covering the
/// components.
const D_OMEGA: f64 = 0.05;
fn frequencies() -> Vec<f64> {
    (0..79).map(|j| 0.1 + D_OMEGA * j as f64).collect()
}

/// The box's values as a table, at `frequencies` and `headings`: amplitude and phase of each
/// RAO, and the drift.
fn box_table(frequencies: &[f64], headings: &[f64]) -> ForceRaoSpec {
    let grid = |f: &dyn Fn(f64, f64) -> f64| -> Vec<Vec<f64>> {
        frequencies
            .iter()
            .map(|&w| headings.iter().map(|&b| f(w, b)).collect())
            .collect()
    };
    let rao = |i: usize| move |w: f64, b: f64| HULL.froude_krylov(w, b)[i];
    ForceRaoSpec {
        frequencies: frequencies.to_vec(),
        headings: headings.to_vec(),
        amplitude: std::array::from_fn(|i| {
            grid(&|w, b| {
                let (re, im) = rao(i)(w, b);
                re.hypot(im)
            })
        }),
        phase: std::array::from_fn(|i| {
            grid(&|w, b| {
                let (re, im) = rao(i)(w, b);
                im.atan2(re)
            })
        }),
        drift: [
            Some(grid(&|w, b| HULL.drift(w, b)[0])),
            Some(grid(&|w, b| HULL.drift(w, b)[1])),
        ],
    }
}

fn bins() -> Vec<f64> {
    (0..HEADING_BINS).map(bin_heading).collect()
}

/// The bound on linear interpolation's error over the grid interval holding `omega`, for each
/// of `values(ω)`'s entries, at every heading bin: `Δω²/8 · max |f''|` (the remainder of
/// linear interpolation). `max |f''|` is estimated by second differences of step Δω/16 over
/// the interval widened by one step each side; a second difference is `f''` at some point
/// within its three samples, and the sampled maximum falls short of the true one by at most
/// `|f'''| Δω/16`, which over the box's smooth RAOs (their scale in ω is the ≈ 0.5 rad/s over
/// which `kL/2` moves by π at these frequencies, ten times the grid step) is a few per cent of
/// `|f''|`: the factor 2 covers it with room.
fn interpolation_bound<const N: usize>(
    omega: f64,
    values: impl Fn(f64, f64) -> [f64; N],
) -> [f64; N] {
    let j = ((omega - 0.1) / D_OMEGA).floor();
    let lo = 0.1 + D_OMEGA * j;
    let d = D_OMEGA / 16.0;
    let mut max = [0.0_f64; N];
    for b in bins() {
        for s in 0..=18 {
            let w = lo - d + d * s as f64;
            let (a, m, c) = (values(w - d, b), values(w, b), values(w + d, b));
            for i in 0..N {
                max[i] = max[i].max(((a[i] - 2.0 * m[i] + c[i]) / (d * d)).abs());
            }
        }
    }
    max.map(|f2| 2.0 * D_OMEGA * D_OMEGA / 8.0 * f2)
}

fn box_re_im(w: f64, b: f64) -> [f64; 6] {
    let f = HULL.froude_krylov(w, b);
    [f[0].0, f[0].1, f[1].0, f[1].1, f[2].0, f[2].1]
}

/// The bound on each load's difference between the waves on the table and on the box: per
/// component `A_k` times its RAO's interpolation bound (re + im), summed; the drift by
/// Newman's products (`|√a − √b| ≤ √(2|a − b|)` for the table's entries, whatever their
/// signs).
fn load_bounds(waves: &Waves) -> ([f64; 3], [f64; 2]) {
    let mut first = [0.0; 3];
    let (mut d, mut s) = ([0.0; 2], [0.0; 2]);
    for c in waves.components() {
        let e = interpolation_bound(c.omega, box_re_im);
        for i in 0..3 {
            first[i] += c.amplitude * (e[2 * i] + e[2 * i + 1]);
        }
        let et = interpolation_bound(c.omega, |w, b| HULL.drift(w, b));
        for i in 0..2 {
            let t_max = bins()
                .into_iter()
                .map(|b| HULL.drift(c.omega, b)[i].abs())
                .fold(0.0, f64::max);
            d[i] += c.amplitude * (2.0 * et[i]).sqrt();
            s[i] += c.amplitude * t_max.sqrt();
        }
    }
    // F = Re(u conj v) with |u|, |v| ≤ S (+ D for the table's): |ΔF| ≤ 2 D (S + D) + D².
    let drift = std::array::from_fn(|i| 2.0 * d[i] * (s[i] + d[i]) + d[i] * d[i]);
    (first, drift)
}

#[test]
fn a_table_of_the_box_values_gives_the_box_loads_within_the_interpolation_error() {
    let table = box_table(&frequencies(), &bins())
        .check()
        .expect("a valid table");
    let on_box = Waves::new(&sea(), &HULL);
    let on_table = Waves::new(&sea(), &table);
    let (first_bound, drift_bound) = load_bounds(&on_box);
    let mut worst = [0.0_f64; 5];
    for i in 0..200 {
        let t = 1.7 * i as f64;
        let (x, y) = (15.0 * (0.1 * t).sin(), 190.0 - 3.0 * t);
        let psi = (0.37 * i as f64).rem_euclid(TAU) - PI;
        let (f_box, d_box) = on_box.direct_loads(t, x, y, psi);
        let (f_tab, d_tab) = on_table.direct_loads(t, x, y, psi);
        for j in 0..3 {
            let e = (f_box[j] - f_tab[j]).abs();
            assert!(
                e <= first_bound[j],
                "load {j} at t = {t}: {e} > {}",
                first_bound[j]
            );
            worst[j] = worst[j].max(e / first_bound[j]);
        }
        for j in 0..2 {
            let e = (d_box[j] - d_tab[j]).abs();
            assert!(
                e <= drift_bound[j],
                "drift {j} at t = {t}: {e} > {}",
                drift_bound[j]
            );
            worst[3 + j] = worst[3 + j].max(e / drift_bound[j]);
        }
        assert_eq!(d_tab[2], 0.0);
    }
    // The bound is not vacuous: a table 5 % off the box breaks it.
    let mut off = box_table(&frequencies(), &bins());
    off.amplitude[0]
        .iter_mut()
        .flatten()
        .for_each(|a| *a *= 1.05);
    let off = Waves::new(&sea(), &off.check().unwrap());
    let broken = (0..200).any(|i| {
        let t = 1.7 * i as f64;
        let (f_box, _) = on_box.direct_loads(t, 0.0, 190.0, 0.3);
        let (f_off, _) = off.direct_loads(t, 0.0, 190.0, 0.3);
        (f_box[0] - f_off[0]).abs() > first_bound[0]
    });
    assert!(
        broken,
        "a 5 % error in the surge RAO stays within {first_bound:?}"
    );
    eprintln!("worst error / bound: {worst:?}; bounds {first_bound:?} {drift_bound:?}");
}

#[test]
fn a_table_on_the_grid_itself_is_the_box_to_rounding() {
    // At the table's own frequencies and headings there is nothing to interpolate: amplitude
    // and phase back to re and im cost a few ulp.
    let f = frequencies();
    let table = box_table(&f, &bins()).check().unwrap();
    for &w in &f[3..60] {
        for b in bins() {
            let (want, got) = (HULL.froude_krylov(w, b), table.raos(w, b));
            let scale = want.iter().map(|v| v.0.hypot(v.1)).fold(1.0, f64::max);
            for (a, g) in want.iter().zip(&got) {
                assert!((a.0 - g.0).abs() <= 1e-14 * scale && (a.1 - g.1).abs() <= 1e-14 * scale);
            }
            let (dw, dg) = (HULL.drift(w, b), RaoSource::drift(&table, w, b));
            assert!((dw[0] - dg[0]).abs() <= 1e-12 * dw[0].abs().max(1.0));
            assert!((dw[1] - dg[1]).abs() <= 1e-12 * dw[1].abs().max(1.0));
        }
    }
}

#[test]
fn a_half_table_is_mirrored_to_the_other_side() {
    // 0 to π every 5°: 37 headings.
    let half: Vec<f64> = (0..=36).map(|m| PI * m as f64 / 36.0).collect();
    let f = frequencies();
    let full = box_table(&f, &bins()).check().unwrap();
    let mirrored = box_table(&f, &half).check().unwrap();
    for &w in &[0.5, 0.83, 1.4] {
        for m in 0..72 {
            // Off the grid in heading too: both interpolate the same values (the box is
            // symmetric, F_X even and F_Y, F_N odd in β), so they agree to rounding.
            let b = bin_heading(m) + 0.02;
            let (a, g) = (full.raos(w, b), mirrored.raos(w, b));
            for (x, y) in a.iter().zip(&g) {
                assert!(
                    (x.0 - y.0).abs() < 1e-6 * (1.0 + x.0.abs()),
                    "{w} {b}: {a:?} {g:?}"
                );
                assert!(
                    (x.1 - y.1).abs() < 1e-6 * (1.0 + x.1.abs()),
                    "{w} {b}: {a:?} {g:?}"
                );
            }
            let (a, g) = (
                RaoSource::drift(&full, w, b),
                RaoSource::drift(&mirrored, w, b),
            );
            assert!((a[0] - g[0]).abs() < 1e-6 * (1.0 + a[0].abs()));
            assert!((a[1] - g[1]).abs() < 1e-6 * (1.0 + a[1].abs()));
        }
    }
}

#[test]
fn a_table_without_drift_takes_the_box_drift_or_none() {
    let mut spec = box_table(&frequencies(), &bins());
    spec.drift = [None, None];
    let table = spec.check().unwrap();
    assert!(!table.has_drift());
    assert_eq!(RaoSource::drift(&table, 0.8, 1.0), [0.0, 0.0]);
    let with_box = table.with_box_drift(HULL);
    assert_eq!(RaoSource::drift(&with_box, 0.8, 1.0), HULL.drift(0.8, 1.0));
}

#[test]
fn bad_tables_are_rejected_naming_the_field() {
    let good = box_table(&[0.3, 0.6, 0.9], &[0.0, 1.0, 2.0, 4.0]);
    assert!(good.check().is_ok());
    let fields = |spec: &ForceRaoSpec| -> Vec<(String, String)> {
        spec.check()
            .expect_err("a bad table")
            .into_iter()
            .map(|v| (v.field, v.rule))
            .collect()
    };
    let mut s = good.clone();
    s.frequencies = vec![0.3, 0.9, 0.6];
    assert_eq!(fields(&s)[0].0, "frequencies");
    assert!(fields(&s)[0].1.contains("strictly increasing"));
    let mut s = good.clone();
    s.frequencies[0] = -0.3;
    assert_eq!(
        fields(&s)[0],
        ("frequencies".into(), "must be finite and > 0".into())
    );
    let mut s = good.clone();
    s.headings[3] = 7.0;
    assert_eq!(
        fields(&s)[0],
        ("headings".into(), "must be in [0, 2π) rad".into())
    );
    let mut s = good.clone();
    s.headings = vec![0.0, 1.0, 3.0];
    for grid in s.amplitude.iter_mut().chain(s.phase.iter_mut()) {
        grid.iter_mut().for_each(|r| r.truncate(3));
    }
    for d in s.drift.iter_mut().flatten() {
        d.iter_mut().for_each(|r| r.truncate(3));
    }
    assert!(
        fields(&s)[0].1.contains("must run from 0 to π"),
        "{:?}",
        fields(&s)
    );
    let mut s = good.clone();
    s.amplitude[1][2].pop();
    assert_eq!(fields(&s)[0].0, "sway_amp");
    assert!(fields(&s)[0].1.contains("4 values (one per heading)"));
    let mut s = good.clone();
    s.phase[2].pop();
    assert_eq!(fields(&s)[0].0, "yaw_phase");
    assert!(fields(&s)[0].1.contains("3 rows (one per frequency)"));
    let mut s = good.clone();
    s.amplitude[0][1][1] = f64::NAN;
    assert_eq!(fields(&s)[0], ("surge_amp".into(), "must be finite".into()));
    let mut s = good.clone();
    s.amplitude[2][0][0] = -1.0;
    assert_eq!(fields(&s)[0].0, "yaw_amp");
    let mut s = good.clone();
    s.drift[1] = None;
    assert_eq!(fields(&s)[0].0, "sway_drift");
}

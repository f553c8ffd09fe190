//! Synthetic runs for the figures' tests: shaped like the reference runs, without the
//! estimates (a PID), and at sea.

use coxswain_studies::trace::Trace;

/// FT-ORDCL's 25 columns, from its declarations.
pub(crate) fn ftordcl_columns() -> Vec<&'static str> {
    coxswain::log::LogSchema::new(coxswain::control::ftordcl::CHANNELS, true)
        .names()
        .collect()
}

/// A synthetic run shaped like the reference runs: a 200 m circle travelled clockwise at
/// 4 m/s, the vessel sailing astern with the desired point z0 = 10 m behind it, exponentially
/// decaying errors, and a steady error of size `steady` (FT-ORDCL ~1e-3, FT-NN ~1e-1).
pub(crate) fn synthetic_trace(controller: &str, steady: f64, rows: usize) -> Trace {
    let mut trace = Trace::new("synthetic", controller, ftordcl_columns());
    let h = 300.0 / (rows - 1) as f64;
    for k in 0..rows {
        let t = k as f64 * h;
        let (x_d, y_d) = (200.0 * (0.02 * t).sin(), 200.0 * (0.02 * t).cos());
        // Direction of travel of the desired point; the vessel points the other way.
        let (vx, vy) = ((0.02 * t).cos(), -(0.02 * t).sin());
        let phi_ss = (-vy).atan2(-vx);
        let blend = (-t / 15.0).exp();
        let phi = phi_ss + blend * (-0.02 * std::f64::consts::PI - phi_ss);
        let z_e = 12.0 * (-t / 8.0).exp() + steady * (0.3 * t).sin();
        let theta_e = 0.4 * (-t / 6.0).exp() * t.cos() + steady * 0.1 * (0.2 * t).cos();
        let dist = 10.0 + z_e;
        let x = x_d + dist * phi.cos() + blend * 5.0;
        let y = y_d + dist * phi.sin() - blend * 3.0;
        let u = -4.0 * (1.0 - (-t / 5.0).exp());
        let v = 0.05 * (0.2 * t).sin() * (1.0 + blend);
        let r = -0.02 * (1.0 - blend) + 0.01 * blend * t.sin();
        let d_u = 8.6e4 + 2e4 * (0.3 * t).sin() + 1e4 * (0.2 * t).cos();
        let d_u_hat = d_u - (3e4 * (-t / 4.0).exp() + steady * 1e3 * (0.3 * t).cos());
        let d_r = -3e5 + 1e5 * (0.2 * t).sin() + 1e5 * (0.5 * t).cos();
        let d_r_hat = d_r - (1e5 * (-t / 4.0).exp() + steady * 1e4 * (0.5 * t).sin());
        let tau_u = -d_u_hat + 5e3 * (-t / 3.0).exp() * (3.0 * t).sin();
        let tau_r = -d_r_hat + 1e6 * (-t / 3.0).exp();
        let w_u = 1e3 * (1.0 - (-t / 20.0).exp()) / steady.sqrt();
        let w_r = 1e4 * (1.0 - (-t / 30.0).exp()) / steady.sqrt();
        let row = [
            t,
            x,
            y,
            phi,
            u,
            v,
            r,
            x_d,
            y_d,
            z_e,
            theta_e,
            0.1 * z_e,
            0.1 * theta_e,
            u - 0.1,
            r - 0.01,
            tau_u,
            tau_r,
            d_u,
            d_u_hat,
            d_r,
            d_r_hat,
            w_u,
            w_r,
            steady * (0.1 * t).sin(),
            steady * (0.1 * t).cos(),
        ];
        assert_eq!(row.len(), ftordcl_columns().len());
        trace.push_row(row);
    }
    trace
}

/// A run of a controller that computes no network or observer signals: the synthetic run
/// without the estimates `D_u_hat`, `D_r_hat` and FT-ORDCL's internal channels (its
/// declarations': the weight norms and prediction errors).
pub(crate) fn without_estimates(trace: Trace) -> Trace {
    use coxswain::control::{ChannelGroup, ftordcl::CHANNELS};
    let internal = |n: &str| {
        CHANNELS
            .iter()
            .any(|c| c.name == n && c.group == ChannelGroup::Internal)
    };
    let kept: Vec<&'static str> = trace
        .names()
        .iter()
        .copied()
        .filter(|n| !["D_u_hat", "D_r_hat"].contains(n) && !internal(n))
        .collect();
    let mut out = Trace::new(
        trace.scenario.clone(),
        trace.controller.clone(),
        kept.clone(),
    );
    for k in 0..trace.len() {
        out.push_row(kept.iter().map(|n| trace.col(n)[k]));
    }
    out
}

/// `trace` at sea: its columns and the sea's seven (WORLD §7, §8) of the supply vessel's order
/// of size in a moderate sea (docs/world.md: H_s ≈ 1.9 m, T_p ≈ 9 s): an elevation of two
/// swells (0.7 and 1.1 rad/s), wave loads oscillating with them about a small drift, and wind
/// loads varying slowly with the relative wind angle, plus a gust; its recorded target sea the
/// JONSWAP spectrum of H_s = 1.875 m, T_p = 9 s.
pub(crate) fn at_sea(trace: &Trace) -> Trace {
    let mut names: Vec<&'static str> = trace.names().to_vec();
    names.extend(super::sea::SEA_COLUMNS);
    let mut out = Trace::new(trace.scenario.clone(), trace.controller.clone(), names);
    for k in 0..trace.len() {
        let t = trace.col("t")[k];
        let (a, b) = ((0.7 * t).cos(), (1.1 * t + 1.0).cos());
        let slow = (0.02 * t).sin();
        let gust = 0.2 * (0.3 * t).sin();
        let sea = [
            0.7 * a + 0.3 * b,
            -4e3 * (1.0 + gust) * (0.02 * t).cos(),
            1.5e4 * (1.0 + gust) * slow,
            -6e4 * (1.0 + gust) * slow,
            -2e3 + 8e4 * a + 3e4 * b,
            5e3 + 2e5 * (0.7 * t + 0.5).sin(),
            -3e6 * a * slow,
        ];
        out.push_row(trace.names().iter().map(|n| trace.col(n)[k]).chain(sea));
    }
    // The sea state the figure draws as the target (docs/world.md's code 4 at T_p = 9 s).
    out.set_wave_spec(coxswain::environment::WaveSpec {
        hs: 1.875,
        tp: 9.0,
        ..Default::default()
    });
    out
}

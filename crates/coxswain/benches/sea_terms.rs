//! The sea's terms alone, per RK4 step (four stages, the step's three times): the waves (64
//! long-crested components, the benchmark sea of `common/world.rs`) along a path at 4 m/s
//! turning at 0.02 rad/s (the paper's circle), the wind with NORSOK gusts, and the gusts
//! alone. Each iteration is 2000 steps of 0.01 s from `start`, as a 20-s run steps them.
//!
//! `cargo bench -p coxswain --bench sea_terms` (add `-- --quick` for a short run).

#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use coxswain::environment::{ForceTerm, StagePoint, Waves, Wind, WindSpec};
use coxswain::integrate::{RK4_STAGE_TIME, rk4_distinct_times};
use coxswain::prelude::*;
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/sea4.rs"]
mod sea4;

const H: f64 = 0.01;
const STEPS: usize = 2000;

/// The paper's circle (200 m at 0.02 rad/s), heading along it: every stage's point of the
/// 2000 steps, computed once (so that the benchmark times the terms only).
fn points() -> Vec<StagePoint> {
    let mut out = Vec::with_capacity(4 * STEPS);
    for k in 0..STEPS {
        let times = rk4_distinct_times(k as f64 * H, H);
        for (stage, &slot) in RK4_STAGE_TIME.iter().enumerate() {
            let t = times[slot];
            let (s, c) = (0.02 * t).sin_cos();
            let phi = -0.02 * t;
            let (sin_phi, cos_phi) = phi.sin_cos();
            out.push(StagePoint {
                stage,
                t,
                state: VesselState {
                    x: 200.0 * s,
                    y: 200.0 * c,
                    phi,
                    u: 4.0,
                    v: 0.0,
                    r: -0.02,
                },
                sin_phi,
                cos_phi,
            });
        }
    }
    out
}

fn steps(term: &mut dyn ForceTerm, points: &[StagePoint]) -> f64 {
    term.start(H);
    points.iter().map(|p| term.load(p)[0]).sum()
}

fn terms(c: &mut Criterion) {
    let (waves, hull, geometry, gusty) =
        (sea4::waves(), sea4::hull(), sea4::geometry(), sea4::wind());
    let points = points();
    let mut group = c.benchmark_group("sea_terms_2000_steps");
    group
        .sample_size(30)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    let mut w = Waves::new(&waves, &hull);
    group.bench_function("waves_64", |b| b.iter(|| black_box(steps(&mut w, &points))));
    let mut wind = Wind::new(&gusty, geometry);
    group.bench_function("wind_gusts", |b| {
        b.iter(|| black_box(steps(&mut wind, &points)))
    });
    let mut calm = Wind::new(
        &WindSpec {
            gust_seed: None,
            ..gusty
        },
        geometry,
    );
    group.bench_function("wind_steady", |b| {
        b.iter(|| black_box(steps(&mut calm, &points)))
    });
    group.finish();
}

criterion_group!(benches, terms);
criterion_main!(benches);

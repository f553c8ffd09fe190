//! Criterion benchmarks of the world models' cost (WORLD §3, §4): Case-1 FT-ORDCL runs of
//! 20 s (2,001 steps) in the paper's ideal world, and with the actuator chain (saturation,
//! rate limit, lag) and the sensor model (noise on every channel, a delay, sample-and-hold)
//! configured. The budget: at most 15 % more per step. Instruction counts (callgrind, release
//! build, the marginal cost of a 20-s run): 4,842 per step in the ideal world, 5,538 with every
//! stage on and the noise drawn at every step (+14.4 %), 5,197 with the sensor sampled at
//! 10 Hz (+7.3 %); the sensor's six normal draws and the controller's own tracking errors of
//! the measurement are the most. Wall time: criterion runs one configuration after another,
//! and on a shared machine the drift between them is larger than the difference;
//! `world_cost.rs` measures the ratio in pairs instead (+20 % with the noise at every step,
//! +10 to +14 % at 10 Hz; docs/performance.md, "What the world models cost per step"). The
//! `noise_draw` group times one draw alone.
//!
//! `cargo bench -p coxswain --bench world` (add `-- --quick` for a short run). Each run
//! starts from `Simulation::reset`, so the iterations time stepping only.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/sea4.rs"]
mod sea4;
#[path = "common/world.rs"]
mod setup;

fn world_runs(c: &mut Criterion) {
    let mut group = c.benchmark_group("world");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    for (name, mut sim) in setup::configurations() {
        group.bench_function(name, |b| b.iter(|| setup::run(&mut sim)));
    }
    group.finish();
}

/// One draw of the sensor's noise, alone: the standard normal (rand_distr's ziggurat) from a
/// ChaCha8 stream, as `Sensor` draws it; and one 64-bit output of the stream.
fn noise_draw(c: &mut Criterion) {
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{RngCore, SeedableRng};
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    c.bench_function("standard_normal_draw", |b| {
        b.iter(|| -> f64 { StandardNormal.sample(&mut rng) })
    });
    c.bench_function("chacha8_next_u64", |b| b.iter(|| rng.next_u64()));
}

criterion_group!(benches, world_runs, noise_draw);
criterion_main!(benches);

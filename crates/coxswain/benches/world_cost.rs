//! The world models' cost as a ratio, measured in pairs (WORLD §3, §4; the budget: a run with
//! actuators and sensors configured at most 15 % slower per step than the ideal world's).
//!
//! On a shared machine a run's wall time drifts by tens of per cent within seconds (other
//! tenants), more than the difference to measure, so benchmarks timed one after another
//! (`world.rs`, criterion) cannot resolve it. Here each configuration of `common/world.rs` is
//! timed in pairs with the ideal world, the two runs back to back and in alternating order, and
//! the ratio of each pair is kept: a slow phase slows both runs of a pair alike. Printed: the
//! median ratio over the pairs with its quartiles, and the ratio of the fastest runs.
//!
//! `cargo bench -p coxswain --bench world_cost` (optional: the number of pairs, default 400,
//! and a filter: only the configurations whose name contains it, e.g. `-- sea 400`).

#![allow(missing_docs)]

use std::time::Instant;

#[path = "common/sea4.rs"]
mod sea4;
#[path = "common/world.rs"]
mod setup;

fn time(sim: &mut setup::Sim) -> f64 {
    let start = Instant::now();
    setup::run(sim);
    start.elapsed().as_secs_f64()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the pair count.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let pairs = args
        .iter()
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(400)
        .max(1);
    let filter = args
        .iter()
        .find(|a| !a.starts_with('-') && a.parse::<usize>().is_err());
    let mut configurations = setup::configurations();
    let (ideal_name, mut ideal) = configurations.remove(0);
    // Warm up: caches, branch predictors and the CPU's clock.
    for _ in 0..20 {
        time(&mut ideal);
    }
    println!("{pairs} pairs per configuration, each against `{ideal_name}`");
    for (name, mut sim) in configurations {
        if filter.is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        let mut ratios = Vec::with_capacity(pairs);
        let (mut fastest_ideal, mut fastest) = (f64::INFINITY, f64::INFINITY);
        for i in 0..pairs {
            let (a, b) = if i % 2 == 0 {
                let a = time(&mut ideal);
                (a, time(&mut sim))
            } else {
                let b = time(&mut sim);
                (time(&mut ideal), b)
            };
            ratios.push(b / a);
            fastest_ideal = fastest_ideal.min(a);
            fastest = fastest.min(b);
        }
        ratios.sort_by(f64::total_cmp);
        let pct = |r: f64| 100.0 * (r - 1.0);
        println!(
            "{name}: median {:+.1} % (quartiles {:+.1} % to {:+.1} %), fastest runs {:+.1} % \
             ({:.0} µs against {:.0} µs)",
            pct(quantile(&ratios, 0.5)),
            pct(quantile(&ratios, 0.25)),
            pct(quantile(&ratios, 0.75)),
            pct(fastest / fastest_ideal),
            fastest * 1e6,
            fastest_ideal * 1e6,
        );
    }
}

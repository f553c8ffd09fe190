//! Criterion benchmarks of the hot paths on the reference configuration (SPEC §9, Case 1):
//! one FT-ORDCL step, one RK4 plant step and whole 300-s runs (FT-ORDCL's, and the MPC
//! baseline's of `scenarios/case1-mpc.toml`, CONTROL §3).
//!
//! `cargo bench -p coxswain` (add `-- --quick` for a short run). Each benchmark keeps its time
//! small: 20 samples, 3 s of measurement after 0.5 s of warm-up.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use coxswain::PAPER_INITIAL_STATE;
use coxswain::control::mpc::{Mpc, MpcParams};
use coxswain::environment::{Environment, StageDisturbances};
use coxswain::prelude::*;
use coxswain::sim::Discard;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};

const STEP: f64 = 0.01;

fn case1_plant() -> Plant<SinusoidalEnvironment> {
    let vessel = Vessel::supply();
    Plant::new(
        vessel,
        SinusoidalEnvironment::paper(PaperCase::Case1, vessel.spec()),
    )
}

fn reference_controller() -> FtOrdcl {
    FtOrdcl::from_params(FtOrdclParams::reference(Scheme::FtOrdcl), STEP).expect("valid parameters")
}

/// One sample of the closed loop: time, measured state, reference.
type Sample = (f64, VesselState, ReferenceSample);

/// The controller's input as the simulator builds it: the measurement of `state` (its
/// heading's `sin_cos`) and the task's errors (2)–(5), (12) relative to `reference`.
#[inline]
fn control_input(
    task: &TrackingTask,
    t: f64,
    state: &VesselState,
    reference: &ReferenceSample,
) -> ControlInput {
    let measurement = Measurement::new(*state);
    ControlInput {
        t,
        measurement,
        reference: *reference,
        tracking: task.errors(&measurement, reference),
        path: None,
    }
}

/// The closed loop of the reference configuration stepped by hand up to `t = k0 h`; returns
/// the controller as it is then and the samples of the `n` steps that follow.
fn steady_segment(k0: usize, n: usize) -> (FtOrdcl, Vec<Sample>) {
    let plant = case1_plant();
    let task = TrackingTask::PAPER;
    let mut controller = reference_controller();
    let mut diagnostics = vec![0.0; controller.channels().len()];
    let mut state = PAPER_INITIAL_STATE;
    let mut step = |controller: &mut FtOrdcl, k: usize, state: &mut VesselState| {
        let t = k as f64 * STEP;
        let reference = Circle::PAPER.sample(t);
        let measured = *state;
        let out = controller
            .step(
                &control_input(&task, t, &measured, &reference),
                &mut diagnostics,
            )
            .expect("the run completes");
        *state = plant.rk4_step(t, &measured, [out.tau_u, out.tau_r], STEP);
        (t, measured, reference)
    };
    for k in 0..k0 {
        step(&mut controller, k, &mut state);
    }
    let snapshot = controller.clone();
    let samples = (k0..k0 + n)
        .map(|k| step(&mut controller, k, &mut state))
        .collect();
    (snapshot, samples)
}

fn configure(c: &mut Criterion) -> BenchmarkGroup<'_, WallTime> {
    let mut group = c.benchmark_group("coxswain");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    group
}

/// One FT-ORDCL step (45 RBF nodes, M = 5) on the measurements of the settled closed loop
/// (t ≥ 200 s), replayed in a cycle of 10 s. Each iteration builds the controller's input as
/// the simulator does (the heading's `sin_cos` and the task's errors), which the controller
/// step computed itself before the tracking task moved to the simulator.
fn controller_step(c: &mut Criterion) {
    let (mut controller, samples) = steady_segment(20_000, 1_000);
    let task = TrackingTask::PAPER;
    let mut diagnostics = vec![0.0; controller.channels().len()];
    let mut i = 0;
    let mut group = configure(c);
    group.bench_function("controller_step", |b| {
        b.iter(|| {
            let (t, s, reference) = &samples[i];
            i = (i + 1) % samples.len();
            let input = control_input(
                black_box(&task),
                black_box(*t),
                black_box(s),
                black_box(reference),
            );
            let out = controller.step(&input, black_box(&mut diagnostics));
            black_box(out.expect("the run completes"))
        })
    });
    group.finish();
}

/// One RK4 step of the Case-1 plant from a settled state: `Plant::rk4_step` on its own (three
/// direct evaluations of `τ_e`), and as the simulator steps it (`τ_e` of consecutive steps from
/// the run's `StageDisturbances`, then `Plant::rk4_step_with_disturbances`).
fn plant_rk4_step(c: &mut Criterion) {
    let plant = case1_plant();
    let (_, samples) = steady_segment(20_000, 1);
    let (t, s, _) = samples[0];
    let tau = [2.0e4, -3.0e5];
    let mut group = configure(c);
    group.bench_function("plant_rk4_step", |b| {
        b.iter(|| {
            black_box(plant.rk4_step(black_box(t), black_box(&s), black_box(tau), black_box(STEP)))
        })
    });
    let mut stages = plant.environment.stage_disturbances(STEP);
    let mut k = 20_000_usize;
    group.bench_function("plant_rk4_step_staged", |b| {
        b.iter(|| {
            let disturbances = stages.at_step(&plant.environment, k as f64 * STEP);
            k += 1;
            black_box(plant.rk4_step_with_disturbances(
                black_box(&s),
                black_box(tau),
                black_box(STEP),
                &disturbances,
            ))
        })
    });
    group.finish();
}

/// Whole 300-s Case-1 FT-ORDCL runs (30,000 steps), without output and with the metrics.
fn case1_runs(c: &mut Criterion) {
    let plant = case1_plant();
    let config = SimConfig::new(300.0, STEP);
    let mut group = configure(c);
    group.bench_function("case1_run_300s", |b| {
        b.iter(|| {
            let mut controller = reference_controller();
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                Discard,
            )
            .expect("the run completes")
        })
    });
    group.bench_function("case1_run_300s_metrics", |b| {
        b.iter(|| {
            let mut controller = reference_controller();
            let mut metrics =
                MetricsAccumulator::new(&MetricsConfig::default(), config.step, config.steps);
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                &mut metrics,
            )
            .expect("the run completes");
            metrics.finish()
        })
    });
    group.finish();
}

/// A whole 300-s Case-1 run of the MPC baseline with its defaults (`scenarios/case1-mpc.toml`:
/// `T_s = 0.1 s`, `N = 30`, `N_c = 10`; 3,001 solves), without output. Ten samples: a run takes
/// most of a second.
fn case1_mpc_run(c: &mut Criterion) {
    let plant = case1_plant();
    let config = SimConfig::new(300.0, STEP);
    let mut group = c.benchmark_group("coxswain");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_millis(500));
    group.bench_function("case1_mpc_run_300s", |b| {
        b.iter(|| {
            let mut controller =
                Mpc::from_params(MpcParams::default(), STEP).expect("valid parameters");
            simulate(
                &plant,
                &Circle::PAPER,
                &mut controller,
                PAPER_INITIAL_STATE,
                &config,
                Discard,
            )
            .expect("the run completes")
        })
    });
    group.finish();
}

criterion_group!(
    benches,
    controller_step,
    plant_rk4_step,
    case1_runs,
    case1_mpc_run
);
criterion_main!(benches);

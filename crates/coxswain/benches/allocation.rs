//! Thrust allocation's cost per controller period (BOATS §3): one `Thrusters::step` of the
//! Otter's two propellers, with MSS's pseudo-inverse and with the QP on clarabel, under a
//! command that moves in and out of saturation (so the QP's active set changes).
//!
//! `cargo bench -p coxswain --bench allocation`

#![allow(missing_docs)]

use std::hint::black_box;

use coxswain::actuator::{AllocationSpec, ThrusterKind, ThrusterSet, ThrusterSpec};
use criterion::{Criterion, criterion_group, criterion_main};

fn otter(allocation: AllocationSpec) -> coxswain::actuator::Thrusters {
    let propeller = |name, l_y| ThrusterSpec {
        name,
        kind: ThrusterKind::Propeller,
        l_x: 0.0,
        l_y,
        k_pos: 0.01108,
        k_neg: 0.006445,
        n_min: -101.73666550381692,
        n_max: 103.93086427398005,
        time_constant: 0.1,
    };
    ThrusterSet {
        thrusters: vec![propeller("left", -0.395), propeller("right", 0.395)],
        allocation,
    }
    .check(0.05)
    .expect("the Otter's propellers are valid")
}

fn allocation(c: &mut Criterion) {
    for (name, spec) in [
        ("pseudo_inverse_step", AllocationSpec::PSEUDO_INVERSE),
        ("qp_step", AllocationSpec::QP),
    ] {
        let mut t = otter(spec);
        let mut k = 0_u64;
        c.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                // Surge between −100 and 300 N, yaw ±40 N·m: saturating a third of the time.
                let phase = (k % 64) as f64 / 64.0 * std::f64::consts::TAU;
                let tau = [100.0 + 200.0 * phase.sin(), 40.0 * (2.0 * phase).cos()];
                black_box(t.step(black_box(tau)))
            })
        });
    }
}

criterion_group!(benches, allocation);
criterion_main!(benches);

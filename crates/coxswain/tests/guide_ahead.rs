//! Path following's guidance taken ahead of the step (`Simulation::guide_ahead`, BOATS §4):
//! what a plant that publishes the guidance before it is commanded needs. The sample is the
//! step's own, and asking for it (twice, at every step) changes no number of the run.

mod common;

use coxswain::control::{ControllerParams, HeadingAutopilotParams};
use coxswain::guidance::{LosLaw, LosSpec};
use coxswain::navigation::EkfSpec;
use coxswain::prelude::*;
use coxswain::sensor::SensorSpec;
use coxswain::sim::{Simulation, StepRecord};

const H: f64 = 0.05;

/// The Otter's inertia (vessels/otter.toml) on a diagonal hull, SIMotter's ALOS gains on a
/// square route of 50 m legs, for 150 s (past the first switches), with a noisy sensor.
fn otter()
-> Simulation<SinusoidalEnvironment, Circle, coxswain::control::heading_autopilot::HeadingAutopilot>
{
    let otter = common::otter_inertia();
    let route = LosSpec {
        waypoints: vec![[0.0, 0.0], [50.0, 0.0], [50.0, 50.0], [0.0, 50.0]],
        densify: 2,
        law: LosLaw::Alos { gamma: 0.001 },
        delta: 10.0,
        r_switch: 5.0,
        k_f: 0.3,
    };
    let sensor = SensorSpec {
        noise_std: [0.5, 0.5, 0.01, 0.05, 0.05, 0.001],
        seed: 3,
        ..SensorSpec::default()
    };
    Simulation::new(
        Plant::new(
            VesselSpec::diagonal(&otter).check().unwrap(),
            SinusoidalEnvironment::NONE,
        ),
        Circle::PAPER,
        HeadingAutopilotParams::default().build(H).unwrap(),
        VesselState::default(),
        SimConfig::new(150.0, H),
    )
    .with_path_following(route.check().unwrap())
    .with_sensor(sensor.check().unwrap())
}

/// Each step's state, input and path sample, as bits.
fn bits(r: &StepRecord<'_>) -> Vec<u64> {
    let p = r.path.unwrap();
    let mut v: Vec<u64> = r.state.to_array().iter().map(|x| x.to_bits()).collect();
    v.extend([r.output.tau_u, r.output.tau_r].map(f64::to_bits));
    v.extend([p.psi_ref, p.x_e, p.y_e, p.pi_h, p.adaptive, p.psi_d, p.r_d].map(f64::to_bits));
    v.push(p.waypoint as u64);
    v
}

#[test]
fn the_sample_taken_ahead_is_the_steps_own() {
    let mut plain = otter();
    let mut expected = Vec::new();
    while !plain.is_finished() {
        expected.push(bits(&plain.step().unwrap()));
    }
    let mut ahead = otter();
    let mut got = Vec::new();
    let mut switches = 0;
    while !ahead.is_finished() {
        let sample = ahead.guide_ahead().unwrap();
        assert_eq!(
            ahead.guide_ahead(),
            Some(sample),
            "asked again at k = {}",
            ahead.k()
        );
        let record = ahead.step().unwrap();
        assert_eq!(record.path, Some(sample), "k = {}", record.k);
        switches += usize::from(
            got.last()
                .is_some_and(|b: &Vec<u64>| b[15] != sample.waypoint as u64),
        );
        got.push(bits(&record));
    }
    assert_eq!(got, expected);
    // The run turned at least one waypoint, so the switch logic was exercised ahead too.
    assert!(switches >= 1, "{switches}");
}

#[test]
fn nothing_to_take_ahead_without_a_route_or_with_a_navigation_filter() {
    let mut bare = Simulation::new(
        Plant::new(Vessel::supply(), SinusoidalEnvironment::NONE),
        Circle::PAPER,
        HeadingAutopilotParams::default().build(H).unwrap(),
        VesselState::default(),
        SimConfig::new(1.0, H),
    );
    assert_eq!(bare.guide_ahead(), None);
    let gnss = [0.5, 0.5, 0.01, 0.05, 0.05, 0.001];
    let mut filtered = otter().with_navigation(
        EkfSpec::new(VesselSpec::supply(), gnss, VesselState::default())
            .check()
            .unwrap(),
    );
    assert_eq!(filtered.guide_ahead(), None);
    // Asking did not step the guidance: the first step's sample is a fresh one's.
    assert_eq!(filtered.step().unwrap().path.unwrap().waypoint, 1);
}

//! The plant's step in a sea: the state-aware loads ([`Sea`]) at each RK4 stage's own time
//! and state, beside `τ_e` at the stage's time. A simulation without a sea never comes here.

use crate::actuator::chain::{Actuator, ActuatorSample};
use crate::environment::{Environment, Sea, StagePoint};
use crate::integrate::{RK4_STAGE_TIME, rk4_distinct_times, rk4_staged, sin_cos_near};
use crate::vessel::VesselState;

use super::plant::Plant;
use super::record::{SimError, finite_lumped};

impl<E: Environment> Plant<E> {
    /// One RK4 step of `h` from `(t, s)` (with `sin φ`, `cos φ` of `s` given), the input of
    /// each stage given, `τ_e` at the three distinct stage times given, and the sea's loads
    /// evaluated at each stage's `(t, η, ν)` and added to `τ_e`; with `record`, the sea keeps
    /// its stage-1 values (its channels).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn rk4_step_in_sea(
        &self,
        t: f64,
        s: &VesselState,
        sin0: f64,
        cos0: f64,
        inputs: &[[f64; 2]; 4],
        h: f64,
        disturbances: &[[f64; 3]; 3],
        sea: &mut Sea,
        record: bool,
    ) -> VesselState {
        let times = rk4_distinct_times(t, h);
        let y0 = s.to_array();
        let y = rk4_staged(
            #[inline(always)]
            |stage, y| {
                let (sin_phi, cos_phi) = if stage == 0 {
                    (sin0, cos0)
                } else {
                    sin_cos_near(y0[2], sin0, cos0, y[2])
                };
                let state = VesselState::from_array(*y);
                let time = RK4_STAGE_TIME[stage];
                let point = StagePoint {
                    stage,
                    t: times[time],
                    state,
                    sin_phi,
                    cos_phi,
                };
                let load = sea.load(&point, record && stage == 0);
                let d = disturbances[time];
                let d = [d[0] + load[0], d[1] + load[1], d[2] + load[2]];
                self.derivative_with_disturbance_and_heading(
                    &state,
                    inputs[stage],
                    d,
                    sin_phi,
                    cos_phi,
                )
            },
            y0,
            h,
        );
        VesselState::from_array(y)
    }
}

/// The plant advanced over one controller period in the sea: the input `tau` through the
/// actuator (if any) as the calm step passes it, `n` RK4 steps of `h / n` (the first with the
/// given `disturbances`, the stage times of `(t, h)` when `n = 1`), the sea's channels recorded
/// at the period's first stage. Returns the state at `t + h` and what the actuator applied.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn advance_in_sea<E: Environment>(
    plant: &Plant<E>,
    sea: &mut Sea,
    actuator: Option<&mut Actuator>,
    state: &VesselState,
    trig: (f64, f64),
    tau: [f64; 2],
    t: f64,
    h: f64,
    n: usize,
    disturbances: &[[f64; 3]; 3],
) -> (VesselState, Option<ActuatorSample>) {
    let n = n.max(1);
    let dt = h / n as f64;
    let (mut actuator, target, sample) = match actuator {
        None => (None, tau, None),
        Some(a) => {
            let command = a.command(tau, h);
            let applied = if a.has_lag() {
                a.applied()
            } else {
                command.target
            };
            let sample = ActuatorSample {
                applied,
                saturated: command.saturated,
            };
            (a.has_lag().then_some(a), command.target, Some(sample))
        }
    };
    let mut s = *state;
    for j in 0..n {
        let inputs = match &mut actuator {
            Some(a) => a.lag_step(target, dt),
            None => [target; 4],
        };
        let t_j = t + j as f64 * dt;
        let (sin0, cos0) = if j == 0 { trig } else { s.phi.sin_cos() };
        let own;
        let d = if n == 1 {
            disturbances
        } else {
            let env = &plant.environment;
            own = rk4_distinct_times(t_j, dt).map(|time| env.disturbance(time));
            &own
        };
        s = plant.rk4_step_in_sea(t_j, &s, sin0, cos0, &inputs, dt, d, sea, j == 0);
    }
    (s, sample)
}

/// The plant's period in a sea ([`advance_in_sea`]) and the lumped unknowns of its start with
/// the loads of stage 1, which the step records. Inlined, with the stages and the sea's loads,
/// into the step, and so into the run's AVX2 loop ([`crate::isa`]); only the terms' work at a
/// step's start (the gusts' and the waves' phasors) is called out of line.
#[inline(always)]
#[allow(clippy::too_many_arguments, clippy::result_large_err)]
pub(super) fn sea_period<E: Environment>(
    plant: &Plant<E>,
    sea: &mut Sea,
    actuator: Option<&mut Actuator>,
    state: &VesselState,
    trig: (f64, f64),
    tau: [f64; 2],
    nominal: [f64; 2],
    t: f64,
    h: f64,
    n: usize,
    disturbances: &[[f64; 3]; 3],
) -> Result<(VesselState, [f64; 2], Option<ActuatorSample>), SimError> {
    let (next, actuator) = advance_in_sea(
        plant,
        sea,
        actuator,
        state,
        trig,
        tau,
        t,
        h,
        n,
        disturbances,
    );
    let (d, l) = (disturbances[0], sea.recorded_load());
    let loaded = [d[0] + l[0], d[1] + l[1], d[2] + l[2]];
    let lumped = plant.lumped_unknowns_for(state, tau, loaded, nominal);
    finite_lumped(t, state, lumped)?;
    Ok((next, lumped, actuator))
}

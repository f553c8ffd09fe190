//! What the controller sees when a run has a sensor (WORLD §4) or a navigation filter
//! (CONTROL §2), or follows a route (BOATS §4): the stepper's observation stage, kept out of
//! its hot path.

use crate::control::ControlInput;
use crate::guidance::los::LosGuidance;
use crate::guidance::tracking::{TrackingError, TrackingTask};
use crate::navigation::{Ekf, NavigationError, NavigationSample};
use crate::reference::ReferenceSample;
use crate::sensor::Sensor;
use crate::vessel::{Measurement, VesselState};

/// What the controller sees when the run has a sensor or a navigation filter: the sensor's
/// measurement of `truth` (or the truth, without one) and, with a filter (CONTROL §2), the
/// filter's estimate instead (its prediction over the last period and, at a new sample of the
/// sensor, every period without one, its correction); with the task's errors of what it sees,
/// the measured state and the filter's record. Kept out of line, so that an ideal step
/// carries none of this code.
#[inline(never)]
#[allow(clippy::type_complexity)]
pub(super) fn observe(
    sensor: Option<&mut Sensor>,
    navigation: Option<&mut Ekf>,
    task: &TrackingTask,
    k: usize,
    t: f64,
    truth: Measurement,
    reference: ReferenceSample,
) -> Result<
    (
        Measurement,
        TrackingError,
        Option<VesselState>,
        Option<NavigationSample>,
    ),
    NavigationError,
> {
    let (measurement, measured, sample_every) = match sensor {
        None => (truth, None, 1),
        Some(sensor) => {
            let m = sensor.measure(k, &truth);
            (m, Some(m.state), sensor.spec().sample_every)
        }
    };
    match navigation {
        None => Ok((
            measurement,
            task.errors(&measurement, &reference),
            measured,
            None,
        )),
        Some(filter) => {
            let fresh = k.is_multiple_of(sample_every);
            let sample = filter.update(t, fresh.then_some(&measurement.state))?;
            let m = filter.measurement();
            Ok((m, task.errors(&m, &reference), measured, Some(sample)))
        }
    }
}

/// The step's guidance: `guidance` stepped from the position in `input` (what the controller
/// sees), its sample put in `input`; nothing without a route.
#[inline(always)]
pub(super) fn guide(guidance: &mut Option<LosGuidance>, input: &mut ControlInput, h: f64) {
    if let Some(g) = guidance {
        let seen = &input.measurement.state;
        input.path = Some(g.step(seen.x, seen.y, h));
    }
}

//! The step's checks: the state against the divergence bounds before a step, and what the
//! controller (or the caller) returned against the input bounds. Each passes at once when
//! all is well and otherwise asks its cold diagnosis, whose verdict it is.

use crate::control::{ControlError, ControlOutput, Controller};
use crate::reference::ReferenceSample;
use crate::vessel::VesselState;

use super::config::{Bound, DivergenceLimits};
use super::record::SimError;
/// The state against the divergence bounds: the step's check, which passes at once when
/// every quantity is finite and well within its bound, and otherwise asks
/// [`diagnose_limits`], whose verdict it is.
// `SimError` is large (its `ControlError` carries the state); a step returns `Ok(())`.
#[allow(clippy::result_large_err)]
#[inline(always)]
pub(super) fn check_limits(
    t: f64,
    s: &VesselState,
    reference: &ReferenceSample,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    let (dx, dy) = (s.x - reference.x_d, s.y - reference.y_d);
    let bound = limits.max_distance;
    // Each comparison is false for a NaN, so a NaN anywhere takes the full check; `&` (not
    // `&&`): one branch for all of them.
    let clear = s.is_finite()
        & (s.u.abs() <= limits.max_speed)
        & (s.v.abs() <= limits.max_speed)
        & (s.r.abs() <= limits.max_yaw_rate)
        & (bound >= 0.0)
        & (dx * dx + dy * dy <= 0.25 * (bound * bound));
    if clear {
        Ok(())
    } else {
        diagnose_limits(t, s, reference, limits)
    }
}

/// The divergence check in full, naming the first quantity out of bounds.
#[allow(clippy::result_large_err)]
#[cold]
#[inline(never)]
fn diagnose_limits(
    t: f64,
    s: &VesselState,
    reference: &ReferenceSample,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    if !s.is_finite() {
        return Err(SimError::NonFiniteState { t, state: *s });
    }
    let (dx, dy) = (s.x - reference.x_d, s.y - reference.y_d);
    // `hypot` only when the distance may be near its bound: below half of it (by the squares,
    // with a margin far beyond their rounding) the check passes whatever `hypot` returns.
    let bound = limits.max_distance;
    let distance = if bound >= 0.0 && dx * dx + dy * dy <= 0.25 * (bound * bound) {
        0.0
    } else {
        dx.hypot(dy)
    };
    for (quantity, value, bound) in [
        (Bound::Surge, s.u, limits.max_speed),
        (Bound::Sway, s.v, limits.max_speed),
        (Bound::YawRate, s.r, limits.max_yaw_rate),
        (Bound::Distance, distance, limits.max_distance),
    ] {
        beyond(t, quantity, value, bound, s)?;
    }
    Ok(())
}

/// `value` against its `bound`: the divergence of `quantity`, if `|value|` exceeds it.
#[allow(clippy::result_large_err)]
fn beyond(
    t: f64,
    quantity: Bound,
    value: f64,
    bound: f64,
    state: &VesselState,
) -> Result<(), SimError> {
    if value.abs() > bound {
        return Err(SimError::Divergence {
            t,
            quantity,
            value: value.abs(),
            bound,
            state: *state,
        });
    }
    Ok(())
}

/// The inputs' bounds, and that everything the controller returned is finite: passes at once
/// when all is well, and otherwise asks [`diagnose_output`], whose verdict it is.
#[allow(clippy::result_large_err)]
#[inline(always)]
pub(super) fn check_output<C: Controller + ?Sized>(
    t: f64,
    state: &VesselState,
    output: &ControlOutput,
    diagnostics: &[f64],
    controller: &C,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    // A comparison with a NaN is false, and an infinite input exceeds any finite bound or is
    // caught by `is_finite`; `&`, not `&&`: one branch for all of it.
    let estimate_finite = output
        .estimate
        .is_none_or(|e| e[0].is_finite() & e[1].is_finite());
    let diagnostics_finite = diagnostics.iter().fold(true, |ok, v| ok & v.is_finite());
    let clear = output.tau_u.is_finite()
        & output.tau_r.is_finite()
        & (output.tau_u.abs() <= limits.max_tau_u)
        & (output.tau_r.abs() <= limits.max_tau_r)
        & estimate_finite
        & diagnostics_finite;
    if clear {
        Ok(())
    } else {
        diagnose_output(t, state, output, diagnostics, controller, limits)
    }
}

/// The output check in full, naming the first quantity at fault.
#[allow(clippy::result_large_err)]
#[cold]
#[inline(never)]
fn diagnose_output<C: Controller + ?Sized>(
    t: f64,
    state: &VesselState,
    output: &ControlOutput,
    diagnostics: &[f64],
    controller: &C,
    limits: &DivergenceLimits,
) -> Result<(), SimError> {
    for (quantity, value, bound) in [
        (Bound::TauU, output.tau_u, limits.max_tau_u),
        (Bound::TauR, output.tau_r, limits.max_tau_r),
    ] {
        if !value.is_finite() {
            return Err(ControlError::non_finite(t, quantity.name(), value, state).into());
        }
        beyond(t, quantity, value, bound, state)?;
    }
    if let Some(estimate) = output.estimate {
        for (quantity, value) in [("D_u_hat", estimate[0]), ("D_r_hat", estimate[1])] {
            if !value.is_finite() {
                return Err(ControlError::non_finite(t, quantity, value, state).into());
            }
        }
    }
    if let Some(i) = diagnostics.iter().position(|v| !v.is_finite()) {
        let name = controller
            .channels()
            .get(i)
            .map_or("a diagnostic", |c| c.name);
        return Err(ControlError::non_finite(t, name, diagnostics[i], state).into());
    }
    Ok(())
}

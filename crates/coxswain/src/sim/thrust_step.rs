//! The thrusters' part of a period (BOATS §2, §3): the command allocated (or the caller's
//! shaft speeds taken in its place), what the held shaft speeds produce taken as the plant's
//! input, and the controller told what it got. A simulation without thrusters never comes
//! here.

use crate::actuator::thrusters::Thrusters;
use crate::control::Controller;

/// The thrusters' period for the command `tau` (`τ_u`, `τ_r`), allocated, or for the
/// commanded shaft speeds `speeds` (one per thruster, checked) in allocation's place: returns
/// the input the plant receives (`τ_X`, `τ_N` of the held speeds) and the disturbance at the
/// period's three stage times with their sway force `τ_Y` added (a force held over the
/// period, as the speeds are). `controller` (the acting controller, `None` for a caller's
/// input) hears [`Controller::applied`].
#[inline]
pub(super) fn thrust_period<C: Controller>(
    thrusters: &mut Thrusters,
    controller: Option<&mut C>,
    tau: [f64; 2],
    speeds: Option<&[f64]>,
    mut disturbances: [[f64; 3]; 3],
) -> ([f64; 2], [[f64; 3]; 3]) {
    let applied = match speeds {
        None => thrusters.step(tau),
        Some(n_c) => thrusters.step_speeds(n_c),
    };
    let received = [applied[0], applied[2]];
    if let Some(c) = controller {
        c.applied(tau, received);
    }
    if applied[1] != 0.0 {
        for d in disturbances.iter_mut() {
            d[1] += applied[1];
        }
    }
    (received, disturbances)
}

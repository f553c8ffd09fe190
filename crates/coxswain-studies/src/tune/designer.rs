//! What a tune file may tune: the choices of the designer, not the conditions they are
//! judged on. A parameter is a key of the controller (`controller.<key>`, the family's own
//! keys) or of the navigation filter (`observer.<key>`); a co-design study that sizes the
//! actuator with the gains opts in to its keys (`actuator.<key>`) with `co_design = true`.
//! The run's set-up and the task (`duration`, `step`, the path, `controller.z0`, the initial
//! state), the plant and the conditions (vessel, current, disturbance, sensor, sea) and the
//! scoring (`metrics.*`, `limits.*`) are refused: tuning them changes the question, not the
//! answer (a shorter run "improves" every integral).

use crate::sweep::vary::VaryKey;

/// Why `key` cannot be tuned (`None` when it can), with `co_design` the file's opt-in to
/// the actuator's keys.
pub fn refusal(key: &VaryKey, co_design: bool) -> Option<String> {
    if key.is_controller_param() {
        return None;
    }
    let what = match key.section() {
        Some("observer") => return None,
        Some("actuator") if co_design => return None,
        Some("actuator") => {
            return Some(
                "is the actuator, part of the plant: only the controller's keys \
                 (controller.<key>) and the navigation filter's (observer.<key>) are tuned; a \
                 study that sizes the actuator with the gains sets co_design = true"
                    .into(),
            );
        }
        Some("" | "initial" | "controller") | None => {
            "the task (the run's set-up, the path, z0, the initial state)"
        }
        Some("metrics" | "limits") => "the scoring",
        Some(_) => "the conditions or the plant",
    };
    Some(format!(
        "is part of {what}, not a design choice: only the controller's keys (controller.<key>) \
         and the navigation filter's (observer.<key>) are tuned (the actuator's with \
         co_design = true)"
    ))
}

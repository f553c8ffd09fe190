//! The true plant: a vessel in Fossen's form and its environment, with the RK4 step the
//! simulator advances it by.

use crate::current::Current;
use crate::environment::Environment;
use crate::integrate::{RK4_STAGE_TIME, rk4_distinct_times, rk4_staged, sin_cos_near};
use crate::vessel::{Vessel, VesselState};

/// The true plant: a vessel, what the controller does not know of it (uncertainty and
/// disturbance), and the water it moves in (a current, or none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<E> {
    /// The vessel (Fossen form).
    pub vessel: Vessel,
    /// Uncertain dynamics and disturbances.
    pub environment: E,
    /// The ocean current (WORLD §2), or none: the plain model of WORLD §1, evaluated by the
    /// same expressions as before the current existed.
    pub current: Option<Current>,
}

impl<E> Plant<E> {
    /// The plant of `vessel` in `environment`, without a current.
    pub fn new(vessel: Vessel, environment: E) -> Self {
        Self {
            vessel,
            environment,
            current: None,
        }
    }

    /// The same plant in the current `current` (WORLD §2).
    pub fn with_current(self, current: Current) -> Self {
        Self {
            current: Some(current),
            ..self
        }
    }
}

impl<E: Environment> Plant<E> {
    /// The state derivative (1a)–(1f) at time `t` with inputs `(τ_u, τ_r)`.
    pub fn derivative(&self, t: f64, s: &VesselState, tau: [f64; 2]) -> [f64; 6] {
        if self.current.is_some() {
            return self.derivative_with_disturbance(s, tau, self.environment.disturbance(t));
        }
        let unknown = self.environment.unknown_forces(t, s.nu());
        self.vessel
            .derivative(s, [tau[0] + unknown[0], unknown[1], tau[1] + unknown[2]])
    }

    /// [`Plant::derivative`] with the disturbance `τ_e(t)` already evaluated
    /// ([`Environment::disturbance`]): the same value, without evaluating `τ_e` again.
    pub fn derivative_with_disturbance(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
    ) -> [f64; 6] {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.derivative_with_disturbance_and_heading(s, tau, disturbance, sin_phi, cos_phi)
    }

    /// [`Plant::derivative_with_disturbance`] with `sin φ`, `cos φ` already computed too.
    #[inline(always)]
    pub(super) fn derivative_with_disturbance_and_heading(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
        sin_phi: f64,
        cos_phi: f64,
    ) -> [f64; 6] {
        if let Some(current) = &self.current {
            return self.derivative_in_current(current, s, tau, disturbance, sin_phi, cos_phi);
        }
        let unknown = self
            .environment
            .unknown_forces_with_disturbance(s.nu(), disturbance);
        let forces = [tau[0] + unknown[0], unknown[1], tau[1] + unknown[2]];
        self.vessel
            .derivative_with_heading_trig(s, forces, sin_phi, cos_phi)
    }

    /// The relative-velocity model of WORLD §2: with `ν_r = ν − ν_c`,
    /// `ν̇ = M⁻¹ (τ + τ_e + f(ν_r) − C(ν_r) ν_r − D(ν_r) ν_r) − S(r) ν_c`,
    /// `S(r) ν_c = (−r v_c, r u_c, 0)`, and `η̇ = R(φ) ν` over ground.
    #[inline(never)]
    fn derivative_in_current(
        &self,
        current: &Current,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
        sin_phi: f64,
        cos_phi: f64,
    ) -> [f64; 6] {
        let [u_c, v_c, _] = current.body_velocity(sin_phi, cos_phi);
        let nu_r = [s.u - u_c, s.v - v_c, s.r];
        let unknown = self
            .environment
            .unknown_forces_with_disturbance(nu_r, disturbance);
        // Summed as the plain model sums them, so that V = 0 gives its bits.
        let forces = [tau[0] + unknown[0], unknown[1], tau[1] + unknown[2]];
        let n = self.vessel.internal_forces(nu_r);
        let a = self
            .vessel
            .accelerations([n[0] + forces[0], n[1] + forces[1], n[2] + forces[2]]);
        [
            s.u * cos_phi - s.v * sin_phi, // (1a)
            s.u * sin_phi + s.v * cos_phi, // (1b)
            s.r,                           // (1c)
            a[0] + s.r * v_c,
            a[1] - s.r * u_c,
            a[2],
        ]
    }

    /// (42): the true lumped unknowns `(D_u, D_r)` at `(t, s)`, the surge and yaw rows of
    /// `−C(ν)ν − D(ν)ν + f + τ_e`; for the paper's vessel
    /// `D_u = m22 v r − d11 u + f_u + τ_eu`, `D_r = (m11 − m22) u v − d33 r + f_r + τ_er`.
    ///
    /// This is what a controller with the plant's own diagonal inertia misses, for a diagonal
    /// vessel without current; [`Plant::lumped_unknowns_for`] is the general form of WORLD §1.
    pub fn lumped_unknowns(&self, t: f64, s: &VesselState) -> [f64; 2] {
        self.lumped_unknowns_with_disturbance(s, self.environment.disturbance(t))
    }

    /// WORLD §1's lumped unknowns for a controller of nominal inertia `nominal = (m̂11, m̂33)`
    /// under the held input `τ`: `D_u = m̂11 u̇ − τ_u`, `D_r = m̂33 ṙ − τ_r`, with `u̇`, `ṙ` the
    /// plant's true accelerations at `(s, τ)` (`disturbance = τ_e(t)`). For a diagonal vessel
    /// without current (or one of speed 0) and `m̂ = (m11, m33)` it is (42) by (42)'s own expressions
    /// ([`Plant::lumped_unknowns_with_disturbance`]; equal in exact arithmetic), so the paper's
    /// runs log the same bits. Inlined into the step (which calls it once per period).
    #[inline(always)]
    pub fn lumped_unknowns_for(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        disturbance: [f64; 3],
        nominal: [f64; 2],
    ) -> [f64; 2] {
        let m = self.vessel.mass();
        if self.current.is_none_or(|c| c.speed() == 0.0)
            && self.vessel.is_diagonal()
            && nominal[0] == m[0][0]
            && nominal[1] == m[2][2]
        {
            return self.lumped_unknowns_with_disturbance(s, disturbance);
        }
        let d = self.derivative_with_disturbance(s, tau, disturbance);
        [nominal[0] * d[3] - tau[0], nominal[1] * d[5] - tau[1]]
    }

    /// [`Plant::lumped_unknowns`] with the disturbance `τ_e(t)` already evaluated.
    pub fn lumped_unknowns_with_disturbance(
        &self,
        s: &VesselState,
        disturbance: [f64; 3],
    ) -> [f64; 2] {
        let nu = s.nu();
        let n = self.vessel.internal_forces(nu);
        let unknown = self
            .environment
            .unknown_forces_with_disturbance(nu, disturbance);
        [n[0] + unknown[0], n[2] + unknown[2]]
    }

    /// One RK4 step of length `h` from `(t, s)` with `τ` held constant: [`rk4`](crate::integrate::rk4) of
    /// [`Plant::derivative`], to rounding. Evaluates `τ_e` three times, at `t`, at `t + h/2`
    /// (shared by stages 2 and 3) and at `t + h`, and the heading's `sin_cos` once (see
    /// [`Plant::rk4_step_with_disturbances`]).
    pub fn rk4_step(&self, t: f64, s: &VesselState, tau: [f64; 2], h: f64) -> VesselState {
        let [t0, t_half, t_end] = rk4_distinct_times(t, h);
        let env = &self.environment;
        let disturbances = [
            env.disturbance(t0),
            env.disturbance(t_half),
            env.disturbance(t_end),
        ];
        self.rk4_step_with_disturbances(s, tau, h, &disturbances)
    }

    /// [`Plant::rk4_step`] from `(t, s)` with the disturbance already evaluated at the three
    /// distinct stage times [`rk4_distinct_times`]`(t, h)`:
    /// `disturbances = [τ_e(t), τ_e(t + h/2), τ_e(t + h)]`.
    ///
    /// The heading's `sin φ`, `cos φ` are computed once, at the start; each later stage's, at
    /// `φ + δ` with the small stage increment `δ`, by the angle-addition formulas with short
    /// series for `sin δ` and `cos δ − 1` (exact to about one ulp for `|δ| ≤ 1/32`, `sin_cos`
    /// beyond): the same values to rounding, without three of the four `sin_cos` of the step.
    pub fn rk4_step_with_disturbances(
        &self,
        s: &VesselState,
        tau: [f64; 2],
        h: f64,
        disturbances: &[[f64; 3]; 3],
    ) -> VesselState {
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.rk4_step_with_heading_trig(s, sin_phi, cos_phi, tau, h, disturbances)
    }

    /// [`Plant::rk4_step_with_disturbances`] with `sin φ`, `cos φ` of `s` already computed.
    #[inline(always)]
    pub(super) fn rk4_step_with_heading_trig(
        &self,
        s: &VesselState,
        sin0: f64,
        cos0: f64,
        tau: [f64; 2],
        h: f64,
        disturbances: &[[f64; 3]; 3],
    ) -> VesselState {
        self.rk4_step_with_stage_inputs(s, sin0, cos0, &[tau; 4], h, disturbances)
    }

    /// One RK4 step of length `h` from `(t, s)` with the input of each of the four stages
    /// given (`inputs[i]` at stage `i`): the plant's step under an actuator lag (WORLD §3,
    /// [`Actuator::lag_step`](crate::actuator::chain::Actuator::lag_step)), whose applied input varies
    /// within the step. With the same input at every stage it is [`Plant::rk4_step`].
    pub fn rk4_step_with_inputs(
        &self,
        t: f64,
        s: &VesselState,
        inputs: &[[f64; 2]; 4],
        h: f64,
    ) -> VesselState {
        let [t0, t_half, t_end] = rk4_distinct_times(t, h);
        let env = &self.environment;
        let disturbances = [
            env.disturbance(t0),
            env.disturbance(t_half),
            env.disturbance(t_end),
        ];
        let (sin_phi, cos_phi) = s.phi.sin_cos();
        self.rk4_step_with_stage_inputs(s, sin_phi, cos_phi, inputs, h, &disturbances)
    }

    /// [`Plant::rk4_step_with_inputs`] with `sin φ`, `cos φ` of `s` and the disturbance at the
    /// three distinct stage times already computed.
    #[inline(always)]
    pub(super) fn rk4_step_with_stage_inputs(
        &self,
        s: &VesselState,
        sin0: f64,
        cos0: f64,
        inputs: &[[f64; 2]; 4],
        h: f64,
        disturbances: &[[f64; 3]; 3],
    ) -> VesselState {
        let y0 = s.to_array();
        let y = rk4_staged(
            #[inline(always)]
            |stage, y| {
                let d = disturbances[RK4_STAGE_TIME[stage]];
                let (sin_phi, cos_phi) = if stage == 0 {
                    (sin0, cos0)
                } else {
                    sin_cos_near(y0[2], sin0, cos0, y[2])
                };
                let state = VesselState::from_array(*y);
                let tau = inputs[stage];
                self.derivative_with_disturbance_and_heading(&state, tau, d, sin_phi, cos_phi)
            },
            y0,
            h,
        );
        VesselState::from_array(y)
    }
}

/// The plant advanced over one controller period from `(t, state)` (whose `sin φ`, `cos φ`
/// are `trig`) with the input `tau` held (zero-order hold): one RK4 step of `h`, `τ_e` at each
/// stage's own time (`disturbances`), or `n > 1` RK4 steps of `h / n`. A function, not a
/// closure, so that it is inlined into the step.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn held_step<E: Environment>(
    plant: &Plant<E>,
    state: &VesselState,
    trig: (f64, f64),
    tau: [f64; 2],
    t: f64,
    h: f64,
    n: usize,
    disturbances: &[[f64; 3]; 3],
) -> VesselState {
    if n <= 1 {
        plant.rk4_step_with_heading_trig(state, trig.0, trig.1, tau, h, disturbances)
    } else {
        let dt = h / n as f64;
        let mut s = *state;
        for j in 0..n {
            s = plant.rk4_step(t + j as f64 * dt, &s, tau, dt);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{PaperCase, SinusoidalEnvironment};
    use crate::integrate::rk4;

    fn case_plant(case: PaperCase) -> Plant<SinusoidalEnvironment> {
        let vessel = Vessel::supply();
        Plant::new(vessel, SinusoidalEnvironment::paper(case, vessel.spec()))
    }

    /// The plant's RK4 step agrees to rounding with the plain RK4 of `Plant::derivative`
    /// (one `τ_e` and one `sin_cos` per stage).
    #[test]
    fn plant_rk4_step_agrees_with_plain_rk4_of_the_derivative() {
        let plant = case_plant(PaperCase::Case2);
        let mut s = VesselState {
            x: 20.0,
            y: 190.0,
            phi: -0.06,
            u: -3.9,
            v: 0.2,
            r: 0.02,
        };
        let tau = [2.0e4, -3.0e5];
        for k in 0..2_000 {
            let t = k as f64 * 0.01;
            let plain = VesselState::from_array(rk4(
                |t, y| plant.derivative(t, &VesselState::from_array(*y), tau),
                t,
                s.to_array(),
                0.01,
            ));
            let fast = plant.rk4_step(t, &s, tau, 0.01);
            for (a, b) in fast.to_array().into_iter().zip(plain.to_array()) {
                assert!(
                    (a - b).abs() <= 1e-14 * b.abs().max(1e-3),
                    "k = {k}: {a} vs {b}"
                );
            }
            s = plain;
        }
    }
}

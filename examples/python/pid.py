# Needs no extra: pip install coxswain
"""A controller written in Python against the Rust plant: a PI velocity controller on a
simple line-of-sight guidance, stepped through `coxswain.Simulation` with the caller's inputs.

The guidance asks the vessel to sail astern towards the desired point (the paper's set-up:
the point z0 = 10 m behind the vessel): u_d = −(U + k_z z_e) cos θ_e, r_d = k_θ sin θ_e, where
U is the path speed; PI loops on u − u_d and r − r_d give τ_u, τ_r, scaled by the nominal
inertia m11, m33. The same plant, disturbances, tracking errors and metrics as `coxswain run`.

    python examples/python/pid.py [--duration 150]
"""

import argparse
import math

import coxswain

# Gains (per second): 1/s for the proportional loops, 1/s² for the integrators; k_z 1/s.
K_Z, K_THETA, K_U, K_IU, K_R, K_IR = 0.5, 1.0, 1.0, 0.3, 2.0, 0.5
M11, M33 = 120e3, 636e5  # the supply vessel's surge and yaw inertia (SPEC §1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=150.0)
    args = parser.parse_args()
    sim = coxswain.Simulation({"duration": args.duration})
    h = sim.dt
    int_u = int_r = 0.0
    while not sim.finished:
        e, s, ref = sim.tracking_error, sim.state, sim.reference
        speed = math.hypot(ref["x_d_dot"], ref["y_d_dot"])
        u_d = -(speed + K_Z * e["z_e"]) * math.cos(e["theta_e"])
        r_d = K_THETA * math.sin(e["theta_e"])
        e_u, e_r = s[3] - u_d, s[5] - r_d
        int_u += e_u * h
        int_r += e_r * h
        sim.step((-M11 * (K_U * e_u + K_IU * int_u), -M33 * (K_R * e_r + K_IR * int_r)))
    m = sim.metrics()
    e = sim.tracking_error
    print(f"Python PI on the Rust plant, {args.duration:g} s: IAE of z_e = {m['iae_z_e']:.2f} m·s, "
          f"final z_e = {e['z_e']:.3f} m, theta_e = {e['theta_e']:.4f} rad, "
          f"max |tau_u| = {m['max_abs_tau_u']:.3g} N")


if __name__ == "__main__":
    main()

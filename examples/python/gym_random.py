# Needs the examples extra (gymnasium): pip install "coxswain[examples]"
"""A short random-policy rollout of the Gymnasium environment coxswain/Tracking-v0.

    python examples/python/gym_random.py [--steps 200] [--seed 0]
"""

import argparse

import gymnasium
import numpy as np

import coxswain.gym  # noqa: F401  (registers coxswain/Tracking-v0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    env = gymnasium.make("coxswain/Tracking-v0", render_mode="rgb_array")
    obs, info = env.reset(seed=args.seed)
    env.action_space.seed(args.seed)
    total, steps = 0.0, 0
    for steps in range(1, args.steps + 1):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += float(reward)
        if terminated or truncated:
            break
    frame = np.asarray(env.render())
    print(f"{steps} steps to t = {info['t']:.2f} s, return {total:.4g}, "
          f"z_e = {obs[0]:.2f} m, frame {frame.shape}"
          + (f", fault: {info['fault']}" if "fault" in info else ""))
    env.close()


if __name__ == "__main__":
    main()

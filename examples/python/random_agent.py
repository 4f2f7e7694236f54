#!/usr/bin/env python3
"""Random actions on every (environment, backend) pair of cipg, through the Gymnasium API.

For each pair it plays a few seeded episodes with uniformly random actions and prints their
lengths, returns and how they ended; --frame saves the last state of each pair, drawn by the
off-screen renderer, as a NumPy array file (H x W x 3 uint8).

    PYTHONPATH=build/python python3 examples/python/random_agent.py --episodes 3
"""

import argparse

import numpy as np

import cipg


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--frame", metavar="PREFIX", help="save <PREFIX><gym id>.npy frames")
    args = parser.parse_args()

    for (env_id, backend), name in cipg.gym_ids().items():
        env = cipg.make(env_id, backend=backend, render_mode="rgb_array" if args.frame else None)
        env.action_space.seed(args.seed)
        results = []
        for episode in range(args.episodes):
            obs, info = env.reset(seed=args.seed + episode)
            total, steps = 0.0, 0
            while True:
                obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
                total += reward
                steps += 1
                if terminated or truncated:
                    break
            results.append(f"{steps} steps, return {total:.2f}, {'terminated' if terminated else 'truncated'}")
        print(f"{name:28s} " + "; ".join(results))
        if args.frame:
            np.save(f"{args.frame}{name.replace('/', '_')}.npy", env.render())
        env.close()


if __name__ == "__main__":
    main()

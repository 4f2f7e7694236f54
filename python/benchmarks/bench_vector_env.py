#!/usr/bin/env python3
"""Throughput of cipg.VectorEnv against the single-environment Python loop (and against
Gymnasium's own classic-control environments when Gymnasium is importable).

For every (environment, backend) pair it measures environment steps per second of
  - the single-env loop: env.step(action) from Python, reset when an episode ends;
  - cipg.VectorEnv with N = 1, 16, 256, 4096 environments on 1 and 2 threads (next-step autoreset,
    actions drawn beforehand, so the loop is step() alone);
  - Gymnasium's environment of each cipg id that is one (cipg/CartPole-v1 -> CartPole-v1, ...;
    cipg/names.py), single and SyncVectorEnv with N = 16, where Gymnasium is importable.
Observations are float64 and the vector environment returns its buffers (copy=False), so the
figures are the C++ stepping and the Python call, not conversions or copies.
Each figure is the best of --repeats timings of at least --seconds each. It prints a Markdown
table (the one in docs/python.md). This is a benchmark, not a test: nothing is asserted.

    PYTHONPATH=build/python python3 python/benchmarks/bench_vector_env.py
"""

import argparse
import os
import platform
import time

import numpy as np

import cipg

SIZES = (1, 16, 256, 4096)
THREADS = (1, 2)


def best_rate(run, seconds, repeats):
    """Best steps/s over `repeats` timings; run(k) performs k rounds and returns the steps done."""
    rounds, best = 1, 0.0
    while True:  # grow the round count until one timing lasts `seconds`
        start = time.perf_counter()
        steps = run(rounds)
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            break
        rounds = max(rounds * 2, int(rounds * seconds / max(elapsed, 1e-9) * 1.2))
    best = steps / elapsed
    for _ in range(repeats - 1):
        start = time.perf_counter()
        steps = run(rounds)
        best = max(best, steps / (time.perf_counter() - start))
    return best


def single_loop(make_env, num_actions, seconds, repeats):
    env = make_env()
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(num_actions, size=4096).tolist()

    def run(rounds):
        for k in range(rounds):
            _, _, terminated, truncated, _ = env.step(actions[k % 4096])
            if terminated or truncated:
                env.reset()
        return rounds

    return best_rate(run, seconds, repeats)


def vector_loop(venv, num_actions, seconds, repeats):
    venv.reset(seed=0)
    actions = np.random.default_rng(0).integers(num_actions, size=(64, venv.num_envs))

    def run(rounds):
        for k in range(rounds):
            venv.step(actions[k % 64])
        return rounds * venv.num_envs

    return best_rate(run, seconds, repeats)


def fmt(rate):
    return f"{rate / 1e6:.2f} M" if rate >= 1e6 else f"{rate / 1e3:.0f} k" if rate >= 1e3 else f"{rate:.0f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=0.3, help="minimum length of one timing")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    parser.add_argument("--only", nargs="*", default=None, help="restrict to these gym ids")
    args = parser.parse_args()

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, NumPy {np.__version__}, cipg {cipg.__version__}")
    print(f"timing: best of {args.repeats}, each >= {args.seconds} s; steps/s (k = 1e3, M = 1e6)\n")
    header = ["pair", "single-env loop"] + [f"N={n} t={t}" for n in args.sizes for t in THREADS]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for (env_id, backend), name in cipg.gym_ids().items():
        if args.only and name not in args.only:
            continue
        n_actions = int(cipg.make(env_id, backend=backend).action_space.n)
        cells = [name, fmt(single_loop(lambda: cipg.make(env_id, backend=backend, observation_dtype="float64"),
                                       n_actions, args.seconds, args.repeats))]
        for n in args.sizes:
            for t in THREADS:
                venv = cipg.VectorEnv(env_id, n, backend=backend, num_threads=t, copy=False,
                                      observation_dtype="float64")
                cells.append(fmt(vector_loop(venv, n_actions, args.seconds, args.repeats)))
                del venv
        print("| " + " | ".join(cells) + " |", flush=True)

    if not cipg.HAS_GYMNASIUM:
        print("\nGymnasium is not importable: no comparison with its classic-control environments.")
        return
    import gymnasium

    print(f"\nGymnasium {gymnasium.__version__} (its own Python classic-control environments):\n")
    print("| Gymnasium env | single-env loop | SyncVectorEnv N=16 |")
    print("|---|---|---|")
    for pair, name in cipg.gym_ids().items():
        if not cipg.names.is_gymnasium_environment(*pair):
            continue
        gym_name = name.split("/", 1)[1]
        n_actions = int(gymnasium.make(gym_name).action_space.n)
        single = single_loop(lambda: gymnasium.make(gym_name).unwrapped, n_actions, args.seconds, args.repeats)
        venv = gymnasium.vector.SyncVectorEnv([lambda: gymnasium.make(gym_name)] * 16)
        vector = vector_loop(venv, n_actions, args.seconds, args.repeats)
        print(f"| {gym_name} | {fmt(single)} | {fmt(vector)} |", flush=True)


if __name__ == "__main__":
    main()

"""A Python agent benchmarked through a task's protocol (cipg.benchmark, docs/python.md).

Grid Q-iteration: the observation box is cut into a grid of cells; every iteration takes the
protocol's i.i.d. samples (a random action in a drawn training state), adds them to a replay of
all samples so far, and sweeps Q(cell, a) = mean over the samples in (cell, a) of
r + gamma max_b Q(cell', b) (0 past a terminal state). The policy is greedy in Q: deterministic,
so act() ignores its uniforms.

    PYTHONPATH=build/python python3 examples/python/benchmark_agent.py --task mountain_car --runs 5 \\
        --out results/grid-q
    build/bin/cipg compare results/grid-q results/run-mountain_car-analytic-cipg-rrc-...
"""

import argparse

import numpy as np

import cipg


class GridQ:
    """Tabular Q-iteration on a grid over the observation box (its size is the parameter `cells`)."""

    def __init__(self, info):
        self.m = info["num_actions"]
        self.d = info["observation_dim"]
        self.gamma = info["gamma"]
        self.cells = int(info["params"]["cells"])
        self.sweeps = int(info["params"]["sweeps"])
        self.q = np.zeros((self.cells ** self.d, self.m))
        self.replay = []  # (cell, action, reward, next cell, terminal) arrays, one block per iteration
        self.low = self.high = None

    def _cell(self, obs):
        z = (np.asarray(obs, dtype=float).reshape(-1, self.d) - self.low) / (self.high - self.low)
        idx = np.clip((z * self.cells).astype(int), 0, self.cells - 1)
        return np.ravel_multi_index(idx.T, (self.cells,) * self.d)

    def train_iteration(self, sampler):
        states, actions, rewards, nexts, terminal = [], [], [], [], []
        while sampler.remaining > 0:
            obs = sampler.draw()
            a = int(sampler.rng.uniform() * self.m)
            r, next_obs, term, _ = sampler.step(a)
            states.append(obs), actions.append(a), rewards.append(r), nexts.append(next_obs), terminal.append(term)
        states, nexts = np.array(states), np.array(nexts)
        if self.low is None:  # the grid spans the training states of the first iteration
            both = np.vstack([states, nexts])
            self.low, self.high = both.min(axis=0), both.max(axis=0) + 1e-9
        self.replay.append((self._cell(states), np.array(actions), np.array(rewards), self._cell(nexts),
                            np.array(terminal, dtype=bool)))
        cell, a, r, nxt, term = (np.concatenate(x) for x in zip(*self.replay))
        key = cell * self.m + a
        count = np.bincount(key, minlength=self.q.size).reshape(self.q.shape)
        for _ in range(self.sweeps):
            target = r + self.gamma * np.where(term, 0.0, self.q[nxt].max(axis=1))
            total = np.bincount(key, weights=target, minlength=self.q.size).reshape(self.q.shape)
            self.q = np.where(count > 0, total / np.maximum(count, 1), self.q)
        return True

    def act(self, obs, u):
        if self.low is None:  # before training: the first action everywhere
            return np.zeros(len(obs), dtype=np.int64)
        return self.q[self._cell(obs)].argmax(axis=1)

    def greedy(self, obs):
        return self.act(obs, None)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="mountain_car")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--iterations", type=int, default=None, help="default: the task's")
    parser.add_argument("--eval-episodes", type=int, default=None, help="default: the task's")
    parser.add_argument("--cells", type=float, default=16)
    parser.add_argument("--out", default=None)
    parser.add_argument("--resume", action="store_true")
    args = parser.parse_args()
    overrides = {} if args.eval_episodes is None else {"eval_episodes": args.eval_episodes}
    result = cipg.benchmark(args.task, GridQ, runs=args.runs, seed=args.seed, out=args.out, name="grid-q",
                            params={"cells": args.cells, "sweeps": 30}, iterations=args.iterations,
                            overrides=overrides, resume=args.resume)
    print(result["headline"])
    print(f"{result['computed']} runs computed, {result['reused']} reused; results in {result['out']}")


if __name__ == "__main__":
    main()

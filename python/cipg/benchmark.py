"""Benchmark a Python agent through a task's protocol, as `cipg run` runs the paper's algorithms.

    import cipg

    class Agent:
        def __init__(self, info):             # once per run: sizes, protocol, params, ...
            ...
        def train_iteration(self, sampler):   # one policy iteration on the protocol's samples
            obs = sampler.draw()               # an i.i.d. training state (or sampler.reset())
            reward, next_obs, terminated, truncated = sampler.step(action)
        def act(self, obs, u):                 # obs: (k, d) observations, u: (k,) uniforms in [0, 1)
            return actions                     # (k,) integers in [0, info["num_actions"])

    result = cipg.benchmark("mountain_car", Agent, runs=5, seed=1, out="results/my-agent")

The task's protocol (samples per iteration, iterations, discount, evaluation episodes), the run
seeds, the evaluation (in C++, on the task's SIMD batch where it has one: `act` then receives a
block of lanes at once) and the result folder (config.toml, runs/, policies/, raw.csv,
summary.csv, metrics.jsonl, figures/, STATUS) are those of `cipg run`, so `cipg compare` puts the
agent beside the paper's algorithms. An interrupted benchmark (Ctrl-C) keeps its finished runs;
calling it again with resume=True computes only the missing ones, with identical results for an
agent whose behaviour depends only on its info and the generators it is given.

docs/python.md ("Benchmark your agent") documents the shape in full; examples/python/
benchmark_agent.py is a complete agent.
"""

from __future__ import annotations

import os
import re
from typing import Any, Callable, Mapping, Optional

from cipg import _core

__all__ = ["benchmark"]


def _agent_name(agent: Any, name: Optional[str]) -> str:
    if name is None:
        name = getattr(agent, "__name__", type(agent).__name__)
    name = re.sub(r"(?<!^)(?=[A-Z])", "-", str(name)).lower()  # MyAgent -> my-agent
    if not re.fullmatch(r"[a-z0-9][a-z0-9_.-]*", name):
        raise ValueError(f"benchmark: agent name {name!r} must be letters, digits, '-', '_' or '.'")
    return name


def benchmark(task: str, agent: Callable[[dict], Any], runs: int = 5, seed: int = 1, out: Optional[str] = None, *,
              backend: str = "analytic", name: Optional[str] = None, params: Optional[Mapping[str, float]] = None,
              iterations: Optional[int] = None, overrides: Optional[Mapping[str, Any]] = None,
              resume: bool = False, threads: int = 1, progress: bool = False, figures: bool = True) -> dict:
    """Trains and evaluates `agent` on `task` under the task's protocol into the folder `out`.

    agent: a factory called once per run with a dict `info` (num_actions, observation_dim,
        state_dim, samples_per_iteration, gamma, action_names, observation_names, params) that
        returns the run's agent (a class works); see the module docstring for its methods.
    runs, seed, iterations: as `cipg run --runs --seed --iterations` (iterations: the task's).
    name: the algorithm's name in the results, "py-<name>" (default: the factory's name).
    params: the agent's own numeric parameters with their defaults (recorded in config.toml;
        `overrides` may set them like any experiment parameter).
    overrides: further experiment parameters by their `cipg run -s` names (eval_episodes, ...).
    out: the result folder (default results/benchmark-<task>-<name>); resume=True finishes an
        interrupted one. threads: worker threads (the agent is called one call at a time).

    Returns a dict: out, algorithm, complete, computed, reused, diverged, warnings, headline.
    Raises KeyboardInterrupt when interrupted (the finished runs are kept) and ValueError on bad
    input (an unknown task or key, a folder of another configuration).
    """
    label = _agent_name(agent, name)
    settings = {"runs": int(runs), "seed": str(int(seed))}
    if iterations is not None:
        settings["iterations"] = int(iterations)
    for key, value in (overrides or {}).items():
        settings[str(key)] = value
    folder = out if out is not None else os.path.join("results", f"benchmark-{task}-{label}")
    return _core.run_agent(task, backend, label, agent, dict(params or {}), settings, str(folder), bool(resume),
                           int(threads), bool(progress), bool(figures))

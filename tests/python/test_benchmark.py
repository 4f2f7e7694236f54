"""cipg.benchmark: a Python agent through a task's protocol into the result folder of `cipg run`,
resumable after an interrupt with identical results, and bad agents refused with clear errors."""

import csv
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import cipg

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"
SMALL = {"samples_per_iteration": 300, "eval_episodes": 5, "eval_max_steps": 300}
# enough samples for the grid agent to reach the goal within 6 iterations (about 1 s)
LEARNING = {"samples_per_iteration": 1000, "eval_episodes": 5, "eval_max_steps": 500}


def raw_rows(folder):
    with open(os.path.join(folder, "raw.csv")) as f:
        return list(csv.DictReader(f))


def test_the_example_agent_writes_a_run_folder_and_learns(tmp_path):
    sys.path.insert(0, str(EXAMPLES))
    try:
        from benchmark_agent import GridQ
    finally:
        sys.path.pop(0)
    out = tmp_path / "gridq"
    result = cipg.benchmark("mountain_car", GridQ, runs=2, seed=3, out=str(out), name="grid-q",
                            params={"cells": 12, "sweeps": 30}, iterations=6, overrides=LEARNING)
    assert result["complete"] and result["computed"] == 2 and result["algorithm"] == "py-grid-q"
    for name in ("config.toml", "raw.csv", "runs.csv", "summary.csv", "metrics.jsonl", "runs/run_001.json",
                 "policies/run_000.json", "STATUS"):
        assert (out / name).exists(), name
    config = (out / "config.toml").read_text()
    assert 'algorithm = "py-grid-q"' in config and "cells = 12" in config and "eval_episodes = 5" in config
    rows = raw_rows(out)
    assert [r["iteration"] for r in rows] == [str(i) for i in range(7)] * 2
    assert all(r["mean_return"] != "" for r in rows)
    # the greedy grid policy reaches the goal more often than the untrained one (always action 0)
    last = [float(r["success_rate"]) for r in rows if r["iteration"] == "6"]
    first = [float(r["success_rate"]) for r in rows if r["iteration"] == "0"]
    assert np.mean(last) > np.mean(first)
    assert "mountain_car-analytic-py-grid-q after 6 iterations" in result["headline"]
    # the same folder again without resume is refused; with resume nothing is recomputed
    with pytest.raises(ValueError, match="already holds results"):
        cipg.benchmark("mountain_car", GridQ, runs=2, seed=3, out=str(out), name="grid-q",
                       params={"cells": 12, "sweeps": 30}, iterations=6, overrides=LEARNING)
    again = cipg.benchmark("mountain_car", GridQ, runs=2, seed=3, out=str(out), name="grid-q",
                           params={"cells": 12, "sweeps": 30}, iterations=6, overrides=LEARNING, resume=True)
    assert again["reused"] == 2 and again["computed"] == 0


SCRIPT = textwrap.dedent("""
    import os, signal, sys
    sys.path.insert(0, {examples!r})
    import cipg
    from benchmark_agent import GridQ
    calls = [0]
    class Interrupting(GridQ):
        def train_iteration(self, sampler):
            calls[0] += 1
            if os.environ.get("INTERRUPT") and calls[0] == 7:  # inside the third run
                os.kill(os.getpid(), signal.SIGINT)
            return super().train_iteration(sampler)
    try:
        r = cipg.benchmark("mountain_car", Interrupting, runs=4, seed=5, out=sys.argv[1], name="grid-q",
                           params={{"cells": 10, "sweeps": 10}}, iterations=3, overrides={small!r},
                           resume=len(sys.argv) > 2)
        print("complete", r["computed"], r["reused"])
    except KeyboardInterrupt as e:
        print("interrupted:", e)
        sys.exit(130)
""")


def test_an_interrupted_benchmark_resumes_to_the_uninterrupted_result(tmp_path):
    script = tmp_path / "bench.py"
    script.write_text(SCRIPT.format(examples=str(EXAMPLES), small=SMALL))

    def run(folder, *extra, interrupt=False):
        env = dict(os.environ, INTERRUPT="1" if interrupt else "")
        return subprocess.run([sys.executable, str(script), str(folder), *extra], capture_output=True, text=True,
                              env=env)

    whole = run(tmp_path / "whole")
    assert whole.returncode == 0, whole.stderr
    cut = run(tmp_path / "cut", interrupt=True)
    assert cut.returncode == 130, cut.stdout + cut.stderr
    assert "run it again with resume=True" in cut.stdout
    status = (tmp_path / "cut" / "STATUS").read_text()
    assert status.startswith("incomplete"), status
    resumed = run(tmp_path / "cut", "resume")
    assert resumed.returncode == 0, resumed.stderr
    computed, reused = map(int, resumed.stdout.split()[1:3])
    assert reused >= 2 and computed + reused == 4  # only the missing runs were computed
    assert (tmp_path / "cut" / "raw.csv").read_bytes() == (tmp_path / "whole" / "raw.csv").read_bytes()


class NoTraining:
    def __init__(self, info):
        pass

    def act(self, obs, u):
        return np.zeros(len(obs), dtype=np.int64)


class OutOfRange(NoTraining):
    def train_iteration(self, sampler):
        return True

    def act(self, obs, u):
        return np.full(len(obs), 7)


class Overspending(NoTraining):  # valid actions (iteration 0 is evaluated before any training)
    def train_iteration(self, sampler):
        sampler.draw()
        for _ in range(sampler.remaining + 1):
            sampler.step(0)
            if sampler.remaining == 0:
                sampler.draw()
        return True


@pytest.mark.parametrize("agent, message", [
    (NoTraining, "has no train_iteration"),
    (OutOfRange, "agent.act returned action 7; expected 0 to 2"),
    (Overspending, "samples of this iteration are spent"),
])
def test_bad_agents_are_clear_errors(tmp_path, agent, message):
    with pytest.raises(ValueError, match=message):
        cipg.benchmark("mountain_car", agent, runs=1, out=str(tmp_path / "bad"), iterations=1, overrides=SMALL)

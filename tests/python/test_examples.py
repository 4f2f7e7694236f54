"""The Python examples run and do what they say: the random agent visits every pair, and the NumPy
actor-critic with cipg.critics.FRRC learns the chain's optimal policy."""

import os
import pathlib
import subprocess
import sys

import numpy as np

import cipg

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def run(script, *args):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], check=True, capture_output=True,
                          text=True, env=os.environ.copy()).stdout


def test_random_agent_visits_every_pair(tmp_path):
    out = run("random_agent.py", "--episodes", "1", "--frame", str(tmp_path) + "/")
    lines = out.strip().splitlines()
    assert [line.split()[0] for line in lines] == list(cipg.gym_ids().values())
    for name in cipg.gym_ids().values():
        frame = np.load(tmp_path / f"{name.replace('/', '_')}.npy")
        assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3


def test_chain_actor_critic_learns_the_optimal_policy():
    out = run("chain_actor_critic.py", "--iterations", "3", "--samples", "500")
    rows = [line.split() for line in out.strip().splitlines()[1:]]
    first, last = rows[0], rows[-1]
    optimal_last, states = map(int, last[1].split("/"))
    assert optimal_last >= states - 1  # the nearer end is the best action in every state
    assert float(last[2]) > float(first[2]) + 1.0  # greedy return rises from the untrained policy

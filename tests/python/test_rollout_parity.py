"""Python against the C++ executable: for every (environment, backend) pair, one episode stepped
through cipg.make equals `cipg rollout` with the same seed and actions, bit for bit (the CSV
writes each double as the shortest text that reads back exactly)."""

import csv
import io
import subprocess

import numpy as np

import cipg
from conftest import random_actions

STEPS = 120
SEED = 2024


def rollout_csv(exe, env_id, backend, seed, actions):
    """Rows of `cipg rollout` as dicts of strings."""
    text = subprocess.run(
        [exe, "rollout", "--env", env_id, "--backend", backend, "--seed", str(seed),
         "--actions", ",".join(str(a) for a in actions), "--out", "-"],
        check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(text)))


def test_python_episode_equals_cipg_rollout(pair, cipg_exe):
    env = cipg.make(*pair)
    actions = random_actions(env.action_space.n, STEPS, seed=SEED + 1)
    rows = rollout_csv(cipg_exe, *pair, SEED, actions)
    names = env.cipg_spec["state"]["names"]
    input_name = env.cipg_spec["input_name"]

    def state_of(row):
        return np.array([float(row[n]) for n in names])

    env.reset(seed=SEED)
    assert np.array_equal(env.get_state(), state_of(rows[0]))
    for t, row in enumerate(rows[1:]):
        _, reward, term, trunc, info = env.step(int(actions[t]))
        assert int(row["action"]) == actions[t]
        assert np.array_equal(env.get_state(), state_of(row)), f"state differs at step {t + 1}"
        assert reward == float(row["reward"]), t
        assert info["applied_input"] == float(row[input_name]), t
        assert (term, trunc) == (row["terminated"] == "1", row["truncated"] == "1"), t
    # the rollout stops where the episode ends, or after the actions
    assert len(rows) - 1 == (env.elapsed_steps if (term or trunc) else STEPS)

"""Pickling and copy.deepcopy of cipg.Env for every pair: the copy has the original's state, step
counter, episode flag and RNG stream; on the analytic models it continues bit for bit as the
original does, and on every backend the episodes after the next reset() are identical. With
Gymnasium, an AsyncVectorEnv started with "spawn" (which pickles its environment factories, here
closures over one environment) steps the copies in other processes."""

import copy
import pickle

import numpy as np
import pytest

import cipg
from conftest import random_actions


def run(env, actions):
    """Observations, rewards and flags of `actions` (stopping at an episode's end)."""
    out = []
    for a in actions:
        obs, reward, term, trunc, info = env.step(int(a))
        out.append((obs.copy(), reward, term, trunc, info["applied_input"]))
        if term or trunc:
            break
    return out


def same(first, second):
    """True if two runs are identical, bit for bit."""
    return len(first) == len(second) and all(
        np.array_equal(a[0], b[0]) and a[1:] == b[1:] for a, b in zip(first, second))


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_copy_carries_state_counter_and_rng(pair, how):
    env = cipg.make(*pair)
    env.reset(seed=21)
    actions = random_actions(env.action_space.n, 400, seed=22)
    played = run(env, actions[:5])
    assert len(played) == 5  # still inside the episode
    twin = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    assert twin is not env and twin._raw is not env._raw
    assert np.array_equal(twin.get_state(), env.get_state())
    assert twin.elapsed_steps == env.elapsed_steps == 5
    assert twin.spec.id == env.spec.id and twin.observation_space == env.observation_space
    if pair[1] == "analytic":
        # the whole state is the model's state: the copy continues bit for bit
        assert same(run(env, actions[5:]), run(twin, actions[5:]))
        assert np.array_equal(env.reset()[0], twin.reset()[0])  # and the RNG stream came along
    else:
        # an engine's copy is placed in the reported state (its contact caches are not carried):
        # the RNG stream came along, so the next episodes are the same
        assert np.array_equal(env.reset()[0], twin.reset()[0])
        assert same(run(env, actions[:200]), run(twin, actions[:200]))


def test_copy_of_an_ended_or_fresh_episode(pair):
    fresh = copy.deepcopy(cipg.make(*pair))
    with pytest.raises(cipg.ResetNeeded):
        fresh.step(0)  # not reset yet: neither is the copy
    # the step counter came along: the copy truncates where the original does
    limited = cipg.make(*pair, max_episode_steps=8)
    limited.reset(seed=5)
    run(limited, [0] * 5)
    limited_twin = copy.deepcopy(limited)
    ended_at = run(limited_twin, [0] * 10)
    assert ended_at[-1][2] or (ended_at[-1][3] and limited_twin.elapsed_steps == 8)
    env = cipg.make(*pair, max_episode_steps=3)
    env.reset(seed=1)
    run(env, [0, 0, 0, 0])
    ended = pickle.loads(pickle.dumps(env))
    with pytest.raises(cipg.ResetNeeded):
        ended.step(0)
    assert np.array_equal(ended.reset()[0], env.reset()[0])


def test_async_vector_env_steps_copies(gymnasium):
    pair = next(iter(cipg.gym_ids()))
    env = cipg.make(*pair)
    env.reset(seed=3)
    venv = gymnasium.vector.AsyncVectorEnv([lambda: env, lambda: env], context="spawn")
    try:
        obs, _ = venv.reset(seed=[4, 4])
        assert np.array_equal(obs[0], obs[1]) and np.array_equal(obs[0], cipg.make(*pair).reset(seed=4)[0])
        step = venv.step(np.zeros(2, dtype=np.int64))
        assert np.array_equal(step[0][0], step[0][1])
    finally:
        venv.close()

"""API conformance of cipg.make for every (environment, backend) pair: spaces, observations inside
them, determinism under a seed, Gymnasium's seeding and terminated/truncated rules, render shape."""

import numpy as np
import pytest

import cipg
from conftest import random_actions


def episode(env, seed, actions):
    """Observations, rewards and flags of one episode under a fixed action sequence."""
    obs, info = env.reset(seed=seed)
    out = [(obs.copy(), 0.0, False, False)]
    for a in actions:
        obs, r, term, trunc, info = env.step(int(a))
        out.append((obs.copy(), r, term, trunc))
        if term or trunc:
            break
    return out


def test_spaces_and_metadata(pair):
    env = cipg.make(*pair)
    spec = env.cipg_spec
    task = cipg.names.registration(pair[0])
    d = len(spec["observation"]["names"])
    # float32 observations by default where the task's analytic model is a Gymnasium environment
    dtype = np.float32 if task["exact"] else np.float64
    assert env.observation_dtype is dtype
    assert env.observation_space.shape == (d,)
    assert env.observation_space.dtype == dtype
    assert env.observation_space.low.dtype == dtype and env.observation_space.high.shape == (d,)
    assert np.all(env.observation_space.low <= env.observation_space.high)
    assert int(env.action_space.n) == len(spec["action_names"]) >= 2
    assert env.metadata["render_modes"] == ["rgb_array"]
    assert env.metadata["render_fps"] == task["render_fps"] > 0
    assert env.spec.id == cipg.gym_id(*pair) and env.spec.id.startswith("cipg/")
    assert env.spec.reward_threshold == task["reward_threshold"]
    assert env.spec.vector_entry_point == "cipg.vector:VectorEnv"
    assert env.unwrapped is env
    assert env.max_episode_steps == env.spec.max_episode_steps == spec["max_episode_steps"] > 0
    params = {p["name"]: p["default"] for p in cipg.environment_params(*pair)}
    assert env.max_episode_steps == int(params["max_episode_steps"])


def test_observation_dtype_option(pair):
    wide = cipg.make(*pair, observation_dtype="float64")
    narrow = cipg.make(*pair, observation_dtype=np.float32)
    assert wide.observation_space.dtype == np.float64 and narrow.observation_space.dtype == np.float32
    a, _ = wide.reset(seed=5)
    b, _ = narrow.reset(seed=5)
    assert a.dtype == np.float64 and b.dtype == np.float32 and np.array_equal(a.astype(np.float32), b)
    for action in random_actions(wide.action_space.n, 50, seed=6):
        a, _, term, trunc, _ = wide.step(int(action))
        b, *_ = narrow.step(int(action))
        assert np.array_equal(a.astype(np.float32), b) and narrow.observation_space.contains(b)
        if term or trunc:
            break
    with pytest.raises(ValueError, match="observation_dtype"):
        cipg.make(*pair, observation_dtype="int32")


def test_time_limit_off_lifts_the_own_limit(pair):
    env = cipg.make(*pair, time_limit=False)
    assert env.max_episode_steps is None and env.spec.max_episode_steps is None
    assert env.cipg_spec["max_episode_steps"] is None
    with pytest.raises(ValueError, match="time_limit=False"):
        cipg.make(*pair, time_limit=False, max_episode_steps=10)


def test_zero_dimensional_arrays_are_actions(pair):
    env, twin = cipg.make(*pair), cipg.make(*pair)
    env.reset(seed=2)
    twin.reset(seed=2)
    for a in random_actions(env.action_space.n, 20, seed=3):
        one = env.step(np.array(a))  # a 0-d int64 array, as Discrete.sample() wrapped by some wrappers
        two = twin.step(int(a))
        assert np.array_equal(one[0], two[0]) and one[1:4] == two[1:4]
        if one[2] or one[3]:
            break
    env.reset(seed=2)
    with pytest.raises(TypeError, match="integer"):
        env.step(np.array(1.0))


def test_observations_stay_in_the_space(pair):
    env = cipg.make(*pair)
    obs, info = env.reset(seed=3)
    assert info == {}
    assert isinstance(obs, np.ndarray) and obs.dtype == env.observation_dtype
    assert env.observation_space.contains(obs)
    for a in random_actions(env.action_space.n, 300, seed=4):
        obs, r, term, trunc, info = env.step(int(a))
        assert env.observation_space.contains(obs), obs
        assert isinstance(r, float) and np.isfinite(r)
        assert isinstance(term, bool) and isinstance(trunc, bool)
        assert set(info) == {"applied_input"} and np.isfinite(info["applied_input"])
        if term or trunc:
            obs, _ = env.reset()
            assert env.observation_space.contains(obs)


def test_same_seed_same_episode_and_reset_continues(pair):
    env_a, env_b = cipg.make(*pair), cipg.make(*pair)
    actions = random_actions(env_a.action_space.n, 200, seed=5)
    first = episode(env_a, 11, actions)
    again = episode(env_b, 11, actions)
    assert len(first) == len(again)
    for (o1, r1, t1, u1), (o2, r2, t2, u2) in zip(first, again):
        assert np.array_equal(o1, o2) and r1 == r2 and t1 == t2 and u1 == u2
    # reset() continues the stream: two unseeded resets after a seeded one equal a second run of the same
    env_a.reset(seed=12)
    starts_a = [env_a.reset()[0] for _ in range(3)]
    env_b.reset(seed=12)
    starts_b = [env_b.reset()[0] for _ in range(3)]
    assert all(np.array_equal(x, y) for x, y in zip(starts_a, starts_b))
    # reset(seed=s) reseeds: it gives the start of the seeded episode again
    assert np.array_equal(env_a.reset(seed=11)[0], first[0][0])


def test_terminated_and_truncated_rules(pair):
    env = cipg.make(*pair)
    limit = env.max_episode_steps
    for seed in (1, 2):
        env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        steps = 0
        while True:
            _, _, term, trunc, _ = env.step(int(rng.integers(env.action_space.n)))
            steps += 1
            assert not (term and trunc)
            assert env.elapsed_steps == steps
            if trunc:
                assert steps == limit  # truncation is the step limit, and only that
            if term or trunc:
                break
            assert steps < limit
        with pytest.raises(cipg.ResetNeeded):
            env.step(0)


def test_step_before_reset_is_refused(pair):
    env = cipg.make(*pair)
    with pytest.raises(cipg.ResetNeeded):
        env.step(0)


def test_state_round_trip_and_sample_state(pair):
    # deterministic dynamics: two environments placed in the same state step identically (a
    # reported state need not carry an engine's whole internal state, so this compares two
    # placements, not a placement with the original run)
    env, twin = cipg.make(*pair, noise=False), cipg.make(*pair, noise=False)
    env.reset(seed=7)
    env.step(0)
    state = env.get_state()
    assert state.dtype == np.float64 and state.shape == (len(env.cipg_spec["state"]["names"]),)

    def three_steps(e):
        out = []
        for _ in range(3):
            obs, _, term, trunc, _ = e.step(1)
            out.append(obs)
            if term or trunc:
                break
        return np.array(out)

    env.set_state(state)
    twin.set_state(state)
    assert env.elapsed_steps == 0
    assert np.array_equal(env.get_state(), state) and np.array_equal(twin.get_state(), state)
    assert np.array_equal(three_steps(env), three_steps(twin))
    s1, s2 = env.sample_state(cipg.Rng(9)), env.sample_state(9)
    assert np.array_equal(s1, s2)
    box = env.cipg_spec["state"]
    assert np.all(s1 >= box["low"]) and np.all(s1 <= box["high"])
    env.reset(seed=1, options={"state": s1})
    assert np.array_equal(env.get_state(), s1)


def test_render_rgb_array(pair):
    env = cipg.make(*pair, render_mode="rgb_array", width=160, height=120)
    env.reset(seed=1)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.shape == (120, 160, 3)
    assert frame.std() > 0  # something is drawn on the background
    env.step(1)
    assert env.render().shape == (120, 160, 3)
    assert cipg.make(*pair).render() is None  # no render_mode: nothing rendered, as in Gymnasium
    env.close()

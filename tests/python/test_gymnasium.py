"""cipg through Gymnasium's own entry points (skipped where Gymnasium is not importable, as in CI;
docs/python.md says how to run them with a Gymnasium source tree):

  - every pair is registered with its real step limit, its task's reward threshold and
    cipg.VectorEnv as vector_entry_point; gymnasium.make and Gymnasium's check_env pass on all;
  - the ids named as Gymnasium's ("cipg/CartPole-v1") have the spaces, limit, threshold and render
    rate of Gymnasium's environment of that name, and the other ids are no Gymnasium names;
  - max_episode_steps given to gymnasium.make is where episodes are truncated, above or below the
    environment's default; TimeAwareObservation works;
  - cipg.ResetNeeded is Gymnasium's ResetNeeded.
"""

import numpy as np
import pytest

import cipg


def registered(gymnasium, pair):
    """The EnvSpec Gymnasium holds for a pair."""
    return gymnasium.spec(cipg.gym_id(*pair))


def test_registration_carries_limit_threshold_and_vector_entry_point(pair, gymnasium):
    spec = registered(gymnasium, pair)
    params = {p["name"]: p["default"] for p in cipg.environment_params(*pair)}
    assert spec.max_episode_steps == int(params["max_episode_steps"])
    assert spec.reward_threshold == cipg.names.registration(pair[0])["reward_threshold"]
    assert spec.vector_entry_point == "cipg.vector:VectorEnv"
    assert spec.kwargs == {"env_id": pair[0], "backend": pair[1]}


def test_gymnasium_make_and_env_checker(pair, gymnasium):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(cipg.gym_id(*pair))
    assert isinstance(env.unwrapped, cipg.Env) and isinstance(env.unwrapped, gymnasium.Env)
    assert isinstance(env.observation_space, gymnasium.spaces.Box)
    assert isinstance(env.action_space, gymnasium.spaces.Discrete)
    assert env.spec.max_episode_steps == registered(gymnasium, pair).max_episode_steps
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    env.step(env.action_space.sample())
    check_env(env.unwrapped, skip_render_check=True)
    frame = gymnasium.make(cipg.gym_id(*pair), render_mode="rgb_array")
    frame.reset(seed=0)
    assert frame.render().ndim == 3


def test_gymnasium_names_are_gymnasiums_environments(pair, gymnasium):
    name = cipg.gym_id(*pair).split("/", 1)[1]
    if not cipg.names.is_gymnasium_environment(*pair):
        assert name not in gymnasium.registry  # the other tasks do not pose as Gymnasium's
        return
    theirs, ours = gymnasium.make(name), gymnasium.make(cipg.gym_id(*pair))
    assert ours.observation_space == theirs.observation_space  # bounds, shape and float32 dtype
    assert ours.action_space == theirs.action_space
    assert ours.spec.max_episode_steps == theirs.spec.max_episode_steps
    assert ours.spec.reward_threshold == theirs.spec.reward_threshold
    assert ours.metadata["render_fps"] == theirs.metadata["render_fps"]
    obs, _ = ours.reset(seed=0)
    assert obs.dtype == theirs.reset(seed=0)[0].dtype == np.float32


def episode_length(env, seed):
    """(steps, terminated, truncated) of one random-action episode of a Gymnasium-made env."""
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    steps = 0
    while True:
        _, _, term, trunc, _ = env.step(int(rng.integers(env.action_space.n)))
        steps += 1
        if term or trunc:
            return steps, term, trunc


def test_max_episode_steps_below_the_default_is_honoured(pair, gymnasium):
    env = gymnasium.make(cipg.gym_id(*pair), max_episode_steps=3)
    assert env.spec.max_episode_steps == 3
    steps, term, trunc = episode_length(env, 9)
    assert (trunc and steps == 3) or (term and steps <= 3)


def test_max_episode_steps_above_the_default_is_honoured(gymnasium):
    # on the tasks without a terminal goal every random episode runs to the limit
    endless = [p for p in cipg.gym_ids() if cipg.make(*p).cipg_spec["goal"] == "none"]
    assert endless
    for pair in endless:
        default = registered(gymnasium, pair).max_episode_steps
        env = gymnasium.make(cipg.gym_id(*pair), max_episode_steps=default + 25)
        assert episode_length(env, 9) == (default + 25, False, True)
        assert episode_length(gymnasium.make(cipg.gym_id(*pair)), 9) == (default, False, True)


def test_time_aware_observation_sees_the_limit(gymnasium):
    from gymnasium.wrappers import TimeAwareObservation

    pair = next(iter(cipg.gym_ids()))
    env = TimeAwareObservation(gymnasium.make(cipg.gym_id(*pair)))
    obs, _ = env.reset(seed=0)
    assert obs[-1] == 0
    obs, *_ = env.step(0)
    assert obs[-1] == 1


def test_reset_needed_is_gymnasiums(gymnasium):
    assert issubclass(cipg.ResetNeeded, gymnasium.error.ResetNeeded) and issubclass(cipg.ResetNeeded, RuntimeError)
    env = cipg.make(*next(iter(cipg.gym_ids())))
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)


def test_make_vec_vector_entry_point_gives_cipg_vector_env(pair, gymnasium):
    venv = gymnasium.make_vec(cipg.gym_id(*pair), 3, vectorization_mode="vector_entry_point")
    assert isinstance(venv, cipg.VectorEnv) and venv.num_envs == 3
    single = gymnasium.make(cipg.gym_id(*pair))
    assert venv.single_observation_space == single.observation_space
    assert venv.single_action_space == single.action_space
    assert venv.cipg_spec["max_episode_steps"] == single.spec.max_episode_steps
    limited = gymnasium.make_vec(cipg.gym_id(*pair), 2, vectorization_mode="vector_entry_point", max_episode_steps=4)
    limited.reset(seed=0)
    for _ in range(4):
        _, _, term, trunc, _ = limited.step(np.zeros(2, dtype=np.int64))
    assert np.all(term | trunc)
    for mode in gymnasium.vector.AutoresetMode:  # a custom vector environment takes its options as kwargs
        venv = gymnasium.make_vec(cipg.gym_id(*pair), 2, vectorization_mode="vector_entry_point", autoreset_mode=mode)
        assert venv.metadata["autoreset_mode"] == mode

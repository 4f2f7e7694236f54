"""Bad input from Python raises ValueError or TypeError with cipg's message and never takes the
interpreter down: unknown ids, backends and parameters, wrong actions, dtypes and shapes, NaN."""

import numpy as np
import pytest

import cipg


def test_unknown_environment_backend_and_parameter(pair):
    with pytest.raises(ValueError, match="unknown environment") as info:
        cipg.make("no_such_environment")
    assert pair[0] in str(info.value)  # the message lists the valid ids
    with pytest.raises(ValueError, match="backend"):
        cipg.make(pair[0], backend="no_such_backend")
    with pytest.raises(ValueError, match="no_such_parameter"):
        cipg.make(*pair, no_such_parameter=1)
    with pytest.raises(TypeError, match="must be a bool, int, float or str"):
        cipg.make(*pair, max_episode_steps=[1])


def test_parameter_value_out_of_range(pair):
    params = {p["name"]: p for p in cipg.environment_params(*pair)}
    assert params, "every environment has parameters"
    name = "max_episode_steps" if "max_episode_steps" in params else next(iter(params))
    with pytest.raises(ValueError, match=name):
        cipg.make(*pair, **{name: "not-a-number"})


def test_wrong_actions(pair):
    env = cipg.make(*pair)
    env.reset(seed=0)
    n = int(env.action_space.n)
    with pytest.raises(ValueError, match=r"out of range; expected 0\.\." + str(n - 1)):
        env.step(n)
    with pytest.raises(ValueError, match="out of range"):
        env.step(-1)
    with pytest.raises(TypeError, match="action must be an integer"):
        env.step(0.5)
    with pytest.raises(TypeError, match="action must be an integer"):
        env.step(True)
    with pytest.raises(TypeError):
        env.step("left")
    env.step(np.int32(0))  # NumPy integers are integers
    env.step(np.int64(n - 1))


def test_bad_states(pair):
    env = cipg.make(*pair)
    env.reset(seed=0)
    d = len(env.cipg_spec["state"]["names"])
    state = env.get_state()
    with pytest.raises(ValueError, match="expected a finite number"):
        env.set_state(np.full(d, np.nan))
    with pytest.raises(ValueError, match=rf"shape \({d},\)"):
        env.set_state(np.zeros(d + 1))
    with pytest.raises(TypeError, match="real numbers"):
        env.set_state(np.zeros(d, dtype=bool))
    with pytest.raises(TypeError, match="real numbers"):
        env.set_state(np.zeros(d, dtype=complex))
    with pytest.raises(ValueError, match="outside"):
        env.set_state(state + 1e9)
    with pytest.raises(ValueError, match="unknown options"):
        env.reset(options={"start": state})


def test_bad_seeds_and_render_mode(pair):
    env = cipg.make(*pair)
    with pytest.raises(ValueError, match=r"outside \[0, 2\^64 - 1\]"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match=r"outside \[0, 2\^64 - 1\]"):
        env.reset(seed=2 ** 64)
    with pytest.raises(TypeError, match="integer"):
        env.reset(seed=1.5)
    env.reset(seed=2 ** 64 - 1)
    with pytest.raises(ValueError, match="render_mode"):
        cipg.make(*pair, render_mode="human")
    with pytest.raises(ValueError, match="frame"):
        cipg.make(*pair, render_mode="rgb_array", width=4, height=4).render()

"""cipg's Gymnasium-named models against Gymnasium's environments over whole closed-loop episodes
(skipped without Gymnasium), with python/benchmarks/compare_gymnasium.py's episodes (the numbers
docs/python.md quotes come from that script):

  - one step from the same state agrees to a few units in the last place of each state component,
    with Gymnasium as it is (NumPy's sin/cos) and with the C library's sin/cos;
  - with the C library's sin and cos in Gymnasium, whole closed-loop cart-pole episodes (30 seeds,
    long balanced episodes) are identical bit for bit: states, lengths, endings; so are the
    mountain car's with Gymnasium as it is (its step calls math.cos, the C library's).
"""

import importlib.util
import pathlib

import numpy as np
import pytest

import cipg

ROOT = pathlib.Path(__file__).resolve().parents[2]
ULPS_PER_STEP = 4  # NumPy's sin/cos differ from the C library's by up to 3 ulp (docs/python.md)


@pytest.fixture
def compare(gymnasium):
    """python/benchmarks/compare_gymnasium.py as a module."""
    spec = importlib.util.spec_from_file_location("compare_gymnasium",
                                                  ROOT / "python" / "benchmarks" / "compare_gymnasium.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def gymnasium_pairs():
    """The pairs that are exactly a Gymnasium environment, with Gymnasium's name."""
    return [(pair, gid.split("/", 1)[1]) for pair, gid in cipg.gym_ids().items()
            if cipg.names.is_gymnasium_environment(*pair)]


@pytest.mark.parametrize("pair,name", gymnasium_pairs(), ids=lambda x: str(x))
@pytest.mark.parametrize("functions", ["NumPy", "C library"])
def test_one_step_agrees_to_a_few_ulp(compare, gymnasium, pair, name, functions):
    patched = compare.math_functions(gymnasium.make(name), None if functions == "C library" else [])
    for seed in range(5):
        one_step, _, g_states, _, _ = compare.episode_pair(pair, name, seed, patched)
        # the difference after each step, against a few ulp of the state component it is in
        scale = np.spacing(np.maximum(np.abs(np.array(g_states[1:len(one_step) + 1])), 1.0)).max(axis=1)
        assert np.all(np.array(one_step) <= ULPS_PER_STEP * scale), (seed, max(one_step))


@pytest.mark.parametrize("prefix,functions", [("CartPole", "C library"), ("MountainCar", "NumPy")])
def test_whole_episodes_are_bit_identical(compare, gymnasium, prefix, functions):
    # the cart-pole once Gymnasium's sin/cos are the C library's; the car as Gymnasium is (its
    # step calls math.cos, the C library's)
    (pair, name), = [(p, n) for p, n in gymnasium_pairs() if n.startswith(prefix)]
    patched = compare.math_functions(gymnasium.make(name), None if functions == "C library" else [])
    lengths = []
    for seed in range(30):
        _, c_states, g_states, c_end, g_end = compare.episode_pair(pair, name, seed, patched)
        assert c_end == g_end and len(c_states) == len(g_states)
        assert all(np.array_equal(a, b) for a, b in zip(c_states, g_states)), seed
        lengths.append(c_end)
    assert min(lengths) > 50  # long episodes: the policy balances the pole, swings the car up

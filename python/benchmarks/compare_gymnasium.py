#!/usr/bin/env python3
"""cipg's Gymnasium-named models against Gymnasium's own environments, step by step and over whole
closed-loop episodes, with Gymnasium as it is (NumPy's sin/cos) and with Gymnasium's sin/cos
replaced by the C library's (math.sin/math.cos, which cipg's C++ calls). docs/python.md quotes it.

    PYTHONPATH=build/python:<gymnasium source> /usr/bin/python3 python/benchmarks/compare_gymnasium.py

For each pair (a cipg id that is exactly a Gymnasium environment, cipg/names.py) it prints:
  - sin and cos: how many of the calls Gymnasium makes on float64 arguments return another value than the C library's,
    the largest difference, and the largest distance in units in the last place (ulp) of values
    away from a zero of the function (near a zero the value's ulp is tiny and the count meaningless);
  - one step from the same state: the largest difference of the next state, over every step of the
    episodes below (cipg placed in Gymnasium's state each step);
  - closed loop: each environment driven by the same deterministic policy of its own observations
    from the same start state, for whole episodes (seeds 0..29): how many episodes are identical bit
    for bit, end on another step, and the largest state difference met.
"""

import argparse
import math
import types

import numpy as np

import cipg
from cipg._gymnasium import gymnasium

SEEDS = range(30)


def policy(name):
    """A deterministic feedback policy of an observation for Gymnasium environment `name`: it keeps
    episodes long (a balancing cart-pole, an energy-pumping acrobot, a car swinging with its speed)."""
    if name.startswith("CartPole"):
        return lambda o: int(o[2] + 0.5 * o[3] + 0.05 * o[1] > 0)
    if name.startswith("Acrobot"):
        return lambda o: 2 if o[4] + 0.3 * o[5] > 0 else 0
    return lambda o: 2 if o[1] >= 0 else 0  # mountain car: push along the velocity


def math_functions(env, record=None):
    """(module of Gymnasium environment `env`, {name: replacement}): its sin and cos replaced by the
    C library's (record None), or by NumPy's own that also record, per call on float64 arguments,
    NumPy's value and the C library's into the list `record`."""
    module = __import__(type(env.unwrapped).__module__, fromlist=["_"])

    def recording(numpy_f, libm_f):
        def f(x):
            y = numpy_f(x)
            if np.asarray(x).dtype == np.float64:  # Gymnasium's acrobot starts from float32 angles
                for xi, yi in zip(np.ravel(x), np.ravel(y)):
                    record.append((float(yi), libm_f(float(xi))))
            return y
        return f

    sin, cos = (math.sin, math.cos) if record is None else (recording(np.sin, math.sin), recording(np.cos, math.cos))
    proxy = types.SimpleNamespace(**{k: getattr(np, k) for k in dir(np) if not k.startswith("__")})
    proxy.sin, proxy.cos = sin, cos
    patch = {"np": proxy, "sin": sin, "cos": cos}
    return module, {k: v for k, v in patch.items() if hasattr(module, k)}


class Patched:
    """Context: the module-level names of `patch` replaced in `module` while inside."""

    def __init__(self, module, patch):
        self.module, self.patch, self.saved = module, patch, {}

    def __enter__(self):
        for k, v in self.patch.items():
            self.saved[k] = getattr(self.module, k)
            setattr(self.module, k, v)

    def __exit__(self, *args):
        for k, v in self.saved.items():
            setattr(self.module, k, v)


def ulps(a, b):
    """Largest distance between two float64 arrays in units in the last place of the larger value
    (for the values of one function, not for states, whose small components would inflate it)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    scale = np.spacing(np.maximum(np.abs(a), np.abs(b)))
    return float(np.max(np.abs(a - b) / np.where(scale > 0, scale, np.finfo(float).tiny)))


def episode_pair(pair, name, seed, patched):
    """One closed-loop episode of each from Gymnasium's start state of `seed`: (the largest state
    difference after each step of cipg placed in Gymnasium's state, states of cipg, states of
    Gymnasium, steps of each)."""
    theirs = gymnasium.make(name).unwrapped
    ours = cipg.make(*pair, time_limit=False)
    probe = cipg.make(*pair, time_limit=False)
    limit = gymnasium.spec(name).max_episode_steps
    act = policy(name)
    with Patched(*patched):
        g_obs, _ = theirs.reset(seed=seed)
        c_obs, _ = ours.reset(seed=seed, options={"state": np.array(theirs.state, dtype=np.float64)})
        g_states, c_states, one_step = [np.array(theirs.state, dtype=np.float64)], [ours.get_state()], []
        g_done = c_done = None
        for t in range(limit):
            if g_done is None:
                g_before = np.array(theirs.state, dtype=np.float64)
                a = act(g_obs)
                g_obs, _, g_term, _, _ = theirs.step(a)
                g_states.append(np.array(theirs.state, dtype=np.float64))
                probe.reset(seed=0, options={"state": g_before})
                probe.step(a)
                one_step.append(float(np.max(np.abs(probe.get_state() - g_states[-1]))))
                if g_term:
                    g_done = t + 1
            if c_done is None:
                c_obs, _, c_term, _, _ = ours.step(act(c_obs))
                c_states.append(ours.get_state())
                if c_term:
                    c_done = t + 1
            if g_done is not None and c_done is not None:
                break
    return one_step, c_states, g_states, (c_done or limit), (g_done or limit)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args()
    if gymnasium is None:
        raise SystemExit("compare_gymnasium.py needs Gymnasium importable (PYTHONPATH=<gymnasium source>)")
    print(f"Gymnasium {gymnasium.__version__}, NumPy {np.__version__}, cipg {cipg.__version__}; "
          f"closed-loop episodes of seeds {SEEDS.start}..{SEEDS.stop - 1}\n")
    print("| cipg id | Gymnasium's sin/cos | sin/cos calls: differing from the C library's, largest | "
          "one step from the same state: largest difference | episodes identical | episodes ending on another step | "
          "largest state difference |")
    print("|---|---|---|---|---|---|---|")
    for pair, gid in cipg.gym_ids().items():
        if not cipg.names.is_gymnasium_environment(*pair):
            continue
        name = gid.split("/", 1)[1]
        for label in ("NumPy", "C library"):
            calls = []
            patched = math_functions(gymnasium.make(name), None if label == "C library" else calls)
            worst, identical, other_end, largest = 0.0, 0, 0, 0.0
            for seed in SEEDS:
                one_step, c, g, c_end, g_end = episode_pair(pair, name, seed, patched)
                worst = max(worst, max(one_step))
                n = min(len(c), len(g))
                diff = max(float(np.max(np.abs(x - y))) for x, y in zip(c[:n], g[:n]))
                largest = max(largest, diff)
                identical += int(c_end == g_end and diff == 0.0)
                other_end += int(c_end != g_end)
            call_text = "(the C library's)" if label == "C library" else "no NumPy sin or cos calls"
            if calls:
                values = np.array(calls)
                away = np.abs(values[:, 1]) >= 2.0 ** -10  # away from a zero of sin or cos
                call_text = (f"{int(np.sum(values[:, 0] != values[:, 1]))} of {len(calls)}; by at most "
                             f"{np.max(np.abs(values[:, 0] - values[:, 1])):.3g}, "
                             f"{max(ulps(a, b) for a, b in values[away]):.0f} ulp where the value is >= 2^-10")
            print(f"| {gid} | {label} | {call_text} | {worst:.3g} | {identical} of {len(SEEDS)} | "
                  f"{other_end} of {len(SEEDS)} | {largest:.3g} |", flush=True)


if __name__ == "__main__":
    main()

"""Gymnasium's vector wrappers (gymnasium.wrappers.vector) on cipg.VectorEnv; skipped where
Gymnasium is not importable.

Oracle: the same wrapper over Gymnasium's own SyncVectorEnv of N cipg.Env, with the same seeds and
actions, in each of the three autoreset modes (masked resets included): every observation,
reward, flag and info must agree. Bit for bit, except where the batch engine runs a SIMD kernel
(kind "simd"): its lanes agree with the scalar model to a few ulp per step (test_vector_env.py), so
there float64 values agree to 1e-12 and float32 ones to 2 float32 ulp. The infos compared are all
of them except "applied_input" (and its mask), which only cipg.Env's step info carries
(docs/python.md). The wrappers that do not apply to a Box observation and a Discrete action, or
that need rendering or a missing array library, are checked to refuse cleanly.
"""

import re
import warnings

import numpy as np
import pytest

import cipg

N = 3
STEPS = 45
MODES = ["next_step", "same_step", "disabled"]
# the analytic backend of every task (the physics backends step the same rules, test_vector_env.py)
PAIRS = [p for p in cipg.gym_ids() if p[1] == "analytic"]
SINGLE_INFO_ONLY = ("applied_input", "_applied_input")


def limit_of(pair):
    """A step limit short enough that every environment ends several times in STEPS steps."""
    names = {p["name"] for p in cipg.environment_params(*pair)}
    return {"max_episode_steps": 12} if "max_episode_steps" in names else {}


def finite_or_inf(bound, value):
    """`value` where `bound` is finite, the bound itself (an infinity) elsewhere."""
    return np.where(np.isfinite(bound), value, bound)


def wrapper_cases(g):
    """{name: function(vector env) -> wrapped vector env} of every vector wrapper that applies to a
    Box observation and a Discrete action."""
    W = g.wrappers.vector
    return {
        "RecordEpisodeStatistics": lambda e: W.RecordEpisodeStatistics(e),
        "DictInfoToList": lambda e: W.DictInfoToList(e),
        "ClipReward": lambda e: W.ClipReward(e, min_reward=-0.5, max_reward=0.25),
        "TransformReward": lambda e: W.TransformReward(e, lambda r: 3.0 * r - 1.0),
        "VectorizeTransformReward": lambda e: W.VectorizeTransformReward(e, g.wrappers.TransformReward,
                                                                         func=lambda r: r * r + 0.5),
        "NormalizeReward": lambda e: W.NormalizeReward(e, gamma=0.9),
        "NormalizeObservation": lambda e: W.NormalizeObservation(e),
        "TransformObservation": lambda e: W.TransformObservation(e, lambda o: 2 * o + 1),
        "VectorizeTransformObservation": lambda e: W.VectorizeTransformObservation(
            e, g.wrappers.TransformObservation, func=lambda o: -o, observation_space=e.single_observation_space),
        "FlattenObservation": lambda e: W.FlattenObservation(e),
        "ReshapeObservation": lambda e: W.ReshapeObservation(e, (e.single_observation_space.shape[0], 1)),
        "RescaleObservation": lambda e: W.RescaleObservation(
            e, finite_or_inf(e.single_observation_space.low, -1.0).astype(e.single_observation_space.dtype),
            finite_or_inf(e.single_observation_space.high, 1.0).astype(e.single_observation_space.dtype)),
        "DtypeObservation": lambda e: W.DtypeObservation(e, np.float64),
        "TransformAction": lambda e: W.TransformAction(e, lambda a: (a + 1) % e.single_action_space.n),
        "VectorizeTransformAction": lambda e: W.VectorizeTransformAction(
            e, g.wrappers.TransformAction, func=lambda a: e.single_action_space.n - 1 - a,
            action_space=e.single_action_space),
        # a stack as a training script builds it
        "Stack": lambda e: W.RecordEpisodeStatistics(W.NormalizeReward(W.ClipReward(
            W.NormalizeObservation(W.FlattenObservation(e)), -1.0, 1.0))),
    }


WRAPPERS = ["RecordEpisodeStatistics", "DictInfoToList", "ClipReward", "TransformReward", "VectorizeTransformReward",
            "NormalizeReward", "NormalizeObservation", "TransformObservation", "VectorizeTransformObservation",
            "FlattenObservation", "ReshapeObservation", "RescaleObservation", "DtypeObservation", "TransformAction",
            "VectorizeTransformAction", "Stack"]


def sync_vector_env(g, pair, mode, **params):
    """Gymnasium's SyncVectorEnv of N single cipg.Env, given a copy of reset's options: it pops
    "reset_mask" from the dict it gets, so a RecordEpisodeStatistics above it would find no mask
    in its own dict and reset every environment's statistics (cipg.VectorEnv leaves the dict alone)."""

    class CopiedOptions(g.vector.VectorWrapper):
        def reset(self, *, seed=None, options=None):
            return self.env.reset(seed=seed, options=None if options is None else dict(options))

    return CopiedOptions(g.vector.SyncVectorEnv([lambda: cipg.make(*pair, **params) for _ in range(N)],
                                                autoreset_mode=g.vector.AutoresetMode[mode.upper()]))


def close(a, b, kind):
    """Equal arrays (same shape and dtype), bit for bit or, for a SIMD batch, to a few ulp."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if kind != "simd" or a.dtype.kind != "f":
        return np.array_equal(a, b)
    tol = 2 * np.finfo(np.float32).eps if a.dtype == np.float32 else 1e-12
    return np.allclose(a, b, rtol=tol, atol=tol)


def strip(infos):
    """The infos without what only cipg.Env's step info carries, and without wall-clock times."""
    if isinstance(infos, list):
        return [strip(i) for i in infos]
    out = {}
    for key, value in infos.items():
        if key in SINGLE_INFO_ONLY or key == "t":
            continue
        out[key] = strip(value) if isinstance(value, dict) else value
    return out


def same_infos(a, b, kind, where=""):
    """Asserts that two infos (dicts or DictInfoToList's lists) hold the same keys and values."""
    if isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            same_infos(x, y, kind, f"{where}[{i}]")
        return
    assert sorted(a) == sorted(b), (where, sorted(a), sorted(b))
    for key in a:
        x, y = a[key], b[key]
        if isinstance(x, dict):
            same_infos(x, y, kind, f"{where}.{key}")
        elif isinstance(x, np.ndarray) and x.dtype == object:
            assert isinstance(y, np.ndarray) and y.dtype == object and len(x) == len(y), (where, key)
            for u, v in zip(x, y):
                assert (u is None and v is None) or close(u, v, kind), (where, key)
        else:
            assert close(x, y, kind), (where, key, x, y)


def run(g, pair, mode, make_wrapper):
    """Steps the wrapper over cipg.VectorEnv and over SyncVectorEnv side by side, compares them
    after every call, and returns how many episodes ended and how many masked resets were made
    (None when Gymnasium's wrapper refuses this autoreset mode or fails on this observation space,
    as it does over Gymnasium's own SyncVectorEnv)."""
    params = limit_of(pair)
    ours = cipg.VectorEnv(pair[0], N, backend=pair[1], autoreset_mode=mode, **params)
    kind = ours._raw.kind
    try:
        b = make_wrapper(sync_vector_env(g, pair, mode, **params))
    except ValueError as refused:
        # Gymnasium's observation wrappers refuse same-step mode (NormalizeObservation also the
        # disabled mode): they refuse cipg.VectorEnv in that mode with the same error
        assert "autoreset_mode" in str(refused)
        with pytest.raises(ValueError, match=re.escape(str(refused).split(",")[0])):
            make_wrapper(ours)
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. "missing autoreset_mode", "spaces do not match"
        a = make_wrapper(ours)
    assert a.observation_space == b.observation_space and a.action_space == b.action_space
    rng = np.random.default_rng(11)
    try:
        obs_b, info_b = b.reset(seed=40)
    except ValueError as failed:
        # Gymnasium's DtypeObservation turns a one-component observation into a scalar (it calls
        # the dtype on the array), which its vector form cannot stack: it fails alike on both
        with pytest.raises(type(failed), match=re.escape(str(failed))):
            a.reset(seed=40)
        return None
    obs_a, info_a = a.reset(seed=40)
    assert close(obs_a, obs_b, kind)
    same_infos(strip(info_a), strip(info_b), kind)
    ended = masked = 0
    for t in range(STEPS):
        actions = rng.integers(ours.single_action_space.n, size=N)
        out_a = a.step(actions.copy())
        out_b = b.step(actions.copy())
        for x, y in zip(out_a[:4], out_b[:4]):
            assert close(x, y, kind), (t, x, y)
        same_infos(strip(out_a[4]), strip(out_b[4]), kind, f"step {t}")
        done = np.logical_or(out_a[2], out_a[3])
        ended += int(done.sum())
        # disabled mode must reset what ended; the others reset a random subset now and then
        mask = done if mode == "disabled" else (rng.random(N) < 0.5 if t % 9 == 8 else None)
        if mask is not None and mask.any():
            masked += 1
            seeds = [int(s) for s in rng.integers(1000, size=N)]
            options = {"reset_mask": mask.copy()}
            try:
                obs_a, info_a = a.reset(seed=seeds, options=options)
            except ValueError as error:
                # NormalizeObservation refuses partial resets (its running statistics are shared
                # by all environments); so does the oracle, and both step on without a reset
                assert "partial resets" in str(error) and not mask.all()
                with pytest.raises(ValueError, match="partial resets"):
                    b.reset(seed=seeds, options={"reset_mask": mask.copy()})
                continue
            obs_b, info_b = b.reset(seed=seeds, options={"reset_mask": mask.copy()})
            assert close(obs_a, obs_b, kind), t
            same_infos(strip(info_a), strip(info_b), kind, f"reset {t}")
    return ended, masked


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", WRAPPERS)
@pytest.mark.parametrize("pair", PAIRS, ids=lambda p: f"{p[0]}-{p[1]}")
def test_wrapper_on_cipg_vector_env_equals_it_on_sync_vector_env(gymnasium, pair, name, mode):
    counts = run(gymnasium, pair, mode, wrapper_cases(gymnasium)[name])
    if counts is not None:  # None: refused alike by both (checked inside run)
        ended, masked = counts
        assert ended > 0 and masked > 0  # episodes ended (and autoreset); masked resets made (or refused alike)


def test_record_episode_statistics_keeps_the_unmasked_episodes(gymnasium):
    # every environment's episode return and length, counted by hand from the unwrapped rewards,
    # equals what RecordEpisodeStatistics reports when it ends, with masked resets of the ended
    # ones in disabled mode (the others' episodes run on across the reset)
    pair = next(p for p in PAIRS if limit_of(p))
    env = gymnasium.wrappers.vector.RecordEpisodeStatistics(
        cipg.VectorEnv(pair[0], N, backend=pair[1], autoreset_mode="disabled", max_episode_steps=7))
    env.reset(seed=3)
    rng = np.random.default_rng(2)
    returns, lengths, reported = np.zeros(N), np.zeros(N, dtype=int), 0
    for t in range(60):
        _, rew, term, trunc, infos = env.step(rng.integers(env.single_action_space.n, size=N))
        returns += rew
        lengths += 1
        done = term | trunc
        if done.any():
            assert np.array_equal(infos["_episode"], done)
            assert np.array_equal(infos["episode"]["r"][done], returns[done])
            assert np.array_equal(infos["episode"]["l"][done], lengths[done])
            reported += int(done.sum())
            env.reset(options={"reset_mask": done.copy()})
            returns[done], lengths[done] = 0, 0
        else:
            assert "episode" not in infos
    assert reported >= N * (60 // 7) and len(env.return_queue) == min(100, reported)


def test_wrappers_that_do_not_apply_refuse_cleanly(gymnasium):
    # Box actions only (cipg's actions are Discrete); Dict/Tuple observations only; images only;
    # rendering (cipg.VectorEnv does not render); array libraries that are not installed here
    W = gymnasium.wrappers.vector
    pair = PAIRS[0]
    venv = cipg.VectorEnv(pair[0], N, backend=pair[1])
    for make, error in ((lambda: W.ClipAction(venv), TypeError),
                        (lambda: W.RescaleAction(venv, -1.0, 1.0), TypeError),
                        (lambda: W.FilterObservation(venv, [0]), ValueError),
                        (lambda: W.GrayscaleObservation(venv), ValueError),
                        (lambda: W.ResizeObservation(venv, (2, 2)), ValueError),
                        (lambda: W.HumanRendering(venv), ValueError),
                        (lambda: W.RecordVideo(venv, "unused-video-folder"), ValueError)):
        with pytest.raises(error):
            make()
    for name in ("NumpyToTorch", "JaxToNumpy", "JaxToTorch"):
        try:
            getattr(W, name)(venv)
        except ImportError:
            continue  # torch / jax are not installed
        pytest.fail(f"{name} was built: torch or jax is installed, so test the conversion here")


def test_copy_false_views_refuse_writing_wrappers(gymnasium):
    # the zero-copy option hands out the read-only C++ buffers: a wrapper that writes into the
    # rewards it gets fails (the default, copy=True, is what Gymnasium's wrappers need)
    pair = PAIRS[0]
    env = gymnasium.wrappers.vector.ClipReward(cipg.VectorEnv(pair[0], N, backend=pair[1], copy=False), 0.0, 0.5)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="read-only"):
        env.step(np.zeros(N, dtype=np.int64))

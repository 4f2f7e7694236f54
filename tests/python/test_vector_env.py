"""cipg.VectorEnv against N single environments stepped by hand with Gymnasium's autoreset rules,
for every (environment, backend) pair; 1 and 2 threads identical; buffers shared, not copied.
Bit for bit, except where the batch engine runs the problem's SIMD kernel (kind "simd"), whose
lanes agree with the scalar model to a few ulp per step (tests/test_vector_env.cc measures 6.9e-16
relative over such episodes): there observations agree to 1e-14, rewards and flags exactly."""

import numpy as np
import pytest

import cipg

N = 5
STEPS = 80


def same(a, b, kind):
    """Equal bit for bit, or to 1e-14 of the scale for a SIMD batch's lanes."""
    if kind != "simd":
        return np.array_equal(a, b)
    return a.shape == b.shape and np.allclose(a, b, rtol=1e-14, atol=1e-14)


def reference(pair, seeds, actions, mode, **params):
    """Observations, rewards and flags of N single cipg.Env stepped with the autoreset rule `mode`."""
    envs = [cipg.make(*pair, **params) for _ in seeds]
    obs = np.array([e.reset(seed=s)[0] for e, s in zip(envs, seeds)])
    pending = np.zeros(len(envs), dtype=bool)
    out = [(obs.copy(), None, None, None, None)]
    for a in actions:
        o = np.empty_like(obs)
        r = np.zeros(len(envs))
        term = np.zeros(len(envs), dtype=bool)
        trunc = np.zeros(len(envs), dtype=bool)
        final = {}
        for i, env in enumerate(envs):
            if mode == "next_step" and pending[i]:
                o[i] = env.reset()[0]
                pending[i] = False
                continue
            o[i], r[i], term[i], trunc[i], _ = env.step(int(a[i]))
            if term[i] or trunc[i]:
                if mode == "next_step":
                    pending[i] = True
                else:
                    final[i] = o[i].copy()
                    o[i] = env.reset()[0]
        out.append((o, r, term, trunc, final))
    return out


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_vector_env_equals_single_envs(pair, mode):
    # a short step limit makes every environment end, and autoreset, several times
    limit = {"max_episode_steps": 17} if "max_episode_steps" in {
        p["name"] for p in cipg.environment_params(*pair)} else {}
    probe = cipg.make(*pair, **limit)
    actions = np.random.default_rng(8).integers(probe.action_space.n, size=(STEPS, N))
    seeds = [100 + i for i in range(N)]
    expected = reference(pair, seeds, actions, mode, **limit)
    ended_somewhere = False
    for threads in (1, 2):
        venv = cipg.VectorEnv(pair[0], N, backend=pair[1], num_threads=threads, autoreset_mode=mode, **limit)
        obs, infos = venv.reset(seed=100)
        assert infos == {} and obs.shape == (N, probe.observation_space.shape[0])
        assert obs.dtype == probe.observation_dtype == venv.observation_dtype
        kind = venv._raw.kind
        assert same(obs, expected[0][0], kind)
        for t in range(STEPS):
            obs, rew, term, trunc, infos = venv.step(actions[t])
            e_obs, e_rew, e_term, e_trunc, e_final = expected[t + 1]
            assert same(obs, e_obs, kind), (threads, t)
            assert np.array_equal(rew, e_rew) and np.array_equal(term, e_term) and np.array_equal(trunc, e_trunc)
            if mode == "same_step" and e_final:
                ended_somewhere = True
                assert sorted(np.flatnonzero(infos["_final_obs"])) == sorted(e_final)
                for i, f in e_final.items():
                    assert same(infos["final_obs"][i], f, kind)
            elif mode == "same_step":
                assert infos == {}
            ended_somewhere |= bool(np.any(term | trunc))
    assert ended_somewhere  # the autoreset path was exercised


def test_arrays_belong_to_the_caller_by_default(pair):
    venv = cipg.VectorEnv(pair[0], 4, backend=pair[1])
    obs0, _ = venv.reset(seed=1)
    kept = obs0.copy()
    obs1, rew1, term1, trunc1, _ = venv.step(np.zeros(4, dtype=np.int64))
    obs2, rew2, term2, trunc2, _ = venv.step(np.ones(4, dtype=np.int32))
    for first, second in ((obs0, obs1), (obs1, obs2), (rew1, rew2), (term1, term2), (trunc1, trunc2)):
        assert first is not second and first.flags.writeable and first.flags.owndata
        assert not np.shares_memory(first, second)
    assert np.array_equal(obs0, kept)  # later steps did not overwrite it
    obs2 *= 0  # Gymnasium's wrappers write into what they get
    rew2 += 1


def test_copy_false_returns_the_buffers(pair):
    venv = cipg.VectorEnv(pair[0], 4, backend=pair[1], copy=False, observation_dtype="float64")
    obs0, _ = venv.reset(seed=1)
    obs1, rew1, term1, trunc1, _ = venv.step(np.zeros(4, dtype=np.int64))
    obs2, rew2, term2, trunc2, _ = venv.step(np.ones(4, dtype=np.int32))
    assert obs1 is obs2 and rew1 is rew2 and term1 is term2 and trunc1 is trunc2 and obs0 is obs1
    assert not obs1.flags.writeable and not obs1.flags.owndata
    assert venv.observation_space.shape == (4, venv.single_observation_space.shape[0])
    assert venv.action_space.shape == (4,) and venv.metadata["autoreset_mode"] is not None


def test_step_before_reset_is_refused(pair):
    venv = cipg.VectorEnv(pair[0], 2, backend=pair[1])
    with pytest.raises(cipg.ResetNeeded):
        venv.step(np.zeros(2, dtype=np.int64))


def test_seeds_per_environment(pair):
    venv = cipg.VectorEnv(pair[0], 3, backend=pair[1])
    obs_list = venv.reset(seed=[5, None, 7])[0].copy()
    single = [cipg.make(*pair).reset(seed=s)[0] for s in (5, 7)]
    assert np.array_equal(obs_list[0], single[0]) and np.array_equal(obs_list[2], single[1])
    obs_int = venv.reset(seed=5)[0].copy()
    assert np.array_equal(obs_int[0], single[0]) and np.array_equal(obs_int[2], single[1])


def test_bad_actions_and_arguments(pair):
    venv = cipg.VectorEnv(pair[0], 3, backend=pair[1])
    venv.reset(seed=0)
    with pytest.raises(TypeError, match="integer dtype"):
        venv.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        venv.step(np.zeros(4, dtype=np.int64))
    with pytest.raises(ValueError, match="out of range"):
        venv.step(np.array([0, 99, 0]))
    with pytest.raises(ValueError, match="seeds for 3 environments"):
        venv.reset(seed=[1, 2])
    with pytest.raises(ValueError, match="num_envs"):
        cipg.VectorEnv(pair[0], 0, backend=pair[1])
    with pytest.raises(ValueError, match="autoreset_mode"):
        cipg.VectorEnv(pair[0], 2, backend=pair[1], autoreset_mode="disabled")


def test_gymnasium_vector_api(gymnasium):
    pair = next(iter(cipg.gym_ids()))
    venv = cipg.VectorEnv(pair[0], 2, backend=pair[1])
    assert isinstance(venv, gymnasium.vector.VectorEnv)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    assert isinstance(venv.action_space, gymnasium.spaces.MultiDiscrete)
    obs, _ = venv.reset(seed=0)
    assert venv.observation_space.contains(obs.copy())

"""cipg.VectorEnv against N single environments stepped by hand with Gymnasium's autoreset rules
(next-step, same-step, disabled) and masked resets,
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


class ByHand:
    """N single cipg.Env under one of Gymnasium's autoreset rules, applied by hand: the oracle of
    cipg.VectorEnv (as Gymnasium's SyncVectorEnv does it: a masked reset resets only the masked
    environments and clears their pending autoreset)."""

    def __init__(self, pair, n, mode, **params):
        self.envs = [cipg.make(*pair, **params) for _ in range(n)]
        self.mode = mode
        self.pending = np.zeros(n, dtype=bool)
        self.obs = None

    def reset(self, seeds, mask=None):
        """Observations of all environments after resetting the masked ones (seeds: one each)."""
        if self.obs is None:
            self.obs = np.array([e.reset(seed=s)[0] for e, s in zip(self.envs, seeds)])
        for i in np.flatnonzero(np.ones(len(self.envs), dtype=bool) if mask is None else mask):
            self.obs[i] = self.envs[i].reset(seed=seeds[i])[0]
            self.pending[i] = False
        return self.obs.copy()

    def step(self, actions):
        """(obs, rewards, terminated, truncated, {i: final observation} of same-step mode)."""
        n = len(self.envs)
        r, term, trunc, final = np.zeros(n), np.zeros(n, dtype=bool), np.zeros(n, dtype=bool), {}
        for i, env in enumerate(self.envs):
            if self.pending[i]:
                assert self.mode == "next_step", "disabled mode: an ended environment was stepped"
                self.obs[i] = env.reset()[0]
                self.pending[i] = False
                continue
            self.obs[i], r[i], term[i], trunc[i], _ = env.step(int(actions[i]))
            if term[i] or trunc[i]:
                if self.mode == "same_step":
                    final[i] = self.obs[i].copy()
                    self.obs[i] = env.reset()[0]
                else:
                    self.pending[i] = True
        return self.obs.copy(), r, term, trunc, final


def short_limit(pair):
    """A step limit that makes every environment end, and autoreset, several times in STEPS steps."""
    return {"max_episode_steps": 17} if "max_episode_steps" in {
        p["name"] for p in cipg.environment_params(*pair)} else {}


@pytest.mark.parametrize("mode", ["next_step", "same_step", "disabled"])
def test_vector_env_equals_single_envs(pair, mode):
    # every 11th step (and in disabled mode whenever an environment ended) a masked reset, some
    # environments with a new seed, the others continuing their stream
    limit = short_limit(pair)
    probe = cipg.make(*pair, **limit)
    rng = np.random.default_rng(8)
    actions = rng.integers(probe.action_space.n, size=(STEPS, N))
    masks = rng.random((STEPS, N)) < 0.4
    new_seeds = [[int(s) if s < 500 else None for s in row] for row in rng.integers(1000, size=(STEPS, N))]
    ended_somewhere = masked_somewhere = False
    for threads in (1, 2):
        hand = ByHand(pair, N, mode, **limit)
        expected = hand.reset([100 + i for i in range(N)])
        venv = cipg.VectorEnv(pair[0], N, backend=pair[1], num_threads=threads, autoreset_mode=mode, **limit)
        obs, infos = venv.reset(seed=100)
        assert infos == {} and obs.shape == (N, probe.observation_space.shape[0])
        assert obs.dtype == probe.observation_dtype == venv.observation_dtype
        kind = venv._raw.kind
        assert same(obs, expected, kind)
        for t in range(STEPS):
            obs, rew, term, trunc, infos = venv.step(actions[t])
            e_obs, e_rew, e_term, e_trunc, e_final = hand.step(actions[t])
            assert same(obs, e_obs, kind), (threads, t)
            assert np.array_equal(rew, e_rew) and np.array_equal(term, e_term) and np.array_equal(trunc, e_trunc)
            if mode == "same_step" and e_final:
                ended = np.zeros(N, dtype=bool)
                ended[list(e_final)] = True
                assert sorted(infos) == ["_final_info", "_final_obs", "final_info", "final_obs"]
                assert np.array_equal(infos["_final_obs"], ended) and np.array_equal(infos["_final_info"], ended)
                assert infos["final_info"] == {}
                assert all(infos["final_obs"][i] is None for i in np.flatnonzero(~ended))
                for i, f in e_final.items():
                    assert same(infos["final_obs"][i], f, kind)
            else:
                assert infos == {}
            ended_somewhere |= bool(np.any(term | trunc))
            mask = (term | trunc) if mode == "disabled" else (masks[t] if t % 11 == 10 else None)
            if mask is not None and mask.any():
                masked_somewhere = True
                options = {"reset_mask": mask}
                obs, infos = venv.reset(seed=new_seeds[t], options=options)
                assert infos == {} and options["reset_mask"] is mask  # the caller's dict is left alone
                assert same(obs, hand.reset(new_seeds[t], mask), kind), (threads, t)
    assert ended_somewhere and masked_somewhere  # the autoreset and masked-reset paths were exercised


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
    with pytest.raises(cipg.ResetNeeded, match="never reset"):
        venv.step(np.zeros(2, dtype=np.int64))
    venv.reset(seed=3, options={"reset_mask": np.array([False, True])})  # environment 0 still never reset
    with pytest.raises(cipg.ResetNeeded, match=r"environments \[0\] were never reset"):
        venv.step(np.zeros(2, dtype=np.int64))
    venv.reset(options={"reset_mask": np.array([True, False])})
    assert venv.step(np.zeros(2, dtype=np.int64))[0].shape[0] == 2


def test_disabled_mode_refuses_to_step_an_ended_environment():
    pair = next(p for p in cipg.gym_ids() if short_limit(p))
    venv = cipg.VectorEnv(pair[0], 3, backend=pair[1], autoreset_mode="disabled", max_episode_steps=2)
    venv.reset(seed=0)
    for _ in range(2):
        _, _, term, trunc, _ = venv.step(np.zeros(3, dtype=np.int64))
    ended = term | trunc
    assert ended.all()  # a 2-step limit: every environment is done after 2 steps
    with pytest.raises(cipg.ResetNeeded, match=r"environments \[0, 1, 2\] ended and autoreset is disabled"):
        venv.step(np.zeros(3, dtype=np.int64))
    venv.reset(options={"reset_mask": np.array([True, False, True])})
    with pytest.raises(cipg.ResetNeeded, match=r"environments \[1\] ended"):
        venv.step(np.zeros(3, dtype=np.int64))
    venv.reset(options={"reset_mask": np.array([False, True, False])})
    _, rew, term, trunc, _ = venv.step(np.zeros(3, dtype=np.int64))
    assert not (term | trunc).any()


def test_reset_mask_is_checked_as_gymnasium_checks_it():
    pair = next(iter(cipg.gym_ids()))
    venv = cipg.VectorEnv(pair[0], 3, backend=pair[1])
    venv.reset(seed=0)
    for bad, error, text in (([True, False, True], TypeError, "NumPy array"),
                             (np.ones(2, dtype=bool), ValueError, r"shape \(3,\)"),
                             (np.ones(3, dtype=np.int64), TypeError, "dtype bool"),
                             (np.zeros(3, dtype=bool), ValueError, "no True value")):
        with pytest.raises(error, match=text):
            venv.reset(options={"reset_mask": bad})
    with pytest.raises(ValueError, match="unknown options \\['state'\\]; the only option is 'reset_mask'"):
        venv.reset(options={"state": [0.0]})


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
        cipg.VectorEnv(pair[0], 2, backend=pair[1], autoreset_mode="never")


def test_gymnasium_vector_api(gymnasium):
    pair = next(iter(cipg.gym_ids()))
    venv = cipg.VectorEnv(pair[0], 2, backend=pair[1])
    assert isinstance(venv, gymnasium.vector.VectorEnv)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    assert isinstance(venv.action_space, gymnasium.spaces.MultiDiscrete)
    obs, _ = venv.reset(seed=0)
    assert venv.observation_space.contains(obs.copy())

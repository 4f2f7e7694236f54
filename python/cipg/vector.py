"""cipg.VectorEnv: N copies of one environment stepped inside C++ with the GIL released.

Gymnasium's vector API (1.x): reset(seed, options) -> (obs, infos) and step(actions) ->
(obs, rewards, terminations, truncations, infos) with batched NumPy arrays. The default autoreset
mode is Gymnasium's next-step mode: an environment that ends in step t is reset by step t + 1,
which ignores its action and returns its start observation with reward 0 and both flags false.
In same-step mode it is reset within step t; infos["final_obs"] (an object array, None where
nothing ended) and infos["_final_obs"] (mask) hold the observations it ended in.

The returned observation, reward and flag arrays are read-only views of buffers that every
reset() and step() overwrites in place (no copy per step); copy them to keep them.
Seeds: reset(seed=s) seeds environment i with s + i, a list gives one seed (or None) each, and
reset() continues every stream (the first reset without a seed draws entropy, as Gymnasium does).
Results do not depend on num_threads.
"""

import secrets

import numpy as np

from cipg import _core
from cipg._gymnasium import gymnasium
from cipg.names import gym_id
from cipg.spaces import Box, Discrete, MultiDiscrete

_MODES = ("next_step", "same_step")

if gymnasium is not None:
    _Base = gymnasium.vector.VectorEnv
    _MODE_ENUM = {"next_step": gymnasium.vector.AutoresetMode.NEXT_STEP,
                  "same_step": gymnasium.vector.AutoresetMode.SAME_STEP}
else:
    _Base = object
    _MODE_ENUM = {m: m for m in _MODES}


def _mode_name(mode):
    if gymnasium is not None and isinstance(mode, gymnasium.vector.AutoresetMode):
        mode = {v: k for k, v in _MODE_ENUM.items()}.get(mode, mode.value)
    if mode not in _MODES:
        raise ValueError(f"autoreset_mode {mode!r} is not supported; expected one of {', '.join(_MODES)}")
    return mode


class VectorEnv(_Base):
    """num_envs copies of (env_id, backend) stepped in C++ on num_threads threads."""

    def __init__(self, env_id, num_envs, backend="analytic", num_threads=1, autoreset_mode="next_step", noise=True,
                 **params):
        mode = _mode_name(autoreset_mode)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs must be an integer; got {type(num_envs).__name__}")
        if isinstance(num_threads, bool) or not isinstance(num_threads, (int, np.integer)):
            raise TypeError(f"num_threads must be an integer; got {type(num_threads).__name__}")
        self._raw = _core.RawVectorEnv(env_id, int(num_envs), backend, params, bool(noise), int(num_threads), mode)
        info = _core.RawEnvironment(env_id, backend, params, bool(noise)).spec
        self.cipg_spec = info
        self.num_envs = int(num_envs)
        obs = info["observation"]
        n = len(info["action_names"])
        self.single_observation_space = Box(low=obs["low"], high=obs["high"], shape=obs["low"].shape,
                                            dtype=np.float64)
        self.single_action_space = Discrete(n)
        self.observation_space = Box(low=np.tile(obs["low"], (self.num_envs, 1)),
                                     high=np.tile(obs["high"], (self.num_envs, 1)),
                                     shape=(self.num_envs, len(obs["low"])), dtype=np.float64)
        self.action_space = MultiDiscrete(np.full(self.num_envs, n, dtype=np.int64))
        self.metadata = {"render_modes": [], "autoreset_mode": _MODE_ENUM[mode]}
        self.render_mode = None
        self.closed = False
        self.spec = None
        self.id = gym_id(env_id, backend)
        self._mode = mode
        self._views = self._raw.views()
        self._seeded = False

    @property
    def num_threads(self):
        """Threads that step the environments."""
        return self._raw.num_threads

    @property
    def autoreset_mode(self):
        """"next_step" or "same_step"."""
        return self._mode

    def reset(self, *, seed=None, options=None):
        """Resets every environment; seed is None, an int (environment i gets seed + i) or a list
        of one int-or-None per environment. Returns (observations, infos)."""
        if options:
            raise ValueError(f"reset: options are not supported by cipg.VectorEnv; got {sorted(options)}")
        if seed is None:
            seeds = None if self._seeded else [secrets.randbits(64) for _ in range(self.num_envs)]
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            if seed < 0:
                raise ValueError(f"seed = {seed} is negative; expected an integer in [0, 2^64 - 1]")
            seeds = [int(seed) + i for i in range(self.num_envs)]
        elif isinstance(seed, (list, tuple)):
            seeds = list(seed)
        else:
            raise TypeError(f"seed must be None, an int or a list of ints; got {type(seed).__name__}")
        self._raw.reset(seeds)
        self._seeded = True
        return self._views["observations"], {}

    def step(self, actions):
        """Steps every environment with its integer action (shape (num_envs,)); returns
        (observations, rewards, terminations, truncations, infos)."""
        self._raw.step(actions)
        v = self._views
        infos = {}
        if self._mode == "same_step":
            ended = v["ended"]
            if ended.any():
                final = np.full(self.num_envs, None, dtype=object)
                for i in np.flatnonzero(ended):
                    final[i] = v["final_observations"][i].copy()
                infos = {"final_obs": final, "_final_obs": ended.copy()}
        return v["observations"], v["rewards"], v["terminated"], v["truncated"], infos

    def get_state(self, index):
        """The full state of environment `index`."""
        return self._raw.get_state(index)

    def close(self, **kwargs):
        """Marks the environment closed (its buffers go with the object)."""
        self.closed = True

    def render(self):
        """Vector environments do not render; returns None."""
        return None

    def __repr__(self):
        return f"cipg.VectorEnv({self.id}, num_envs={self.num_envs}, num_threads={self.num_threads})"

"""cipg.VectorEnv: N copies of one environment stepped inside C++ with the GIL released.

Gymnasium's vector API (1.x): reset(seed, options) -> (obs, infos) and step(actions) ->
(obs, rewards, terminations, truncations, infos) with batched NumPy arrays. The default autoreset
mode is Gymnasium's next-step mode: an environment that ends in step t is reset by step t + 1,
which ignores its action and returns its start observation with reward 0 and both flags false.
In same-step mode it is reset within step t; infos["final_obs"] (an object array, None where
nothing ended) and infos["_final_obs"] (mask) hold the observations it ended in.

By default every reset() and step() returns arrays the caller owns (new arrays, as Gymnasium's
SyncVectorEnv with copy=True). copy=False returns read-only views of the C++ buffers instead,
which the next call overwrites in place (no copy per step; copy what you keep).
Seeds: reset(seed=s) seeds environment i with s + i, a list gives one seed (or None) each, and
reset() continues every stream (the first reset without a seed draws entropy, as Gymnasium does).
Results do not depend on num_threads.
"""

import secrets
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from cipg import _core
from cipg._gymnasium import gymnasium
from cipg.envs import ResetNeeded, observation_dtype_of
from cipg.names import gym_id, registration
from cipg.spaces import Box, Discrete, MultiDiscrete

_MODES = ("next_step", "same_step")

if gymnasium is not None:
    _Base = gymnasium.vector.VectorEnv
    _MODE_ENUM = {"next_step": gymnasium.vector.AutoresetMode.NEXT_STEP,
                  "same_step": gymnasium.vector.AutoresetMode.SAME_STEP}
else:
    _Base = object
    _MODE_ENUM = {m: m for m in _MODES}


def _mode_name(mode: Any) -> str:
    """"next_step" or "same_step" from a name or Gymnasium's AutoresetMode; ValueError otherwise."""
    if gymnasium is not None and isinstance(mode, gymnasium.vector.AutoresetMode):
        mode = {v: k for k, v in _MODE_ENUM.items()}.get(mode, mode.value)
    if mode not in _MODES:
        raise ValueError(f"autoreset_mode {mode!r} is not supported; expected one of {', '.join(_MODES)}")
    return mode


def _integer(value: Any, name: str) -> int:
    """`value` as an int; TypeError for a bool or a non-integer."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer; got {type(value).__name__}")
    return int(value)


class VectorEnv(_Base):
    """num_envs copies of (env_id, backend) stepped in C++ on num_threads threads.

    observation_dtype: as cipg.make's (None: the task's default). copy=False returns the C++
    buffers as read-only views instead of new arrays. Other keyword parameters are the
    environment's own (max_episode_steps among them: gymnasium.make_vec passes the registered limit).
    """

    def __init__(self, env_id: str, num_envs: int, backend: str = "analytic", num_threads: int = 1,
                 autoreset_mode: Any = "next_step", noise: bool = True, observation_dtype: Any = None,
                 copy: bool = True, render_mode: Optional[str] = None, **params: Any):
        mode = _mode_name(autoreset_mode)
        num_envs, num_threads = _integer(num_envs, "num_envs"), _integer(num_threads, "num_threads")
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: cipg.VectorEnv does not render; expected None")
        self._dtype = observation_dtype_of(env_id, observation_dtype)
        self._raw = _core.RawVectorEnv(env_id, num_envs, backend, params, bool(noise), num_threads, mode)
        info = _core.RawEnvironment(env_id, backend, params, bool(noise)).spec
        self.cipg_spec = info
        self.num_envs = num_envs
        self.copy = bool(copy)
        obs = info["observation"]
        n = len(info["action_names"])
        low, high = obs["low"].astype(self._dtype), obs["high"].astype(self._dtype)
        self.single_observation_space = Box(low=low, high=high, shape=low.shape, dtype=self._dtype)
        self.single_action_space = Discrete(n)
        self.observation_space = Box(low=np.tile(low, (num_envs, 1)), high=np.tile(high, (num_envs, 1)),
                                     shape=(num_envs, len(low)), dtype=self._dtype)
        self.action_space = MultiDiscrete(np.full(num_envs, n, dtype=np.int64))
        self.metadata = {"render_modes": [], "render_fps": registration(env_id)["render_fps"],
                         "autoreset_mode": _MODE_ENUM[mode]}
        self.render_mode = None
        self.closed = False
        self.spec = None
        self.id = gym_id(env_id, backend)
        self._mode = mode
        self._views = self._raw.views()
        self._seeded = False
        self._started = False

    @property
    def num_threads(self) -> int:
        """Threads that step the environments."""
        return self._raw.num_threads

    @property
    def autoreset_mode(self) -> str:
        """"next_step" or "same_step"."""
        return self._mode

    @property
    def observation_dtype(self) -> type:
        """np.float32 or np.float64."""
        return self._dtype

    def _out(self, array: np.ndarray, observation: bool = False) -> np.ndarray:
        """A returned array: a new one (copy=True) or the read-only view itself; observations in
        this environment's dtype."""
        if observation and self._dtype is not np.float64:
            return array.astype(self._dtype)
        return array.copy() if self.copy else array

    def reset(self, *, seed: Union[None, int, Sequence[Optional[int]]] = None,
              options: Optional[dict] = None) -> Tuple[np.ndarray, dict]:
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
        self._started = True
        return self._out(self._views["observations"], observation=True), {}

    def step(self, actions: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Steps every environment with its integer action (shape (num_envs,)); returns
        (observations, rewards, terminations, truncations, infos)."""
        if not self._started:
            raise ResetNeeded(f"{self.id}: call reset() before step()")
        self._raw.step(actions)
        v = self._views
        infos = {}
        if self._mode == "same_step":
            ended = v["ended"]
            if ended.any():
                final = np.full(self.num_envs, None, dtype=object)
                for i in np.flatnonzero(ended):
                    final[i] = v["final_observations"][i].astype(self._dtype)
                infos = {"final_obs": final, "_final_obs": ended.copy()}
        return (self._out(v["observations"], observation=True), self._out(v["rewards"]), self._out(v["terminated"]),
                self._out(v["truncated"]), infos)

    def get_state(self, index: int) -> np.ndarray:
        """The full state of environment `index`."""
        return self._raw.get_state(index)

    def close(self, **kwargs: Any) -> None:
        """Marks the environment closed (its buffers go with the object)."""
        self.closed = True

    def render(self) -> None:
        """Vector environments do not render; returns None."""
        return None

    def __repr__(self) -> str:
        return f"cipg.VectorEnv({self.id}, num_envs={self.num_envs}, num_threads={self.num_threads})"

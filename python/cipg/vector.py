"""cipg.VectorEnv: N copies of one environment stepped inside C++ with the GIL released.

Gymnasium's vector API (1.x): reset(seed, options) -> (obs, infos) and step(actions) ->
(obs, rewards, terminations, truncations, infos) with batched NumPy arrays. The three autoreset
modes are Gymnasium's (metadata["autoreset_mode"]):
  - next_step (the default): an environment that ends in step t is reset by step t + 1, which
    ignores its action and returns its start observation with reward 0 and both flags false;
  - same_step: it is reset within step t; infos["final_obs"] (an object array, None where nothing
    ended), infos["final_info"] (the ended environments' step infos, empty dicts here) and their
    masks "_final_obs" and "_final_info" tell what it ended in;
  - disabled: nothing resets by itself; the caller resets the ended environments with
    reset(options={"reset_mask": mask}), and stepping one that ended raises ResetNeeded.
reset(options={"reset_mask": mask}) resets only the environments where the bool array `mask` is
True (in every mode); the others keep their state, episode and pending autoreset.
Infos: reset's are {}; step's are {} except the same-step keys above (the batch engine does not
record the applied input that cipg.Env's info carries).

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

_MODES = ("next_step", "same_step", "disabled")

if gymnasium is not None:
    _Base = gymnasium.vector.VectorEnv
    _MODE_ENUM = {"next_step": gymnasium.vector.AutoresetMode.NEXT_STEP,
                  "same_step": gymnasium.vector.AutoresetMode.SAME_STEP,
                  "disabled": gymnasium.vector.AutoresetMode.DISABLED}
else:
    _Base = object
    _MODE_ENUM = {m: m for m in _MODES}


def _mode_name(mode: Any) -> str:
    """"next_step", "same_step" or "disabled" from a name or Gymnasium's AutoresetMode; ValueError
    otherwise."""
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

    autoreset_mode: "next_step" (the default), "same_step", "disabled" or Gymnasium's
    AutoresetMode. observation_dtype: as cipg.make's (None: the task's default). copy=False (the
    zero-copy option) returns the C++ buffers as read-only views instead of new arrays. Other keyword parameters are the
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
        # disabled mode runs the engine in next-step mode and refuses to step an ended environment,
        # so the engine's autoreset never happens
        engine_mode = "same_step" if mode == "same_step" else "next_step"
        self._raw = _core.RawVectorEnv(env_id, num_envs, backend, params, bool(noise), num_threads, engine_mode)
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
        self._disabled = mode == "disabled"
        self._views = self._raw.views()
        self._unseeded = np.ones(num_envs, dtype=bool)  # never reset: no seed drawn yet
        self._ready = False  # every environment has been reset at least once
        self._ended = np.zeros(num_envs, dtype=bool)  # disabled mode: ended and not reset since

    @property
    def num_threads(self) -> int:
        """Threads that step the environments."""
        return self._raw.num_threads

    @property
    def autoreset_mode(self) -> str:
        """"next_step", "same_step" or "disabled"."""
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

    def _seed_list(self, seed: Union[None, int, Sequence[Optional[int]]]) -> list:
        """One seed (an int or None: continue the stream) per environment, from reset's `seed`."""
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            if seed < 0:
                raise ValueError(f"seed = {seed} is negative; expected an integer in [0, 2^64 - 1]")
            return [int(seed) + i for i in range(self.num_envs)]
        if isinstance(seed, (list, tuple)):
            return list(seed)  # the C++ side checks the count and each value
        raise TypeError(f"seed must be None, an int or a list of ints; got {type(seed).__name__}")

    def _reset_mask(self, mask: Any) -> np.ndarray:
        """options["reset_mask"] checked as Gymnasium's vector environments check it: a NumPy bool
        array of shape (num_envs,) with at least one True."""
        if not isinstance(mask, np.ndarray):
            raise TypeError(f"options['reset_mask'] must be a NumPy array; got {type(mask).__name__}")
        if mask.shape != (self.num_envs,):
            raise ValueError(f"options['reset_mask'] must have shape ({self.num_envs},); got {mask.shape}")
        if mask.dtype != np.bool_:
            raise TypeError(f"options['reset_mask'] must have dtype bool; got {mask.dtype}")
        if not mask.any():
            raise ValueError("options['reset_mask'] has no True value; expected at least one environment to reset")
        return mask.copy()

    def reset(self, *, seed: Union[None, int, Sequence[Optional[int]]] = None,
              options: Optional[dict] = None) -> Tuple[np.ndarray, dict]:
        """Resets every environment, or those where options["reset_mask"] is True; seed is None, an
        int (environment i gets seed + i) or a list of one int-or-None per environment (only the
        reset ones use theirs). Returns (observations of all environments, infos = {}); `options`
        is not modified."""
        options = {} if options is None else dict(options)
        mask = options.pop("reset_mask", None)
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)}; the only option is 'reset_mask'")
        targets = np.ones(self.num_envs, dtype=bool) if mask is None else self._reset_mask(mask)
        seeds = self._seed_list(seed)
        # the first reset of an environment without a seed draws one from entropy, as Gymnasium does
        for i in np.flatnonzero(targets & self._unseeded):
            if i < len(seeds) and seeds[i] is None:
                seeds[i] = secrets.randbits(64)
        self._raw.reset(seeds, None if mask is None else targets.tolist())
        self._unseeded[targets] = False
        self._ready = not self._unseeded.any()
        self._ended[targets] = False
        return self._out(self._views["observations"], observation=True), {}

    def step(self, actions: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Steps every environment with its integer action (shape (num_envs,)); returns
        (observations, rewards, terminations, truncations, infos). Raises ResetNeeded before every
        environment has been reset, and in disabled mode when an ended one was not reset."""
        if not self._ready:
            raise ResetNeeded(f"{self.id}: environments {np.flatnonzero(self._unseeded).tolist()} were never "
                              "reset; call reset() before step()")
        if self._disabled and self._ended.any():
            raise ResetNeeded(f"{self.id}: environments {np.flatnonzero(self._ended).tolist()} ended and autoreset "
                              "is disabled; reset them with reset(options={'reset_mask': mask}) before step()")
        v = self._views
        if self.copy:  # one call steps and returns new arrays (no per-array copy in Python)
            obs, rewards, terminations, truncations = self._raw.step_arrays(actions, self._dtype is np.float32)
        else:
            self._raw.step(actions)
            obs, rewards, terminations, truncations = (self._out(v["observations"], observation=True), v["rewards"],
                                                       v["terminated"], v["truncated"])
        infos = {}
        if self._mode == "same_step":
            ended = v["ended"]
            if ended.any():
                final = np.full(self.num_envs, None, dtype=object)
                for i in np.flatnonzero(ended):
                    final[i] = v["final_observations"][i].astype(self._dtype)
                infos = {"final_obs": final, "_final_obs": ended.copy(),
                         "final_info": {}, "_final_info": ended.copy()}
        elif self._disabled:
            np.logical_or(terminations, truncations, out=self._ended)
        return obs, rewards, terminations, truncations, infos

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

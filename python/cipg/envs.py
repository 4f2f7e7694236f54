"""cipg's environments with the Gymnasium API (reset, step, spaces, render, close).

With Gymnasium importable, Env is a gymnasium.Env subclass with gymnasium.spaces; without it the
same class has the same methods and attributes over cipg.spaces. Seeding, terminated/truncated and
info follow Gymnasium's documentation:
  - reset(seed=s) reseeds the environment's RNG with s; reset() continues its stream; the very
    first reset without a seed seeds from the operating system's entropy, as Gymnasium does.
  - terminated: a terminal state was reached (bootstrap with discount 0); truncated: the step
    limit max_episode_steps was hit in a non-terminal state; never both.
  - step's info holds "applied_input" (the force, thrust or move applied, noise included);
    reset's info is empty.
An Env can be pickled and deep-copied: the copy continues from the same state, step counter and
RNG stream (docs/python.md says what an engine's copy does not carry).
"""

import dataclasses
import secrets
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from cipg import _core
from cipg._gymnasium import gymnasium
from cipg.names import default_observation_dtype, gym_id, registration
from cipg.spaces import Box, Discrete

#: The step limit given to the C++ environment when its own limit is lifted (time_limit=False):
#: the largest max_episode_steps cipg's environments accept, an episode of 10^8 steps.
UNLIMITED_STEPS = 100_000_000
_DTYPES = {"float32": np.float32, "float64": np.float64}

if gymnasium is not None:

    class ResetNeeded(gymnasium.error.ResetNeeded, RuntimeError):
        """step() was called before reset() or after the episode ended (Gymnasium's ResetNeeded)."""

else:

    class ResetNeeded(RuntimeError):
        """step() was called before reset() or after the episode ended."""


@dataclasses.dataclass
class EnvSpec:
    """The spec of an environment made without Gymnasium (Gymnasium's EnvSpec fields that apply)."""

    id: str
    entry_point: str = "cipg.envs:Env"
    reward_threshold: Optional[float] = None
    max_episode_steps: Optional[int] = None
    kwargs: dict = dataclasses.field(default_factory=dict)
    vector_entry_point: str = "cipg.vector:VectorEnv"


def observation_dtype_of(env_id: str, dtype: Any) -> type:
    """The NumPy float type of observations: `dtype` ("float32", "float64", np.float32, np.float64)
    or, for None, the task's default (names.default_observation_dtype)."""
    if dtype is None:
        dtype = default_observation_dtype(env_id)
    name = np.dtype(dtype).name if not isinstance(dtype, str) else dtype
    if name not in _DTYPES:
        raise ValueError(f"observation_dtype {dtype!r} is not supported; expected 'float32' or 'float64'")
    return _DTYPES[name]


def split_step_limit(env_id: str, backend: str, params: Dict[str, Any],
                     time_limit: bool) -> Tuple[Dict[str, Any], Optional[int]]:
    """(the parameters the C++ environment is built with, the step limit Python truncates at).

    The C++ environment's own limit is lifted to UNLIMITED_STEPS and the Python layer counts the
    steps, so that a copy can carry its step counter; the limit is the max_episode_steps parameter
    as given or by default (validated by the environment's own parameter rules), or None with
    time_limit=False (a max_episode_steps given as well is refused: it would be ignored).
    """
    resolved = dict(_core.environment_resolve(env_id, backend, params))
    if "max_episode_steps" not in resolved:
        return params, None  # an environment without a step limit (a user's plug-in)
    if not time_limit and "max_episode_steps" in params:
        raise ValueError("time_limit=False lifts the environment's own step limit; max_episode_steps cannot be "
                         "given with it (gymnasium.make(..., max_episode_steps=n) sets Gymnasium's TimeLimit)")
    limit = int(resolved["max_episode_steps"]) if time_limit else None
    return dict(params, max_episode_steps=UNLIMITED_STEPS), limit


_Base = gymnasium.Env if gymnasium is not None else object


class Env(_Base):
    """One cipg environment (environment id, backend) with the Gymnasium API.

    observation_dtype: "float32" or "float64"; None takes the task's default (float32 for the tasks
    whose analytic model is a Gymnasium environment, float64 for the paper's). time_limit=False
    lifts the environment's own step limit (gymnasium.make does so and lets Gymnasium's TimeLimit
    truncate). Other keyword parameters are the environment's own (`cipg envs` lists them with
    units and defaults; cipg.environment_params(id, backend) returns them).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, env_id: str, backend: str = "analytic", render_mode: Optional[str] = None,
                 noise: bool = True, width: int = 600, height: int = 400, observation_dtype: Any = None,
                 time_limit: bool = True, **params: Any):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r} is not supported; expected None or 'rgb_array'")
        self._dtype = observation_dtype_of(env_id, observation_dtype)
        raw_params, self._limit = split_step_limit(env_id, backend, params, bool(time_limit))
        self._made_with = (env_id, backend, raw_params, bool(noise))
        self._raw = _core.RawEnvironment(*self._made_with)
        info = self._raw.spec
        info["max_episode_steps"] = self._limit
        self.cipg_spec = info
        self.render_mode = render_mode
        self._size = (int(width), int(height))
        task = registration(env_id)
        self.metadata = dict(Env.metadata, render_fps=task["render_fps"])
        obs = info["observation"]
        self.observation_space = Box(low=obs["low"].astype(self._dtype), high=obs["high"].astype(self._dtype),
                                     shape=obs["low"].shape, dtype=self._dtype)
        self.action_space = Discrete(len(info["action_names"]))
        kwargs = {"env_id": env_id, "backend": backend, "noise": bool(noise),
                  "observation_dtype": np.dtype(self._dtype).name, **params}
        if not time_limit:
            kwargs["time_limit"] = False
        fields = dict(id=gym_id(env_id, backend), entry_point="cipg.envs:Env", kwargs=kwargs,
                      reward_threshold=task["reward_threshold"], max_episode_steps=self.max_episode_steps,
                      vector_entry_point="cipg.vector:VectorEnv")
        self.spec = (gymnasium.envs.registration.EnvSpec(**fields) if gymnasium is not None else EnvSpec(**fields))
        self._episode_over = True
        self._seeded = False
        self._elapsed = 0

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        """The observation in this environment's dtype (a new array each call)."""
        return obs if self._dtype is np.float64 else obs.astype(self._dtype)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None) -> Tuple[np.ndarray, dict]:
        """Starts an episode: reseeds with `seed` (an int in [0, 2^64)) or continues the RNG stream.

        options may hold "state": a full start state to place the system in after the reset.
        Returns (observation, info).
        """
        obs = self._raw.reset(secrets.randbits(64) if seed is None and not self._seeded else seed)
        if gymnasium is not None:
            super().reset(seed=seed)  # Gymnasium's own np_random, after cipg has checked the seed
        self._seeded = True
        options = {} if options is None else dict(options)
        state = options.pop("state", None)
        if options:
            raise ValueError(f"reset: unknown options {sorted(options)}; the only option is 'state'")
        if state is not None:
            self._raw.set_state(state)
            obs = self._raw.observe()
        self._episode_over = False
        self._elapsed = 0
        return self._observation(obs), {}

    def step(self, action: Union[int, np.integer, np.ndarray]) -> Tuple[np.ndarray, float, bool, bool, dict]:
        """Applies an integer action (a Python or NumPy integer, or a 0-d integer array); returns
        (observation, reward, terminated, truncated, info)."""
        if self._episode_over:
            raise ResetNeeded(f"{self.spec.id}: call reset() before step() (and after an episode ends)")
        if isinstance(action, np.ndarray) and action.ndim == 0:
            action = action[()]  # the NumPy scalar: an integer dtype passes, a float one is refused as before
        obs, reward, terminated, truncated, applied = self._raw.step(action)
        self._elapsed += 1
        # the environment's rule (envs/environment.h): truncated at the limit unless terminated
        truncated = truncated or (not terminated and self._limit is not None and self._elapsed >= self._limit)
        self._episode_over = terminated or truncated
        return self._observation(obs), float(reward), bool(terminated), bool(truncated), {"applied_input": applied}

    def render(self) -> Optional[np.ndarray]:
        """With render_mode "rgb_array": the current state as a height x width x 3 uint8 array; else None."""
        if self.render_mode != "rgb_array":
            return None
        return self._raw.render(*self._size)

    def close(self) -> None:
        """Releases nothing that the garbage collector would not; kept for the Gymnasium API."""

    def set_state(self, state: np.ndarray) -> None:
        """Places the system in a full state (cipg_spec["state"] lists its components); an episode
        continues from there with the step counter restarted."""
        self._raw.set_state(state)
        self._episode_over = False
        self._elapsed = 0

    def get_state(self) -> np.ndarray:
        """The full state (float64 array)."""
        return self._raw.get_state()

    def sample_state(self, rng: Union[int, "_core.Rng"]) -> np.ndarray:
        """A state from the task's training distribution, drawn with `rng` (a cipg.Rng or an int seed)."""
        if not isinstance(rng, _core.Rng):
            rng = _core.Rng(rng)
        return self._raw.sample_state(rng)

    @property
    def elapsed_steps(self) -> int:
        """Steps since the last reset or set_state."""
        return self._elapsed

    @property
    def max_episode_steps(self) -> Optional[int]:
        """The step limit at which the environment truncates an episode itself (None with time_limit=False)."""
        return self._limit

    @property
    def observation_dtype(self) -> type:
        """np.float32 or np.float64."""
        return self._dtype

    @property
    def action_names(self) -> list:
        """The name of each action."""
        return list(self.cipg_spec["action_names"])

    def __getstate__(self) -> dict:
        """Everything but the C++ object (the step counter among it), plus what rebuilds that: its
        state and RNG stream."""
        saved = {k: v for k, v in self.__dict__.items() if k != "_raw"}
        saved["_raw_saved"] = (self._raw.get_state(), self._raw.rng_state())
        return saved

    def __setstate__(self, saved: dict) -> None:
        """Rebuilds the C++ environment and places it in the saved state and RNG stream."""
        saved = dict(saved)
        state, rng = saved.pop("_raw_saved")
        self.__dict__.update(saved)
        self._raw = _core.RawEnvironment(*self._made_with)
        try:
            self._raw.set_state(state)
        except ValueError:
            # only an ended episode's last state can lie outside the state box (e.g. past the
            # failure angle); such an episode needs a reset first, which draws a new state anyway
            if not self._episode_over:
                raise
        self._raw.set_rng_state(rng)

    if gymnasium is None:

        @property
        def unwrapped(self) -> "Env":
            """The environment itself (no wrappers without Gymnasium)."""
            return self

        def __enter__(self) -> "Env":
            return self

        def __exit__(self, *args: Any) -> bool:
            self.close()
            return False


def make(env_id: str, backend: str = "analytic", **kwargs: Any) -> Env:
    """The environment (env_id, backend) with the Gymnasium API; kwargs are render_mode, noise,
    width, height (of rendered frames), observation_dtype, time_limit and the environment's own
    parameters."""
    return Env(env_id, backend=backend, **kwargs)

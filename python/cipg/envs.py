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
"""

import dataclasses
import secrets

import numpy as np

from cipg import _core
from cipg._gymnasium import gymnasium
from cipg.names import gym_id
from cipg.spaces import Box, Discrete

RENDER_FPS = 30  # the frame rate `cipg render` writes videos at by default


class ResetNeeded(RuntimeError):
    """step() was called before reset() or after the episode ended."""


@dataclasses.dataclass
class EnvSpec:
    """The spec of an environment made without Gymnasium (Gymnasium's EnvSpec fields that apply)."""

    id: str
    entry_point: str = "cipg.envs:Env"
    max_episode_steps: int = None
    kwargs: dict = dataclasses.field(default_factory=dict)


_Base = gymnasium.Env if gymnasium is not None else object


class Env(_Base):
    """One cipg environment (environment id, backend) with the Gymnasium API.

    Keyword parameters other than the ones below are the environment's own (`cipg envs` lists
    them with units and defaults; cipg.environment_params(id, backend) returns them).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": RENDER_FPS}

    def __init__(self, env_id, backend="analytic", render_mode=None, noise=True, width=600, height=400, **params):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r} is not supported; expected None or 'rgb_array'")
        self._raw = _core.RawEnvironment(env_id, backend, params, bool(noise))
        info = self._raw.spec
        self.cipg_spec = info
        self.render_mode = render_mode
        self._size = (int(width), int(height))
        obs = info["observation"]
        self.observation_space = Box(low=obs["low"], high=obs["high"], shape=obs["low"].shape, dtype=np.float64)
        self.action_space = Discrete(len(info["action_names"]))
        kwargs = {"env_id": env_id, "backend": backend, "noise": bool(noise), **params}
        if gymnasium is not None:
            self.spec = gymnasium.envs.registration.EnvSpec(
                id=gym_id(env_id, backend), entry_point="cipg.envs:Env", kwargs=kwargs)
        else:
            self.spec = EnvSpec(id=gym_id(env_id, backend), kwargs=kwargs)
        self._episode_over = True
        self._seeded = False

    def reset(self, *, seed=None, options=None):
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
        return obs, {}

    def step(self, action):
        """Applies an integer action; returns (observation, reward, terminated, truncated, info)."""
        if self._episode_over:
            raise ResetNeeded(f"{self.spec.id}: call reset() before step() (and after an episode ends)")
        obs, reward, terminated, truncated, applied = self._raw.step(action)
        self._episode_over = terminated or truncated
        return obs, float(reward), bool(terminated), bool(truncated), {"applied_input": applied}

    def render(self):
        """With render_mode "rgb_array": the current state as a height x width x 3 uint8 array; else None."""
        if self.render_mode != "rgb_array":
            return None
        return self._raw.render(*self._size)

    def close(self):
        """Releases nothing that the garbage collector would not; kept for the Gymnasium API."""

    def set_state(self, state):
        """Places the system in a full state (cipg_spec["state"] lists its components); an episode
        continues from there with the step counter restarted."""
        self._raw.set_state(state)
        self._episode_over = False

    def get_state(self):
        """The full state (float64 array)."""
        return self._raw.get_state()

    def sample_state(self, rng):
        """A state from the task's training distribution, drawn with `rng` (a cipg.Rng or an int seed)."""
        if not isinstance(rng, _core.Rng):
            rng = _core.Rng(rng)
        return self._raw.sample_state(rng)

    @property
    def elapsed_steps(self):
        """Steps since the last reset or set_state."""
        return self._raw.elapsed_steps

    @property
    def max_episode_steps(self):
        """The step limit at which an episode is truncated."""
        return self.cipg_spec["max_episode_steps"]

    @property
    def action_names(self):
        """The name of each action."""
        return list(self.cipg_spec["action_names"])

    if gymnasium is None:

        @property
        def unwrapped(self):
            """The environment itself (no wrappers without Gymnasium)."""
            return self

        def __enter__(self):
            return self

        def __exit__(self, *args):
            self.close()
            return False


def make(env_id, backend="analytic", **kwargs):
    """The environment (env_id, backend) with the Gymnasium API; kwargs are render_mode, noise,
    width, height (of rendered frames) and the environment's own parameters."""
    return Env(env_id, backend=backend, **kwargs)

"""Registers every (environment, backend) pair with Gymnasium, if it is importable, so that
gymnasium.make("cipg/CartPole-v1"), gymnasium.make("cipg/PaperMountainCarBox2d-v0") and
gymnasium.make_vec(id, n, vectorization_mode="vector_entry_point") work (ids: cipg/names.py).

Each id is registered with the pair's real step limit as max_episode_steps, so gymnasium.make adds
Gymnasium's TimeLimit as for Gymnasium's own environments, and the environment it makes has its own
limit lifted (make_for_gymnasium): gymnasium.make(id, max_episode_steps=n) then truncates at n,
whatever the environment's default. The task table's reward threshold goes into reward_threshold;
vector_entry_point is cipg.VectorEnv, which make_vec gives max_episode_steps as its step limit.
"""

from typing import Any, List

from cipg import _core
from cipg._gymnasium import gymnasium
from cipg.envs import Env
from cipg.names import gym_ids, registration


def make_for_gymnasium(env_id: str, backend: str = "analytic", **kwargs: Any) -> Env:
    """gymnasium.make's constructor of the registered ids: cipg.Env with time_limit=False, so that
    Gymnasium's TimeLimit alone decides where an episode is truncated."""
    return Env(env_id, backend, time_limit=False, **kwargs)


make_for_gymnasium.metadata = Env.metadata  # what gymnasium.make reads for the render modes


def default_max_episode_steps(env_id: str, backend: str):
    """The default of the pair's max_episode_steps parameter, or None if it has none."""
    for p in _core.environment_params(env_id, backend):
        if p["name"] == "max_episode_steps":
            return int(p["default"])
    return None


def register_with_gymnasium() -> List[str]:
    """Registers the ids once (again: nothing happens); returns them, or [] without Gymnasium."""
    if gymnasium is None:
        return []
    registered = []
    for (env_id, backend), name in gym_ids().items():
        if name not in gymnasium.registry:
            gymnasium.register(id=name, entry_point="cipg.registration:make_for_gymnasium",
                               vector_entry_point="cipg.vector:VectorEnv",
                               kwargs={"env_id": env_id, "backend": backend},
                               max_episode_steps=default_max_episode_steps(env_id, backend),
                               reward_threshold=registration(env_id)["reward_threshold"])
        registered.append(name)
    return registered

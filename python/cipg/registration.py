"""Registers every (environment, backend) pair with Gymnasium, if it is importable, so that
gymnasium.make("cipg/MountainCar-v0") and gymnasium.make("cipg/MountainCarBox2d-v0") work.

The environments truncate at their own step limit, so no TimeLimit wrapper is asked for
(max_episode_steps=None); gymnasium.make(..., backend=..., <parameter>=...) passes keywords on.
"""

from cipg._gymnasium import gymnasium
from cipg.names import gym_ids


def register_with_gymnasium():
    """Registers the ids once (again: nothing happens); returns them, or [] without Gymnasium."""
    if gymnasium is None:
        return []
    registered = []
    for (env_id, backend), name in gym_ids().items():
        if name not in gymnasium.registry:
            gymnasium.register(id=name, entry_point="cipg.envs:Env", kwargs={"env_id": env_id, "backend": backend},
                               max_episode_steps=None)
        registered.append(name)
    return registered

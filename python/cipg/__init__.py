"""cipg from Python: the suite's environments (analytic models, Bullet, Box2D) with the Gymnasium
API, a batched vector environment stepped in C++, and the critics and feature maps on NumPy
arrays. docs/python.md describes it.

    import cipg
    env = cipg.make("mountain_car", backend="box2d")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(2)
"""

from cipg import critics, features
from cipg.benchmark import benchmark
from cipg._core import __version__, Rng, environment_backends, environment_ids, environment_params, environment_summary
from cipg._gymnasium import gymnasium
from cipg.envs import Env, EnvSpec, ResetNeeded, make
from cipg.names import gym_id, gym_ids
from cipg.registration import register_with_gymnasium
from cipg.vector import VectorEnv

#: True when the environments are gymnasium.Env subclasses (Gymnasium importable).
HAS_GYMNASIUM = gymnasium is not None

register_with_gymnasium()

__all__ = [
    "Env", "EnvSpec", "HAS_GYMNASIUM", "ResetNeeded", "Rng", "VectorEnv", "benchmark", "critics", "environment_backends",
    "environment_ids", "environment_params", "environment_summary", "features", "gym_id", "gym_ids", "make",
    "register_with_gymnasium",
]

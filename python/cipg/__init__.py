"""cipg from Python: the suite's environments (analytic models, Bullet, Box2D) with the Gymnasium
API, a batched vector environment stepped in C++, and the critics and feature maps on NumPy
arrays. docs/python.md describes it.

    import cipg
    env = cipg.make("mountain_car", backend="box2d")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(2)
"""

import sys

from cipg import _build_info as BUILD_INFO


def _explain_import_failure(error):
    """An ImportError that names the interpreter the extension module was built for."""
    return ImportError(
        f"cipg's extension module cannot be loaded by this interpreter ({sys.executable}, Python "
        f"{sys.version.split()[0]}): {error}. It was built for {BUILD_INFO.INTERPRETER} (Python "
        f"{BUILD_INFO.PYTHON_VERSION}, NumPy {BUILD_INFO.NUMPY_VERSION}); run that interpreter, or rebuild for this "
        f"one (cmake -DPython3_EXECUTABLE={sys.executable}, or pip install . with it; docs/python.md)")


try:
    import numpy  # noqa: F401  (the module needs it; say so before the module fails less clearly)
    from cipg import _core
except ImportError as error:
    raise _explain_import_failure(error) from error

from cipg import critics, features  # noqa: E402
from cipg.benchmark import benchmark  # noqa: E402
from cipg._core import (  # noqa: E402
    Rng, __version__, environment_backends, environment_ids, environment_params, environment_summary)
from cipg._gymnasium import gymnasium  # noqa: E402
from cipg.envs import Env, EnvSpec, ResetNeeded, make  # noqa: E402
from cipg.names import gym_id, gym_ids  # noqa: E402
from cipg.registration import register_with_gymnasium  # noqa: E402
from cipg.vector import VectorEnv  # noqa: E402

#: True when the environments are gymnasium.Env subclasses (Gymnasium importable).
HAS_GYMNASIUM = gymnasium is not None

register_with_gymnasium()

__all__ = [
    "BUILD_INFO", "Env", "EnvSpec", "HAS_GYMNASIUM", "ResetNeeded", "Rng", "VectorEnv", "benchmark", "critics",
    "environment_backends", "environment_ids", "environment_params", "environment_summary", "features", "gym_id",
    "gym_ids", "make", "register_with_gymnasium",
]

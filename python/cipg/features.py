"""Feature maps phi(observation) of algorithms/features.h, for one observation or a batch (rows)."""

from cipg import _core
from cipg._core import FeatureMap


def rbf(axis_centers, scale, sigma, constant=True, components=None):
    """Gaussian RBFs on the tensor grid of per-axis centres (last axis fastest):
    phi = [1, exp(-|z - c_k|^2 / (2 sigma^2)) ...], z_i = obs[components[i]] / scale[i]."""
    return _core.rbf_features([list(map(float, c)) for c in axis_centers], scale, float(sigma), bool(constant),
                              [] if components is None else list(components))


def for_env(env):
    """The default feature map of the task of `env` (a cipg.Env, possibly wrapped by Gymnasium)."""
    return _core.task_features(env.unwrapped._raw)


__all__ = ["FeatureMap", "rbf", "for_env"]

"""Gymnasium-style names of cipg's (environment, backend) pairs: "cipg/MountainCar-v0" for the
analytic model, "cipg/MountainCarBox2d-v0" for another backend; derived from the registry, never listed."""

from cipg import _core

NAMESPACE = "cipg"
VERSION = 0


def _camel(text):
    return "".join(part[:1].upper() + part[1:] for part in text.split("_"))


def gym_id(env_id, backend="analytic"):
    """The Gymnasium id of (env_id, backend), e.g. ("mountain_car", "box2d") -> "cipg/MountainCarBox2d-v0"."""
    suffix = "" if backend == "analytic" else _camel(backend)
    return f"{NAMESPACE}/{_camel(env_id)}{suffix}-v{VERSION}"


def pairs():
    """Every registered (environment id, backend) pair, in the registry's order."""
    return [(env_id, backend) for env_id in _core.environment_ids() for backend in _core.environment_backends(env_id)]


def gym_ids():
    """The Gymnasium id of every pair, by pair: {(env_id, backend): gym_id}."""
    return {pair: gym_id(*pair) for pair in pairs()}

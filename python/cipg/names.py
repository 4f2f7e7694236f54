"""The Gymnasium ids of cipg's (environment, backend) pairs, derived from the task table
(tasks/task_table.cc, GymnasiumRegistration), never listed here:

  - a task whose analytic model IS a Gymnasium environment carries Gymnasium's name:
    ("cartpole", "analytic") -> "cipg/CartPole-v1"; its other backends insert the backend's name:
    ("cartpole", "bullet") -> "cipg/CartPoleBullet-v1";
  - the paper's tasks carry names Gymnasium does not use: ("mountain_car", "box2d") ->
    "cipg/PaperMountainCarBox2d-v0";
  - a task without a registration (a user's plug-in) gets its id in CamelCase: "cipg/MyTask-v0".
"""

from typing import Dict, List, Optional, Tuple

from cipg import _core

NAMESPACE = "cipg"


def _camel(text: str) -> str:
    """"mountain_car" -> "MountainCar"."""
    return "".join(part[:1].upper() + part[1:] for part in text.split("_"))


def registration(env_id: str) -> dict:
    """The task table's registration data of `env_id` (name, exact, reward_threshold, render_fps,
    paper, title), with the defaults of GymnasiumRegistration for an id without a task."""
    found = _core.task_registration(env_id)
    if found is None:
        found = {"name": "", "exact": False, "reward_threshold": None, "render_fps": 30, "paper": False, "title": ""}
    if not found["name"]:
        found = dict(found, name=f"{_camel(env_id)}-v0")
    return found


def gym_id(env_id: str, backend: str = "analytic") -> str:
    """The Gymnasium id of (env_id, backend), e.g. ("cartpole", "bullet") -> "cipg/CartPoleBullet-v1"."""
    name, _, version = registration(env_id)["name"].rpartition("-v")
    suffix = "" if backend == "analytic" else _camel(backend)
    return f"{NAMESPACE}/{name}{suffix}-v{version}"


def is_gymnasium_environment(env_id: str, backend: str = "analytic") -> bool:
    """True if (env_id, backend) is exactly the Gymnasium environment of the same name (an analytic
    model whose task says so); then gymnasium.make("cipg/X") behaves as gymnasium.make("X")."""
    return backend == "analytic" and bool(registration(env_id)["exact"])


def default_observation_dtype(env_id: str) -> str:
    """"float32" for the tasks whose analytic model is a Gymnasium environment (as Gymnasium's
    classic control observations are), "float64" for the others."""
    return "float32" if registration(env_id)["exact"] else "float64"


def pairs() -> List[Tuple[str, str]]:
    """Every registered (environment id, backend) pair, in the registry's order."""
    return [(env_id, backend) for env_id in _core.environment_ids() for backend in _core.environment_backends(env_id)]


def gym_ids() -> Dict[Tuple[str, str], str]:
    """The Gymnasium id of every pair, by pair: {(env_id, backend): gym_id}."""
    return {pair: gym_id(*pair) for pair in pairs()}


def pair_of(gymnasium_id: str) -> Optional[Tuple[str, str]]:
    """The (environment id, backend) pair registered as `gymnasium_id`, or None."""
    return {name: pair for pair, name in gym_ids().items()}.get(gymnasium_id)

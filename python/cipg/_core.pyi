"""Type stubs of cipg._core, the extension module (python/src/): what the pure-Python package wraps."""

from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Seed = Union[int, np.integer]
_Array = npt.ArrayLike

class Rng:
    """cipg's seeded PCG64 generator (core/rng.h), for sample_state."""

    def __init__(self, seed: _Seed) -> None: ...
    def uniform(self) -> float:
        """Next uniform double in [0, 1)."""

def environment_ids() -> list[str]:
    """Registered environment ids."""

def environment_backends(id: str) -> list[str]:
    """Registered backends of environment `id`."""

def environment_params(id: str, backend: str = "analytic") -> list[dict[str, str]]:
    """Parameters of (id, backend): name, default, unit, valid values, meaning."""

def environment_resolve(id: str, backend: str = "analytic",
                        params: dict[str, Union[bool, int, float, str]] = ...) -> list[tuple[str, str]]:
    """Every parameter of (id, backend) as (name, value text) after applying `params` over the defaults."""

def environment_summary(id: str, backend: str = "analytic") -> str:
    """One line describing (id, backend)."""

def task_registration(id: str) -> Optional[dict[str, Any]]:
    """The task table's Gymnasium registration of environment `id`, or None when no task is registered for it."""

class RawEnvironment:
    """One cipg environment (envs/environment.h) without the Gymnasium layer."""

    def __init__(self, id: str, backend: str = "analytic", params: dict[str, Union[bool, int, float, str]] = ...,
                 noise: bool = True) -> None: ...
    @property
    def spec(self) -> dict[str, Any]:
        """The environment's static description as a dict."""
    def reset(self, seed: Optional[_Seed] = None) -> npt.NDArray[np.float64]:
        """Reseeds (if `seed` is given) or continues the RNG stream, draws a start state, returns the observation."""
    def step(self, action: Union[int, np.integer]) -> tuple[npt.NDArray[np.float64], float, bool, bool, float]:
        """Applies an action; returns (observation, reward, terminated, truncated, applied_input)."""
    def set_state(self, state: _Array) -> None:
        """Places the system in a full state."""
    def get_state(self) -> npt.NDArray[np.float64]:
        """The full state."""
    def observe(self) -> npt.NDArray[np.float64]:
        """The observation of the current state."""
    def sample_state(self, rng: Rng) -> npt.NDArray[np.float64]:
        """A state from the training distribution drawn with `rng`."""
    @property
    def elapsed_steps(self) -> int:
        """Steps since the last reset or set_state."""
    def rng_state(self) -> bytes:
        """The environment RNG's whole state as bytes (to save and continue its stream)."""
    def set_rng_state(self, state: bytes) -> None:
        """Continues the RNG stream from a state returned by rng_state()."""
    def render(self, width: int = 600, height: int = 400) -> npt.NDArray[np.uint8]:
        """The current state drawn off-screen (OSMesa) as a height x width x 3 uint8 array."""

class RawVectorEnv:
    """N environments stepped in C++ with the GIL released (no Gymnasium layer)."""

    def __init__(self, id: str, num_envs: int, backend: str = "analytic",
                 params: dict[str, Union[bool, int, float, str]] = ..., noise: bool = True, num_threads: int = 1,
                 autoreset_mode: str = "next_step", registered_batch: bool = True) -> None: ...
    @property
    def num_envs(self) -> int:
        """Number of environments N."""
    @property
    def num_threads(self) -> int:
        """Threads that step them."""
    @property
    def autoreset_mode(self) -> str:
        """'next_step' or 'same_step'."""
    @property
    def kind(self) -> str:
        """How the lanes are computed: 'simd' (the problem's SIMD kernel), 'engine' (an engine's shared worlds) or 'scalar'."""
    @property
    def id(self) -> str:
        """The environment id."""
    def reset(self, seeds: Optional[Sequence[Optional[_Seed]]] = None,
              mask: Optional[Sequence[bool]] = None) -> None:
        """Resets the environments flagged by mask (None: every one); seeds is None (continue every stream) or one int-or-None per environment."""
    def step(self, actions: _Array) -> None:
        """Steps every environment (one integer action each) and applies the autoreset rule."""
    def views(self) -> dict[str, np.ndarray]:
        """Read-only NumPy views of the output buffers, overwritten in place by every reset() and step()."""
    def get_state(self, index: int) -> npt.NDArray[np.float64]:
        """The full state of environment `index`."""

class Critic:
    """A linear critic V(s) = theta^T phi(s) (algorithms/critic.h)."""

    def __init__(self, kind: str, n: int, gamma: float, xi: float = ..., min_denominator: float = ...,
                 frrc_weight: str = "", td_alpha0: float = ..., td_alpha_c: float = ...) -> None: ...
    def update(self, phi: _Array, reward: float, phi_next: _Array, discount: float = 1.0) -> bool:
        """One transition; bootstraps with gamma * discount. False on a numerical fault."""
    def update_batch(self, phi: _Array, rewards: _Array, phi_next: _Array, discounts: _Array) -> int:
        """k transitions in order (rows); returns how many were applied before any fault."""
    def value(self, phi: _Array) -> float:
        """V(phi) = theta^T phi."""
    def reset(self) -> None:
        """Back to theta = 0, P = I / xi, no fault."""
    @property
    def theta(self) -> npt.NDArray[np.float64]:
        """Value weights theta (n), a copy."""
    @property
    def weights(self) -> npt.NDArray[np.float64]:
        """Every learned parameter: [theta; w] (2n) for RC, RRC, FRRC; theta otherwise."""
    @property
    def inverse(self) -> npt.NDArray[np.float64]:
        """P, the inverse of the state matrix (n x n or 2n x 2n)."""
    @property
    def n(self) -> int:
        """Feature dimension."""
    @property
    def gamma(self) -> float:
        """Discount factor."""
    @property
    def name(self) -> str:
        """Kind."""
    @property
    def samples(self) -> int:
        """Samples consumed since the last reset."""
    @property
    def fault(self) -> Optional[dict[str, Any]]:
        """None, or the recorded numerical fault as a dict."""

class FeatureMap:
    """A map phi from observations to feature vectors (algorithms/features.h)."""

    def __call__(self, observation: _Array) -> npt.NDArray[np.float64]:
        """phi of one observation (d,) -> (n,), or row by row of a batch (k, d) -> (k, n)."""
    @property
    def dim(self) -> int:
        """Number of features n."""
    @property
    def obs_dim(self) -> int:
        """Observation components the map reads."""
    @property
    def centers(self) -> Optional[list[list[float]]]:
        """RBF centres (K x axes) in scaled coordinates, in feature order."""
    @property
    def sigma(self) -> Optional[float]:
        """RBF width in scaled coordinates."""

def rbf_features(axis_centers: Sequence[Sequence[float]], scale: _Array, sigma: float, constant: bool = True,
                 components: Sequence[int] = ...) -> FeatureMap:
    """Gaussian RBFs on the tensor grid of per-axis centres over z_i = obs[components[i]] / scale[i]."""

def task_features(env: RawEnvironment) -> FeatureMap:
    """The default feature map of the environment's task (tasks/, docs/tasks.md)."""

class Sampler:
    """The protocol's training samples of one iteration (cipg.benchmark)."""

    @property
    def remaining(self) -> int:
        """Samples left in this iteration."""
    @property
    def used(self) -> int:
        """Samples taken in this iteration."""
    def draw(self) -> npt.NDArray[np.float64]:
        """A training state drawn i.i.d. (the paper's samples); its observation."""
    def reset(self) -> npt.NDArray[np.float64]:
        """A start state of an episode; its observation."""
    def step(self, action: int) -> tuple[float, npt.NDArray[np.float64], bool, bool]:
        """One sample from the current state: (reward, next observation, terminated, truncated)."""
    @property
    def rng(self) -> Rng:
        """The run's training generator (cipg.Rng), seeded from the run's seed."""

def run_agent(task: str, backend: str, name: str, factory: Any, params: dict[str, float], overrides: dict[str, Any],
              out: str, resume: bool, threads: int, progress: bool, figures: bool) -> dict[str, Any]:
    """Runs a Python agent through a task's protocol into a result folder (see cipg.benchmark)."""

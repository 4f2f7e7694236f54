"""The two spaces cipg needs, with the fields of Gymnasium's Box and Discrete.

When Gymnasium is importable these names are Gymnasium's own classes (gymnasium.spaces.Box,
Discrete, MultiDiscrete); otherwise they are the small stand-ins below, which carry the same
attributes (low, high, shape, dtype; n, start; nvec) and methods (sample, contains, seed).
"""

import numpy as np

from cipg._gymnasium import gymnasium


class _Space:
    """Common part of the stand-in spaces: a shape, a dtype and a seeded NumPy generator."""

    def __init__(self, shape, dtype, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        """Reseeds the generator used by sample(); returns [seed]."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    @property
    def np_random(self):
        """The generator behind sample()."""
        return self._np_random

    def __contains__(self, x):
        return self.contains(x)


class Box(_Space):
    """A box of real vectors low <= x <= high (bounds may be infinite)."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        low = np.asarray(low, dtype=dtype)
        high = np.asarray(high, dtype=dtype)
        shape = low.shape if shape is None else tuple(shape)
        super().__init__(shape, dtype, seed)
        self.low = np.broadcast_to(low, shape).copy()
        self.high = np.broadcast_to(high, shape).copy()

    def contains(self, x):
        """True if x has this shape, a float dtype and lies inside the bounds."""
        if not isinstance(x, np.ndarray):
            x = np.asarray(x)
        return bool(
            x.shape == self.shape
            and np.issubdtype(x.dtype, np.floating)
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def sample(self):
        """A point of the box: uniform where both bounds are finite, else Gaussian or exponential tails."""
        lo, hi = self.low, self.high
        out = np.empty(self.shape, dtype=self.dtype)
        both = np.isfinite(lo) & np.isfinite(hi)
        low_only = np.isfinite(lo) & ~np.isfinite(hi)
        high_only = ~np.isfinite(lo) & np.isfinite(hi)
        neither = ~np.isfinite(lo) & ~np.isfinite(hi)
        out[both] = self._np_random.uniform(lo[both], hi[both])
        out[low_only] = lo[low_only] + self._np_random.exponential(size=int(low_only.sum()))
        out[high_only] = hi[high_only] - self._np_random.exponential(size=int(high_only.sum()))
        out[neither] = self._np_random.normal(size=int(neither.sum()))
        return out

    def __eq__(self, other):
        """Same shape, dtype and bounds (as Gymnasium's Box compares)."""
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Discrete(_Space):
    """The integers start, ..., start + n - 1."""

    def __init__(self, n, seed=None, start=0):
        super().__init__((), np.int64, seed)
        self.n = np.int64(n)
        self.start = np.int64(start)

    def contains(self, x):
        """True if x is an integer in range."""
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "iu"):
            return bool(self.start <= int(x) < self.start + self.n)
        return False

    def sample(self):
        """A uniformly drawn element."""
        return np.int64(self.start + self._np_random.integers(self.n))

    def __eq__(self, other):
        """Same n and start."""
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    def __repr__(self):
        return f"Discrete({self.n})"


class MultiDiscrete(_Space):
    """One Discrete(nvec[i]) per component, as the batched action space of a vector environment."""

    def __init__(self, nvec, seed=None):
        nvec = np.asarray(nvec, dtype=np.int64)
        super().__init__(nvec.shape, np.int64, seed)
        self.nvec = nvec

    def contains(self, x):
        """True if x is an integer array of this shape with 0 <= x < nvec."""
        x = np.asarray(x)
        return bool(x.shape == self.shape and x.dtype.kind in "iu" and np.all(x >= 0) and np.all(x < self.nvec))

    def sample(self):
        """A uniformly drawn element."""
        return self._np_random.integers(self.nvec).astype(np.int64)

    def __eq__(self, other):
        """Same nvec."""
        return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)

    def __repr__(self):
        return f"MultiDiscrete({self.nvec})"


if gymnasium is not None:
    Box = gymnasium.spaces.Box  # noqa: F811
    Discrete = gymnasium.spaces.Discrete  # noqa: F811
    MultiDiscrete = gymnasium.spaces.MultiDiscrete  # noqa: F811

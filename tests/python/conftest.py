"""Shared fixtures of the Python tests: every registered (environment, backend) pair, and whether
Gymnasium is importable (tests that need it skip cleanly when it is not)."""

import os
import sys

# CIPG_TEST_PYTHONPATH: folders (":"-separated) put in front of sys.path before cipg is imported,
# e.g. a Gymnasium source tree, so that the tests that need Gymnasium run (docs/python.md):
#   CIPG_TEST_PYTHONPATH=/path/to/gymnasium-src ctest --test-dir build -L python
for folder in reversed([f for f in os.environ.get("CIPG_TEST_PYTHONPATH", "").split(os.pathsep) if f]):
    sys.path.insert(0, folder)

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import cipg  # noqa: E402

PAIRS = cipg.gym_ids()


def pair_id(pair):
    """A readable test id for an (environment, backend) pair."""
    return f"{pair[0]}-{pair[1]}"


@pytest.fixture(params=list(PAIRS), ids=pair_id)
def pair(request):
    """Every registered (environment id, backend) pair."""
    return request.param


@pytest.fixture
def gymnasium():
    """The gymnasium module, or a skip when it is not importable (as on Debian 12)."""
    if not cipg.HAS_GYMNASIUM:
        pytest.skip("gymnasium is not importable (Debian 12 does not package it)")
    return cipg._gymnasium.gymnasium


@pytest.fixture
def cipg_exe():
    """The cipg executable of this build (CTest sets CIPG_EXE)."""
    exe = os.environ.get("CIPG_EXE", "")
    if not exe or not os.path.exists(exe):
        pytest.skip("CIPG_EXE is not set to the cipg executable (run under CTest)")
    return exe


def random_actions(num_actions, count, seed):
    """A fixed pseudo-random action sequence."""
    return np.random.default_rng(seed).integers(num_actions, size=count)

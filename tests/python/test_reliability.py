"""Reliability of the Python objects (issue 29): one object used from two threads (class 4) and
processes forked after the parent stepped a threaded VectorEnv or rendered a frame (class 6).

Oracle for the threads: both threads give the same inputs, so whatever order the calls run in,
2K calls from two threads must end exactly where 2K calls from one thread end. Without the
object guard (python/src/object_guard.h) the calls overlap inside C++ with the GIL released:
segfaults, hangs and wrong results.
"""

import os
import signal
import threading

import numpy as np
import pytest

import cipg
from cipg import critics

CALLS = 300


def run_in_threads(body, threads=2):
    errors = []

    def wrapped():
        try:
            body()
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    pool = [threading.Thread(target=wrapped) for _ in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join(timeout=120)
        assert not t.is_alive(), "a thread hung"
    assert not errors, errors


@pytest.mark.parametrize("backend,env_id", [("analytic", "pendulum"), ("box2d", "mountain_car"),
                                            ("bullet", "pendulum")])
def test_one_vector_env_from_two_threads_steps_as_one_thread_would(backend, env_id):
    n = 16
    shared = cipg.VectorEnv(env_id, n, backend=backend, num_threads=2)
    shared.reset(seed=5)
    actions = np.ones(n, dtype=np.int64)

    def body():
        for _ in range(CALLS):
            shared.step(actions)
            shared.get_state(0)

    run_in_threads(body)
    alone = cipg.VectorEnv(env_id, n, backend=backend, num_threads=2)
    alone.reset(seed=5)
    for _ in range(2 * CALLS):
        alone.step(actions)
    for i in range(n):
        np.testing.assert_array_equal(shared.get_state(i), alone.get_state(i))


def test_one_critic_from_two_threads_updates_as_one_thread_would():
    rng = np.random.default_rng(3)
    k, n = 64, 12
    phi, r, phi2 = rng.uniform(-1, 1, (k, n)), rng.uniform(-1, 1, k), rng.uniform(-1, 1, (k, n))
    g = np.full(k, 1.0)
    shared = critics.RRC(n, 0.9)

    def body():
        for _ in range(CALLS // 3):
            assert shared.update_batch(phi, r, phi2, g) == k
            shared.theta  # noqa: B018 - a read while the other thread updates

    run_in_threads(body)
    alone = critics.RRC(n, 0.9)
    for _ in range(2 * (CALLS // 3)):
        alone.update_batch(phi, r, phi2, g)
    np.testing.assert_array_equal(shared.weights, alone.weights)
    assert shared.samples == alone.samples


def fork_and_wait(child_body, seconds=60):
    """Runs child_body in a forked child (SIGALRM after `seconds`); returns its exit status."""
    pid = os.fork()
    if pid == 0:
        signal.alarm(seconds)
        try:
            code = child_body()
        except BaseException:  # noqa: BLE001 - any failure is exit 3
            code = 3
        os._exit(code)
    _, status = os.waitpid(pid, 0)
    return status


def test_a_forked_child_steps_a_threaded_vector_env_of_its_parent_and_a_new_one():
    v = cipg.VectorEnv("pendulum", 8, num_threads=2)
    v.reset(seed=1)
    actions = np.zeros(8, dtype=np.int64)
    v.step(actions)
    expected = cipg.VectorEnv("pendulum", 8, num_threads=1)
    expected.reset(seed=1)
    for _ in range(3):
        expected.step(actions)

    def child():
        v.step(actions)  # the parent's object: its helper threads do not exist here
        v.step(actions)
        fresh = cipg.VectorEnv("pendulum", 8, num_threads=2)
        fresh.reset(seed=1)
        fresh.step(actions)
        same = all(np.array_equal(v.get_state(i), expected.get_state(i)) for i in range(8))
        del fresh
        return 0 if same else 4

    status = fork_and_wait(child)
    assert os.WIFEXITED(status), f"the child was killed by signal {os.WTERMSIG(status)} (14: it hung)"
    assert os.WEXITSTATUS(status) == 0


def test_a_forked_child_of_a_process_that_rendered_gets_an_error_not_a_hang():
    env = cipg.make("pendulum", render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render().shape[2] == 3

    def child():
        other = cipg.make("pendulum", render_mode="rgb_array")
        other.reset(seed=0)
        try:
            other.render()
        except RuntimeError as e:
            return 0 if "fork" in str(e) else 5
        return 6  # rendering in the child is refused (docs/rendering.md)

    status = fork_and_wait(child)
    assert os.WIFEXITED(status), f"the child was killed by signal {os.WTERMSIG(status)} (14: it hung)"
    assert os.WEXITSTATUS(status) == 0


@pytest.mark.parametrize("axes,per_axis", [(6, 64), (5, 64), (3, 17)])
def test_an_rbf_grid_too_large_is_refused_with_its_size(axes, per_axis):
    """The grid size multiplied per-axis counts into an int: 64^6 gave dim 1, 64^5 x 2 gave -2^31 + 1."""
    with pytest.raises(ValueError, match=r"features; at most 4096 are supported"):
        cipg.features.rbf([np.linspace(-1, 1, per_axis)] * axes, np.ones(axes), 0.5)
    assert cipg.features.rbf([np.linspace(-1, 1, 64)] * 2, np.ones(2), 0.5, constant=False).dim == 4096


@pytest.mark.parametrize("action", [2**63, 2**64, -(2**63) - 1, 2**100])
def test_an_action_beyond_64_bits_is_the_documented_value_error(action):
    """pybind11's cast said "Unable to cast Python instance" (a RuntimeError) for 2^63 and beyond."""
    env = cipg.make("pendulum")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"out of range; expected 0\.\.2"):
        env.step(action)
    v = cipg.VectorEnv("pendulum", 3)
    v.reset(seed=0)
    with pytest.raises(ValueError, match=r"out of range; expected 0\.\.2"):
        v.step([0, action, 1])
    with pytest.raises(ValueError, match=r"out of range; expected 0\.\.2"):
        v.step(np.array([0, 1, 2**63], dtype=np.uint64) if action == 2**63 else [action, 0, 0])


def test_a_large_bullet_vector_env_under_an_address_space_limit_raises_memory_error():
    """Bullet used its allocator's null pointer unchecked: a segfault in 2 of about 12 tries."""
    import resource

    def child():
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        with open("/proc/self/statm") as f:
            vm = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
        outcomes = []
        for extra_mb, n in [(64, 200000), (128, 400000), (256, 800000), (96, 300000)]:
            resource.setrlimit(resource.RLIMIT_AS, (vm + extra_mb * 2**20, hard))
            try:
                cipg.VectorEnv("pendulum", n, backend="bullet")
                outcomes.append("built")
            except MemoryError:
                outcomes.append("memory")
            resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        return 0 if "memory" in outcomes else 7

    status = fork_and_wait(child, seconds=120)
    assert os.WIFEXITED(status), f"the child was killed by signal {os.WTERMSIG(status)}"
    assert os.WEXITSTATUS(status) == 0

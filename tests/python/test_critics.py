"""cipg.critics against the batch solutions of their linear systems (the oracles of the C++ tests,
tests/critic_oracles.h, written again in NumPy), the discount convention, faults, feature maps.

Tolerance rule (as in tests/test_critics.cc): a recursive inverse carries the rounding of every
earlier step, so the relative error of theta against the batch solve is bounded by a multiple of
eps * max_j cond(G_j) over the stream; the C++ suite measured at most 14 such units and allows
200, and so does this file.
"""

import numpy as np
import pytest

import cipg
from cipg import critics

EPS = np.finfo(float).eps
FACTOR = 200
N, K, GAMMA = 6, 400, 0.9


def stream(seed, n=N, k=K):
    """A random well-conditioned transition stream: phi, phi' ~ U[-1, 1]^n, r ~ U[-1, 1]."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, (k, n)), rng.uniform(-1, 1, k), rng.uniform(-1, 1, (k, n))


def rlstd_system(phi, r, phi2, g, xi, k):
    a = xi * np.eye(phi.shape[1]) + sum(np.outer(phi[i], phi[i] - g * phi2[i]) for i in range(k))
    return a, sum(r[i] * phi[i] for i in range(k))


def gc_system(phi, r, phi2, g, reg, k):
    """G = reg + sum [[phi d^T, g phi' phi^T], [phi d^T, phi phi^T]], b = sum [r phi; r phi]."""
    n = phi.shape[1]
    G = reg.copy()
    b = np.zeros(2 * n)
    for i in range(k):
        d = phi[i] - g * phi2[i]
        G[:n, :n] += np.outer(phi[i], d)
        G[:n, n:] += g * np.outer(phi2[i], phi[i])
        G[n:, :n] += np.outer(phi[i], d)
        G[n:, n:] += np.outer(phi[i], phi[i])
        b[:n] += r[i] * phi[i]
        b[n:] += r[i] * phi[i]
    return G, b


def frrc_reg(n, xi, k, weight):
    """xi I plus weight on coordinate (i mod 2n) for every sample i < k (the cyclic ridge)."""
    reg = xi * np.eye(2 * n)
    for i in range(k):
        reg[i % (2 * n), i % (2 * n)] += weight
    return reg


def system(kind, phi, r, phi2, xi, k, weight=None):
    n = phi.shape[1]
    if kind == "rlstd":
        return rlstd_system(phi, r, phi2, GAMMA, xi, k)
    reg = {"rc": xi * np.eye(2 * n), "rrc": xi * (k + 1) * np.eye(2 * n)}.get(kind)
    if kind == "frrc":
        reg = frrc_reg(n, xi, k, weight)
    return gc_system(phi, r, phi2, GAMMA, reg, k)


MAKERS = {"rlstd": critics.RLSTD, "rc": critics.RC, "rrc": critics.RRC, "frrc": critics.FRRC}


@pytest.mark.parametrize("kind", ["rlstd", "rc", "rrc", "frrc"])
@pytest.mark.parametrize("xi", [1e-2, 1.0])
def test_least_squares_critics_equal_their_batch_solution(kind, xi):
    phi, r, phi2 = stream(seed=len(kind) + int(xi * 10))
    critic = MAKERS[kind](N, GAMMA, xi=xi)
    assert critic.name == kind and critic.n == N and critic.gamma == GAMMA
    worst_cond = 1.0
    done = 0
    for k in (1, 10, 100, K):
        for i in range(done, k):
            assert critic.update(phi[i], r[i], phi2[i])
            j = i + 1
            if j <= 4 * N or j == k:
                G, _ = system(kind, phi, r, phi2, xi, j, weight=2 * N * xi)
                worst_cond = max(worst_cond, np.linalg.cond(G))
        done = k
        G, b = system(kind, phi, r, phi2, xi, k, weight=2 * N * xi)
        x = np.linalg.solve(G, b)
        got = critic.weights
        assert got.shape == x.shape
        assert np.linalg.norm(got - x) / np.linalg.norm(x) <= FACTOR * EPS * worst_cond, (k, worst_cond)
        assert np.array_equal(critic.theta, got[:N])
        # P is the inverse of G: P G = I to the same rule
        assert np.linalg.norm(critic.inverse @ G - np.eye(len(x))) <= FACTOR * EPS * worst_cond * len(x)
    assert critic.samples == K and critic.fault is None


def test_frrc_literal_weight_and_batch_update():
    phi, r, phi2 = stream(seed=3)
    literal = critics.FRRC(N, GAMMA, xi=1.0, weight="literal")
    batched = critics.FRRC(N, GAMMA, xi=1.0, weight="literal")
    for i in range(K):
        literal.update(phi[i], r[i], phi2[i])
    assert batched.update_batch(phi, r, phi2, np.ones(K)) == K
    assert np.array_equal(literal.weights, batched.weights)  # the same C++ updates in the same order
    G, b = gc_system(phi, r, phi2, GAMMA, frrc_reg(N, 1.0, K, 1.0), K)
    x = np.linalg.solve(G, b)
    assert np.linalg.norm(literal.weights - x) / np.linalg.norm(x) <= FACTOR * EPS * np.linalg.cond(G) * 10


def test_discount_scales_gamma():
    # discount 0 (a terminal next state) equals a critic with gamma 0; discount 1 keeps gamma
    phi, r, phi2 = stream(seed=4)
    terminal = critics.RLSTD(N, GAMMA, xi=1.0)
    no_future = critics.RLSTD(N, 0.0, xi=1.0)
    for i in range(50):
        terminal.update(phi[i], r[i], phi2[i], discount=0.0)
        no_future.update(phi[i], r[i], phi2[i])
    assert np.array_equal(terminal.theta, no_future.theta)
    A, b = rlstd_system(phi, r, phi2, 0.0, 1.0, 50)
    assert np.allclose(terminal.theta, np.linalg.solve(A, b), rtol=1e-12, atol=0)


def test_td0_follows_its_recursion():
    # v += alpha_t (r + gamma v.phi' - v.phi) phi, alpha_t = alpha0 alpha_c / (alpha_c + t^(2/3));
    # NumPy's dot sums in another order, so equality is to rounding: measured 4.2e-16, allowed 10x, 4e-15
    phi, r, phi2 = stream(seed=5)
    critic = critics.TD0(N, GAMMA, alpha0=0.5, alpha_c=100.0)
    v = np.zeros(N)
    for t in range(K):
        alpha = 0.5 * 100.0 / (100.0 + t ** (2.0 / 3.0))
        v = v + alpha * (r[t] + GAMMA * v @ phi2[t] - v @ phi[t]) * phi[t]
        critic.update(phi[t], r[t], phi2[t])
    assert np.linalg.norm(critic.theta - v) / np.linalg.norm(v) <= 4e-15
    assert critic.value(phi[0]) == pytest.approx(float(critic.theta @ phi[0]), rel=1e-15)


def test_numerical_fault_is_recorded_not_raised():
    critic = critics.RRC(N, GAMMA)
    phi = np.ones(N)
    assert not critic.update(phi, float("nan"), phi)
    fault = critic.fault
    assert fault["kind"] == "non_finite" and fault["step"] == "rho" and "rho" in fault["message"]
    assert not critic.update(phi, 1.0, phi)  # refused until reset
    critic.reset()
    assert critic.fault is None and critic.update(phi, 1.0, phi) and critic.samples == 1


def test_critic_bad_input():
    critic = critics.FRRC(N, GAMMA)
    with pytest.raises(ValueError, match=r"phi must have shape \(6,\)"):
        critic.update(np.zeros(5), 0.0, np.zeros(N))
    with pytest.raises(TypeError, match="real numbers"):
        critic.update(np.zeros(N, dtype=bool), 0.0, np.zeros(N))
    # integer features convert exactly: the same update as with floats
    twin = critics.FRRC(N, GAMMA)
    assert critic.update(np.arange(N), 1.0, np.ones(N, dtype=np.int32))
    assert twin.update(np.arange(N, dtype=float), 1.0, np.ones(N))
    assert np.array_equal(critic.weights, twin.weights)
    critic.reset()
    with pytest.raises(TypeError):
        critic.update("abc", 0.0, np.zeros(N))
    with pytest.raises(ValueError, match="discount"):
        critic.update(np.zeros(N), 0.0, np.zeros(N), discount=2.0)
    with pytest.raises(ValueError, match="critic_xi"):
        critics.RRC(N, GAMMA, xi=-1.0)
    with pytest.raises(ValueError, match="gamma"):
        critics.RRC(N, 1.5)
    with pytest.raises(ValueError, match="unknown critic"):
        cipg.critics.Critic("lstd", N, GAMMA)
    with pytest.raises(ValueError, match="critic_frrc_weight"):
        critics.FRRC(N, GAMMA, weight="3n")
    with pytest.raises(TypeError, match="no inverse"):
        critics.TD0(N, GAMMA).inverse


def test_rbf_features_match_their_formula():
    centers = [[-1.0, 0.0, 1.0], [-0.5, 0.5]]
    scale = np.array([2.0, 0.1])
    f = cipg.features.rbf(centers, scale, sigma=0.7)
    assert f.dim == 1 + 6 and f.obs_dim == 2 and f.sigma == 0.7
    grid = np.array([[a, b] for a in centers[0] for b in centers[1]])  # last axis fastest
    assert np.array_equal(f.centers, grid)
    obs = np.random.default_rng(6).uniform(-1, 1, (20, 2))
    z = obs / scale
    expected = np.exp(-((z[:, None, :] - grid[None, :, :]) ** 2).sum(-1) / (2 * 0.7 ** 2))
    phi = f(obs)
    assert phi.shape == (20, 7) and np.all(phi[:, 0] == 1.0)
    # the per-axis factorisation reorders the products: measured 1.1e-16, allowed 10x, 1e-15
    assert np.max(np.abs(phi[:, 1:] - expected)) <= 1e-15
    assert np.array_equal(f(obs[3]), phi[3])
    with pytest.raises(ValueError, match="shape"):
        f(np.zeros(3))
    with pytest.raises(ValueError, match="sigma"):
        cipg.features.rbf(centers, scale, sigma=0.0)
    with pytest.raises(ValueError, match="scale"):
        cipg.features.rbf(centers, [1.0, -1.0], sigma=1.0)


def test_task_features_of_every_environment(pair):
    env = cipg.make(*pair)
    f = cipg.features.for_env(env)
    obs, _ = env.reset(seed=1)
    phi = f(obs)
    assert phi.shape == (f.dim,) and np.all(np.isfinite(phi)) and phi[0] == 1.0

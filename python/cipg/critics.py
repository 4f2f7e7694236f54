"""The critics of algorithms/critic.h for a NumPy actor-critic: V(s) = theta^T phi(s).

Each takes feature vectors as float arrays of length n. update(phi, reward, phi_next, discount)
learns from one transition with target reward + gamma * discount * V(phi_next), where discount is
Gymnasium's (0 when the next state is terminal, 1 otherwise; a truncated step keeps 1). A
numerical fault (docs/algorithms.md) makes update return False and is kept in `fault`; the critic
then refuses updates until reset().
"""

from cipg._core import Critic


def RLSTD(n, gamma, xi=1e-4, min_denominator=1e-10):
    """Recursive LSTD: theta = (xi I + sum phi d^T)^-1 sum r phi, d = phi - gamma discount phi'."""
    return Critic("rlstd", n, gamma, xi=xi, min_denominator=min_denominator)


def RC(n, gamma, xi=1e-4, min_denominator=1e-10):
    """Recursive LSTD with gradient correction (the paper's eq. 14-18), regularised only by P0 = I / xi."""
    return Critic("rc", n, gamma, xi=xi, min_denominator=min_denominator)


def RRC(n, gamma, xi=1e-4, min_denominator=1e-10):
    """RC with xi added on every coordinate after each sample (sustained ridge, O(n^3) per update)."""
    return Critic("rrc", n, gamma, xi=xi, min_denominator=min_denominator)


def FRRC(n, gamma, xi=1e-4, min_denominator=1e-10, weight="2n"):
    """RC with a ridge on one cyclic coordinate per sample (O(n^2)); weight "2n" adds 2n xi, "literal" xi."""
    return Critic("frrc", n, gamma, xi=xi, min_denominator=min_denominator, frrc_weight=weight)


def TD0(n, gamma, alpha0=0.1, alpha_c=1000.0):
    """TD(0) with step size alpha0 alpha_c / (alpha_c + t^(2/3))."""
    return Critic("td0", n, gamma, td_alpha0=alpha0, td_alpha_c=alpha_c)


__all__ = ["Critic", "RLSTD", "RC", "RRC", "FRRC", "TD0"]

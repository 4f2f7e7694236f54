#!/usr/bin/python3
"""Pure-Python/NumPy reference implementations, timed on this machine, to compare cipg against.

What a researcher would otherwise reach for: Gymnasium's classic-control environments are pure
Python over numpy (state as a numpy array, scalar math per step), and the usual research code of
an RLS-TD critic is a NumPy matrix update per sample. Gymnasium is not installable here (no PyPI),
so this script re-implements, in that style and with the suite's constants:
  - the mountain car of eq. 33 and the cart-pole of eq. 31 (+ cart, RK4, 2 substeps per 0.1 s),
    step functions only (Gymnasium's own MountainCar/CartPole steps are timed too, for reference);
  - an evaluation rollout: environment step + RBF features + Gibbs policy sampling with numpy;
  - RRC and FRRC critic updates (2n x 2n P, Sherman-Morrison steps with np.outer).
Run with Debian's python3 (it has numpy): /usr/bin/python3 benchmarks/peers/python_reference.py
Prints one JSON object: {"name": {"value": ..., "unit": ...}, ...}.
"""
import json
import math
import sys
import time

import numpy as np


def rate(fn, n):
    """Calls fn() n times and returns calls per second (best of 3)."""
    best = 0.0
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = max(best, n / (time.perf_counter() - t0))
    return best


class MountainCar:
    """Eq. 33 with the update order of the suite (Gymnasium style: numpy state, scalar math)."""

    def __init__(self):
        self.state = np.array([-0.5, 0.0])

    def step(self, action):
        x, v = self.state
        v = v + 0.001 * (action - 1) - 0.0025 * math.cos(3 * x)
        v = min(max(v, -0.07), 0.07)
        x = min(max(x + v, -1.2), 0.5)
        if x == -1.2:
            v = 0.0
        terminated = x >= 0.5
        self.state = np.array([x, v])
        if terminated:
            self.state = np.array([-0.5, 0.0])
        return self.state, (1.0 if terminated else 0.0), terminated, False


class CartPole:
    """Eq. 31 plus the cart equation, RK4 with 2 substeps per 0.1 s step, +-10 N uniform noise."""

    def __init__(self, seed=0):
        self.rng = np.random.default_rng(seed)
        self.state = np.array([0.1, 0.0, 0.0, 0.0])

    @staticmethod
    def deriv(s, force):
        th, thd, _, xd = s
        a = 1.0 / 10.0
        sin_t, cos_t = math.sin(th), math.cos(th)
        ml = 2.0 * 0.5
        thdd = (9.8 * sin_t - a * ml * thd * thd * sin_t * cos_t - a * cos_t * force) / (4.0 * 0.5 / 3.0 - a * ml * cos_t * cos_t)
        xdd = a * (force + ml * (thd * thd * sin_t - thdd * cos_t))
        return np.array([thd, thdd, xd, xdd])

    def step(self, action):
        force = (action - 1) * 50.0 + self.rng.uniform(-10.0, 10.0)
        s = self.state
        h = 0.05
        for _ in range(2):
            k1 = self.deriv(s, force)
            k2 = self.deriv(s + h / 2 * k1, force)
            k3 = self.deriv(s + h / 2 * k2, force)
            k4 = self.deriv(s + h * k3, force)
            s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        terminated = abs(s[0]) > math.pi / 2
        self.state = np.array([0.1, 0.0, 0.0, 0.0]) if terminated else s
        return s[:2], (-1.0 if terminated else 0.0), terminated, False


class GymMountainCar:
    """Gymnasium's MountainCar-v0 step (its constants: force 0.001, gravity 0.0025, reward -1)."""

    def __init__(self):
        self.state = np.array([-0.5, 0.0], dtype=np.float32)

    def step(self, action):
        position, velocity = self.state
        velocity += (action - 1) * 0.001 + math.cos(3 * position) * (-0.0025)
        velocity = np.clip(velocity, -0.07, 0.07)
        position += velocity
        position = np.clip(position, -1.2, 0.6)
        if position == -1.2 and velocity < 0:
            velocity = 0
        terminated = bool(position >= 0.5 and velocity >= 0)
        self.state = (position, velocity)
        if terminated:
            self.state = (-0.5, 0.0)
        return np.array(self.state, dtype=np.float32), -1.0, terminated, False


class GymCartPole:
    """Gymnasium's CartPole-v1 step (Euler, tau 0.02 s, its constants)."""

    def __init__(self):
        self.state = np.array([0.0, 0.0, 0.05, 0.0])

    def step(self, action):
        x, x_dot, theta, theta_dot = self.state
        force = 10.0 if action == 1 else -10.0
        costheta, sintheta = math.cos(theta), math.sin(theta)
        temp = (force + 0.05 * theta_dot**2 * sintheta) / 1.1
        thetaacc = (9.8 * sintheta - costheta * temp) / (0.5 * (4.0 / 3.0 - 0.1 * costheta**2 / 1.1))
        xacc = temp - 0.05 * thetaacc * costheta / 1.1
        x, x_dot = x + 0.02 * x_dot, x_dot + 0.02 * xacc
        theta, theta_dot = theta + 0.02 * theta_dot, theta_dot + 0.02 * thetaacc
        self.state = (x, x_dot, theta, theta_dot)
        terminated = bool(x < -2.4 or x > 2.4 or theta < -0.2095 or theta > 0.2095)
        if terminated:
            self.state = (0.0, 0.0, 0.05, 0.0)
        return np.array(self.state, dtype=np.float32), 1.0, terminated, False


def pendulum_features(obs, centers, sigma=0.5):
    z = np.array([obs[0] / (math.pi / 2), obs[1] / 2.0])
    return np.concatenate(([1.0], np.exp(-np.sum((centers - z) ** 2, axis=1) / (2 * sigma * sigma))))


def rollout_rate(n):
    env = CartPole(1)
    centers = np.array([[a, b] for a in (-0.5, 0.0, 0.5) for b in (-0.5, 0.0, 0.5)])
    u = np.random.default_rng(2).uniform(-1, 1, size=(10, 3))
    rng = np.random.default_rng(3)
    obs = env.state[:2]

    def one():
        nonlocal obs
        phi = pendulum_features(obs, centers)
        logits = u.T @ phi
        p = np.exp(logits - logits.max())
        p /= p.sum()
        a = rng.choice(3, p=p)
        obs, _, _, _ = env.step(a)

    return rate(one, n)


def critic_rate(kind, n_features, n):
    """RRC or FRRC update in the usual NumPy research-code form."""
    rng = np.random.default_rng(4)
    n2 = 2 * n_features
    xi = 1e-2
    P = np.eye(n2) / xi
    b = np.zeros(n2)
    phis = rng.uniform(0, 1, size=(256, n_features))
    nexts = rng.uniform(0, 1, size=(256, n_features))
    rewards = rng.uniform(-1, 1, size=256)
    state = {"k": 0, "p": 0, "P": P, "b": b}

    def one():
        k = state["k"] % 256
        phi, nxt, r = phis[k], nexts[k], rewards[k]
        P = state["P"]
        u1 = np.concatenate((phi, phi))
        v1 = np.concatenate((phi - 0.9 * nxt, np.zeros(n_features)))
        u2 = np.concatenate((0.9 * nxt, phi))
        v2 = np.concatenate((np.zeros(n_features), phi))
        for u, v in ((u1, v1), (u2, v2)):
            Pu = P @ u
            vP = v @ P
            P = P - np.outer(Pu, vP) / (1.0 + vP @ u)
        coords = range(n2) if kind == "rrc" else (state["p"],)
        for j in coords:
            P = P - xi * np.outer(P[:, j], P[j, :]) / (1.0 + xi * P[j, j])
        state["p"] = (state["p"] + 1) % n2
        state["b"] = state["b"] + r * u1
        rho = P @ state["b"]
        state["P"] = P
        state["k"] += 1
        return rho

    return rate(one, n)


def main():
    quick = "--quick" in sys.argv
    scale = 10 if quick else 1
    out = {}
    mc, cp, gmc, gcp = MountainCar(), CartPole(), GymMountainCar(), GymCartPole()
    out["python_mountain_car_step"] = {"value": rate(lambda: mc.step(2), 200000 // scale), "unit": "steps/s"}
    out["python_pendulum_step"] = {"value": rate(lambda: cp.step(2), 50000 // scale), "unit": "steps/s"}
    out["python_gymnasium_mountaincar_step"] = {"value": rate(lambda: gmc.step(2), 100000 // scale), "unit": "steps/s"}
    out["python_gymnasium_cartpole_step"] = {"value": rate(lambda: gcp.step(1), 100000 // scale), "unit": "steps/s"}
    out["python_pendulum_rollout"] = {"value": rollout_rate(20000 // scale), "unit": "steps/s"}
    out["numpy_rrc_update_n12"] = {"value": critic_rate("rrc", 12, 2000 // scale), "unit": "updates/s"}
    out["numpy_frrc_update_n12"] = {"value": critic_rate("frrc", 12, 20000 // scale), "unit": "updates/s"}
    out["numpy_version"] = {"value": np.__version__, "unit": ""}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()

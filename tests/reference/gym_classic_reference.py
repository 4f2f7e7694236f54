#!/usr/bin/env python3
"""Trajectories of the classic-control cart-pole and acrobot, for tests/test_gym_classic.cc.

The "reference" engine is written here from the published equations of motion (Barto, Sutton &
Anderson 1983 for the cart-pole; Sutton & Barto's book for the acrobot) with the constants of
Gymnasium's CartPole-v1 and Acrobot-v1, using only the standard library. The "gymnasium" engine
replays the same episodes through an importable Gymnasium, placing each start state with
env.unwrapped.state.

Input (stdin): episodes of two lines each, the four start-state numbers and the actions; with
--transitions, one line per transition instead, four state numbers and an action, each stepped
once from that state.
Output (stdout): one line per step, the four state numbers, the reward and 0/1 for terminated,
floats printed with repr (shortest text that reads back to the same double).

usage: gym_classic_reference.py {cartpole,acrobot} [--variant V] [--engine reference|gymnasium]
                                [--transitions]
  cartpole variants: euler (default), semi_implicit_euler; acrobot variants: book (default), nips
"""

import argparse
import math
import sys

PI = math.pi


# ---- cart-pole: state (x, x_dot, theta, theta_dot) -------------------------------------------

CART = dict(g=9.8, m_cart=1.0, m_pole=0.1, l=0.5, force=10.0, tau=0.02,
            x_limit=2.4, theta_limit=12 * 2 * PI / 360)


def cart_step(state, action, semi_implicit):
    x, v, th, w = state
    c = CART
    f = c["force"] if action == 1 else -c["force"]
    mt = c["m_pole"] + c["m_cart"]          # total mass
    ml = c["m_pole"] * c["l"]               # pole mass times half-length
    cs, sn = math.cos(th), math.sin(th)
    # common term, then the pole's and the cart's accelerations
    q = (f + ml * (w * w) * sn) / mt
    th_acc = (c["g"] * sn - cs * q) / (c["l"] * (4.0 / 3.0 - c["m_pole"] * (cs * cs) / mt))
    x_acc = q - ml * th_acc * cs / mt
    tau = c["tau"]
    if semi_implicit:
        v = v + tau * x_acc
        x = x + tau * v
        w = w + tau * th_acc
        th = th + tau * w
    else:
        x, v, th, w = x + tau * v, v + tau * x_acc, th + tau * w, w + tau * th_acc
    failed = x < -c["x_limit"] or x > c["x_limit"] or th < -c["theta_limit"] or th > c["theta_limit"]
    return (x, v, th, w), 1.0, failed


# ---- acrobot: state (theta1, theta2, dtheta1, dtheta2) ---------------------------------------

ACRO = dict(m1=1.0, m2=1.0, l1=1.0, lc1=0.5, lc2=0.5, i1=1.0, i2=1.0, g=9.8, dt=0.2,
            v1=4 * PI, v2=9 * PI)


def acro_rates(y, torque, nips):
    """(th1', th2', th1'', th2'') of the two-link arm: Lagrange's equations solved for th2''."""
    q1, q2, u1, u2 = y
    k = ACRO
    m1, m2, l1, lc1, lc2, i1, i2, g = (k[n] for n in ("m1", "m2", "l1", "lc1", "lc2", "i1", "i2", "g"))
    c2, s2 = math.cos(q2), math.sin(q2)
    d1 = m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + i1 + i2
    d2 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2
    # generalised gravity and velocity forces (gravity as cos(angle - pi/2), the book's form)
    phi2 = m2 * lc2 * g * math.cos(q1 + q2 - PI / 2.0)
    phi1 = ((-m2) * l1 * lc2 * (u2 * u2) * s2 - 2 * m2 * l1 * lc2 * u2 * u1 * s2
            + (m1 * lc1 + m2 * l1) * g * math.cos(q1 - PI / 2) + phi2)
    num = torque + d2 / d1 * phi1
    if not nips:
        num = num - m2 * l1 * lc2 * (u1 * u1) * s2
    a2 = (num - phi2) / (m2 * (lc2 * lc2) + i2 - (d2 * d2) / d1)
    a1 = -(d2 * a2 + phi1) / d1
    return (u1, u2, a1, a2)


def wrap(x, lo, hi):
    span = hi - lo
    while x > hi:
        x = x - span
    while x < lo:
        x = x + span
    return x


def acro_step(state, action, nips):
    torque = (-1.0, 0.0, 1.0)[action]
    h = ACRO["dt"] - 0.0
    half = h / 2.0

    def moved(y, step, k):
        return tuple(yi + step * ki for yi, ki in zip(y, k))

    r1 = acro_rates(state, torque, nips)
    r2 = acro_rates(moved(state, half, r1), torque, nips)
    r3 = acro_rates(moved(state, half, r2), torque, nips)
    r4 = acro_rates(moved(state, h, r3), torque, nips)
    six = h / 6.0
    y = [state[i] + six * (r1[i] + 2 * r2[i] + 2 * r3[i] + r4[i]) for i in range(4)]
    y[0] = wrap(y[0], -PI, PI)
    y[1] = wrap(y[1], -PI, PI)
    y[2] = min(max(y[2], -ACRO["v1"]), ACRO["v1"])
    y[3] = min(max(y[3], -ACRO["v2"]), ACRO["v2"])
    goal = -math.cos(y[0]) - math.cos(y[1] + y[0]) > 1.0
    return tuple(y), (0.0 if goal else -1.0), goal


# ---- engines ----------------------------------------------------------------------------------

def reference_episode(env, variant, start, actions):
    state = tuple(start)
    for a in actions:
        if env == "cartpole":
            state, reward, term = cart_step(state, a, variant == "semi_implicit_euler")
        else:
            state, reward, term = acro_step(state, a, variant == "nips")
        yield state, reward, term


_GYM = {}


def gymnasium_env(env, variant):
    if (env, variant) not in _GYM:
        import gymnasium
        gymnasium.logger.min_level = 40  # stepping past termination is intended here: no warnings
        e = gymnasium.make("CartPole-v1" if env == "cartpole" else "Acrobot-v1").unwrapped
        e.reset(seed=0)
        if env == "cartpole" and variant == "semi_implicit_euler":
            e.kinematics_integrator = "semi-implicit euler"
        if env == "acrobot" and variant == "nips":
            e.book_or_nips = "nips"
        _GYM[(env, variant)] = e
    return _GYM[(env, variant)]


def gymnasium_episode(env, variant, start, actions):
    import numpy as np
    e = gymnasium_env(env, variant)
    e.state = np.array(start, dtype=np.float64)
    e.steps_beyond_terminated = None  # the cart-pole's reward 1 on its first terminal step
    for a in actions:
        _, reward, term, _, _ = e.step(int(a))
        yield tuple(float(v) for v in e.state), float(reward), bool(term)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("env", choices=["cartpole", "acrobot"])
    parser.add_argument("--variant", default="")
    parser.add_argument("--engine", choices=["reference", "gymnasium"], default="reference")
    parser.add_argument("--transitions", action="store_true")
    args = parser.parse_args()
    episode = reference_episode if args.engine == "reference" else gymnasium_episode
    lines = [line.split() for line in sys.stdin.read().splitlines() if line.strip()]
    if args.transitions:
        episodes = [([float(t) for t in line[:4]], [int(line[4])]) for line in lines]
    else:
        episodes = [([float(t) for t in lines[i]], [int(t) for t in lines[i + 1]]) for i in range(0, len(lines) - 1, 2)]
    out = []
    for start, actions in episodes:
        for state, reward, term in episode(args.env, args.variant, start, actions):
            out.append(" ".join(repr(v) for v in state) + " " + repr(reward) + " " + ("1" if term else "0"))
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""A NumPy actor-critic on the 20-state chain walk with cipg's FRRC critic.

Each iteration draws m i.i.d. training transitions (a state from the task's training
distribution, an action from the current Gibbs policy, one step), fits a fresh FRRC critic
V(s) = theta^T phi(s) on them, and moves the actor along delta * grad log pi(a | s) with the
critic's TD errors delta = r + gamma V(s') - V(s). The chain rewards both ends, so the optimal
action in each state heads for the nearer end; the script prints in how many states the
policy's most probable action is that one, and the mean discounted return of greedy rollouts.

    PYTHONPATH=build/python python3 examples/python/chain_actor_critic.py --iterations 10
"""

import argparse

import numpy as np

import cipg


def gibbs(actor, phi):
    """Action probabilities pi(. | s) = softmax(actor^T phi) for rows of phi (k x n) -> (k x A)."""
    z = phi @ actor
    z -= z.max(axis=1, keepdims=True)
    p = np.exp(z)
    return p / p.sum(axis=1, keepdims=True)


def greedy_return(env, features, actor, gamma, start, steps=60):
    """Discounted return of the greedy policy from state `start` (noise on, seeded)."""
    obs, _ = env.reset(seed=int(start), options={"state": np.array([float(start)])})
    total, discount = 0.0, 1.0
    for _ in range(steps):
        a = int(np.argmax(gibbs(actor, features(obs)[None, :])[0]))
        obs, r, terminated, truncated, _ = env.step(a)
        total += discount * r
        discount *= gamma
        if terminated or truncated:
            break
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--samples", type=int, default=1000, help="training transitions per iteration")
    parser.add_argument("--gamma", type=float, default=0.9)
    parser.add_argument("--xi", type=float, default=1e-4, help="FRRC's l2 regularisation")
    parser.add_argument("--step", type=float, default=0.5, help="actor step size")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    env = cipg.make("chain")
    features = cipg.features.for_env(env)  # the task's RBFs: [1, 11 Gaussians over the states]
    n, num_actions = features.dim, int(env.action_space.n)
    num_states = int(env.observation_space.high[0])
    left, right = env.unwrapped.action_names.index("left"), env.unwrapped.action_names.index("right")
    optimal = np.array([left if s <= num_states / 2 else right for s in range(1, num_states + 1)])
    all_phi = features(np.arange(1, num_states + 1, dtype=float)[:, None])

    rng = np.random.default_rng(args.seed)
    state_rng = cipg.Rng(args.seed)
    actor = np.zeros((n, num_actions))
    env.reset(seed=args.seed)
    print("iteration  optimal_states  greedy_return")
    for it in range(args.iterations + 1):
        best = np.argmax(gibbs(actor, all_phi), axis=1)
        ret = np.mean([greedy_return(env, features, actor, args.gamma, s) for s in range(1, num_states + 1)])
        print(f"{it:9d}  {int(np.sum(best == optimal)):7d}/{num_states}  {ret:13.3f}")
        if it == args.iterations:
            break
        phi = np.empty((args.samples, n))
        phi_next = np.empty((args.samples, n))
        rewards = np.empty(args.samples)
        actions = np.empty(args.samples, dtype=int)
        for k in range(args.samples):
            s = env.unwrapped.sample_state(state_rng)
            env.unwrapped.set_state(s)
            phi[k] = features(s)
            a = rng.choice(num_actions, p=gibbs(actor, phi[k][None, :])[0])
            obs, rewards[k], _, _, _ = env.step(int(a))
            phi_next[k] = features(obs)
            actions[k] = a
        critic = cipg.critics.FRRC(n, args.gamma, xi=args.xi)
        applied = critic.update_batch(phi, rewards, phi_next, np.ones(args.samples))
        if applied < args.samples:
            raise SystemExit(f"critic fault after {applied} samples: {critic.fault['message']}")
        delta = rewards + args.gamma * phi_next @ critic.theta - phi @ critic.theta
        probs = gibbs(actor, phi)
        grad = -probs
        grad[np.arange(args.samples), actions] += 1.0  # d log pi(a|s) / d z = e_a - pi
        actor += args.step * (phi.T @ (delta[:, None] * grad)) / args.samples


if __name__ == "__main__":
    main()

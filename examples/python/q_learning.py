#!/usr/bin/env python3
"""Tabular Q-learning written in Python over rmdp.Environment.

The agent is plain numpy: a Q table of |S| x |A|, epsilon-greedy among the allowed actions
(info["action_mask"], ties broken uniformly), and the one-step update
Q(s, a) += alpha (r + gamma max_{a' in A^s'} Q(s', a') - Q(s, a)), without bootstrapping when the
episode terminates. It prints one line per episode (or every --print-every episodes): the
discounted return, the steps and whether the goal was reached; --csv writes them all. At the end the
greedy policy of Q runs --eval-episodes episodes and its goal rate is printed.

    PYTHONPATH=build/rel/python /usr/bin/python3 examples/python/q_learning.py --episodes 300
    ... --domain tests/5_applications/cli/data/corridor.rmdp --episodes 50 --csv returns.csv

One seed drives everything: the environment's and the agent's generators both start from --seed.
"""

import argparse
import csv
import pathlib
import sys

import numpy as np

import rmdp

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def task_parameters(pairs):
    """--task goal=12 slip=p10 as the keyword arguments of Domain.compile."""
    parameters = {}
    for pair in pairs:
        name, separator, value = pair.partition("=")
        if not separator:
            raise SystemExit(f"q_learning.py: --task expects NAME=VALUE, got {pair!r}")
        parameters[name] = value
    return parameters


def choose(q_row, mask, epsilon, rng):
    """Epsilon-greedy among the allowed actions, ties broken uniformly."""
    allowed = np.flatnonzero(mask)
    if rng.random() < epsilon:
        return int(rng.choice(allowed))
    values = q_row[allowed]
    best = allowed[values == values.max()]
    return int(best[0] if best.size == 1 else rng.choice(best))


def run_episode(env, q, gamma, rng, alpha, epsilon, learn=True):
    """One episode; returns (discounted return, steps, reached the goal)."""
    obs, info = env.reset()
    discounted, weight = 0.0, 1.0
    while True:
        action = choose(q[obs], info["action_mask"], epsilon, rng)
        next_obs, reward, terminated, truncated, info = env.step(action)
        discounted += weight * reward
        weight *= gamma
        if learn:
            target = reward
            if not terminated:
                target += gamma * q[next_obs][info["action_mask"]].max()
            q[obs, action] += alpha * (target - q[obs, action])
        obs = next_obs
        if terminated or truncated:
            reached = terminated and not info.get("not_goal", False)
            return discounted, env.steps, reached


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", default=str(SOURCE_DIR / "domains" / "navigation.rmdp"),
                        help="a .rmdp domain file (default: the paper's navigation domain)")
    parser.add_argument("--task", nargs="*", default=[], metavar="NAME=VALUE",
                        help="task parameters (navigation: goal=4 by default)")
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--alpha", type=float, default=0.2, help="the step size")
    parser.add_argument("--epsilon", type=float, default=0.1, help="the exploration rate")
    parser.add_argument("--max-steps", type=int, default=None,
                        help="truncate episodes after this many steps (default: the task's H)")
    parser.add_argument("--eval-episodes", type=int, default=20,
                        help="episodes of the greedy policy at the end")
    parser.add_argument("--csv", type=pathlib.Path, default=None,
                        help="write episode,return,steps,goal for every episode here")
    parser.add_argument("--print-every", type=int, default=1, metavar="K",
                        help="print every K-th episode")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")

    task = rmdp.Domain(args.domain).compile(**task_parameters(args.task))
    env = rmdp.Environment(task, seed=args.seed, max_steps=args.max_steps)
    rng = np.random.default_rng(args.seed)
    q = np.zeros((task.num_states, task.num_actions))
    print(f"{task!r}: Q-learning, {args.episodes} episodes, alpha {args.alpha}, "
          f"epsilon {args.epsilon}, seed {args.seed}")

    rows = []
    for episode in range(1, args.episodes + 1):
        discounted, steps, reached = run_episode(env, q, task.discount, rng, args.alpha,
                                                 args.epsilon)
        rows.append((episode, discounted, steps, int(reached)))
        if episode % args.print_every == 0 or episode == args.episodes:
            print(f"episode {episode:5d}  return {discounted:8.4f}  steps {steps:4d}  "
                  f"goal {'yes' if reached else 'no'}")
    if args.csv is not None:
        with args.csv.open("w", newline="") as out:
            writer = csv.writer(out)
            writer.writerow(["episode", "return", "steps", "goal"])
            writer.writerows((e, repr(r), s, g) for e, r, s, g in rows)

    tenth = max(1, args.episodes // 10)
    returns = np.array([r for _, r, _, _ in rows])
    print(f"mean return: first {tenth} episodes {returns[:tenth].mean():.4f}, "
          f"last {tenth} {returns[-tenth:].mean():.4f}")
    greedy = [run_episode(env, q, task.discount, rng, 0.0, 0.0, learn=False)
              for _ in range(args.eval_episodes)]
    if greedy:
        goals = sum(reached for _, _, reached in greedy)
        mean = np.mean([r for r, _, _ in greedy])
        print(f"greedy policy: goal in {goals} of {len(greedy)} episodes, mean return {mean:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

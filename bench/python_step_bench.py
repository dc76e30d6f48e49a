#!/usr/bin/env python3
"""rmdp.Environment.step driven from Python against a bare pybind11 call returning the same 5-tuple.

The baseline, rmdp._rmdp._step_baseline(env, action), builds the tuple step() returns (obs, reward,
both flags, the info dict with the action mask made the same way) without stepping. Both loops
have the same body: pick a random allowed action of the current state from a precomputed list,
call, unpack; the step loop also calls reset() when an episode ends (its figures include those
calls). The rounds are interleaved (step, baseline, the loop alone) and the best round of each
kind is kept, so that a busy machine disturbs the ratio less. Target: step at most 2x the baseline,
about 1e6 steps/s (docs/python.md, "Performance"). Run it pinned to one core:

    PYTHONPATH=build/rel/python taskset -c 1 /usr/bin/python3 bench/python_step_bench.py
"""

import argparse
import pathlib
import sys
import time

import numpy as np

import rmdp

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[1]
TASKS = {
    "navigation": ("domains/navigation.rmdp", {}),
    "corridor": ("tests/5_applications/cli/data/corridor.rmdp", {}),
}


def step_loop(env, picks, allowed):
    """Steps with the chosen actions, resetting when an episode ends; returns (ns, resets)."""
    step, reset = env.step, env.reset
    obs, info = reset()
    resets = 0
    start = time.perf_counter_ns()
    for pick in picks:
        actions = allowed[obs]
        obs, reward, terminated, truncated, info = step(actions[pick % len(actions)])
        if terminated or truncated:
            obs, info = reset()
            resets += 1
    return time.perf_counter_ns() - start, resets


def baseline_loop(env, picks, allowed):
    """The same body around the bare call (the state does not change, no episode ends)."""
    baseline = rmdp._rmdp._step_baseline
    obs, info = env.reset()
    start = time.perf_counter_ns()
    for pick in picks:
        actions = allowed[obs]
        obs, reward, terminated, truncated, info = baseline(env, actions[pick % len(actions)])
        if terminated or truncated:
            obs, info = env.reset()
    return time.perf_counter_ns() - start


def reset_loop(env, picks, allowed):
    """reset() alone, as often as the picks (its cost per call, to take the step loop's resets
    off its time)."""
    reset = env.reset
    start = time.perf_counter_ns()
    for pick in picks:
        obs, info = reset()
    return time.perf_counter_ns() - start


def empty_loop(env, picks, allowed):
    """The same body without a call: what the Python loop itself costs."""
    obs, info = env.reset()
    fixed = (obs, 0.0, False, False, info)
    start = time.perf_counter_ns()
    for pick in picks:
        actions = allowed[obs]
        action = actions[pick % len(actions)]
        obs, reward, terminated, truncated, info = fixed
        if terminated or truncated:
            obs, info = env.reset()
    del action
    return time.perf_counter_ns() - start


def measure(name, task, steps, rounds, seed):
    env = rmdp.Environment(task, seed=seed)
    allowed = [tuple(int(a) for a in task.allowed_actions(s)) or (0,) for s in range(task.num_states)]
    picks = np.random.default_rng(seed).integers(0, 1 << 30, size=steps).tolist()
    best = {"step": None, "baseline": None, "loop": None, "reset": None}
    resets = 0
    for index in range(rounds):
        # Alternate the order, so that neither side always runs right after the other.
        order = ("step", "baseline", "loop", "reset") if index % 2 == 0 else ("baseline", "step",
                                                                             "loop", "reset")
        for kind in order:
            if kind == "step":
                value, resets = step_loop(env, picks, allowed)
            elif kind == "baseline":
                value = baseline_loop(env, picks, allowed)
            elif kind == "loop":
                value = empty_loop(env, picks, allowed)
            else:
                value = reset_loop(env, picks, allowed)
            best[kind] = value if best[kind] is None else min(best[kind], value)
    step_ns, base_ns, loop_ns, reset_ns = (best[k] / steps
                                           for k in ("step", "baseline", "loop", "reset"))
    # The step loop's time without its resets (each one a reset() call and its branch).
    stepping_ns = step_ns - resets / steps * reset_ns
    net = (f"{(step_ns - loop_ns) / (base_ns - loop_ns):.2f}" if base_ns > loop_ns
           else "n/a: the loop alone took longer than the baseline's")
    print(f"{name} ({task.num_states} states, {task.num_actions} actions, "
          f"masks: {env._mask_kind}): "
          f"{steps} steps x {rounds} rounds, {resets} resets per round")
    print(f"  env.step      {step_ns:8.1f} ns/call  {1e9 / step_ns:10.3e} steps/s")
    print(f"  baseline      {base_ns:8.1f} ns/call  {1e9 / base_ns:10.3e} calls/s")
    print(f"  loop alone    {loop_ns:8.1f} ns/iteration")
    print(f"  env.reset     {reset_ns:8.1f} ns/call")
    print(f"  ratio {step_ns / base_ns:.2f} (net of the loop: {net}; without the resets: "
          f"{stepping_ns / base_ns:.2f}); target at most 2")
    return step_ns / base_ns


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000, help="steps per round")
    parser.add_argument("--rounds", type=int, default=50, help="interleaved rounds, best kept")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--tasks", default="navigation,corridor",
                        help="comma-separated: " + ",".join(TASKS))
    parser.add_argument("--masks", choices=("auto", "view", "fresh"), default="auto",
                        help="how masks are made: as for the task's size (auto: cached rows of the "
                        "mask matrix here), a row view per step (tasks of more than 65536 states), "
                        "a fresh array per step (mask matrix over 64 MiB)")
    parser.add_argument("--quick", action="store_true", help="a smoke run: 2000 steps, 2 rounds")
    args = parser.parse_args(argv)
    if args.quick:
        args.steps, args.rounds = 2_000, 2
    if args.masks == "view":
        rmdp._rmdp._set_mask_limits(cached_states=0)
    elif args.masks == "fresh":
        rmdp._rmdp._set_mask_limits(matrix_bytes=0)
    for name in args.tasks.split(","):
        if name not in TASKS:
            parser.error(f"unknown task {name!r}; known: {', '.join(TASKS)}")
        path, parameters = TASKS[name]
        task = rmdp.Domain(str(SOURCE_DIR / path)).compile(**parameters)
        measure(name, task, args.steps, args.rounds, args.seed)
    return 0


if __name__ == "__main__":
    sys.exit(main())

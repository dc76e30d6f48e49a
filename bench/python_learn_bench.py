#!/usr/bin/env python3
"""rmdp.learn against the same learning through the C++ API (target: Python within 5%).

Both sides do the same work with the same settings: abstract the task with the default settings
and run experiment::run_experiment (rmdp.learn given a Task does both; rmdp_learn_api_bench does
both in C++). Each side compiles the task once, untimed. The repetitions are interleaved
(Python, C++, Python, ...); each side's median wall and CPU seconds are printed, then the ratios
Python / C++, and the ratio of run_experiment's own wall time (inside the library) on both sides.
Both sides must report the same total steps, which is checked. Pin the run to one
core for stable numbers (the C++ program inherits the affinity):

    PYTHONPATH=build/rel/python taskset -c 1 /usr/bin/python3 bench/python_learn_bench.py \\
        --binary build/rel/bench/rmdp_learn_api_bench

The Python side's time is measured around the call, so it includes what the binding adds: the
argument conversion, the worker thread and the signal polls of run_interruptibly, and the result
object, and reading each run's episodes through their views (what the C++ API hands out). The
(runs, episodes) copy of LearningResult.statistics, which the C++ API has no counterpart of, is
timed apart. The binding's part alone, the
call's wall time less the library's own (LearningResult.wall_seconds), is printed too: on a shared
machine it is the figure that the other processes disturb least.
"""

import argparse
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import rmdp

SOURCE_ROOT = pathlib.Path(__file__).resolve().parents[1]


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=str(SOURCE_ROOT / "build" / "dev" / "bench" /
                                                "rmdp_learn_api_bench"),
                        help="the C++ side, rmdp_learn_api_bench")
    parser.add_argument("--domain", default=str(SOURCE_ROOT / "domains" / "navigation.rmdp"))
    parser.add_argument("--goal", default="4", help="the navigation task's goal (4)")
    parser.add_argument("--algorithm", default="s2l", choices=("sarsa", "active", "passive", "s2l"))
    parser.add_argument("--episodes", type=int, default=50000)
    parser.add_argument("--runs", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repetitions", type=int, default=11, help="timed repetitions per side")
    return parser.parse_args()


def python_side(task, arguments):
    """(wall, cpu, steps, binding's own wall time, statistics matrices' wall time)."""
    wall_start, cpu_start = time.perf_counter(), time.process_time()
    result = rmdp.learn(task, algorithm=arguments.algorithm, episodes=arguments.episodes,
                        runs=arguments.runs, seed=arguments.seed)
    # What the C++ API hands out, each run's records, read through their views.
    per_run = [run.episodes["discounted_return"] for run in result.runs]
    total = sum(float(returns.sum()) for returns in per_run)
    cpu, wall = time.process_time() - cpu_start, time.perf_counter() - wall_start
    matrices_start = time.perf_counter()
    returns = result.statistics["discounted_return"]
    matrices = time.perf_counter() - matrices_start
    assert returns.shape == (arguments.runs, arguments.episodes) and np.isfinite(total)
    assert all(np.array_equal(row, view) for row, view in zip(returns, per_run, strict=True))
    return wall, cpu, result.total_steps, wall - result.wall_seconds, matrices, result.wall_seconds


def cpp_side(arguments):
    completed = subprocess.run(
        [arguments.binary, "--domain", arguments.domain, "-t", f"goal={arguments.goal}",
         "--algorithm", arguments.algorithm, "--episodes", str(arguments.episodes), "--runs",
         str(arguments.runs), "--seed", str(arguments.seed)],
        capture_output=True, text=True, check=True)
    fields = completed.stdout.split()
    return float(fields[1]), float(fields[3]), int(fields[5]), float(fields[7])


def main():
    arguments = parse_arguments()
    task = rmdp.Domain(arguments.domain).compile(goal=arguments.goal)
    python_side(task, arguments)  # warm-up: page faults, the module's first calls
    times = {"python": [], "c++": []}
    for repetition in range(arguments.repetitions):
        # Alternately first, so that neither side always runs on a machine the other just warmed.
        if repetition % 2 == 0:
            python = python_side(task, arguments)
            cpp = cpp_side(arguments)
        else:
            cpp = cpp_side(arguments)
            python = python_side(task, arguments)
        if python[2] != cpp[2]:
            sys.exit(f"not the same work: Python made {python[2]} steps, C++ {cpp[2]}")
        times["python"].append(python)
        times["c++"].append(cpp)
        print(f"repetition {repetition + 1}: Python {python[0]:.4f} s (cpu {python[1]:.4f}), "
              f"C++ {cpp[0]:.4f} s (cpu {cpp[1]:.4f}), {python[2]} steps", flush=True)
    medians = {side: (statistics.median(t[0] for t in rows), statistics.median(t[1] for t in rows))
               for side, rows in times.items()}
    steps = times["python"][0][2]
    outside = statistics.median(t[3] for t in times["python"])
    matrices = statistics.median(t[4] for t in times["python"])
    library = {side: statistics.median(t[-1] for t in rows) for side, rows in times.items()}
    print(f"{arguments.algorithm}, {arguments.runs} runs x {arguments.episodes} episodes, "
          f"{steps} steps on goal {arguments.goal}")
    for side, (wall, cpu) in medians.items():
        print(f"  {side:6s} median {wall:.4f} s wall, {cpu:.4f} s cpu, "
              f"{steps / wall / 1e6:.2f} M steps/s")
    print(f"  the binding's own time (rmdp.learn's wall time less run_experiment's): median "
          f"{1e3 * outside:.2f} ms, {100 * outside / medians['python'][0]:.2f}% of the call")
    print(f"  LearningResult.statistics, the (runs, episodes) copy made on first use (not in the "
          f"times above): median {1e3 * matrices:.2f} ms")
    print(f"  run_experiment alone (ExperimentResult::wall_seconds): Python {library['python']:.4f} s, "
          f"C++ {library['c++']:.4f} s, ratio {library['python'] / library['c++']:.3f}")
    print(f"ratio Python / C++: {medians['python'][0] / medians['c++'][0]:.3f} wall, "
          f"{medians['python'][1] / medians['c++'][1]:.3f} cpu (target <= 1.05)")


if __name__ == "__main__":
    main()

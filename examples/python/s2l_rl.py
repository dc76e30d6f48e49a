#!/usr/bin/env python3
"""S2L-RL with a past abstract policy, run from Python (Section 4 of the paper, Algorithm 4).

1. Learn on a source task of the navigation domain (goal 12 by default) with S2L-RL and save the
   abstract policy greedy in its Q_ab to a policy file.
2. On a target task (goal 4), run S2L-RL twice with the same seed: without past policies, and with
   the saved one as pi_past.
3. Write the per-episode mean discounted return over the runs of both to a CSV file, and, when
   gnuplot is on PATH, a PNG of the two curves drawn by a gnuplot script written next to it.

Everything is computed by the C++ library (rmdp.learn); Python only averages and writes files.

    PYTHONPATH=build/dev/python /usr/bin/python3 examples/python/s2l_rl.py --episodes 300 --runs 10
"""

import argparse
import csv
import pathlib
import shutil
import subprocess
import sys

import numpy as np

import rmdp

SOURCE_ROOT = pathlib.Path(__file__).resolve().parents[2]


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--domain", default=str(SOURCE_ROOT / "domains" / "navigation.rmdp"),
                        help="the navigation domain file (default: the shipped one)")
    parser.add_argument("--source-goal", default="12", help="goal of the source task (12)")
    parser.add_argument("--target-goal", default="4", help="goal of the target task (4)")
    parser.add_argument("--source-episodes", type=int, default=None,
                        help="episodes on the source task (default: --episodes)")
    parser.add_argument("--episodes", type=int, default=300, help="episodes per run, K (300)")
    parser.add_argument("--runs", type=int, default=10, help="runs on the target task, R (10)")
    parser.add_argument("--max-steps", type=int, default=None,
                        help="steps per episode at most, H (the task's horizon)")
    parser.add_argument("--seed", type=int, default=1, help="master seed (1)")
    parser.add_argument("--jobs", type=int, default=1, help="threads (1); results do not depend on it")
    parser.add_argument("--out", default="s2l-rl-out", help="output folder (s2l-rl-out)")
    parser.add_argument("--no-plot", action="store_true", help="write no gnuplot script or PNG")
    return parser.parse_args(argv)


GNUPLOT_SCRIPT = """\
set terminal pngcairo size 800,500
set output '{png}'
set datafile separator ','
set key autotitle columnhead bottom right
set xlabel 'episode'
set ylabel 'mean discounted return ({runs} runs)'
set title 'S2L-RL on goal {target}, with and without the policy learned on goal {source}'
plot '{csv}' using 1:2 with lines lw 2, '' using 1:3 with lines lw 2
"""


def plot(csv_path, arguments):
    """Draws the CSV with gnuplot when it is on PATH; returns the PNG's path or None."""
    gnuplot = shutil.which("gnuplot")
    if gnuplot is None or arguments.no_plot:
        return None
    png = csv_path.with_suffix(".png")
    script = csv_path.with_suffix(".gp")
    script.write_text(GNUPLOT_SCRIPT.format(png=png.name, csv=csv_path.name, runs=arguments.runs,
                                            target=arguments.target_goal,
                                            source=arguments.source_goal), encoding="utf-8")
    subprocess.run([gnuplot, script.name], cwd=csv_path.parent, check=True)
    return png


def main(argv=None):
    arguments = parse_arguments(argv)
    out = pathlib.Path(arguments.out)
    out.mkdir(parents=True, exist_ok=True)
    domain = rmdp.Domain(arguments.domain)
    source = domain.compile(goal=arguments.source_goal)
    target = domain.compile(goal=arguments.target_goal)
    common = dict(algorithm="s2l", max_steps=arguments.max_steps, seed=arguments.seed,
                  jobs=arguments.jobs)

    # The source task: one run; its final Q_ab becomes the past policy.
    learned = rmdp.learn(source, episodes=arguments.source_episodes or arguments.episodes, runs=1,
                         **common)
    policy = out / f"goal{arguments.source_goal}.policy.json"
    rmdp.save_policy(policy, source, learned.runs[0].abstract_q)
    label, bound = rmdp.bind_policy(policy, target)
    print(f"saved {policy}: known in {bound['known_states']} of the target's abstract states")

    # The target task, with the same seed: the runs differ only by the past policy.
    alone = rmdp.learn(target, episodes=arguments.episodes, runs=arguments.runs, **common)
    reuse = rmdp.learn(target, episodes=arguments.episodes, runs=arguments.runs,
                       past_policies=[policy], **common)
    curves = {
        "without_reuse": alone.statistics["discounted_return"].mean(axis=0),
        "with_reuse": reuse.statistics["discounted_return"].mean(axis=0),
    }
    csv_path = out / "s2l_rl.csv"
    with open(csv_path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(["episode", *curves])
        for episode in range(arguments.episodes):
            writer.writerow([episode, *(repr(float(curve[episode])) for curve in curves.values())])

    past_share = np.mean(reuse.statistics["policy"] == reuse.policy_names.index("past"))
    for name, curve in curves.items():
        print(f"{name}: mean discounted return {curve.mean():.4f} over {arguments.episodes} "
              f"episodes x {arguments.runs} runs")
    print(f"the past policy {label} was followed in {100 * past_share:.1f}% of the episodes")
    print(f"wrote {csv_path}")
    png = plot(csv_path, arguments)
    if png is not None:
        print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

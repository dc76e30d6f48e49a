"""examples/python/q_learning.py, run as a user runs it: it learns the navigation task (the greedy
policy of its Q table reaches the goal, later episodes return more than the first ones), writes its
CSV and is reproducible from its seed."""

import csv
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLE = SOURCE_DIR / "examples" / "python" / "q_learning.py"


def run(*args):
    completed = subprocess.run([sys.executable, str(EXAMPLE), *args], env=dict(os.environ),
                               capture_output=True, text=True, timeout=300, check=False)
    assert completed.returncode == 0, completed.stderr
    return completed.stdout


def read_csv(path):
    with open(path, newline="") as rows:
        return list(csv.DictReader(rows))


def test_q_learning_learns_the_navigation_task(tmp_path):
    # Seeds 0-5 all reach the goal in 20 of 20 greedy episodes after 200 episodes, with the mean
    # return of the last 20 episodes at 0.29-0.38 against 0.00-0.10 for the first 20.
    out = tmp_path / "returns.csv"
    stdout = run("--episodes", "200", "--seed", "3", "--print-every", "50", "--csv", str(out))
    rows = read_csv(out)
    assert [int(row["episode"]) for row in rows] == list(range(1, 201))
    returns = [float(row["return"]) for row in rows]
    assert all(0.0 <= r <= 1.0 for r in returns)
    first, last = sum(returns[:20]) / 20, sum(returns[-20:]) / 20
    assert last > first + 0.1, (first, last)
    # Every episode that paid the goal reward reached the goal, and one that did not ran to H.
    for row in rows:
        assert (float(row["return"]) > 0) == (row["goal"] == "1")
        if row["goal"] == "0":
            assert row["steps"] == "500"
    greedy = re.search(r"greedy policy: goal in (\d+) of 20 episodes", stdout)
    assert greedy and int(greedy.group(1)) >= 18, stdout
    assert "episode   200" in stdout and "episode    50" in stdout


def test_q_learning_is_reproducible_from_its_seed(tmp_path):
    args = ["--domain", str(SOURCE_DIR / "tests/5_applications/cli/data/corridor.rmdp"),
            "--episodes", "40", "--eval-episodes", "5"]
    run(*args, "--seed", "1", "--csv", str(tmp_path / "a.csv"))
    run(*args, "--seed", "1", "--csv", str(tmp_path / "b.csv"))
    run(*args, "--seed", "2", "--csv", str(tmp_path / "c.csv"))
    a, b, c = (read_csv(tmp_path / name) for name in ("a.csv", "b.csv", "c.csv"))
    assert a == b
    assert a != c
    # The corridor's goal is two successful moves away: every episode reaches it within H = 50.
    assert all(row["goal"] == "1" and 2 <= int(row["steps"]) <= 50 for row in a)

"""examples/python/s2l_rl.py runs on a small setting and writes its policy, CSV and plot."""

import csv
import math
import shutil
import subprocess
import sys

import numpy as np

import rmdp
from conftest import source_path


def test_the_s2l_rl_example_writes_the_curves(tmp_path, navigation):
    out = tmp_path / "out"
    completed = subprocess.run(
        [sys.executable, source_path("examples/python/s2l_rl.py"), "--episodes", "15", "--runs",
         "2", "--source-episodes", "20", "--max-steps", "150", "--seed", "3", "--out", str(out)],
        capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    assert "wrote" in completed.stdout

    policy = out / "goal12.policy.json"
    assert rmdp.load_policy(policy).task["goal"] == "12"

    with open(out / "s2l_rl.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["episode", "without_reuse", "with_reuse"]
    assert [int(row[0]) for row in rows[1:]] == list(range(15))
    values = np.array([[float(v) for v in row[1:]] for row in rows[1:]])
    assert np.isfinite(values).all() and (values >= 0).all() and (values <= 1).all()

    # The curves are the means over the runs of the same learning from Python.
    alone = rmdp.learn(navigation, algorithm="s2l", episodes=15, runs=2, seed=3, max_steps=150)
    assert np.array_equal(values[:, 0], alone.statistics["discounted_return"].mean(axis=0))
    reuse = rmdp.learn(navigation, algorithm="s2l", episodes=15, runs=2, seed=3, max_steps=150,
                       past_policies=[policy])
    assert np.array_equal(values[:, 1], reuse.statistics["discounted_return"].mean(axis=0))

    png = out / "s2l_rl.png"
    if shutil.which("gnuplot"):
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert (out / "s2l_rl.gp").exists()
    else:
        assert not png.exists()


def test_the_example_can_skip_the_plot(tmp_path):
    out = tmp_path / "out"
    completed = subprocess.run(
        [sys.executable, source_path("examples/python/s2l_rl.py"), "--episodes", "3", "--runs", "1",
         "--max-steps", "50", "--out", str(out), "--no-plot"],
        capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    assert (out / "s2l_rl.csv").exists()
    assert not (out / "s2l_rl.png").exists()
    assert not math.isnan(float(open(out / "s2l_rl.csv").read().splitlines()[1].split(",")[1]))

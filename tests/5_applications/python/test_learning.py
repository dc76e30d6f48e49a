"""rmdp.learn: the learners of the C++ library from Python, bit for bit the results of `rmdp learn`."""

import csv
import json
import math
import os
import pathlib
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import rmdp
from conftest import source_path

FIELDS = ("episode", "policy", "past_index", "steps", "total_reward", "discounted_return",
          "goal_reached", "truncated", "grounding_fallbacks", "groundings", "absent_fallbacks",
          "concrete_value", "abstract_value")


def built_program(relative, what):
    """A program of the build folder (RMDP_BINARY_DIR, as CTest sets it), or a skip when that
    build has not made it."""
    build = pathlib.Path(os.environ.get("RMDP_BINARY_DIR", pathlib.Path(__file__).parents[3] / "build" / "dev"))
    program = build / relative
    if not program.exists():
        pytest.skip(f"{what} {program} is not built")
    return str(program)


def rmdp_binary():
    return built_program("bin/rmdp", "the command line")


def run_cli(*arguments):
    completed = subprocess.run([rmdp_binary(), *arguments, "--no-progress"], capture_output=True,
                               text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    return completed.stdout


def read_episodes_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def real(text):
    return math.nan if text == "" else float(text)


def same_reals(a, b):
    """Equal bit for bit, NaN where both are NaN."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def assert_same_results(a, b):
    for name in FIELDS:
        assert same_reals(a.statistics[name], b.statistics[name]) if a.statistics[name].dtype == np.float64 \
            else np.array_equal(a.statistics[name], b.statistics[name]), name
    for run_a, run_b in zip(a.runs, b.runs, strict=True):
        assert (run_a.run, run_a.seed) == (run_b.run, run_b.seed)
        for table in ("concrete_q", "abstract_q"):
            qa, qb = getattr(run_a, table), getattr(run_b, table)
            assert (qa is None) == (qb is None)
            if qa is not None:
                assert same_reals(qa, qb), table
        assert same_reals(run_a.policy_values, run_b.policy_values)
        assert np.array_equal(run_a.policy_counts, run_b.policy_counts)


def assert_matches_csv(result, rows):
    statistics = result.statistics
    runs, episodes = statistics["steps"].shape
    assert len(rows) == runs * episodes
    names = result.policy_names
    for i, row in enumerate(rows):
        r, e = divmod(i, episodes)
        assert int(row["run"]) == result.runs[r].run
        assert int(row["seed"]) == result.runs[r].seed
        assert int(row["episode"]) == statistics["episode"][r, e] == e
        policy = names[statistics["policy"][r, e]]
        if policy == "past":
            policy += str(statistics["past_index"][r, e] + 1)
        assert row["policy"] == policy
        assert int(row["steps"]) == statistics["steps"][r, e]
        assert int(row["goal"]) == statistics["goal_reached"][r, e]
        assert int(row["truncated"]) == statistics["truncated"][r, e]
        assert int(row["groundings"]) == statistics["groundings"][r, e]
        assert int(row["grounding_fallbacks"]) == statistics["grounding_fallbacks"][r, e]
        assert int(row["absent_fallbacks"]) == statistics["absent_fallbacks"][r, e]
        for column, name in (("return", "total_reward"), ("discounted_return", "discounted_return"),
                             ("concrete_value", "concrete_value"), ("abstract_value", "abstract_value")):
            assert same_reals(real(row[column]), statistics[name][r, e]), (column, r, e)


@pytest.fixture(scope="module")
def navigation_goal12():
    return rmdp.Domain(source_path("domains/navigation.rmdp")).compile(goal=12)


def test_sarsa_equals_the_command_line_bit_for_bit(corridor, corridor_path, tmp_path):
    run_cli("learn", corridor_path, "--algo", "sarsa", "--episodes", "40", "--runs", "3",
            "--seed", "11", "--eval-every", "7", "--epsilon", "0.3", "-o", str(tmp_path / "out"))
    result = rmdp.learn(corridor, algorithm="sarsa", episodes=40, runs=3, seed=11, eval_every=7,
                        epsilon=0.3)
    assert_matches_csv(result, read_episodes_csv(tmp_path / "out" / "episodes.csv"))
    summary = json.loads((tmp_path / "out" / "summary.json").read_text(encoding="utf-8"))
    assert result.optimal_value == summary["values"]["optimal"]
    for key, value in summary["settings"].items():
        assert result.settings[key] == value, key
    assert result.total_steps == summary["totals"]["steps"] == result.statistics["steps"].sum()


@pytest.mark.parametrize("algorithm", ["sarsa", "active", "passive", "s2l"])
def test_every_q_table_equals_the_cpp_apis_bit_for_bit(navigation, tmp_path, algorithm):
    # The command line writes no Q table: the C++ side of the learning benchmark runs
    # run_experiment with the same settings and writes every run's final tables.
    binary = built_program("bench/rmdp_learn_api_bench", "the learning benchmark")
    tables = tmp_path / "q.f64"
    completed = subprocess.run(
        [binary, "--domain", source_path("domains/navigation.rmdp"), "--algorithm", algorithm,
         "--episodes", "40", "--runs", "3", "--seed", "9", "--max-steps", "150", "--q-out",
         str(tables)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    result = rmdp.learn(navigation, algorithm=algorithm, episodes=40, runs=3, seed=9, max_steps=150)
    python_tables = [q.ravel() for run in result.runs for q in (run.concrete_q, run.abstract_q)
                     if q is not None]
    expected = np.fromfile(tables, dtype=np.float64)
    assert expected.size == sum(q.size for q in python_tables)
    assert np.concatenate(python_tables).tobytes() == expected.tobytes()


def test_s2l_equals_the_command_line_with_its_saved_q_ab(navigation, tmp_path):
    navigation_file = source_path("domains/navigation.rmdp")
    policy = tmp_path / "cli.policy.json"
    run_cli("learn", navigation_file, "--algo", "s2l", "--episodes", "30", "--runs", "2",
            "--seed", "5", "--max-steps", "200", "-o", str(tmp_path / "out"),
            "--save-abstract-policy", str(policy))
    result = rmdp.learn(navigation, algorithm="s2l", episodes=30, runs=2, seed=5, max_steps=200)
    assert_matches_csv(result, read_episodes_csv(tmp_path / "out" / "episodes.csv"))
    # The command line saved the first run's Q_ab (shortest round-trip reals): the same file from
    # Python's Q_ab means the same values bit for bit.
    q_ab = result.runs[0].abstract_q
    record = rmdp.load_policy(policy)
    assert len(record.states) == q_ab.shape[0]
    python_policy = tmp_path / "python.policy.json"
    rmdp.save_policy(python_policy, navigation, q_ab)
    assert python_policy.read_bytes() == policy.read_bytes()
    # And a Q_ab one ulp away somewhere gives another file.
    changed = q_ab.copy()
    explored = np.flatnonzero(changed != 0.0)[0]
    changed.flat[explored] = np.nextafter(changed.flat[explored], np.inf)
    rmdp.save_policy(python_policy, navigation, changed)
    assert python_policy.read_bytes() != policy.read_bytes()


def test_the_results_do_not_depend_on_the_number_of_threads(navigation):
    one = rmdp.learn(navigation, algorithm="s2l", episodes=20, runs=4, seed=3, jobs=1, max_steps=150)
    two = rmdp.learn(navigation, algorithm="s2l", episodes=20, runs=4, seed=3, jobs=2, max_steps=150)
    assert_same_results(one, two)
    assert one.settings["jobs"] == 1 and two.settings["jobs"] == 2


def test_runs_split_by_first_run_equal_one_experiment(corridor):
    whole = rmdp.learn(corridor, algorithm="passive", episodes=15, runs=4, seed=9)
    first = rmdp.learn(corridor, algorithm="passive", episodes=15, runs=2, seed=9)
    second = rmdp.learn(corridor, algorithm="passive", episodes=15, runs=2, first_run=2, seed=9)
    assert [run.run for run in second.runs] == [2, 3]
    for name in FIELDS:
        joined = np.concatenate([first.statistics[name], second.statistics[name]])
        assert np.array_equal(joined, whole.statistics[name], equal_nan=joined.dtype == np.float64)
    for part, run in zip(first.runs + second.runs, whole.runs, strict=True):
        assert part.seed == run.seed
        assert same_reals(part.concrete_q, run.concrete_q)
        assert same_reals(part.abstract_q, run.abstract_q)


def test_a_different_seed_gives_different_episodes(corridor):
    a = rmdp.learn(corridor, algorithm="sarsa", episodes=30, seed=1)
    b = rmdp.learn(corridor, algorithm="sarsa", episodes=30, seed=2)
    assert a.runs[0].seed != b.runs[0].seed
    assert not np.array_equal(a.statistics["steps"], b.statistics["steps"])


@pytest.mark.parametrize("keywords, setting", [
    ({"learning_rate": 1.5}, "learning_rate"),
    ({"episodes": 0}, "episodes"),
    ({"runs": 0}, "runs"),
    ({"jobs": 0}, "jobs"),
    ({"algorithm": "nope"}, "algorithm"),
    ({"discount": 1.0}, "discount"),
    ({"epsilon": -0.1}, "epsilon"),
    ({"trace_decay": 2.0}, "trace_decay"),
    ({"trace_cutoff": 0.5}, "trace_cutoff"),
    ({"initial_q": math.inf}, "initial_q"),
    ({"initial_temperature": math.nan}, "initial_temperature"),
    ({"temperature_step": math.inf}, "temperature_step"),
    ({"max_steps": 0}, "max_steps"),
    ({"memory_budget": 1}, "memory_budget"),
])
def test_a_bad_setting_raises_settings_error_naming_the_keyword(corridor, keywords, setting):
    with pytest.raises(rmdp.SettingsError) as raised:
        rmdp.learn(corridor, episodes=keywords.pop("episodes", 5), **keywords)
    assert raised.value.setting == setting
    assert str(raised.value).startswith(setting + " ")
    assert isinstance(raised.value, ValueError)


def test_arguments_of_the_wrong_type(corridor):
    with pytest.raises(TypeError, match="rmdp.Task or rmdp.Abstraction"):
        rmdp.learn("domains/navigation.rmdp", episodes=5)
    with pytest.raises(TypeError, match="past_policies"):
        rmdp.learn(corridor, episodes=5, past_policies="one.policy.json")
    with pytest.raises(TypeError):
        rmdp.learn(corridor, episodes=2.5)
    with pytest.raises(TypeError):
        rmdp.learn(corridor, 5)  # every setting is a keyword


def test_eval_every_evaluates_the_first_every_kth_and_the_last_episode(corridor):
    result = rmdp.learn(corridor, algorithm="s2l", episodes=25, runs=2, eval_every=10)
    evaluated = np.zeros(25, dtype=bool)
    evaluated[[0, 9, 19, 24]] = True
    for name in ("concrete_value", "abstract_value"):
        values = result.statistics[name]
        assert np.isfinite(values[:, evaluated]).all(), name
        assert np.isnan(values[:, ~evaluated]).all(), name
    assert isinstance(result.optimal_value, float)
    # No greedy policy is worth more than V*.
    assert (result.statistics["concrete_value"][:, evaluated] <= result.optimal_value + 1e-9).all()


def test_without_evaluation_there_is_no_value(corridor):
    result = rmdp.learn(corridor, algorithm="active", episodes=5)
    assert result.optimal_value is None
    assert np.isnan(result.statistics["concrete_value"]).all()
    assert np.isnan(result.statistics["abstract_value"]).all()


@pytest.mark.parametrize("algorithm, concrete, abstract", [
    ("sarsa", True, False), ("active", False, True), ("passive", True, True), ("s2l", True, True)])
def test_each_learner_has_its_tables(navigation, algorithm, concrete, abstract):
    result = rmdp.learn(navigation, algorithm=algorithm, episodes=20)
    run = result.runs[0]
    assert result.statistics["goal_reached"].any()  # the only reward: Q != 0 from then on
    if concrete:
        assert run.concrete_q.shape == (navigation.num_states, navigation.num_actions)
        assert run.concrete_q.dtype == np.float64
        assert np.abs(run.concrete_q).max() > 0.0
    else:
        assert run.concrete_q is None
    if abstract:
        assert run.abstract_q.shape == (24, 10)  # |S_ab| x |A_ab| of navigation (docs/cli.md)
        assert np.abs(run.abstract_q).max() > 0.0
    else:
        assert run.abstract_q is None
    assert result.settings["algorithm"] == algorithm
    assert len(run.policy_values) == (2 if algorithm == "s2l" else 0)
    if algorithm == "s2l":
        assert run.policy_counts.sum() == 20
    policies = result.statistics["policy"]
    assert policies.dtype == np.uint8
    if algorithm != "s2l":
        expected = "abstract" if algorithm == "active" else "concrete"
        assert (policies == result.policy_names.index(expected)).all()


def test_the_arrays_are_read_only_and_keep_the_result_alive(corridor):
    result = rmdp.learn(corridor, algorithm="s2l", episodes=10, runs=2)
    run = result.runs[1]
    q = run.concrete_q
    episodes = run.episodes
    statistics = result.statistics
    expected_steps = statistics["steps"][1].copy()
    expected_q = q.copy()
    del result, run
    assert np.array_equal(episodes["steps"], expected_steps)
    assert np.array_equal(q, expected_q)
    for array in (q, episodes["steps"], statistics["steps"]):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array[0] = 1


def test_statistics_have_every_field_as_runs_by_episodes(corridor):
    result = rmdp.learn(corridor, algorithm="s2l", episodes=12, runs=3, seed=4)
    assert set(result.statistics) == set(FIELDS)
    dtypes = {"policy": np.uint8, "goal_reached": np.bool_, "truncated": np.bool_,
              "total_reward": np.float64, "discounted_return": np.float64,
              "concrete_value": np.float64, "abstract_value": np.float64}
    for name, array in result.statistics.items():
        assert array.shape == (3, 12), name
        assert array.dtype == dtypes.get(name, np.int64), name
    for r, run in enumerate(result.runs):
        assert run.run == r
        for name in FIELDS:
            view = run.episodes[name]
            assert view.shape == (12,)
            assert np.array_equal(view, result.statistics[name][r], equal_nan=view.dtype == np.float64)
    assert np.array_equal(result.statistics["episode"], np.tile(np.arange(12), (3, 1)))
    # A goal ends an episode, the horizon truncates it: never both.
    assert not (result.statistics["goal_reached"] & result.statistics["truncated"]).any()
    assert result.total_steps == result.statistics["steps"].sum()
    assert result.wall_seconds > 0.0


def test_s2l_reuses_a_saved_past_policy(navigation, navigation_goal12, tmp_path):
    source = rmdp.learn(navigation_goal12, algorithm="s2l", episodes=40, seed=2, max_steps=200)
    policy = tmp_path / "goal12.policy.json"
    rmdp.save_policy(policy, navigation_goal12, source.runs[0].abstract_q)
    result = rmdp.learn(navigation, algorithm="s2l", episodes=30, runs=2, seed=2, max_steps=200,
                        past_policies=[policy])
    assert result.settings["past_policies"] == [str(policy)]
    assert result.settings["initial_temperature"] == 10.0  # the paper's tau0 with reuse
    assert len(result.past_policies) == 1 and "goal12.policy.json" in result.past_policies[0]
    for run in result.runs:
        assert len(run.policy_values) == 3  # pi_c, pi_ab, the past policy
        assert run.policy_counts.sum() == 30
    past = result.statistics["policy"] == result.policy_names.index("past")
    assert past.any()
    assert (result.statistics["past_index"][past] == 0).all()
    # The past policy is followed by grounding its abstract actions.
    assert result.statistics["groundings"][past].sum() > 0
    # The same run without it differs.
    alone = rmdp.learn(navigation, algorithm="s2l", episodes=30, runs=2, seed=2, max_steps=200)
    assert not np.array_equal(alone.statistics["policy"], result.statistics["policy"])


def test_past_policies_that_cannot_be_used(corridor, navigation, tmp_path):
    with pytest.raises(FileNotFoundError):
        rmdp.learn(navigation, episodes=5, past_policies=[tmp_path / "missing.json"])
    bad = tmp_path / "bad.json"
    bad.write_text("{not json", encoding="utf-8")
    with pytest.raises(rmdp.PolicyFileError, match="bad.json"):
        rmdp.learn(navigation, episodes=5, past_policies=[bad])
    # A policy of another domain.
    corridor_policy = tmp_path / "corridor.json"
    rmdp.save_policy(corridor_policy, corridor, rmdp.learn(corridor, algorithm="active",
                                                             episodes=5).runs[0].abstract_q)
    with pytest.raises(rmdp.PolicyFileError, match="corridor"):
        rmdp.learn(navigation, episodes=5, past_policies=[corridor_policy])
    with pytest.raises(rmdp.SettingsError) as raised:
        rmdp.learn(corridor, algorithm="sarsa", episodes=5, past_policies=[corridor_policy])
    assert raised.value.setting == "algorithm"


def test_ctrl_c_stops_a_long_learning_run(navigation):
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(rmdp.Interrupted) as raised:
            rmdp.learn(navigation, algorithm="s2l", episodes=10_000_000, runs=2, jobs=2)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10.0
    assert "stopped" in str(raised.value)
    assert isinstance(raised.value.__cause__, KeyboardInterrupt)


def test_other_threads_run_while_learning(navigation):
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        rmdp.learn(navigation, algorithm="sarsa", episodes=40_000)  # about 0.5 s
    finally:
        stop.set()
        ticker.join()
    assert len(ticks) > 20


def test_the_settings_repeat_the_experiment(corridor):
    result = rmdp.learn(corridor, algorithm="s2l", episodes=12, runs=2, seed=21, epsilon=0.1,
                        temperature_step=0.5)
    settings = result.settings
    assert settings["discount"] == corridor.discount  # the task's, resolved
    assert settings["max_steps"] == corridor.horizon  # as applied
    assert settings["initial_temperature"] == 0.0  # the paper's tau0 without reuse
    assert (settings["epsilon"], settings["temperature_step"], settings["seed"]) == (0.1, 0.5, 21)
    assert_same_results(rmdp.learn(corridor, **settings), result)


def resident_bytes():
    with open("/proc/self/statm", encoding="ascii") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_results_are_freed_with_their_last_array(navigation):
    def learn_and_drop():
        result = rmdp.learn(navigation, algorithm="s2l", episodes=3000, max_steps=100)
        views = result.runs[0].episodes, result.runs[0].concrete_q, result.statistics
        del result
        return views[1][0, 0]

    for _ in range(5):
        learn_and_drop()
    before = resident_bytes()
    for _ in range(40):
        learn_and_drop()
    # Each result holds its 3000 episode records, Q, Q_ab and the statistics copy: kept, 40 of them
    # add about 48 MB.
    assert resident_bytes() - before < 10 * 2**20

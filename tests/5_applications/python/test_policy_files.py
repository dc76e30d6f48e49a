"""rmdp.save_policy, rmdp.load_policy, rmdp.bind_policy: abstract policy files from Python."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import rmdp
from conftest import source_path


def numbered_q_ab(learned):
    """A Q_ab of the shape of `learned` whose value names its place: 100 sigma + alpha."""
    rows, columns = learned.shape
    return (100.0 * np.arange(rows)[:, None] + np.arange(columns)[None, :]).astype(np.float64)


@pytest.fixture(scope="module")
def navigation_q_ab(navigation):
    return rmdp.learn(navigation, algorithm="active", episodes=10, max_steps=100).runs[0].abstract_q


def test_save_then_load_gives_the_values_and_the_greedy_sets(navigation, navigation_q_ab, tmp_path):
    q_ab = numbered_q_ab(navigation_q_ab)
    path = tmp_path / "numbered.policy.json"
    rmdp.save_policy(path, navigation, q_ab)
    record = rmdp.load_policy(path)
    assert record.path == str(path)
    assert record.format_version == 2
    assert record.domain == "navigation"
    assert record.task == navigation.parameters
    assert record.settings["abstracted_types"] is None
    assert record.settings["semantics"] == "variant"
    assert record.settings["substitution"] == "plain"
    assert len(record) == len(record.states) == q_ab.shape[0]
    # The states in sigma id order, each with its explored alphas in id order and their values.
    for sigma, (state, actions, greedy) in enumerate(record.states):
        assert isinstance(state, str) and state
        alphas = []
        for action, q in actions:
            assert isinstance(action, str)
            assert q == q_ab[sigma, int(q) % 100]
            assert int(q) // 100 == sigma
            alphas.append(int(q) % 100)
        assert alphas == sorted(alphas)
        if actions:
            assert greedy == [max(actions, key=lambda pair: pair[1])[0]]
        else:
            assert greedy == []
    # Every sigma of navigation explores some alpha, and not every alpha.
    assert all(actions for _, actions, _ in record.states)
    assert any(len(actions) < q_ab.shape[1] for _, actions, _ in record.states)


def test_ties_are_all_in_the_greedy_set(navigation, navigation_q_ab, tmp_path):
    path = tmp_path / "zeros.policy.json"
    rmdp.save_policy(path, navigation, np.zeros_like(navigation_q_ab))
    for _, actions, greedy in rmdp.load_policy(path).states:
        assert greedy == [action for action, _ in actions]


def test_the_file_equals_the_command_lines(corridor, corridor_path, tmp_path):
    binary = pathlib.Path(os.environ.get("RMDP_BINARY_DIR", pathlib.Path(__file__).parents[3] / "build" / "dev")) / "bin" / "rmdp"
    if not binary.exists():
        pytest.skip(f"the command line {binary} is not built")
    cli_policy = tmp_path / "cli.policy.json"
    completed = subprocess.run(
        [str(binary), "learn", corridor_path, "--algo", "active", "--episodes", "25", "--seed", "8",
         "--save-abstract-policy", str(cli_policy), "--no-progress"],
        capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    result = rmdp.learn(corridor, algorithm="active", episodes=25, seed=8)
    python_policy = tmp_path / "python.policy.json"
    rmdp.save_policy(python_policy, corridor, result.runs[0].abstract_q)
    assert python_policy.read_bytes() == cli_policy.read_bytes()


def test_a_policy_binds_to_another_task_of_the_domain(navigation, navigation_q_ab, tmp_path):
    path = tmp_path / "goal4.policy.json"
    rmdp.save_policy(path, navigation, navigation_q_ab)
    label, statistics = rmdp.bind_policy(path, navigation)
    assert label.startswith("goal4.policy.json (") and "goal=4" in label
    states = len(navigation_q_ab)
    assert statistics == {"file_states": states, "matched_states": states, "known_states": states,
                          "absent_states": 0, "dropped_actions": 0}
    other = rmdp.Domain(source_path("domains/navigation.rmdp")).compile(goal=12)
    label, statistics = rmdp.bind_policy(path, other)
    assert statistics["file_states"] == states
    assert statistics["known_states"] + statistics["absent_states"] > 0
    assert statistics["matched_states"] <= states


def test_the_recorded_task_may_be_given(corridor, tmp_path):
    q_ab = rmdp.learn(corridor, algorithm="active", episodes=5).runs[0].abstract_q
    path = tmp_path / "named.policy.json"
    rmdp.save_policy(path, corridor, q_ab, task={"target": "c3", "run": 7, "note": "from Python"})
    assert rmdp.load_policy(path).task == {"target": "c3", "run": "7", "note": "from Python"}
    with pytest.raises(TypeError, match="task"):
        rmdp.save_policy(path, corridor, q_ab, task=[("target", "c3")])
    with pytest.raises(TypeError, match="note"):
        rmdp.save_policy(path, corridor, q_ab, task={"note": None})


def test_a_q_ab_of_the_wrong_shape_or_type(navigation, navigation_q_ab, tmp_path):
    path = tmp_path / "never.policy.json"
    with pytest.raises(ValueError, match=r"expected shape \(24, 10\).*got \(24, 9\)"):
        rmdp.save_policy(path, navigation, navigation_q_ab[:, :9])
    with pytest.raises(ValueError, match="shape"):
        rmdp.save_policy(path, navigation, navigation_q_ab.T)
    with pytest.raises(ValueError, match="shape"):
        rmdp.save_policy(path, navigation, navigation_q_ab.ravel())
    with pytest.raises(TypeError, match="float64"):
        rmdp.save_policy(path, navigation, navigation_q_ab.astype(np.float32))
    with pytest.raises(TypeError, match="float64"):
        rmdp.save_policy(path, navigation, np.zeros((24, 10), dtype=np.int64))
    with pytest.raises(TypeError, match="numpy array"):
        rmdp.save_policy(path, navigation, navigation_q_ab.tolist())
    with pytest.raises(TypeError, match="rmdp.Task or rmdp.Abstraction"):
        rmdp.save_policy(path, "navigation", navigation_q_ab)
    assert not path.exists()
    # A non-contiguous matrix of the right shape is read by its strides.
    wide = np.zeros((24, 20))
    wide[:, ::2] = navigation_q_ab
    rmdp.save_policy(path, navigation, wide[:, ::2])
    same = tmp_path / "same.policy.json"
    rmdp.save_policy(same, navigation, np.ascontiguousarray(navigation_q_ab))
    assert path.read_bytes() == same.read_bytes()


def test_a_non_finite_value_is_refused_and_nothing_written(navigation, navigation_q_ab, tmp_path):
    q_ab = navigation_q_ab.copy()
    q_ab[0, :] = np.nan
    path = tmp_path / "nan.policy.json"
    with pytest.raises(rmdp.PolicyFileError, match="nan.policy.json.*not finite"):
        rmdp.save_policy(path, navigation, q_ab)
    assert not path.exists()
    with pytest.raises(rmdp.PolicyFileError, match="no-such-folder"):
        rmdp.save_policy(tmp_path / "no-such-folder" / "p.json", navigation, navigation_q_ab)


def test_bad_files_raise_policy_file_error_naming_the_path(navigation, tmp_path):
    not_json = tmp_path / "broken.json"
    not_json.write_text('{"format": "rmdp-abstract-policy",', encoding="utf-8")
    with pytest.raises(rmdp.PolicyFileError, match=f'policy file "{not_json}"'):
        rmdp.load_policy(not_json)
    with pytest.raises(rmdp.PolicyFileError, match="broken.json"):
        rmdp.bind_policy(not_json, navigation)

    newer = tmp_path / "newer.json"
    text = json.loads((pathlib.Path(source_path("tests/5_applications/cli/data/navigation-rooms.policy.json"))).read_text(encoding="utf-8"))
    text["version"] = 99
    newer.write_text(json.dumps(text), encoding="utf-8")
    with pytest.raises(rmdp.PolicyFileError, match="newer.json.*version"):
        rmdp.load_policy(newer)

    with pytest.raises(FileNotFoundError):
        rmdp.load_policy(tmp_path / "missing.json")
    with pytest.raises(FileNotFoundError):
        rmdp.bind_policy(tmp_path / "missing.json", navigation)
    assert issubclass(rmdp.PolicyFileError, rmdp.Error)


def test_a_policy_of_another_domain_does_not_bind(navigation, corridor):
    corridor_policy = source_path("tests/5_applications/cli/data/corridor.policy.json")
    record = rmdp.load_policy(corridor_policy)
    assert record.domain == "corridor" and record.format_version == 1
    assert record.states == [("at(X)", [("step(X)", 0.5)], ["step(X)"])]
    with pytest.raises(rmdp.PolicyFileError, match="corridor.policy.json.*navigation"):
        rmdp.bind_policy(corridor_policy, navigation)
    # The right domain, but an action it does not have.
    with pytest.raises(rmdp.PolicyFileError, match="step"):
        rmdp.bind_policy(corridor_policy, corridor)

"""rmdp.evaluate_policy, value_iteration, greedy_policy and the residuals, against numpy."""

import gc
import threading

import numpy as np
import pytest

import rmdp

# --- numpy references, built from task.transitions alone -------------------------------------


def pair_states(task):
    """The state of every pair: p belongs to s when state_indptr[s] <= p < state_indptr[s+1]."""
    counts = np.diff(task.transitions.state_indptr.astype(np.int64))
    return np.repeat(np.arange(task.num_states), counts)


def outcome_pairs(task):
    counts = np.diff(task.transitions.indptr.astype(np.int64))
    return np.repeat(np.arange(task.num_pairs), counts)


def reference_system(task, pi):
    """Dense P_pi and R_pi of Equation (1), the terminal states' rows empty (V = 0 there)."""
    t = task.transitions
    states = pair_states(task)[outcome_pairs(task)]  # the state of every outcome
    weight = pi[outcome_pairs(task)] * t.probabilities
    p = np.zeros((task.num_states, task.num_states))
    np.add.at(p, (states, t.indices.astype(np.int64)), weight)
    r = np.zeros(task.num_states)
    np.add.at(r, states, weight * t.rewards)
    p[task.terminal] = 0.0
    r[task.terminal] = 0.0
    p[:, task.terminal] = 0.0
    return p, r


def reference_values(task, pi):
    """V^pi by a dense solve of (I - gamma P_pi) V = R_pi."""
    p, r = reference_system(task, pi)
    return np.linalg.solve(np.eye(task.num_states) - task.discount * p, r)


def uniform_pairs(task):
    counts = np.diff(task.transitions.state_indptr.astype(np.int64))
    return 1.0 / counts[pair_states(task)]


def random_pairs(task, rng):
    """A random stochastic policy over the pairs, each pi(.|s) summing to 1."""
    weights = rng.random(task.num_pairs) + 0.05
    sums = np.bincount(pair_states(task), weights=weights, minlength=task.num_states)
    return weights / sums[pair_states(task)]


def random_actions(task, rng):
    """A random deterministic policy: one allowed action per state (0 where none is allowed)."""
    actions = np.zeros(task.num_states, dtype=np.int64)
    for s in range(task.num_states):
        allowed = task.allowed_actions(s)
        if len(allowed):
            actions[s] = rng.choice(allowed)
    return actions


def one_hot_pairs(task, actions):
    t = task.transitions
    return (t.actions == actions[pair_states(task)]).astype(np.float64)


def dense(task, pi):
    """The pair distribution pi as a (num_states, num_actions) matrix, 0 outside A^s."""
    matrix = np.zeros((task.num_states, task.num_actions))
    matrix[pair_states(task), task.transitions.actions.astype(np.int64)] = pi
    return matrix


@pytest.fixture(params=["corridor", "navigation"])
def task(request, corridor, navigation):
    return {"corridor": corridor, "navigation": navigation}[request.param]


# --- V^pi -------------------------------------------------------------------------------------


def test_v_pi_equals_a_dense_numpy_solve(task):
    rng = np.random.default_rng(7)
    for pi in (uniform_pairs(task), random_pairs(task, rng),
               one_hot_pairs(task, random_actions(task, rng))):
        values = rmdp.evaluate_policy(task, pi)
        assert values.dtype == np.float64 and values.shape == (task.num_states,)
        expected = reference_values(task, pi)
        assert np.allclose(values, expected, rtol=0, atol=1e-10 * max(1.0, np.abs(expected).max()))


def test_the_corridor_under_its_only_sensible_policy_has_a_closed_form(corridor):
    # c1 -> c2 -> c3 with success 0.8: V(c2) = (0.8 (1 - 0.1) - 0.2 * 0.1) / (1 - 0.9 * 0.2) and
    # V(c1) = (-0.1 + 0.8 * 0.9 V(c2)) / (1 - 0.9 * 0.2).
    toward_goal = np.array([corridor.action_names.index(f"move({c})") for c in ("c2", "c3", "c3")])
    assert corridor.goal[2]  # the action of c3 is ignored: the episode has ended there
    values = rmdp.evaluate_policy(corridor, toward_goal)
    v2 = (0.8 * 0.9 - 0.2 * 0.1) / (1 - 0.9 * 0.2)
    v1 = (-0.1 + 0.8 * 0.9 * v2) / (1 - 0.9 * 0.2)
    assert values == pytest.approx([v1, v2, 0.0], abs=1e-12)


def test_v_pi_satisfies_the_bellman_equation(task):
    rng = np.random.default_rng(11)
    for pi in (uniform_pairs(task), random_pairs(task, rng)):
        values = rmdp.evaluate_policy(task, pi)
        scale = np.abs(values).max()
        assert rmdp.bellman_residual(task, pi, values) <= 1e-9 * scale
        # The residual sees a wrong V: the check can fail.
        wrong = values.copy()
        wrong[np.flatnonzero(~task.terminal)[0]] += 1.0
        assert rmdp.bellman_residual(task, pi, wrong) >= 1.0 - task.discount


def test_the_three_forms_of_a_policy_give_the_same_values(task):
    rng = np.random.default_rng(3)
    actions = random_actions(task, rng)
    pairs = one_hot_pairs(task, actions)
    by_actions = rmdp.evaluate_policy(task, actions)
    assert np.array_equal(by_actions, rmdp.evaluate_policy(task, pairs))
    assert np.array_equal(by_actions, rmdp.evaluate_policy(task, dense(task, pairs)))
    for dtype in (np.int32, np.uint32, np.uint64):
        assert np.array_equal(by_actions, rmdp.evaluate_policy(task, actions.astype(dtype)))
    assert np.array_equal(by_actions, rmdp.evaluate_policy(task, actions.tolist()))
    stochastic = random_pairs(task, rng)
    assert np.array_equal(rmdp.evaluate_policy(task, stochastic),
                          rmdp.evaluate_policy(task, dense(task, stochastic)))


def test_values_are_zero_in_goal_and_terminal_states(task):
    values = rmdp.evaluate_policy(task, uniform_pairs(task))
    assert task.goal.any()
    assert np.all(values[task.terminal] == 0.0)
    assert np.any(values[~task.terminal] != 0.0)


def test_policy_value_is_the_expectation_under_b0(task):
    pi = uniform_pairs(task)
    values = rmdp.evaluate_policy(task, pi)
    assert rmdp.policy_value(task, pi) == pytest.approx(float(task.initial @ values), abs=1e-15)


def test_the_uniform_policy_is_what_greedy_policy_gives_for_a_flat_q(task):
    flat = rmdp.greedy_policy(task, np.zeros((task.num_states, task.num_actions)))
    assert flat.dtype == np.float64 and flat.shape == (task.num_pairs,)
    inside = ~task.terminal[pair_states(task)]
    assert np.allclose(flat[inside], uniform_pairs(task)[inside], rtol=0, atol=1e-15)
    assert np.allclose(rmdp.evaluate_policy(task, flat),
                       rmdp.evaluate_policy(task, uniform_pairs(task)), rtol=0, atol=1e-12)


def test_the_methods_agree_within_the_accuracy_contract(navigation):
    pi = random_pairs(navigation, np.random.default_rng(5))
    lu = rmdp.evaluate_policy(navigation, pi, method="sparse_lu")
    iterative = rmdp.evaluate_policy(navigation, pi, method=rmdp.EvaluationMethod.iterative,
                                     tolerance=1e-9)
    assert np.abs(iterative - lu).max() <= 1e-9 * np.abs(lu).max()
    evaluator = rmdp.PolicyEvaluator(navigation, method="iterative")
    assert np.array_equal(evaluator.evaluate(pi), iterative)
    report = evaluator.last_report
    assert report.method == rmdp.EvaluationMethod.iterative
    assert 0.0 < report.error_bound <= 1e-9 * np.abs(lu).max()
    assert report.iterations > 0


def test_a_policy_evaluator_reuses_its_answers_bit_for_bit(navigation):
    evaluator = rmdp.PolicyEvaluator(navigation)
    assert evaluator.method == rmdp.EvaluationMethod.automatic
    pi = random_pairs(navigation, np.random.default_rng(2))
    first = evaluator.evaluate(pi)
    assert evaluator.last_report.method == rmdp.EvaluationMethod.sparse_lu
    assert not evaluator.last_report.answer_reused
    again = evaluator.evaluate(pi)
    assert evaluator.last_report.answer_reused
    assert np.array_equal(first, again)
    assert np.array_equal(first, rmdp.evaluate_policy(navigation, pi))


def test_a_policy_evaluator_can_be_shared_by_threads(navigation):
    rng = np.random.default_rng(9)
    policies = [random_pairs(navigation, rng) for _ in range(4)]
    expected = [rmdp.evaluate_policy(navigation, pi) for pi in policies]
    evaluator = rmdp.PolicyEvaluator(navigation, cached_patterns=1)
    failures = []

    def work(k):
        for _ in range(5):
            if not np.array_equal(evaluator.evaluate(policies[k]), expected[k]):
                failures.append(k)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(policies))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert failures == []


# --- V*, greedy policies ----------------------------------------------------------------------


def test_value_iteration_bounds_every_policy_and_its_greedy_policy_is_optimal(task):
    result = rmdp.value_iteration(task)
    optimal = result.values
    assert optimal.shape == (task.num_states,) and result.pair_values.shape == (task.num_pairs,)
    assert result.policy.shape == (task.num_states,)
    assert result.error_bound <= 1e-12 and result.iterations > 0
    assert np.all(optimal[task.terminal] == 0.0)
    scale = np.abs(optimal).max()
    rng = np.random.default_rng(13)
    for pi in (uniform_pairs(task), random_pairs(task, rng),
               one_hot_pairs(task, random_actions(task, rng))):
        assert np.all(rmdp.evaluate_policy(task, pi) <= optimal + 1e-9 * scale)
    # V* is the fixed point of the optimality backup, and its greedy policies attain it.
    assert rmdp.bellman_optimality_residual(task, optimal) <= 1e-9 * scale
    assert np.allclose(rmdp.evaluate_policy(task, result.policy), optimal, rtol=0,
                       atol=1e-9 * scale)
    q = np.full((task.num_states, task.num_actions), -np.inf)
    q[pair_states(task), task.transitions.actions.astype(np.int64)] = result.pair_values
    greedy = rmdp.greedy_policy(task, q)
    assert np.allclose(rmdp.evaluate_policy(task, greedy), optimal, rtol=0, atol=1e-9 * scale)
    assert rmdp.optimal_value(task) == pytest.approx(float(task.initial @ optimal), abs=1e-12)
    # A policy that is not optimal somewhere is strictly worse there: the comparison can fail.
    assert np.any(rmdp.evaluate_policy(task, uniform_pairs(task)) < optimal - 1e-6)


def test_q_star_per_pair_is_the_one_step_lookahead_of_v_star(task):
    result = rmdp.value_iteration(task)
    t = task.transitions
    pairs = outcome_pairs(task)
    next_values = np.where(task.terminal[t.indices], 0.0, result.values[t.indices])
    backup = t.probabilities * (t.rewards + task.discount * next_values)
    lookahead = np.bincount(pairs, weights=backup, minlength=task.num_pairs)
    inside = ~task.terminal[pair_states(task)]
    assert np.allclose(result.pair_values[inside], lookahead[inside], rtol=0, atol=1e-9)
    best = np.full(task.num_states, -np.inf)
    np.maximum.at(best, pair_states(task)[inside], result.pair_values[inside])
    assert np.allclose(result.values[~task.terminal], best[~task.terminal], rtol=0, atol=1e-9)


def test_greedy_policy_ignores_actions_outside_the_allowed_set_and_splits_ties(corridor):
    q = np.zeros((corridor.num_states, corridor.num_actions))
    s = 1  # c2: move(c1) and move(c3) allowed
    allowed = corridor.allowed_actions(s).tolist()
    outside = [a for a in range(corridor.num_actions) if a not in allowed]
    assert len(allowed) == 2 and outside
    q[s, outside] = 100.0
    pi = rmdp.greedy_policy(corridor, q)
    begin = corridor.transitions.state_indptr[s]
    assert pi[begin:begin + 2].tolist() == [0.5, 0.5]
    q[s, allowed[1]] = 1.0
    pi = rmdp.greedy_policy(corridor, q)
    assert pi[begin:begin + 2].tolist() == [0.0, 1.0]


def test_the_results_arrays_are_read_only_views_that_keep_the_result_alive(corridor):
    values = rmdp.value_iteration(corridor).values
    assert not values.flags.writeable and not values.flags.owndata
    expected = rmdp.value_iteration(corridor).values.copy()
    gc.collect()
    assert np.array_equal(values, expected)
    # What evaluate_policy returns belongs to the caller.
    fresh = rmdp.evaluate_policy(corridor, uniform_pairs(corridor))
    assert fresh.flags.writeable
    fresh[0] = 1.0


def test_max_goal_probability(corridor):
    result = rmdp.max_goal_probability(corridor)
    assert result.probabilities.tolist() == pytest.approx([1.0, 1.0, 1.0], abs=1e-9)
    assert result.from_initial == pytest.approx(1.0, abs=1e-9)


# --- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize("policy", [["a", "b", "c"], np.zeros(3, dtype=complex),
                                    np.ones(3, dtype=bool), [None, None, None], "uniform"])
def test_a_policy_of_the_wrong_dtype_is_a_type_error(corridor, policy):
    with pytest.raises(TypeError):
        rmdp.evaluate_policy(corridor, policy)


@pytest.mark.parametrize("shape", [(4,), (3, 2), (3, 3, 1), ()])
def test_a_policy_of_the_wrong_shape_is_a_value_error_naming_the_shapes(corridor, shape):
    with pytest.raises(ValueError, match=r"\(num_pairs,\) = \(3,\).*\(num_states, num_actions\) = "
                                         r"\(3, 3\).*\(num_states,\) = \(3,\)"):
        rmdp.evaluate_policy(corridor, np.full(shape, 0.5))
    with pytest.raises(ValueError, match=r"\(num_states,\) = \(3,\)"):
        rmdp.evaluate_policy(corridor, np.zeros(shape, dtype=np.int64))


def test_a_policy_that_is_not_a_distribution_over_the_allowed_actions_is_an_rmdp_error(corridor):
    pi = uniform_pairs(corridor)
    with pytest.raises(rmdp.Error, match="sums to"):
        rmdp.evaluate_policy(corridor, pi * 0.5)
    negative = pi.copy()
    negative[0] = -0.5
    with pytest.raises(rmdp.Error, match="not a probability"):
        rmdp.evaluate_policy(corridor, negative)
    outside = dense(corridor, pi)
    s = 0
    a = next(a for a in range(corridor.num_actions) if a not in corridor.allowed_actions(s))
    outside[s, a] = 0.25
    with pytest.raises(rmdp.Error, match="not in A\\^s of state 0"):
        rmdp.evaluate_policy(corridor, outside)
    actions = random_actions(corridor, np.random.default_rng(0))
    actions[s] = a
    with pytest.raises(rmdp.Error, match="not allowed in state 0"):
        rmdp.evaluate_policy(corridor, actions)
    actions[s] = corridor.num_actions
    with pytest.raises(IndexError):
        rmdp.evaluate_policy(corridor, actions)
    actions[s] = -1
    with pytest.raises(IndexError):
        rmdp.evaluate_policy(corridor, actions)


def test_bad_settings_and_bad_value_arrays_are_reported(corridor):
    pi = uniform_pairs(corridor)
    with pytest.raises(rmdp.SettingsError) as raised:
        rmdp.evaluate_policy(corridor, pi, method="lu")
    assert raised.value.setting == "method"
    with pytest.raises(TypeError):
        rmdp.evaluate_policy(corridor, pi, method=1)
    with pytest.raises(rmdp.SettingsError, match="^tolerance must be positive") as caught:
        rmdp.evaluate_policy(corridor, pi, tolerance=0.0)
    assert caught.value.setting == "tolerance"
    with pytest.raises(TypeError):
        rmdp.evaluate_policy(corridor, pi, direct_limit=-1)
    with pytest.raises(ValueError, match=r"\(num_states,\) = \(3,\)"):
        rmdp.bellman_residual(corridor, pi, np.zeros(4))
    with pytest.raises(TypeError):
        rmdp.bellman_residual(corridor, pi, np.zeros(3, dtype=complex))
    with pytest.raises(ValueError, match=r"\(num_states, num_actions\) = \(3, 3\)"):
        rmdp.greedy_policy(corridor, np.zeros(3))
    with pytest.raises(rmdp.Error, match="did not reach the tolerance in 1 iterations"):
        rmdp.value_iteration(corridor, max_iterations=1)

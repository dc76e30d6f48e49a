"""rmdp.Environment: the contract a Gymnasium environment checker checks (signatures, types,
spaces, masks, determinism under reset(seed=...), terminated vs truncated), that its steps follow T,
bad input, and that it neither leaks nor lets its task die."""

import gc
import math
import os
import weakref

import numpy as np
import pytest

import rmdp
from conftest import source_path

# The corridor's cells: state 0 is at(c1), 1 at(c2), 2 at(c3) (the goal); action k is move(c{k+1}).
C1, C2, C3 = 0, 1, 2


@pytest.fixture(scope="module")
def fuel():
    """Drive along 0..3 with three units of fuel: running out before cell 3 is a terminal state
    that is not a goal."""
    return rmdp.Domain(source_path("tests/5_applications/cli/data/fuel.rmdp")).compile()


@pytest.fixture
def mask_limits():
    """Restores the mask limits a test changes."""
    previous = rmdp._rmdp._set_mask_limits()
    yield
    rmdp._rmdp._set_mask_limits(*previous)


def expected_mask(task, s):
    mask = np.zeros(task.num_actions, dtype=bool)
    if not task.terminal[s]:
        mask[task.allowed_actions(s)] = True
    return mask


def random_episode(env, rng, seed=None, limit=10_000):
    """(obs, reward, terminated, truncated) of each step of one episode, with uniform allowed
    actions from `rng`."""
    obs, info = env.reset(seed=seed)
    trajectory = [(obs, 0.0, False, False)]
    for _ in range(limit):
        allowed = np.flatnonzero(info["action_mask"])
        obs, reward, terminated, truncated, info = env.step(int(rng.choice(allowed)))
        trajectory.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            return trajectory
    raise AssertionError("the episode did not end")


def continue_episode(env, reset_result, rng):
    """The observations of the rest of an episode started by reset_result."""
    obs, info = reset_result
    observed = [obs]
    while True:
        obs, _, terminated, truncated, info = env.step(
            int(rng.choice(np.flatnonzero(info["action_mask"]))))
        observed.append(obs)
        if terminated or truncated:
            return observed


def test_spaces_and_gymnasium_attributes(navigation):
    env = rmdp.Environment(navigation)
    assert env.action_space == rmdp.Discrete(navigation.num_actions)
    assert env.observation_space == rmdp.Discrete(navigation.num_states)
    assert env.action_space is env.action_space  # one object, which a user may seed
    assert env.task is navigation
    assert env.unwrapped is env
    assert env.metadata == {"render_modes": []}
    assert env.render_mode is None and env.spec is None
    assert env.render() is None
    assert env.max_steps == navigation.horizon
    assert env.state is None and env.steps == 0
    assert "navigation" in repr(env)
    env.close()
    with rmdp.Environment(navigation) as managed:
        assert managed.reset()[0] in managed.observation_space


def test_reset_returns_an_int_observation_and_an_info_dict(navigation):
    env = rmdp.Environment(navigation)
    result = env.reset(seed=3, options=None)
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert type(obs) is int and obs in env.observation_space
    assert navigation.initial[obs] > 0
    assert type(info) is dict and set(info) == {"action_mask"}
    assert env.state == obs and env.steps == 0


def test_step_returns_typed_values_that_follow_the_model(navigation):
    env = rmdp.Environment(navigation, seed=11)
    t = navigation.transitions
    rng = np.random.default_rng(11)
    obs, info = env.reset()
    for _ in range(2000):
        allowed = navigation.allowed_actions(obs)
        action = int(rng.choice(allowed))
        result = env.step(action)
        assert isinstance(result, tuple) and len(result) == 5
        new_obs, reward, terminated, truncated, info = result
        assert type(new_obs) is int and new_obs in env.observation_space
        assert type(reward) is float
        assert type(terminated) is bool and type(truncated) is bool
        assert type(info) is dict
        # The outcome is one of T(obs, action, .)'s, paying its reward.
        p = t.state_indptr[obs] + int(np.searchsorted(allowed, action))
        outcomes = slice(t.indptr[p], t.indptr[p + 1])
        matches = np.flatnonzero(t.indices[outcomes] == new_obs)
        assert matches.size == 1
        assert reward == t.rewards[outcomes][matches[0]]
        assert terminated == bool(navigation.terminal[new_obs])
        assert env.state == new_obs
        obs = new_obs
        if terminated or truncated:
            obs, info = env.reset()


def test_the_action_mask_is_a_read_only_bool_array_equal_to_the_allowed_actions(navigation):
    env = rmdp.Environment(navigation, seed=5)
    rng = np.random.default_rng(5)
    obs, info = env.reset()
    for _ in range(1000):
        mask = info["action_mask"]
        assert isinstance(mask, np.ndarray)
        assert mask.dtype == np.bool_ and mask.shape == (navigation.num_actions,)
        assert not mask.flags.writeable
        np.testing.assert_array_equal(mask, expected_mask(navigation, obs))
        np.testing.assert_array_equal(env.action_masks(), mask)
        np.testing.assert_array_equal(env.allowed_actions(), np.flatnonzero(mask))
        obs, _, terminated, truncated, info = env.step(int(rng.choice(np.flatnonzero(mask))))
        if terminated or truncated:
            if terminated:
                assert not info["action_mask"].any()
                assert env.allowed_actions().size == 0
            obs, info = env.reset()


@pytest.mark.parametrize("kind", ["cached", "view", "fresh"])
def test_every_way_of_making_masks_gives_the_same_masks(navigation, mask_limits, kind):
    if kind == "view":
        rmdp._rmdp._set_mask_limits(cached_states=0)
    elif kind == "fresh":
        rmdp._rmdp._set_mask_limits(matrix_bytes=0)
    env = rmdp.Environment(navigation, seed=2)
    assert env._mask_kind == kind
    rng = np.random.default_rng(2)
    obs, info = env.reset()
    shown = []
    for _ in range(300):
        mask = info["action_mask"]
        assert mask.dtype == np.bool_ and not mask.flags.writeable
        np.testing.assert_array_equal(mask, expected_mask(navigation, obs))
        shown.append((obs, mask))
        obs, _, terminated, truncated, info = env.step(int(rng.choice(np.flatnonzero(mask))))
        if terminated or truncated:
            obs, info = env.reset()
    del env, info
    gc.collect()
    # The masks handed out stay valid after their environment is gone.
    for obs, mask in shown:
        np.testing.assert_array_equal(mask, expected_mask(navigation, obs))


def test_the_action_space_samples_within_the_mask(navigation):
    env = rmdp.Environment(navigation, seed=2)
    env.action_space.seed(3)
    obs, info = env.reset()
    for _ in range(200):
        action = env.action_space.sample(mask=info["action_mask"])
        assert action in env.allowed_actions()
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            obs, info = env.reset()


def test_numpy_integer_actions_are_accepted(corridor):
    for action in (np.int64(C2), np.int32(C2), np.uint8(C2), np.intp(C2)):
        env = rmdp.Environment(corridor)
        env.reset()
        obs, *_ = env.step(action)
        assert obs in (C1, C2)


@pytest.mark.parametrize("action", [True, np.bool_(True), 1.0, np.float64(1.0), "1", None, [1],
                                    np.array([1])])
def test_an_action_that_is_not_an_integer_is_a_type_error(corridor, action):
    env = rmdp.Environment(corridor)
    env.reset()
    with pytest.raises(TypeError):
        env.step(action)
    assert env.steps == 0
    env.step(C2)  # the environment is still usable


@pytest.mark.parametrize("action", [C1, C3, -1, 3, 2**40, 2**70, np.int64(-5)])
def test_an_action_outside_the_mask_is_an_invalid_action_error(corridor, action):
    env = rmdp.Environment(corridor)
    env.reset()
    with pytest.raises(rmdp.InvalidActionError) as raised:
        env.step(action)
    assert isinstance(raised.value, rmdp.Error) and isinstance(raised.value, ValueError)
    message = str(raised.value)
    assert f"action {action!r} is not allowed in state 0 'at(c1)'" in message
    assert "1 'move(c2)'" in message  # the allowed actions are listed
    assert env.steps == 0 and env.state == C1
    env.step(C2)


def test_stepping_without_a_running_episode_asks_for_reset(corridor):
    env = rmdp.Environment(corridor, max_steps=1)
    with pytest.raises(rmdp.InvalidActionError, match=r"call reset\(\) first"):
        env.step(C2)
    with pytest.raises(rmdp.Error, match="reset"):
        env.allowed_actions()
    with pytest.raises(rmdp.Error, match="reset"):
        env.action_masks()
    env.reset()
    *_, truncated, _ = env.step(C2)
    assert truncated
    with pytest.raises(rmdp.InvalidActionError, match=r"episode has ended.*call reset\(\)"):
        env.step(C2)
    env.reset()
    env.step(C2)


def test_stepping_after_termination_asks_for_reset(corridor):
    env = rmdp.Environment(corridor, seed=4)
    for _ in range(100):
        env.reset(options={"state": C2})
        obs, reward, terminated, truncated, info = env.step(C3)
        if terminated:
            break
    assert obs == C3 and terminated
    with pytest.raises(rmdp.InvalidActionError, match=r"episode has ended.*call reset\(\)"):
        env.step(C2)


def test_the_same_seed_gives_the_same_trajectory(corridor, navigation):
    for task in (corridor, navigation):
        first = rmdp.Environment(task)
        second = rmdp.Environment(task, seed=99)  # the constructor's seed is replaced by reset's
        for seed in (0, 1, 12345, 2**64 - 1):
            a = random_episode(first, np.random.default_rng(seed % 1000), seed=seed)
            b = random_episode(second, np.random.default_rng(seed % 1000), seed=seed)
            assert a == b


def test_different_seeds_give_different_trajectories(corridor):
    def episodes(seed):
        env = rmdp.Environment(corridor)
        rng = np.random.default_rng(0)  # the same actions' stream: only the environment differs
        first = random_episode(env, rng, seed=seed)
        return [first] + [random_episode(env, rng) for _ in range(19)]

    assert episodes(1) != episodes(2)
    assert episodes(1) == episodes(1)


def test_the_first_reset_without_a_seed_uses_the_constructors_seed(corridor):
    rng = np.random.default_rng
    by_constructor = rmdp.Environment(corridor, seed=7)
    by_reset = rmdp.Environment(corridor, seed=0)
    assert random_episode(by_constructor, rng(1)) == random_episode(by_reset, rng(1), seed=7)
    default = rmdp.Environment(corridor)
    assert random_episode(default, rng(1)) == random_episode(rmdp.Environment(corridor), rng(1),
                                                             seed=0)


def test_reset_without_a_seed_continues_the_stream(corridor):
    env = rmdp.Environment(corridor)
    actions = np.random.default_rng(3)
    continued = [random_episode(env, actions, seed=5)]
    continued += [random_episode(env, actions) for _ in range(19)]
    # The same episodes again from the same seed: the stream is one sequence.
    env.reset(seed=5)
    actions = np.random.default_rng(3)
    again = [random_episode(env, actions, seed=5)] + [random_episode(env, actions)
                                                     for _ in range(19)]
    assert continued == again
    # A reseed before every episode would repeat the first episode's draws instead.
    actions = np.random.default_rng(3)
    reseeded = [random_episode(env, actions, seed=5) for _ in range(20)]
    assert reseeded != continued


def test_the_horizon_truncates_and_reaching_the_goal_terminates(corridor):
    env = rmdp.Environment(corridor, max_steps=2)
    assert env.max_steps == 2
    obs, _ = env.reset()
    # Back and forth between c1 and c2 never reaches the goal: the second step truncates.
    obs, _, terminated, truncated, _ = env.step(C2 if obs == C1 else C1)
    assert not terminated and not truncated and env.steps == 1
    obs, _, terminated, truncated, _ = env.step(C2 if obs == C1 else C1)
    assert not terminated and truncated and env.steps == 2
    assert obs in (C1, C2)
    # Entering the goal on the last step terminates and does not truncate.
    env = rmdp.Environment(corridor, max_steps=1, seed=8)
    for _ in range(100):
        obs, info = env.reset(options={"state": C2})
        assert obs == C2 and env.steps == 0
        obs, reward, terminated, truncated, info = env.step(C3)
        if obs == C3:
            break
        assert truncated and not terminated
    assert obs == C3 and terminated and not truncated
    assert math.isclose(reward, 0.9)  # R(c3) = 1 and -0.1 on move
    assert "not_goal" not in info


def test_a_terminal_state_that_is_not_a_goal_is_reported_in_info(fuel):
    env = rmdp.Environment(fuel, seed=1)
    endings = {"goal": 0, "not_goal": 0}
    for _ in range(200):
        obs, info = env.reset()
        terminated = truncated = False
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step(0)
        assert terminated and not truncated
        assert not info["action_mask"].any()
        if fuel.goal[obs]:
            assert "not_goal" not in info
            endings["goal"] += 1
        else:
            assert info["not_goal"] is True and fuel.terminal[obs]
            endings["not_goal"] += 1
    # Three successful drives in a row, 0.8^3 = 0.512.
    assert 60 < endings["goal"] < 140 and endings["not_goal"] > 60


def test_the_steps_follow_T(corridor):
    """From each non-terminal state and each allowed action, the frequencies of the successors
    over many steps pass a chi-square test against T (at the 0.1% level, fixed seed)."""
    env = rmdp.Environment(corridor, seed=21)
    t = corridor.transitions
    samples = 4000
    chi2_999 = {1: 10.83, 2: 13.82, 3: 16.27}  # the chi-square distribution's 99.9% quantiles
    for s in range(corridor.num_states):
        if corridor.terminal[s]:
            continue
        for k, a in enumerate(corridor.allowed_actions(s)):
            p = t.state_indptr[s] + k
            outcomes = slice(t.indptr[p], t.indptr[p + 1])
            successors, probabilities = t.indices[outcomes], t.probabilities[outcomes]
            counts = dict.fromkeys(successors.tolist(), 0)
            for _ in range(samples):
                env.reset(options={"state": s})
                obs, *_ = env.step(int(a))
                counts[obs] += 1  # a successor outside T's would be a KeyError
            observed = np.array([counts[int(n)] for n in successors])
            expected = samples * probabilities
            statistic = float(((observed - expected) ** 2 / expected).sum())
            assert statistic < chi2_999[max(len(successors) - 1, 1)], (s, a, observed, expected)
    # The move's success probability, directly: 0.8 within 4 standard deviations.
    successes = 0
    for _ in range(samples):
        env.reset(options={"state": C1})
        successes += env.step(C2)[0] == C2
    assert abs(successes / samples - 0.8) < 4 * math.sqrt(0.8 * 0.2 / samples)


def test_the_description_is_in_info_on_request(corridor):
    env = rmdp.Environment(corridor, describe=True)
    obs, info = env.reset()
    assert info["description"] == corridor.describe(obs) == ["at(c1)"]
    obs, _, _, _, info = env.step(C2)
    assert info["description"] == corridor.describe(obs) == env.describe(obs)
    assert env.describe(C3) == ["at(c3)"]
    with pytest.raises(IndexError):
        env.describe(3)
    assert "description" not in rmdp.Environment(corridor).reset()[1]


def test_reset_options(corridor):
    env = rmdp.Environment(corridor)
    obs, info = env.reset(options={"state": C2})
    assert obs == C2 and env.state == C2
    np.testing.assert_array_equal(info["action_mask"], [True, False, True])
    assert env.reset(options={})[0] == C1
    with pytest.raises(ValueError, match="unknown option 'start'"):
        env.reset(options={"start": 1})
    with pytest.raises(TypeError):
        env.reset(options=[("state", 1)])
    with pytest.raises(TypeError):
        env.reset(options={"state": 1.0})
    with pytest.raises(IndexError):
        env.reset(options={"state": 3})
    with pytest.raises(ValueError, match="goal or terminal"):
        env.reset(options={"state": C3})
    # Starting in a chosen state draws from b0 all the same: the stream does not depend on it.
    a, b = rmdp.Environment(corridor), rmdp.Environment(corridor)
    first = a.reset(seed=4)
    second = b.reset(seed=4, options={"state": C1})
    assert continue_episode(a, first, np.random.default_rng(1)) == continue_episode(
        b, second, np.random.default_rng(1))


def test_seeds_and_max_steps_are_checked(corridor):
    for bad in (0, -3):
        with pytest.raises(rmdp.SettingsError, match="max_steps must be at least 1") as raised:
            rmdp.Environment(corridor, max_steps=bad)
        assert raised.value.setting == "max_steps"
    with pytest.raises(TypeError):
        rmdp.Environment(corridor, seed=-1)
    with pytest.raises(TypeError):
        rmdp.Environment(corridor, seed=1.5)
    with pytest.raises(TypeError):
        rmdp.Environment(corridor, 3)  # seed is keyword-only
    with pytest.raises(TypeError):
        rmdp.Environment("corridor")
    with pytest.raises(TypeError):
        rmdp.Environment(corridor).reset(-1)


def resident_bytes():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.mark.parametrize("kind", ["cached", "view", "fresh"])
def test_no_leak_under_repeated_construction(navigation, mask_limits, kind):
    if kind == "view":
        rmdp._rmdp._set_mask_limits(cached_states=0)
    elif kind == "fresh":
        rmdp._rmdp._set_mask_limits(matrix_bytes=0)

    def churn(count):
        for i in range(count):
            env = rmdp.Environment(navigation, seed=i, describe=i % 2 == 0)
            assert env._mask_kind == kind
            obs, info = env.reset()
            for _ in range(5):
                action = int(env.allowed_actions()[0])
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated:
                    env.reset()
            del env, info
        gc.collect()

    churn(200)  # warm up: allocator pools, the mask table
    before = resident_bytes()
    churn(2000)
    grown = resident_bytes() - before
    # A kept environment of this task takes ~11 KB (its generator, its spaces' generators, b0's
    # CDF, the mask rows), a kept step's 5-tuple ~0.4 KB: 2000 leaked environments would add
    # ~22 MB, their 12000 results ~5 MB.
    assert grown < 4 << 20, f"resident memory grew by {grown} bytes"


def test_the_environment_keeps_its_task_alive(corridor_path):
    task = rmdp.Domain(corridor_path).compile()
    alive = weakref.ref(task)
    env = rmdp.Environment(task, seed=1)
    obs, info = env.reset()
    mask = info["action_mask"]
    del task
    gc.collect()
    assert alive() is not None and env.task is alive()
    obs, *_ = env.step(C2)
    assert obs in (C1, C2)
    del env
    gc.collect()
    # The mask handed out keeps what it shows, not the task.
    assert alive() is None
    np.testing.assert_array_equal(mask, [False, True, False])


class Mt19937_64:
    """The library's generator (std::mt19937_64, base/random.hpp), written out in Python."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = [seed & self.MASK]
        for i in range(1, 312):
            previous = self.state[-1]
            self.state.append((6364136223846793005 * (previous ^ (previous >> 62)) + i) & self.MASK)
        self.next = 312

    def __call__(self):
        if self.next >= 312:
            upper, lower = self.MASK ^ ((1 << 31) - 1), (1 << 31) - 1
            s = self.state
            for k in range(312):
                y = (s[k] & upper) | (s[(k + 1) % 312] & lower)
                s[k] = s[(k + 156) % 312] ^ (y >> 1) ^ (0xB5026F5AA96619E9 if y & 1 else 0)
            self.next = 0
        z = self.state[self.next]
        self.next += 1
        z ^= (z >> 29) & 0x5555555555555555
        z ^= (z << 17) & 0x71D67FFFEDA60000 & self.MASK
        z ^= (z << 37) & 0xFFF7EEE000000000 & self.MASK
        return z ^ (z >> 43)

    def uniform_real(self):
        return (self() >> 11) * 2.0**-53


def reference_run(task, seed, actions_rng, steps):
    """What TabularEnvironment draws (tabular_environment.cpp): reset scales one uniform_real by b0's total
    and takes the first state whose running sum exceeds it; a step with several outcomes draws one
    uniform_real and takes the first outcome whose probability exceeds what is left of it."""
    rng = Mt19937_64(seed)
    cdf, total = [], 0.0
    for p in task.initial:
        total += float(p)
        cdf.append(total)
    t = task.transitions
    trajectory = []

    def reset():
        u = rng.uniform_real() * cdf[-1]
        return next(s for s, c in enumerate(cdf) if c > u)

    obs, count = reset(), 0
    trajectory.append(obs)
    for _ in range(steps):
        allowed = task.allowed_actions(obs)
        k = int(actions_rng.integers(len(allowed)))
        p = t.state_indptr[obs] + k
        begin, end = t.indptr[p], t.indptr[p + 1]
        chosen = end - 1
        if end - begin > 1:
            u = rng.uniform_real()
            for o in range(begin, end):
                if u < t.probabilities[o]:
                    chosen = o
                    break
                u -= t.probabilities[o]
        obs, count = int(t.indices[chosen]), count + 1
        trajectory.append((int(allowed[k]), obs, float(t.rewards[chosen])))
        if task.terminal[obs] or count >= task.horizon:
            obs, count = reset(), 0
            trajectory.append(obs)
    return trajectory


def environment_run(task, seed, actions_rng, steps):
    env = rmdp.Environment(task, seed=seed)
    obs, info = env.reset()
    trajectory = [obs]
    for _ in range(steps):
        allowed = env.allowed_actions()
        action = int(allowed[int(actions_rng.integers(len(allowed)))])
        obs, reward, terminated, truncated, info = env.step(action)
        trajectory.append((action, obs, reward))
        if terminated or truncated:
            obs, info = env.reset()
            trajectory.append(obs)
    return trajectory


@pytest.mark.parametrize("seed", [0, 7, 2**63 + 5])
def test_the_draws_are_the_librarys_bit_for_bit(corridor, navigation, seed):
    for task in (corridor, navigation):
        expected = reference_run(task, seed, np.random.default_rng(seed % 97), 1500)
        assert environment_run(task, seed, np.random.default_rng(seed % 97), 1500) == expected

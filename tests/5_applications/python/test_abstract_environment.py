"""rmdp.AbstractEnvironment: the Gymnasium contract over (sigma, alpha), groundings, seeding."""

import gc
import weakref

import numpy as np
import pytest

import rmdp


@pytest.fixture(scope="module")
def abstraction(navigation):
    return rmdp.Abstraction(navigation)


def successors(task, s, a):
    """{s' : T(s, a, s') > 0}."""
    t = task.transitions
    pairs = range(t.state_indptr[s], t.state_indptr[s + 1])
    p = next(p for p in pairs if t.actions[p] == a)
    outcomes = slice(t.indptr[p], t.indptr[p + 1])
    return set(t.indices[outcomes][t.probabilities[outcomes] > 0].tolist())


def run(env, seed, steps, policy_seed=0):
    """A trajectory of uniform masked choices: what a seeded environment must repeat."""
    rng = np.random.default_rng(policy_seed)
    sigma, info = env.reset(seed=seed)
    trajectory = [(sigma, info["ground_state"])]
    for _ in range(steps):
        alpha = int(rng.choice(np.flatnonzero(info["action_mask"])))
        sigma, reward, terminated, truncated, info = env.step(alpha)
        trajectory.append((alpha, sigma, reward, terminated, truncated, info["ground_state"],
                           info["ground_action"], info["grounding"]))
        if terminated or truncated:
            sigma, info = env.reset()
            trajectory.append((sigma, info["ground_state"]))
    return trajectory


def test_the_spaces_and_the_types_of_reset_and_step(abstraction):
    env = rmdp.AbstractEnvironment(abstraction, seed=1)
    assert env.observation_space == rmdp.Discrete(abstraction.num_abstract_states)
    assert env.action_space == rmdp.Discrete(abstraction.num_abstract_actions)
    assert env.action_space is env.action_space
    sigma, info = env.reset()
    assert type(sigma) is int and env.observation_space.contains(sigma)
    mask = info["action_mask"]
    assert mask.dtype == np.bool_ and mask.shape == (abstraction.num_abstract_actions,)
    with pytest.raises(ValueError):
        mask[0] = not mask[0]  # read-only: a mask shown once stays the mask of its state
    assert type(info["ground_state"]) is int and abstraction.sigma(info["ground_state"]) == sigma
    alpha = int(np.flatnonzero(mask)[0])
    result = env.step(alpha)
    assert isinstance(result, tuple) and len(result) == 5
    sigma, reward, terminated, truncated, info = result
    assert type(sigma) is int and type(reward) is float
    assert type(terminated) is bool and type(truncated) is bool
    assert type(info["ground_action"]) is int and info["grounding"] in ("instantiated", "fallback")
    assert env.ground_state == info["ground_state"]
    assert env.abstraction.num_abstract_states == abstraction.num_abstract_states
    assert env.metadata == {"render_modes": []} and env.render_mode is None
    assert env.unwrapped is env
    env.close()


def test_reset_with_a_seed_repeats_the_episode(abstraction):
    env = rmdp.AbstractEnvironment(abstraction, seed=5)
    first = run(env, 11, 150)
    assert run(env, 11, 150) == first  # reset(seed) reseeds the environment and the groundings
    assert run(rmdp.AbstractEnvironment(abstraction, seed=99), 11, 150) == first
    assert run(env, 12, 150) != first


def test_the_first_reset_without_a_seed_uses_the_constructors(abstraction):
    def unseeded(seed):
        env = rmdp.AbstractEnvironment(abstraction, seed=seed)
        sigma, info = env.reset()
        steps = [(sigma, info["ground_state"])]
        for _ in range(40):
            alpha = int(np.flatnonzero(info["action_mask"])[-1])
            sigma, _, terminated, truncated, info = env.step(alpha)
            steps.append((sigma, info["ground_state"], info["ground_action"]))
            if terminated or truncated:
                sigma, info = env.reset()
        return steps

    assert unseeded(3) == unseeded(3)
    seeded = rmdp.AbstractEnvironment(abstraction, seed=0)
    sigma, info = seeded.reset(seed=3)
    assert unseeded(3)[0] == (sigma, info["ground_state"])
    assert unseeded(3) != unseeded(4)


@pytest.mark.parametrize("action_variables", ["fresh", "linked"])
def test_ground_states_follow_t_and_groundings_the_rule(navigation, action_variables):
    abstraction = rmdp.Abstraction(navigation, action_variables=action_variables)
    env = rmdp.AbstractEnvironment(abstraction, seed=2)
    rng = np.random.default_rng(2)
    sigma, info = env.reset(seed=2)
    s = info["ground_state"]
    assert navigation.initial[s] > 0
    steps = fallbacks = 0
    shown = []
    for _ in range(600):
        mask = info["action_mask"]
        assert np.flatnonzero(mask).tolist() == abstraction.abstract_actions(sigma).tolist()
        shown.append((sigma, mask))
        alpha = int(rng.choice(np.flatnonzero(mask)))
        sigma, reward, terminated, truncated, info = env.step(alpha)
        steps += 1
        a, s_next = info["ground_action"], info["ground_state"]
        if info["grounding"] == "instantiated":
            assert a in abstraction.allowed_ground_actions(s, alpha).tolist()
            assert abstraction.alpha(s, a) == alpha
        else:
            assert abstraction.allowed_ground_actions(s, alpha).size == 0
            assert a in navigation.allowed_actions(s).tolist()
            fallbacks += 1
        assert s_next in successors(navigation, s, a)
        assert sigma == abstraction.sigma(s_next)
        assert terminated == bool(navigation.terminal[s_next])
        if terminated:
            assert not info["action_mask"].any()
        if terminated or truncated:
            sigma, info = env.reset()
        s = info["ground_state"]
    assert env.statistics == {"instantiated": steps - fallbacks, "fallbacks": fallbacks}
    for sigma, mask in shown:  # the masks of earlier steps have not changed since
        assert np.flatnonzero(mask).tolist() == abstraction.abstract_actions(sigma).tolist()
    # The abstract actions of sigma include some that its members cannot all take.
    assert 0 < fallbacks < steps
    env.reset_statistics()
    assert env.statistics == {"instantiated": 0, "fallbacks": 0}


def test_the_current_state_action_set_never_falls_back(abstraction):
    env = rmdp.AbstractEnvironment(abstraction, seed=4, action_set="current_state")
    assert env.action_set == "current_state"
    rng = np.random.default_rng(4)
    sigma, info = env.reset()
    for _ in range(300):
        s = info["ground_state"]
        expected = abstraction.instantiable_actions(s).tolist()
        assert np.flatnonzero(info["action_mask"]).tolist() == expected
        sigma, _, terminated, truncated, info = env.step(int(rng.choice(expected)))
        assert info["grounding"] == "instantiated"
        if terminated or truncated:
            sigma, info = env.reset()
    assert env.statistics["fallbacks"] == 0 and env.statistics["instantiated"] == 300


def test_episodes_end_by_termination_or_truncation_and_then_need_reset(corridor):
    abstraction = rmdp.Abstraction(corridor)
    env = rmdp.AbstractEnvironment(abstraction, seed=0)
    move = abstraction.find_action("move(X)")
    sigma, info = env.reset()
    total, terminated, truncated = 0.0, False, False
    while not (terminated or truncated):
        sigma, reward, terminated, truncated, info = env.step(move)
        total += reward
    assert terminated and not truncated and corridor.goal[info["ground_state"]]
    assert reward > 0 and not info["action_mask"].any()
    with pytest.raises(rmdp.InvalidActionError, match=r"reset\(\)"):
        env.step(move)
    env.reset()
    env.step(move)  # a new episode runs

    short = rmdp.AbstractEnvironment(abstraction, max_steps=1)
    assert short.max_steps == 1 and env.max_steps == corridor.horizon
    short.reset(seed=0)
    _, _, terminated, truncated, _ = short.step(move)
    assert truncated and not terminated  # c1 -> c2 at most: the goal c3 is two moves away
    with pytest.raises(rmdp.InvalidActionError, match=r"reset\(\)"):
        short.step(move)


def test_bad_actions(abstraction):
    env = rmdp.AbstractEnvironment(abstraction)
    with pytest.raises(rmdp.InvalidActionError, match=r"reset\(\)"):
        env.step(0)  # before reset
    sigma, info = env.reset(seed=0)
    allowed = np.flatnonzero(info["action_mask"])
    for bad in (1.0, True, np.bool_(True), "0", None, np.float64(0), np.array([0])):
        with pytest.raises(TypeError):
            env.step(bad)
    for bad in (-1, abstraction.num_abstract_actions, 2**70):
        with pytest.raises(IndexError):
            env.step(bad)
    outside = next(x for x in range(abstraction.num_abstract_actions) if x not in allowed)
    with pytest.raises(rmdp.InvalidActionError, match="action_mask"):
        env.step(outside)
    assert env.ground_state == info["ground_state"]  # nothing happened
    env.step(np.int64(allowed[0]))  # numpy integers are actions
    env.step(np.uint32(np.flatnonzero(env.reset()[1]["action_mask"])[0]))


def test_bad_settings(abstraction):
    with pytest.raises(rmdp.SettingsError) as error:
        rmdp.AbstractEnvironment(abstraction, action_set="everything")
    assert error.value.setting == "action_set"
    assert "sigma_members or current_state" in str(error.value)
    with pytest.raises(rmdp.SettingsError) as error:
        rmdp.AbstractEnvironment(abstraction, max_steps=0)
    assert error.value.setting == "max_steps"
    with pytest.raises(TypeError):
        rmdp.AbstractEnvironment(None)
    with pytest.raises(TypeError):
        rmdp.AbstractEnvironment(abstraction, seed=-1)
    with pytest.raises(TypeError):
        rmdp.AbstractEnvironment(abstraction).reset(seed=1.5)


def test_the_spaces_contain_what_reset_and_step_return(abstraction):
    env = rmdp.AbstractEnvironment(abstraction, seed=6)
    sigma, info = env.reset()
    for _ in range(50):
        assert sigma in env.observation_space
        alpha = int(np.flatnonzero(info["action_mask"])[0])
        assert alpha in env.action_space
        sigma, _, terminated, truncated, info = env.step(alpha)
        if terminated or truncated:
            sigma, info = env.reset()
    assert abstraction.num_abstract_actions not in env.action_space


def test_the_environment_keeps_its_abstraction_and_task_alive(corridor_path):
    task = rmdp.Domain(corridor_path).compile()
    abstraction = rmdp.Abstraction(task)
    env = rmdp.AbstractEnvironment(abstraction, seed=1)
    expected = run(env, 1, 30)
    del task, abstraction
    gc.collect()
    assert run(env, 1, 30) == expected
    assert env.abstraction.task.num_states == 3


def resident_bytes():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096


def test_repeated_construction_does_not_leak(abstraction):
    # Each environment owns a ground environment (a generator of 2.5 kB and b0's CDF): 3000 of
    # them leaked would be some 10 MB.
    def churn(count):
        for seed in range(count):
            env = rmdp.AbstractEnvironment(abstraction, seed=seed)
            _, info = env.reset()
            env.step(int(np.flatnonzero(info["action_mask"])[0]))
        gc.collect()

    churn(300)
    before = resident_bytes()
    churn(3000)
    assert resident_bytes() - before < 2_000_000
    env = rmdp.AbstractEnvironment(abstraction)
    gone = weakref.ref(env)
    del env
    gc.collect()
    assert gone() is None

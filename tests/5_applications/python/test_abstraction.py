"""rmdp.Abstraction and rmdp.PartitionReport: sigma, alpha, names, members, groundings, settings,
verification."""

import gc
import weakref

import numpy as np
import pytest

import rmdp

# The paper's abstraction of the navigation domain (Section 5.1): every abstract state explores the
# 10 action predicates less the two its kind of region rules out.
PAPER = dict(
    explore_all=True,
    explore_except=[
        "inRoom:goToMarkerAppGoal",
        "inRoom:goToMarkerAwayGoal",
        "inCorridor:goToEmptyAppGoal",
        "inCorridor:goToEmptyAwayGoal",
    ],
)


@pytest.fixture(scope="module")
def abstraction(navigation):
    return rmdp.Abstraction(navigation)


@pytest.fixture(scope="module")
def paper(navigation):
    return rmdp.Abstraction(navigation, **PAPER)


def test_sizes_are_the_tasks_and_the_abstract_levels(navigation, abstraction):
    assert abstraction.task is navigation
    assert abstraction.num_states == navigation.num_states
    assert abstraction.num_actions == navigation.num_actions
    assert 1 < abstraction.num_abstract_states < abstraction.num_states
    assert 1 < abstraction.num_abstract_actions < abstraction.num_actions
    assert not abstraction.linked


def test_sigma_and_the_members_are_one_partition(abstraction):
    state_map = abstraction.state_map
    assert state_map.dtype == np.uint32 and state_map.shape == (abstraction.num_states,)
    seen = np.zeros(abstraction.num_states, dtype=int)
    for sigma in range(abstraction.num_abstract_states):
        members = abstraction.members(sigma)
        assert members.dtype == np.uint32 and len(members) > 0
        assert np.all(np.diff(members.astype(np.int64)) > 0)  # increasing
        assert np.all(state_map[members] == sigma)
        seen[members] += 1
    assert np.all(seen == 1)  # every state in exactly one S_sigma
    assert [abstraction.sigma(s) for s in range(abstraction.num_states)] == state_map.tolist()


def test_alpha_and_the_ground_actions_agree(navigation, abstraction):
    action_map = abstraction.action_map
    assert action_map.shape == (navigation.num_actions,)
    seen = np.zeros(navigation.num_actions, dtype=int)
    for alpha in range(abstraction.num_abstract_actions):
        ground = abstraction.ground_actions(alpha)
        assert np.all(action_map[ground] == alpha)
        seen[ground] += 1
    assert np.all(seen == 1)  # fresh mode: the A_alpha partition A
    # alpha(s, a) is alpha(a) in fresh mode, and pair_map holds it per pair of task.transitions.
    t = navigation.transitions
    pair_map = abstraction.pair_map
    for s in (0, 7, navigation.num_states - 1):
        for p in range(t.state_indptr[s], t.state_indptr[s + 1]):
            a = int(t.actions[p])
            assert abstraction.alpha(s, a) == abstraction.alpha(a) == pair_map[p]


def test_names_round_trip_and_follow_the_paper(navigation, abstraction):
    names = abstraction.state_names
    assert len(set(names)) == len(names) == abstraction.num_abstract_states
    assert names == sorted(names, key=lambda n: n.encode())  # numbered in bytewise name order
    for sigma, name in enumerate(names):
        assert abstraction.state_name(sigma) == name
        assert abstraction.find_state(name) == sigma
    for alpha, name in enumerate(abstraction.action_names):
        assert abstraction.action_name(alpha) == name
        assert abstraction.find_action(name) == alpha
    assert abstraction.find_state("inRoom(X) ∧ flies(Y)") is None
    assert abstraction.find_action("goToKitchen(X)") is None
    assert "goToDoorAppGoal(X)" in abstraction.action_names
    # Constants become variables: the name of s's sigma is s's description up to renaming.
    s = 0
    assert abstraction.description(s) == ["inRoom(r1)", "seeEmptySpace", "nearGoal"]
    assert abstraction.state_name(abstraction.sigma(s)) == "inRoom(X) ∧ nearGoal ∧ seeEmptySpace"
    # The abstracted description leaves out unobserved predicates (at/1 is the hidden cell).
    assert "at(1)" in navigation.describe(s) and "at(1)" not in abstraction.description(s)


def test_abstract_and_instantiable_actions(navigation, abstraction):
    t = navigation.transitions
    for s in range(navigation.num_states):
        allowed = navigation.allowed_actions(s)
        instantiable = abstraction.instantiable_actions(s)
        assert instantiable.tolist() == sorted({abstraction.alpha(int(a)) for a in allowed})
        for alpha in range(abstraction.num_abstract_actions):
            ground = abstraction.allowed_ground_actions(s, alpha)
            expected = [int(a) for a in allowed if abstraction.alpha(int(a)) == alpha]
            assert ground.tolist() == expected
        if not navigation.goal[s]:
            # A non-goal member's instantiable actions are among its sigma's abstract actions.
            explored = set(abstraction.abstract_actions(abstraction.sigma(s)).tolist())
            assert set(instantiable.tolist()) <= explored
    sizes = [len(abstraction.abstract_actions(x)) for x in range(abstraction.num_abstract_states)]
    assert abstraction.mean_abstract_actions == pytest.approx(np.mean(sizes))
    assert t.state_indptr[-1] == len(abstraction.pair_map)


def test_the_papers_settings_explore_8_abstract_actions_and_are_a_partition(paper):
    assert paper.mean_abstract_actions == 8.0
    report = paper.verify()
    assert report.is_partition, report.describe()
    assert report.covers and report.disjoint and report.non_empty and report.agrees_with_map
    assert report.uncovered.size == 0 and report.overlaps == [] and report.misassigned.size == 0
    assert report.empty.size == 0 and report.not_cores.size == 0
    assert report.counterexample == ""
    assert (report.semantics, report.substitution) == ("variant", "plain")
    assert "partition: yes" in report.describe()
    # S_sigma from the semantics are the map's S_sigma.
    assert len(report.members) == paper.num_abstract_states
    for sigma, members in enumerate(report.members):
        assert members.tolist() == paper.members(sigma).tolist()


def test_both_verification_methods_give_the_same_sets(corridor, abstraction):
    enumerated = abstraction.verify(method="enumerate")
    structural = abstraction.verify(method="structural")
    assert (enumerated.method, structural.method) == ("enumerate", "structural")
    assert enumerated.substitutions > 0 and structural.tests > 0
    assert [m.tolist() for m in enumerated.members] == [m.tolist() for m in structural.members]
    automatic = abstraction.verify(max_enumerated_substitutions=0)
    assert automatic.method == "structural"
    assert rmdp.Abstraction(corridor).verify().is_partition


def test_a_report_that_is_no_partition_names_its_counterexample(navigation):
    # Leaving out every predicate but seeDoor under plain substitution: seeDoor(X) ∧ seeDoor(Y)
    # also grounds to the states that see one door, so the S_sigma overlap.
    left_out = [p for p in navigation.observed_predicates if p != "seeDoor"]
    doors = rmdp.Abstraction(navigation, left_out_predicates=left_out)
    assert all("seeDoor" in n or n == "⊤" for n in doors.state_names)
    report = doors.verify(method="enumerate")
    assert not report.is_partition and not report.disjoint
    assert report.counterexample != "" and "partition: NO" in report.describe()
    state, sigmas = report.overlaps[0]
    assert len(sigmas) >= 2 and doors.sigma(state) in sigmas
    for sigma in sigmas:
        assert state in report.members[sigma].tolist()
    # Object identity removes the overlaps.
    assert rmdp.Abstraction(navigation, left_out_predicates=left_out,
                            substitution="injective").verify().is_partition


def test_settings_change_the_abstraction(corridor, navigation, abstraction):
    # Nothing abstracted: one sigma per observed description, |S_ab| = |S| where all is observed.
    assert rmdp.Abstraction(corridor).num_abstract_states == 1
    assert rmdp.Abstraction(corridor, abstracted_types=[]).num_abstract_states == 3
    ground = rmdp.Abstraction(navigation, abstracted_types=[])
    descriptions = {tuple(ground.description(s)) for s in range(navigation.num_states)}
    assert ground.num_abstract_states == len(descriptions)  # the hidden cell at/1 is not observed
    assert ground.num_abstract_actions == navigation.num_actions
    assert ground.settings["abstracted_types"] == []
    rooms = rmdp.Abstraction(navigation, abstracted_types=["room"])
    assert abstraction.num_abstract_states < rooms.num_abstract_states < len(descriptions)
    nothing = rmdp.Abstraction(navigation, left_out_predicates=navigation.observed_predicates)
    assert nothing.state_names == ["⊤"] and nothing.description(0) == []
    core = rmdp.Abstraction(navigation, semantics="core")
    assert core.num_abstract_states <= abstraction.num_abstract_states
    assert core.verify().is_partition
    grouped = rmdp.Abstraction(navigation, explore_by=["inRoom", "inCorridor"])
    assert grouped.mean_abstract_actions > abstraction.mean_abstract_actions
    linked = rmdp.Abstraction(navigation, action_variables="linked")
    assert linked.linked and linked.settings["action_variables"] == "linked"


def test_the_settings_are_the_keywords(navigation, paper):
    settings = paper.settings
    assert settings["explore_all"] is True
    assert settings["explore_except"] == PAPER["explore_except"]
    again = rmdp.Abstraction(navigation, **settings)
    assert again.state_names == paper.state_names
    assert again.settings == settings
    pairs = rmdp.Abstraction(navigation, explore_all=True,
                             explore_except=[tuple(e.split(":")) for e in PAPER["explore_except"]])
    assert pairs.settings == settings


@pytest.mark.parametrize(
    "keywords, keyword",
    [
        (dict(abstracted_types=["planet"]), "abstracted_types"),
        (dict(left_out_predicates=["flies"]), "left_out_predicates"),
        (dict(left_out_predicates=["goToEmptyAppGoal"]), "left_out_predicates"),
        (dict(explore_by=["inKitchen"]), "explore_by"),
        (dict(explore_by=["inRoom"], explore_all=True), "explore_by"),
        (dict(explore_all=True, action_variables="linked"), "explore_all"),
        (dict(explore_except=["inRoom:goToKitchen"]), "explore_except"),
        (dict(explore_except=["inRoom-goToDoorAppGoal"]), "explore_except"),
        (dict(semantics="exact"), "semantics"),
        (dict(substitution="bijective"), "substitution"),
        (dict(action_variables="shared"), "action_variables"),
    ],
)
def test_bad_settings_raise_settings_error_naming_the_keyword(navigation, keywords, keyword):
    with pytest.raises(rmdp.SettingsError) as error:
        rmdp.Abstraction(navigation, **keywords)
    assert error.value.setting == keyword
    assert str(error.value).startswith(keyword + " ")
    assert isinstance(error.value, ValueError)


def test_bad_enum_names_list_the_good_ones(navigation, abstraction):
    with pytest.raises(rmdp.SettingsError, match="semantics must be variant or core, got 'x'"):
        rmdp.Abstraction(navigation, semantics="x")
    with pytest.raises(rmdp.SettingsError, match="method must be automatic, enumerate or struct"):
        abstraction.verify(method="guess")


def test_bad_types_raise_type_error(navigation):
    with pytest.raises(TypeError):
        rmdp.Abstraction(None)
    with pytest.raises(TypeError):
        rmdp.Abstraction(navigation, abstracted_types="room")
    with pytest.raises(TypeError):
        rmdp.Abstraction(navigation, explore_except=[("inRoom", 3)])
    with pytest.raises(TypeError):
        rmdp.Abstraction(navigation, explore_except="inRoom:goToDoorAppGoal")
    with pytest.raises(TypeError):
        rmdp.Abstraction(navigation, ["room"])  # the settings are keywords only


def test_indices_out_of_range_raise_index_error(abstraction):
    n, m = abstraction.num_abstract_states, abstraction.num_abstract_actions
    for call in (
        lambda: abstraction.sigma(abstraction.num_states),
        lambda: abstraction.sigma(-1),
        lambda: abstraction.alpha(abstraction.num_actions),
        lambda: abstraction.alpha(abstraction.num_states, 0),
        lambda: abstraction.state_name(n),
        lambda: abstraction.action_name(m),
        lambda: abstraction.members(n),
        lambda: abstraction.ground_actions(m),
        lambda: abstraction.abstract_actions(-1),
        lambda: abstraction.instantiable_actions(abstraction.num_states),
        lambda: abstraction.allowed_ground_actions(0, m),
        lambda: abstraction.description(abstraction.num_states),
        lambda: abstraction.grounding(m, 0, 1),
        lambda: abstraction.grounding(0, abstraction.num_states, 1),
    ):
        with pytest.raises(IndexError):
            call()


def test_grounding_draws_from_the_allowed_ground_actions_or_falls_back(navigation, abstraction):
    fallbacks = instantiated = 0
    for s in range(0, navigation.num_states, 5):
        if navigation.goal[s]:
            continue
        allowed = set(navigation.allowed_actions(s).tolist())
        for alpha in range(abstraction.num_abstract_actions):
            candidates = set(abstraction.allowed_ground_actions(s, alpha).tolist())
            drawn = set()
            for seed in range(12):
                a, kind = abstraction.grounding(alpha, s, seed)
                assert (a, kind) == abstraction.grounding(alpha, s, seed)  # one seed, one draw
                if candidates:
                    assert kind == "instantiated" and a in candidates
                    instantiated += 1
                else:
                    assert kind == "fallback" and a in allowed
                    fallbacks += 1
                drawn.add(a)
            if len(candidates) > 1 or (not candidates and len(allowed) > 1):
                assert len(drawn) > 1  # uniform over the set, not its first element
    assert fallbacks > 0 and instantiated > 0
    goal = int(np.flatnonzero(navigation.goal)[0])
    assert navigation.allowed_actions(goal).size == 0
    with pytest.raises(ValueError, match="no allowed action"):
        abstraction.grounding(0, goal, 1)


def test_linked_abstract_actions_depend_on_the_state(navigation):
    linked = rmdp.Abstraction(navigation, action_variables="linked")
    with pytest.raises(ValueError, match=r"alpha\(s, a\)"):
        linked.alpha(0)
    with pytest.raises(ValueError):
        linked.action_map
    t = navigation.transitions
    for s in range(navigation.num_states):
        for p in range(t.state_indptr[s], t.state_indptr[s + 1]):
            assert linked.alpha(s, int(t.actions[p])) == linked.pair_map[p]
    s = 0
    outside = next(a for a in range(navigation.num_actions)
                   if a not in navigation.allowed_actions(s).tolist())
    with pytest.raises(rmdp.InvalidActionError):
        linked.alpha(s, outside)


def test_the_views_are_read_only_and_keep_the_abstraction_alive(navigation):
    abstraction = rmdp.Abstraction(navigation)
    alive = weakref.ref(abstraction)
    members = abstraction.members(0)
    state_map = abstraction.state_map
    expected = members.copy()
    with pytest.raises(ValueError):
        state_map[0] = 1
    assert not members.flags.owndata
    del abstraction
    gc.collect()
    assert alive() is not None
    assert np.array_equal(members, expected)
    del members, state_map
    gc.collect()
    assert alive() is None


def test_an_abstraction_keeps_its_task_alive(corridor_path):
    task = rmdp.Domain(corridor_path).compile()
    expected = task.transitions.probabilities.copy()
    abstraction = rmdp.Abstraction(task)
    del task
    gc.collect()
    assert abstraction.task.num_states == 3
    assert np.array_equal(abstraction.task.transitions.probabilities, expected)
    assert abstraction.description(1) == ["at(c2)"]
    # The report describes the abstraction, which holds the task.
    report = abstraction.verify()
    del abstraction
    gc.collect()
    assert "|S| = 3" in report.describe() and report.members[0].tolist() == [0, 1, 2]


def test_statistics_and_repr(abstraction):
    statistics = abstraction.statistics
    assert set(statistics) == {"seconds", "distinct_patterns", "max_search_leaves",
                               "link_searches"}
    assert statistics["seconds"] >= 0 and statistics["distinct_patterns"] > 0
    assert "abstract_states=%d" % abstraction.num_abstract_states in repr(abstraction)
    assert "is_partition=" in repr(abstraction.verify())

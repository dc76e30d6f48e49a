"""rmdp.Domain and rmdp.Task: reading, parameters, compilation and the model's arrays."""

import gc
import weakref

import numpy as np
import pytest

import rmdp
from conftest import source_path


def test_a_domain_lists_its_parameters_in_declaration_order():
    domain = rmdp.Domain(source_path("domains/navigation.rmdp"))
    assert domain.name == "navigation"
    names = [p.name for p in domain.parameters]
    assert names == ["goal", "slip", "distance", "ties", "step_cost"]
    goal = domain.parameters[0]
    assert (goal.kind, goal.type, goal.default) == ("constant", "cell", "4")


def test_compile_takes_the_task_parameters_as_keywords(corridor_path):
    domain = rmdp.Domain(corridor_path)
    default = domain.compile()
    shorter = domain.compile(target="c2")
    assert default.parameters == {"target": "c3"}
    assert shorter.parameters == {"target": "c2"}
    assert default.num_states == 3
    assert default.goal.tolist() == [False, False, True]
    assert shorter.goal.sum() == 1 and shorter.state_name(np.flatnonzero(shorter.goal)[0]) == "at(c2)"


def test_the_arrays_are_the_models_csr_form(corridor):
    t = corridor.transitions
    assert t.state_indptr.dtype == np.uint32 and t.state_indptr.shape == (corridor.num_states + 1,)
    assert t.actions.shape == (corridor.num_pairs,)
    assert t.indptr.shape == (corridor.num_pairs + 1,)
    assert t.indices.shape == t.probabilities.shape == t.rewards.shape == (corridor.num_transitions,)
    for s in range(corridor.num_states):
        begin, end = t.state_indptr[s], t.state_indptr[s + 1]
        assert t.actions[begin:end].tolist() == corridor.allowed_actions(s).tolist()
    # Each pair's probabilities sum to 1.
    sums = np.add.reduceat(t.probabilities, t.indptr[:-1].astype(np.int64))
    assert np.allclose(sums, 1.0, atol=1e-12)
    assert np.isclose(corridor.initial.sum(), 1.0)
    assert corridor.initial[0] == 1.0 and corridor.describe(0) == ["at(c1)"]
    assert corridor.action_names == [corridor.action_name(a) for a in range(corridor.num_actions)]


def test_the_arrays_copy_nothing_and_cannot_be_written(corridor):
    t = corridor.transitions
    for array in (t.indices, t.probabilities, corridor.goal, corridor.allowed_actions(0)):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array[0] = 0
    # Two views of the same storage: same address, no copy.
    assert t.probabilities.ctypes.data == corridor.transitions.probabilities.ctypes.data
    assert not t.probabilities.flags.owndata


def test_a_view_keeps_its_task_alive(corridor_path):
    task = rmdp.Domain(corridor_path).compile()
    alive = weakref.ref(task)
    probabilities = task.transitions.probabilities
    expected = probabilities.copy()
    del task
    gc.collect()
    assert alive() is not None  # the array's base holds it
    assert np.array_equal(probabilities, expected)
    del probabilities
    gc.collect()
    assert alive() is None


def test_numbers_and_counts_are_given_as_python_numbers():
    domain = rmdp.Domain(source_path("domains/navigation.rmdp"))
    task = domain.compile(goal=14)
    assert task.parameters["goal"] == "14"


def test_in_process_compilation_gives_the_same_model(corridor_path):
    confined = rmdp.Domain(corridor_path).compile()
    settings = rmdp.CompileSettings(confined=False)
    # In-process compilation starts SWI-Prolog here; run it in a child so this test process can
    # keep compiling confined (which needs a process without an engine).
    import multiprocessing

    context = multiprocessing.get_context("fork")
    with context.Pool(1) as pool:
        probabilities = pool.apply(_compile_in_process, (corridor_path,))
    assert probabilities == confined.transitions.probabilities.tolist()
    assert settings.confined is False


def _compile_in_process(path):
    task = rmdp.Domain(path).compile(rmdp.CompileSettings(confined=False))
    return task.transitions.probabilities.tolist()


def resident_bytes():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * 4096


def test_repeated_compilation_does_not_leak(grid_path):
    domain = rmdp.Domain(grid_path(30))

    def use_tasks(count):
        for _ in range(count):
            task = domain.compile()
            views = (task.transitions.probabilities, task.goal, task.allowed_actions(0))
            assert views[0].sum() > 0
            del task, views

    use_tasks(5)  # allocator pools and caches settle first
    gc.collect()
    before = resident_bytes()
    one_task = domain.compile().memory_bytes
    use_tasks(30)
    gc.collect()
    # 900 states: each leaked task would keep its model (one_task bytes, about 0.3 MB).
    assert resident_bytes() - before < 10 * one_task

"""A Python program that uses an installed rmdp exactly as a user would (the package.python test).

usage: consumer.py PREFIX VERSION CORRIDOR NAVIGATION

Run by ../run_python_test.cmake with PYTHONPATH=<PREFIX>/<site-packages> and nothing of the build
tree: imports rmdp, checks that the package and its extension module were loaded from PREFIX,
compiles the corridor and the installed navigation domain (whose knowledge base is found in the
prefix) and evaluates policies, comparing with values known in closed form and with V*.
"""

import pathlib
import sys

import numpy as np


def fail(message):
    print(f"python consumer: {message}", file=sys.stderr)
    sys.exit(1)


def main(prefix, version, corridor_path, navigation_path):
    prefix = pathlib.Path(prefix).resolve()
    import rmdp
    import rmdp._rmdp

    for module in (rmdp, rmdp._rmdp):
        where = pathlib.Path(module.__file__).resolve()
        if prefix not in where.parents:
            fail(f"{module.__name__} was imported from {where}, not from the prefix {prefix}")
    if rmdp.__version__ != version:
        fail(f"rmdp.__version__ is {rmdp.__version__}, the project's version is {version}")

    corridor = rmdp.Domain(corridor_path).compile()
    if (corridor.num_states, corridor.goal.tolist()) != (3, [False, False, True]):
        fail(f"unexpected corridor: {corridor}, goal {corridor.goal.tolist()}")
    toward_goal = np.array([corridor.action_names.index(f"move({c})") for c in ("c2", "c3", "c3")])
    values = rmdp.evaluate_policy(corridor, toward_goal)
    # Each move succeeds with probability 0.8, costs 0.1, and entering c3 pays 1; gamma = 0.9.
    v2 = (0.8 * 0.9 - 0.2 * 0.1) / (1 - 0.9 * 0.2)
    v1 = (-0.1 + 0.8 * 0.9 * v2) / (1 - 0.9 * 0.2)
    if not np.allclose(values, [v1, v2, 0.0], rtol=0, atol=1e-12):
        fail(f"V^pi of the corridor is {values.tolist()}, expected {[v1, v2, 0.0]}")
    optimal = rmdp.value_iteration(corridor)
    if not np.allclose(optimal.values, values, rtol=0, atol=1e-9):
        fail(f"V* of the corridor is {optimal.values.tolist()}, expected {values.tolist()}")

    navigation = rmdp.Domain(navigation_path).compile(goal=4)
    result = rmdp.value_iteration(navigation)
    greedy = rmdp.evaluate_policy(navigation, result.policy)
    if not np.allclose(greedy, result.values, rtol=0, atol=1e-9 * np.abs(result.values).max()):
        fail("the greedy policy of V* does not attain V* on navigation")
    corridor_value = rmdp.policy_value(corridor, toward_goal)
    navigation_value = rmdp.optimal_value(navigation)
    print(f"python consumer ok version={rmdp.__version__} corridor={corridor_value:.12f} "
          f"navigation_states={navigation.num_states} navigation_optimal={navigation_value:.12f}")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        fail("usage: consumer.py PREFIX VERSION CORRIDOR NAVIGATION")
    main(*sys.argv[1:])

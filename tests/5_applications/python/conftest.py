"""Shared fixtures of the Python module's tests: the source tree and tasks compiled once."""

import os
import pathlib

import pytest

import rmdp

SOURCE_DIR = pathlib.Path(os.environ.get("RMDP_SOURCE_DIR", pathlib.Path(__file__).parents[3]))


def source_path(relative):
    """A file of the source tree, as a str (what the module takes)."""
    return str(SOURCE_DIR / relative)


@pytest.fixture(scope="session")
def corridor_path():
    return source_path("tests/5_applications/cli/data/corridor.rmdp")


@pytest.fixture(scope="session")
def corridor(corridor_path):
    """The 3-cell corridor of the CLI tests: 3 states, stochastic moves, a goal."""
    return rmdp.Domain(corridor_path).compile()


@pytest.fixture(scope="session")
def navigation():
    """The paper's navigation domain, goal 4 (its default)."""
    return rmdp.Domain(source_path("domains/navigation.rmdp")).compile()


def grid_domain_text(width):
    """A W x W grid with slipping moves (bench/generated_domain.hpp's): W^2 reachable states."""
    facts = " ".join(f"succ({i}, {i + 1});" for i in range(1, width))
    moves = "\n".join(
        f"action {name} {{ pre {{| {axis}({a}), succ({b}) |}} "
        f"outcome 0.9 {{ add {axis}(J); del {axis}(I); }} outcome 0.1 {{ }} }}"
        for name, axis, a, b in (("east", "x", "I", "I, J"), ("west", "x", "I", "J, I"),
                                 ("north", "y", "I", "I, J"), ("south", "y", "I", "J, I")))
    return (f"domain grid{width};\ntype coord;\nconstants {{ 1..{width} : coord; }}\n"
            "fluent x(coord), y(coord);\nstatic succ(coord, coord);\n"
            f"facts {{ {facts} }}\n{moves}\n"
            f"reward 1 when {{| x({width}), y({width}) |}};\n"
            f"goal {{| x({width}), y({width}) |}};\n"
            "initial { 1: x(1), y(1); }\ndiscount 0.95;\nhorizon 500;\n")


@pytest.fixture
def grid_path(tmp_path):
    """Writes the W x W grid domain and returns its path."""

    def write(width):
        path = tmp_path / f"grid{width}.rmdp"
        path.write_text(grid_domain_text(width))
        return str(path)

    return write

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

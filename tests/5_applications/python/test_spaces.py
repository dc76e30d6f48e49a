"""rmdp.Discrete: Gymnasium's Discrete space by duck typing, reproducible from its seed."""

import numpy as np
import pytest

import rmdp


def test_contains_takes_integers_of_the_range_only():
    space = rmdp.Discrete(4)
    assert space.n == 4 and space.start == 0 and space.shape == () and space.dtype == np.int64
    for x in (0, 3, np.int64(3), np.uint8(2), np.array(1)):
        assert space.contains(x), x
    for x in (4, -1, np.int64(4), True, 1.0, np.float64(1.0), "1", np.array([1]), None):
        assert not space.contains(x), x
    assert 2 in space and 7 not in space
    assert rmdp.Discrete(3, start=5).contains(7) and not rmdp.Discrete(3, start=5).contains(4)


def test_sample_is_uniform_and_reproducible_from_the_seed():
    space = rmdp.Discrete(5)
    space.seed(8)
    first = [space.sample() for _ in range(2000)]
    space.seed(8)
    assert [space.sample() for _ in range(2000)] == first
    counts = np.bincount(first, minlength=5)
    assert counts.min() > 300 and counts.max() < 500  # 400 each expected
    space.seed(9)
    assert [space.sample() for _ in range(50)] != first[:50]


def test_a_mask_restricts_the_sample():
    space = rmdp.Discrete(4, start=10)
    mask = np.array([False, True, False, True])
    space.seed(1)
    draws = {space.sample(mask) for _ in range(200)}
    assert draws == {11, 13}
    assert space.sample(np.zeros(4, dtype=bool)) == 10  # Gymnasium's answer: start
    with pytest.raises(ValueError, match="bool array of shape"):
        space.sample(np.ones(3, dtype=bool))
    with pytest.raises(ValueError, match="bool array of shape"):
        space.sample(np.ones(4, dtype=np.int8))


def test_equality_and_repr():
    assert rmdp.Discrete(3) == rmdp.Discrete(3)
    assert rmdp.Discrete(3) != rmdp.Discrete(3, start=1)
    assert repr(rmdp.Discrete(3, start=1)) == "Discrete(3, start=1)"
    with pytest.raises(ValueError):
        rmdp.Discrete(0)

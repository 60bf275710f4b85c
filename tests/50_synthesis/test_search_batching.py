"""The search's batched calls give, point by point, the values of one call per set (the same designs)."""

import cmath

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.synthesis.design import AttachPoints, _offset_bounds_of
from chacra.synthesis.trimmers import offset_bounds


def _points(rng, n):
    x_a = (rng.normal(size=n) + 1j * rng.normal(size=n)) * 30
    x_b = x_a * np.exp(1j * rng.uniform(-1, 1, n)) + rng.normal(size=n)
    x_b[::5] = x_a[::5]  # K undefined: no turn between the poses
    zeros = np.zeros(n)
    return AttachPoints(x_a, x_b, x_a, zeros, zeros)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), sizes=st.lists(st.integers(1, 60), min_size=0, max_size=4))
def test_offset_bounds_of_several_sets_is_one_call_per_set(seed, sizes):
    """_offset_bounds_of (one offset_bounds call over every connector's points) agrees bit for bit with a call per set."""
    rng = np.random.default_rng(seed)
    o = complex(*rng.normal(size=2) * 20)
    rocker_a = cmath.exp(1j * rng.uniform(-3, 3))
    rocker_b = rocker_a * cmath.exp(1j * rng.uniform(-1, 1))
    sets = [_points(rng, n) for n in sizes]
    batched = _offset_bounds_of(sets, o, rocker_a, rocker_b)
    assert len(batched) == len(sets)
    for points, (low, high, finite) in zip(sets, batched):
        alone = offset_bounds(o, rocker_a, rocker_b, points.attach_a, points.attach_b)
        np.testing.assert_array_equal(low, alone[0])
        np.testing.assert_array_equal(high, alone[1])
        np.testing.assert_array_equal(finite, alone[2])
        assert len(low) == len(points.attach_a)

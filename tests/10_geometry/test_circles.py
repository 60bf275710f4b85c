"""Tests of chacra.geometry.circles: the intersection of two circles, the dyad's closed form."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from chacra.geometry import circle_intersection

PROPERTY = settings(max_examples=150, deadline=None, database=None)

coordinates = st.floats(-200.0, 200.0, allow_nan=False)
radii = st.floats(0.5, 150.0, allow_nan=False)


def cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


@pytest.mark.parametrize("branch, expected", [(1.0, [4.0, 3.0]), (-1.0, [4.0, -3.0])])
def test_symmetric_circles(branch, expected):
    assert np.allclose(circle_intersection([0, 0], 5.0, [8, 0], 5.0, branch), expected)


def test_three_four_five():
    assert np.allclose(circle_intersection([0, 0], 3.0, [5, 0], 4.0), [1.8, 2.4])
    assert np.allclose(circle_intersection([0, 0], 3.0, [5, 0], 4.0, -1.0), [1.8, -2.4])


def test_branch_is_left_of_a_to_b():
    # a -> b points up: "left" is toward -x
    assert np.allclose(circle_intersection([0, 0], 5.0, [0, 8], 5.0, 1.0), [-3.0, 4.0])
    assert np.allclose(circle_intersection([0, 8], 5.0, [0, 0], 5.0, 1.0), [3.0, 4.0])


def test_translated_and_unequal():
    point = circle_intersection([10, 20], 13.0, [31, 20], 20.0)
    assert np.allclose(point, [15.0, 32.0])


def test_tangent_circles_meet_once():
    assert np.allclose(circle_intersection([0, 0], 1.0, [2, 0], 1.0, 1.0), [1.0, 0.0])
    assert np.allclose(circle_intersection([0, 0], 1.0, [2, 0], 1.0, -1.0), [1.0, 0.0])
    assert np.allclose(circle_intersection([0, 0], 3.0, [1, 0], 2.0), [3.0, 0.0])


@pytest.mark.parametrize("centre_b, radius_b", [([10, 0], 2.0), ([1, 0], 1.0), ([0, 0], 3.0), ([0, 0], 5.0)])
def test_none_when_they_do_not_meet(centre_b, radius_b):
    """Apart, one inside the other, and concentric (even equal) circles."""
    assert circle_intersection([0, 0], 5.0, centre_b, radius_b) is None


def test_nearly_concentric_circles():
    assert circle_intersection([0.0, 0.0], 1.0, [0.0, 1e-100], 2.0) is None


def test_returns_a_fresh_array():
    point = circle_intersection((0, 0), 5, (8, 0), 5)
    assert isinstance(point, np.ndarray) and point.shape == (2,) and point.dtype == float


@PROPERTY
@given(coordinates, coordinates, st.floats(-math.pi, math.pi), radii, radii, st.floats(0.01, 0.99),
       st.sampled_from([1.0, -1.0]))
def test_both_distances_hold_and_branch_side(ax, ay, heading, radius_a, radius_b, fraction, branch):
    # build circles that meet: the centre distance lies strictly between |ra - rb| and ra + rb
    low, high = abs(radius_a - radius_b), radius_a + radius_b
    distance = low + fraction * (high - low)
    assume(distance > 1e-3)
    a = np.array([ax, ay])
    b = a + distance * np.array([math.cos(heading), math.sin(heading)])
    point = circle_intersection(a, radius_a, b, radius_b, branch)
    assert point is not None
    scale = 1e-9 * (1.0 + radius_a + radius_b + distance) * max(1.0, (radius_a + radius_b) / distance)
    assert abs(np.hypot(*(point - a)) - radius_a) < 1e3 * scale
    assert abs(np.hypot(*(point - b)) - radius_b) < 1e3 * scale
    side = cross(b - a, point - a)
    assert side * branch >= -1e-9 * distance * radius_a
    other = circle_intersection(a, radius_a, b, radius_b, -branch)
    # the two branches are mirror images across the line a-b
    middle = 0.5 * (point + other)
    assert abs(cross(b - a, middle - a)) < 1e3 * scale * distance


@PROPERTY
@given(coordinates, coordinates, coordinates, coordinates, radii, radii)
def test_none_exactly_when_apart(ax, ay, bx, by, radius_a, radius_b):
    a, b = np.array([ax, ay]), np.array([bx, by])
    distance = float(np.hypot(*(b - a)))
    slack = 1e-6 * (radius_a + radius_b + distance)
    if distance > radius_a + radius_b + slack or distance + slack < abs(radius_a - radius_b):
        assert circle_intersection(a, radius_a, b, radius_b) is None
        assert circle_intersection(a, radius_a, b, radius_b, -1.0) is None


@PROPERTY
@given(st.floats(-180, 180), st.floats(1.0, 50.0), st.floats(1.0, 50.0), st.floats(0.1, 0.9))
def test_rotation_invariance(angle_deg, radius_a, radius_b, fraction):
    """Turning the whole picture turns the answer (same branch)."""
    distance = abs(radius_a - radius_b) + fraction * (radius_a + radius_b - abs(radius_a - radius_b))
    base = circle_intersection([0, 0], radius_a, [distance, 0], radius_b)
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    rotation = np.array([[c, -s], [s, c]])
    turned = circle_intersection([0, 0], radius_a, rotation @ [distance, 0], radius_b)
    assert np.allclose(turned, rotation @ base, atol=1e-8)

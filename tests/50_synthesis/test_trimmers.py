"""chacra.synthesis.trimmers: K = |d_a - d_b| / 2, L = (d_a + d_b) / 2, crank directions, rocker arms."""

import cmath
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from chacra.synthesis.trimmers import crank_directions, rocker_arm_length, trimmer_lengths

coordinate = st.floats(-150.0, 150.0, allow_nan=False, allow_infinity=False)
point = st.builds(complex, coordinate, coordinate)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@pytest.mark.parametrize("d_a, d_b, k, l", [(30.0, 50.0, 10.0, 40.0), (50.0, 30.0, 10.0, 40.0),
                                            (100.0, 100.0, 0.0, 100.0), (0.0, 8.0, 4.0, 4.0),
                                            (12.5, 7.25, 2.625, 9.875)])
def test_trimmer_lengths_known_answers(d_a, d_b, k, l):
    crank, coupler = trimmer_lengths(d_a, d_b)
    assert float(crank) == pytest.approx(k, abs=1e-12)
    assert float(coupler) == pytest.approx(l, abs=1e-12)
    # the bars are collinear at both extremes: L - K and L + K are the two distances
    assert sorted([float(coupler - crank), float(coupler + crank)]) == pytest.approx(sorted([d_a, d_b]), abs=1e-12)


def test_trimmer_lengths_broadcast():
    crank, coupler = trimmer_lengths(np.array([30.0, 50.0, 20.0]), 40.0)
    np.testing.assert_allclose(crank, [5.0, 5.0, 10.0])
    np.testing.assert_allclose(coupler, [35.0, 45.0, 30.0])
    crank, coupler = trimmer_lengths(np.ones((2, 3)), np.full((2, 3), 3.0))
    assert crank.shape == coupler.shape == (2, 3)


def test_crank_is_stretched_toward_the_far_pose_known_answer():
    o = 0j
    # x is farther in pose a
    direction_a, direction_b = crank_directions(o, 50 + 0j, 30j)
    assert complex(direction_a) == pytest.approx(1 + 0j, abs=1e-12)  # toward x_a: stretched
    assert complex(direction_b) == pytest.approx(-1j, abs=1e-12)  # away from x_b: folded back
    # x is farther in pose b
    direction_a, direction_b = crank_directions(o, 30 + 0j, 50j)
    assert complex(direction_a) == pytest.approx(-1 + 0j, abs=1e-12)
    assert complex(direction_b) == pytest.approx(1j, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(o=point, x_a=point, x_b=point)
def test_crank_and_coupler_meet_x_in_both_poses(o, x_a, x_b):
    d_a, d_b = abs(x_a - o), abs(x_b - o)
    assume(min(d_a, d_b) > 1e-3)
    crank, coupler = trimmer_lengths(d_a, d_b)
    direction_a, direction_b = crank_directions(o, x_a, x_b)
    assert abs(direction_a) == pytest.approx(1.0, abs=1e-12)
    assert abs(direction_b) == pytest.approx(1.0, abs=1e-12)
    far_a, far_direction = (True, direction_a) if d_a > d_b else (False, direction_b)
    far_x = x_a if far_a else x_b
    # stretched: the crank points at x in the far pose
    assert abs(far_direction - (far_x - o) / abs(far_x - o)) < 1e-9
    # and bar L spans exactly from the crank's end to x in both poses
    for direction, x in ((direction_a, x_a), (direction_b, x_b)):
        end = o + crank * direction
        assert abs(abs(x - end) - coupler) < 1e-9 * max(1.0, coupler)


def test_rocker_arm_length_known_answer():
    # o at 0, x_a = 10, x_b = 20i, the arm along 1 in pose a and along i in pose b
    k = float(rocker_arm_length(0j, 1 + 0j, 1j, 10 + 0j, 20j))
    # |K - 10|^2 = |K - 20|^2  ->  K = 15
    assert k == pytest.approx(15.0, abs=1e-12)
    assert abs(abs(k * 1 - 10) - abs(k * 1j - 20j)) < 1e-12
    # a negative K means the arm points the other way
    k = float(rocker_arm_length(0j, -1 + 0j, -1j, 10 + 0j, 20j))
    assert k == pytest.approx(-15.0, abs=1e-12)


def test_rocker_arm_length_is_nan_when_no_length_works():
    # rigidly turned by 90 degrees: every K gives the same L in both poses (0/0)
    turn = 1j
    assert math.isnan(float(rocker_arm_length(0j, 1 + 0j, turn, 10 + 3j, (10 + 3j) * turn)))


@settings(max_examples=300, deadline=None)
@given(o=point, x_a=point, x_b=point, angle_a=angle, angle_b=angle)
def test_rocker_arm_length_makes_l_equal_in_both_poses(o, x_a, x_b, angle_a, angle_b):
    e_a, e_b = cmath.exp(1j * angle_a), cmath.exp(1j * angle_b)
    v_a, v_b = x_a - o, x_b - o
    denominator = 2.0 * ((e_a.conjugate() * v_a).real - (e_b.conjugate() * v_b).real)
    assume(abs(denominator) > 1e-2)
    k = float(rocker_arm_length(o, e_a, e_b, x_a, x_b))
    assume(abs(k) < 1e5)
    length_a, length_b = abs(o + k * e_a - x_a), abs(o + k * e_b - x_b)
    assert abs(length_a - length_b) <= 1e-9 * max(1.0, length_a, abs(k))


def test_rocker_arm_length_vectorized():
    rng = np.random.default_rng(7)
    o = rng.normal(size=50) + 1j * rng.normal(size=50)
    x_a = 40 * (rng.normal(size=50) + 1j * rng.normal(size=50))
    x_b = 40 * (rng.normal(size=50) + 1j * rng.normal(size=50))
    e_a, e_b = np.exp(1j * rng.uniform(-3, 3, 50)), np.exp(1j * rng.uniform(-3, 3, 50))
    k = rocker_arm_length(o, e_a, e_b, x_a, x_b)
    assert k.shape == (50,)
    np.testing.assert_allclose(np.abs(o + k * e_a - x_a), np.abs(o + k * e_b - x_b), rtol=1e-9, atol=1e-9)

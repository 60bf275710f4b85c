"""chacra.synthesis.trimmers: K = |d_a - d_b| / 2, L = (d_a + d_b) / 2, crank directions, rocker arms."""

import cmath
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from chacra.synthesis.trimmers import arm_offsets, crank_directions, offset_bounds, rocker_arm_length, trimmer_lengths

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


# ------------------------------------------------------------------ crank on the attachment point


def test_crank_directions_when_x_sits_on_the_axle_in_one_pose():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "invalid value encountered in divide"
        # x on the axle in pose a: stretched toward x_b in pose b, folded opposite it in pose a
        direction_a, direction_b = crank_directions(0j, 0j, 5 + 0j)
        assert complex(direction_b) == pytest.approx(1 + 0j, abs=1e-12)
        assert complex(direction_a) == pytest.approx(-1 + 0j, abs=1e-12)
        # and the trimmer closes in both poses: L = K = 2.5
        crank, coupler = trimmer_lengths(0.0, 5.0)
        assert abs(abs(0j - (crank * direction_a)) - coupler) < 1e-12
        assert abs(abs(5 - (crank * direction_b)) - coupler) < 1e-12
        # x on the axle in pose b, and in both poses (vectorized)
        direction_a, direction_b = crank_directions(np.array([1j, 2 + 0j]), np.array([1j + 4j, 2 + 0j]),
                                                    np.array([1j, 2 + 0j]))
        np.testing.assert_allclose(direction_a, [1j, 1.0], atol=1e-12)
        np.testing.assert_allclose(direction_b, [-1j, -1.0], atol=1e-12)


# ------------------------------------------------------------------ the offset gamma of K from M


def test_arm_offsets_known_answer():
    """o = 0, M along 1 then turned 60 degrees; x from 10 to 14 exp(150 i).

    gamma_a = arg(10 / 1) = 0 and gamma_b = arg(14 exp(150 i) / exp(60 i)) = 90 degrees: K lies along
    x - o in pose a at gamma = 0 (or 180) and in pose b at 90 (or 270). K keeps its side of x - o in both
    poses on (90, 180) and on (270, 360); K = (|v_a|^2 - |v_b|^2) / (2 (|v_a| cos(g) - |v_b| cos(g - 90)))
    is positive on the first: at its middle, 135 degrees, K = -96 / (2 (-5 sqrt 2 - 7 sqrt 2)) = 2 sqrt 2
    and L = |2 sqrt 2 exp(135 i) - 10| = |-12 + 2i| = sqrt 148.
    """
    offsets = arm_offsets(0j, 1 + 0j, cmath.exp(1j * math.radians(60.0)), 10 + 0j,
                          14 * cmath.exp(1j * math.radians(150.0)))
    assert math.degrees(float(offsets.low)) == pytest.approx(90.0, abs=1e-9)
    assert math.degrees(float(offsets.high)) == pytest.approx(180.0, abs=1e-9)
    assert math.degrees(float(offsets.gamma)) == pytest.approx(135.0, abs=1e-9)
    assert float(offsets.arm) == pytest.approx(2 * math.sqrt(2.0), abs=1e-12)
    assert float(offsets.coupler) == pytest.approx(math.sqrt(148.0), abs=1e-12)
    assert bool(offsets.finite)
    # L is the same in both poses to 1e-9
    arm_a = offsets.arm * cmath.exp(1j * offsets.gamma)
    arm_b = offsets.arm * cmath.exp(1j * (offsets.gamma + math.radians(60.0)))
    assert abs(abs(arm_a - 10) - abs(arm_b - 14 * cmath.exp(1j * math.radians(150.0)))) < 1e-9


def test_arm_offsets_say_when_k_passes_through_infinity():
    # M turns 60 degrees while x - o turns 90: K would have to be infinite inside the interval
    offsets = arm_offsets(0j, 1 + 0j, cmath.exp(1j * math.radians(60.0)), 10 + 0j, 14j)
    assert math.degrees(float(offsets.high - offsets.low)) == pytest.approx(150.0, abs=1e-9)
    assert not bool(offsets.finite)


def rocker_drive(gamma: float, o=0j, pivot=30 + 25j, x_a=30 + 0j, turn_deg=30.0, rocker_deg=60.0, samples=60):
    """A rocker (M turning ``rocker_deg`` about ``o``) driving a rotor about ``pivot`` through K at ``gamma``.

    Returns whether the rotor moves monotonically to its pose b and back, and the sine of the K-L angle
    over the motion (signed: it changes sign where K and L become collinear).
    """
    from chacra.synthesis.dyads import drive_rotor

    x_b = pivot + cmath.exp(1j * math.radians(turn_deg)) * (x_a - pivot)
    beta = math.radians(rocker_deg)
    k = float(rocker_arm_length(o, cmath.exp(1j * gamma), cmath.exp(1j * (beta + gamma)), x_a, x_b))
    t = np.concatenate([np.linspace(0, 1, samples // 2 + 1), np.linspace(1, 0, samples // 2 + 1)[1:]])
    end = o + k * np.exp(1j * (beta * t + gamma))
    coupler = abs(end[0] - x_a)
    motion = drive_rotor(np.array([pivot]), np.array([x_a]), np.array([x_b]), end[None, :], np.array([coupler]),
                         samples // 2)
    x = pivot + np.exp(1j * motion.sweep[0]) * (x_a - pivot)
    sine = (np.conj(end - o) * (x - end)).imag / (np.abs(end - o) * np.abs(x - end))
    return bool(motion.valid[0]), sine, x_b


def test_arm_offset_in_the_middle_never_lets_k_and_l_become_collinear():
    """|x - o| grows monotonically as the rotor turns 30 degrees; M turns 60 degrees."""
    o, x_a = 0j, 30 + 0j
    _, _, x_b = rocker_drive(0.0)
    offsets = arm_offsets(o, 1 + 0j, cmath.exp(1j * math.radians(60.0)), x_a, x_b)
    assert bool(offsets.finite)
    # known bounds: K against x_a - o in pose a (gamma_a + 180 = 180), along x_b - o in pose b
    # (gamma_b = arg(x_b) - 60 = -55.5 degrees)
    gamma_b = math.degrees(cmath.phase(x_b)) - 60.0
    assert gamma_b == pytest.approx(-55.49391402, abs=1e-6)
    bounds = sorted(math.degrees(float(v)) % 360.0 for v in (offsets.low, offsets.high))
    assert bounds == pytest.approx([180.0, gamma_b + 360.0], abs=1e-9)
    assert math.degrees(float(offsets.gamma)) % 360.0 == pytest.approx(0.5 * (180.0 + gamma_b + 360.0), abs=1e-9)
    middle_ok, middle_sine, _ = rocker_drive(float(offsets.gamma))
    assert middle_ok
    assert np.abs(middle_sine).min() > 0.5  # far from collinear all the way
    assert (np.sign(middle_sine) == np.sign(middle_sine[0])).all()
    # just inside either bound it still works, with K and L nearly collinear at one pose
    for gamma in (float(offsets.low) + 0.02, float(offsets.high) - 0.02):
        ok, sine, _ = rocker_drive(gamma)
        assert ok
        assert 0 < np.abs(sine).min() < np.abs(middle_sine).min()
    # just outside, K and L pass through collinearity inside the motion: the rotor turns back early
    for gamma in (float(offsets.low) - 0.1, float(offsets.high) + 0.1):
        ok, sine, _ = rocker_drive(gamma)
        assert not ok
        assert (np.sign(sine) != np.sign(sine[0])).any()


def test_offset_bounds_are_those_of_arm_offsets():
    """offset_bounds gives arm_offsets' low, high and finite, value for value, without the rest."""
    rng = np.random.default_rng(4)
    for _ in range(20):
        n = int(rng.integers(1, 50))
        o = complex(*rng.normal(size=2) * 20)
        rocker_a = cmath.exp(1j * rng.uniform(-3, 3))
        rocker_b = rocker_a * cmath.exp(1j * rng.uniform(-1, 1))
        x_a = (rng.normal(size=n) + 1j * rng.normal(size=n)) * 30
        x_b = x_a * np.exp(1j * rng.uniform(-1, 1, n)) + rng.normal(size=n)
        x_b[::5] = x_a[::5]  # K undefined: no turn between the poses
        full = arm_offsets(o, rocker_a, rocker_b, x_a, x_b)
        low, high, finite = offset_bounds(o, rocker_a, rocker_b, x_a, x_b)
        np.testing.assert_array_equal(low, full.low)
        np.testing.assert_array_equal(high, full.high)
        np.testing.assert_array_equal(finite, full.finite)

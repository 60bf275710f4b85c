"""chacra.synthesis.propagators: bars M and N a safety angle alpha away from collinearity.

The copy of the paper in shared/ prints equation (4) as s = (d_a^2 + d_b^2) / (2 cos(alpha) (d_a + d_b));
equal N in both poses needs the difference, s = (d_far - d_near) / (2 cos(alpha)).
"""

import cmath
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from chacra.synthesis.propagators import Propagator, propagator, propagator_offset

EXACT = 1e-9

coordinate = st.floats(-150.0, 150.0, allow_nan=False, allow_infinity=False)
point = st.builds(complex, coordinate, coordinate)


def angle_at_p(p: complex, q: complex, r: complex) -> float:
    """Angle between bar M (p -> q) and the line from p to r, in [0, pi]."""
    return abs(cmath.phase((q - p) / (r - p)))


def distance_to_line(q: complex, p: complex, r: complex) -> float:
    return abs(((q - p) * (r - p).conjugate()).imag) / abs(r - p)


@pytest.mark.parametrize("d_far, d_near, alpha_deg, expected", [
    (100.0, 80.0, 60.0, 20.0),                                   # cos 60 = 1/2: s = 20 / 1
    (100.0, 80.0, 45.0, 20.0 / math.sqrt(2.0)),                  # 20 / (2 / sqrt 2)
    (50.0, 40.0, 0.0, 5.0),                                      # collinear limit: (50 - 40) / 2
    (143.0, 127.0, 35.0, 16.0 / (2.0 * 0.8191520442889918)),     # cos 35 = 0.81915...
])
def test_offset_known_answers(d_far, d_near, alpha_deg, expected):
    alpha = math.radians(alpha_deg)
    assert propagator_offset(d_far, d_near, alpha) == pytest.approx(expected, rel=1e-12)
    assert propagator_offset(d_near, d_far, alpha) == pytest.approx(expected, rel=1e-12)


def test_offset_hand_computed_example_and_the_printed_plus_sign_is_wrong():
    # r = 0, p_a = 100 (far), p_b = 80i (near), alpha = 60 degrees: s = (100 - 80) / (2 * 0.5) = 20
    alpha = math.radians(60.0)
    r, p_a, p_b = 0j, 100 + 0j, 80j
    s = propagator_offset(100.0, 80.0, alpha)
    assert s == pytest.approx(20.0, rel=1e-12)
    # N's squared length: far d^2 + s^2 - 2 d s cos(alpha), near d^2 + s^2 + 2 d s cos(alpha)
    assert 100 ** 2 + s ** 2 - 2 * 100 * s * 0.5 == pytest.approx(80 ** 2 + s ** 2 + 2 * 80 * s * 0.5, rel=1e-12)
    built = propagator(r, p_a, p_b, alpha, 1.0)
    assert built.length_m == pytest.approx(20.0, rel=1e-12)
    assert built.length_n == pytest.approx(math.sqrt(100 ** 2 + 400 - 2000), rel=1e-12)
    assert built.moment_arm == pytest.approx(20.0 * math.sin(alpha), rel=1e-12)

    # the formula as printed gives bars of different length in the two poses
    printed = (100.0 ** 2 + 80.0 ** 2) / (2 * math.cos(alpha) * (100.0 + 80.0))
    assert abs(printed - s) > 1.0
    toward_a, toward_b = (r - p_a) / abs(r - p_a), (r - p_b) / abs(r - p_b)
    q_a = p_a + printed * toward_a * cmath.exp(1j * alpha)
    q_b = p_b + printed * toward_b * cmath.exp(1j * (math.pi - alpha))
    assert abs(abs(q_a - r) - abs(q_b - r)) > 1.0


@settings(max_examples=60, deadline=None)
@given(d_a=st.floats(5.0, 300.0), d_b=st.floats(5.0, 300.0), alpha_deg=st.floats(15.0, 60.0))
def test_printed_plus_formula_never_gives_equal_lengths(d_a, d_b, alpha_deg):
    assume(abs(d_a - d_b) > 0.5)
    alpha = math.radians(alpha_deg)
    far, near = max(d_a, d_b), min(d_a, d_b)
    printed = (d_a ** 2 + d_b ** 2) / (2 * math.cos(alpha) * (d_a + d_b))
    corrected = propagator_offset(d_a, d_b, alpha)
    for s, equal in ((printed, False), (corrected, True)):
        n_far = far ** 2 + s ** 2 - 2 * far * s * math.cos(alpha)
        n_near = near ** 2 + s ** 2 + 2 * near * s * math.cos(alpha)
        assert (abs(n_far - n_near) <= 1e-9 * max(n_far, 1.0)) is equal


def check_propagator(built: Propagator, r, p_a, p_b, alpha, side):
    d_a, d_b = abs(r - p_a), abs(r - p_b)
    s = abs(d_a - d_b) / (2 * math.cos(alpha))
    scale = max(1.0, d_a, d_b, s)
    assert built.length_m == pytest.approx(s, rel=1e-12, abs=1e-12)
    # M and N have the same lengths in both poses
    assert abs(abs(built.joint_a - p_a) - built.length_m) < EXACT * scale
    assert abs(abs(built.joint_b - p_b) - built.length_m) < EXACT * scale
    assert abs(abs(built.joint_a - r) - built.length_n) < EXACT * scale
    assert abs(abs(built.joint_b - r) - built.length_n) < EXACT * scale
    # alpha from the line p-r in the far pose, pi - alpha in the near one
    far_is_a = d_a > d_b
    angle_a, angle_b = angle_at_p(p_a, built.joint_a, r), angle_at_p(p_b, built.joint_b, r)
    expected_a, expected_b = (alpha, math.pi - alpha) if far_is_a else (math.pi - alpha, alpha)
    assert angle_a == pytest.approx(expected_a, abs=1e-9)
    assert angle_b == pytest.approx(expected_b, abs=1e-9)
    # so the two bars are never collinear at the poses
    # the moment arm is s sin(alpha), the distance from q to the line p r, in both poses
    assert built.moment_arm == pytest.approx(s * math.sin(alpha), rel=1e-12, abs=1e-12)
    assert distance_to_line(built.joint_a, p_a, r) == pytest.approx(built.moment_arm, abs=EXACT * scale)
    assert distance_to_line(built.joint_b, p_b, r) == pytest.approx(built.moment_arm, abs=EXACT * scale)
    # both on the chosen side of the line from p to r
    for p, q in ((p_a, built.joint_a), (p_b, built.joint_b)):
        assert math.copysign(1.0, ((r - p).conjugate() * (q - p)).imag) == side
    assert built.side == side


@pytest.mark.parametrize("side", [1.0, -1.0])
@pytest.mark.parametrize("alpha_deg", [20.0, 35.0, 50.0])
def test_propagator_geometry_hand_cases(side, alpha_deg):
    alpha = math.radians(alpha_deg)
    for r, p_a, p_b in ((0j, 100 + 0j, 80j), (10 + 5j, 40 - 20j, 70 + 30j), (-3 + 2j, 12 + 1j, 60 + 44j)):
        check_propagator(propagator(r, p_a, p_b, alpha, side), r, p_a, p_b, alpha, side)


@settings(max_examples=300, deadline=None)
@given(r=point, p_a=point, p_b=point, alpha_deg=st.floats(5.0, 70.0), side=st.sampled_from([1.0, -1.0]))
def test_propagator_geometry_random(r, p_a, p_b, alpha_deg, side):
    assume(min(abs(r - p_a), abs(r - p_b)) > 1e-2)
    assume(abs(abs(r - p_a) - abs(r - p_b)) > 1e-3)
    alpha = math.radians(alpha_deg)
    built = propagator(r, p_a, p_b, alpha, side)
    assert built is not None
    check_propagator(built, r, p_a, p_b, alpha, side)


def test_moment_arm_grows_with_alpha_like_tan():
    r, p_a, p_b = 0j, 100 + 0j, 80j
    arms = [propagator(r, p_a, p_b, math.radians(a), 1.0).moment_arm for a in (20.0, 35.0, 50.0)]
    assert arms[0] < arms[1] < arms[2]
    for a, arm in zip((20.0, 35.0, 50.0), arms):
        assert arm == pytest.approx(10.0 * math.tan(math.radians(a)), rel=1e-12)


def test_no_propagator_when_the_distance_does_not_change():
    assert propagator(0j, 50 + 0j, 50j, math.radians(35), 1.0) is None
    assert propagator(0j, 0j, 50j, math.radians(35), 1.0) is None
    assert propagator(0j, 50 + 0j, 0j, math.radians(35), 1.0) is None


def test_propagator_is_usable_as_a_dyad_between_the_poses():
    """Between the poses (p turning about a pivot), M and N still meet, alpha or more from collinear."""
    from chacra.synthesis.dyads import circle_meet, side_of

    alpha = math.radians(35.0)
    # r is off to one side, so |p - r| grows monotonically as p turns from pose a to pose b
    pivot, p_a, r = 0j, 60 + 0j, 130 * cmath.exp(-1j * math.radians(30.0))
    sweeps = np.linspace(0.0, math.radians(25.0), 26)
    p = pivot + np.exp(1j * sweeps) * (p_a - pivot)
    built = propagator(r, complex(p[0]), complex(p[-1]), alpha, 1.0)
    branch = side_of(p[0], r, built.joint_a)
    q, height_squared, sine = circle_meet(p, built.length_m, r, built.length_n, branch)
    assert (height_squared > 0).all()
    assert q[-1] == pytest.approx(built.joint_b, abs=1e-9)
    # the moment arm between the poses is never below s sin(alpha) (the paper's inequality (5))
    arms = np.abs(((q - p) * np.conj(r - p)).imag) / np.abs(r - p)
    assert arms.min() >= built.moment_arm - 1e-9

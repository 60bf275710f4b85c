"""chacra.synthesis.buildable: the arm-length bound, hole distances and the cheapest fix (known answers)."""

import cmath
import math

import numpy as np
import pytest

from chacra.examples.linkages import four_bar
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.synthesis.buildable import (arm_length_bound, cheapest_fix, hole_gaps, nominal_swing, rocker_swing,
                                        short_gaps, shortest_gap)

# ------------------------------------------------------------------ the bound, by hand


def test_an_80_mm_link_turning_20_degrees_at_alpha_35():
    # chord 2 * 80 sin(10) = 27.78 mm; the rocker swings 180 - 70 = 110 degrees: K = 80 sin(10) / sin(55)
    assert nominal_swing(math.radians(35.0)) == pytest.approx(math.radians(110.0))
    bound = arm_length_bound(80.0, math.radians(20.0), nominal_swing(math.radians(35.0)))
    assert bound == pytest.approx(13.8919 / 0.819152, rel=1e-5)  # 16.96 mm ("about 14" in the issue)
    assert 14.0 <= bound <= 17.5


def test_a_50_mm_link_turning_12_degrees_at_alpha_35_and_50():
    at_35 = arm_length_bound(50.0, math.radians(12.0), nominal_swing(math.radians(35.0)))
    at_50 = arm_length_bound(50.0, math.radians(12.0), nominal_swing(math.radians(50.0)))
    assert at_35 == pytest.approx(5.22642 / 0.819152, rel=1e-5)  # 6.38 mm
    assert at_50 == pytest.approx(5.22642 / 0.642788, rel=1e-5)  # 8.13 mm
    # a larger alpha shortens the swing and lengthens the arm, by sin(55) / sin(40)
    assert at_50 / at_35 == pytest.approx(math.sin(math.radians(55)) / math.sin(math.radians(40)))


def test_the_bound_is_the_arm_whose_end_moves_along_the_same_chord():
    radius, turn, swing = 37.0, math.radians(17.0), math.radians(96.0)
    arm = arm_length_bound(radius, turn, swing)
    assert 2 * arm * math.sin(swing / 2) == pytest.approx(2 * radius * math.sin(turn / 2))
    # signs do not matter, arrays broadcast
    np.testing.assert_allclose(arm_length_bound(np.array([radius, 2 * radius]), -turn, -swing), [arm, 2 * arm])


def test_the_rocker_swing_with_a_far_anchor_is_the_nominal_swing_less_the_parts_turn():
    alpha, turn = math.radians(35.0), math.radians(20.0)
    pivot_a = 10j
    pivot_b = cmath.exp(1j * turn) * pivot_a  # the part turns about the origin
    far = 1e7 + 0j  # N's pivot so far away that the line to it never turns
    swing = rocker_swing(alpha, far, pivot_a, pivot_b, turn, 1.0)
    # p moves away from r (its x falls), so pose a is the near pose: M turns -(pi - 2 alpha) in the parent frame
    assert abs(far - pivot_a) < abs(far - pivot_b)
    assert swing == pytest.approx(-(math.pi - 2 * alpha) - turn, abs=1e-6)
    assert rocker_swing(alpha, far, pivot_a, pivot_b, turn, -1.0) == pytest.approx(math.pi - 2 * alpha - turn,
                                                                                     abs=1e-6)


def test_the_rocker_swing_counts_the_turn_of_the_line_between_the_pivots():
    alpha = math.radians(40.0)
    anchor, pivot_a, pivot_b = 0j, 30 + 0j, 20 + 20j  # |r - p| shrinks from 30 to 28.3: pose a is far
    line_turn = cmath.phase((anchor - pivot_b) / (anchor - pivot_a))
    assert rocker_swing(alpha, anchor, pivot_a, pivot_b, 0.1, 1.0) == pytest.approx(
        math.pi - 2 * alpha + line_turn - 0.1)


# ------------------------------------------------------------------ holes


def test_hole_gaps_of_a_four_bar_are_its_link_lengths():
    mechanism = four_bar(5.0, 50.0, 40.0, 45.0)
    gaps = {g.body: g for g in hole_gaps(mechanism)}
    assert gaps["crank"].distance == pytest.approx(5.0)
    assert gaps["coupler"].distance == pytest.approx(50.0)
    assert gaps["rocker"].distance == pytest.approx(40.0)
    assert gaps["frame"].distance == pytest.approx(45.0)
    assert gaps["crank"].role == "crank" and set(gaps["crank"].joints) == {"motor", "crank-coupler"}
    assert shortest_gap(mechanism).body == "crank"
    # 3 mm pins in 3.2 mm holes need 5.2 mm: the 5 mm crank is too short, a 2 mm pin's 4.2 mm is enough
    assert [g.body for g in short_gaps(mechanism, DEFAULT_HARDWARE)] == ["crank"]
    assert short_gaps(mechanism, Hardware(pin=2.0, hole=2.2)) == []


# ------------------------------------------------------------------ the cheapest fix


def test_the_cheapest_fix_for_a_short_arm():
    # the longest arm found is 3.4 mm for a turn of 8 degrees: 5.2 mm needs sin(theta/2) 5.2 / 3.4 times larger
    fix = cheapest_fix(3.4, math.radians(8.0), DEFAULT_HARDWARE)
    assert fix.turn_deg == pytest.approx(math.degrees(2 * math.asin(math.sin(math.radians(4.0)) * 5.2 / 3.4)))
    assert round(fix.turn_deg) == 12
    assert fix.scale == pytest.approx(5.2 / 3.4)
    # a 3.4 mm arm holds holes of 3.4 - 2 (wall) = 1.4 mm: pins of 1.2 mm, in half millimetres down: 1
    assert fix.pin == 1.0
    assert cheapest_fix(4.6, math.radians(20.0), DEFAULT_HARDWARE).pin == 2.0
    assert cheapest_fix(2.0, math.radians(20.0), DEFAULT_HARDWARE).pin is None
    assert cheapest_fix(0.5, math.radians(60.0), DEFAULT_HARDWARE).turn_deg is None  # no turn is enough

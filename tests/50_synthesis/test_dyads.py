"""chacra.synthesis.dyads: where two circles meet, and a rotor driven through bar L."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.synthesis.dyads import circle_meet, drive_rotor, meet_rotor, side_of
from chacra.synthesis.trimmers import crank_directions, trimmer_lengths


def test_circle_meet_known_answer():
    meeting, height_squared, sine = circle_meet(0j, 5.0, 8 + 0j, 5.0, 1.0)
    assert complex(meeting) == pytest.approx(4 + 3j, abs=1e-12)  # left of the line from 0 to 8
    assert float(height_squared) == pytest.approx((3 / 8) ** 2, abs=1e-12)
    # the angle between the two radii at the meeting point: |(-4, -3) x (4, -3)| / 25 = 24 / 25
    assert float(sine) == pytest.approx(24 / 25, abs=1e-12)
    meeting, _, _ = circle_meet(0j, 5.0, 8 + 0j, 5.0, -1.0)
    assert complex(meeting) == pytest.approx(4 - 3j, abs=1e-12)


def test_circle_meet_unequal_radii_and_rotated_centres():
    first, second = 2 + 1j, 2 + 1j + 13j  # 13 apart, along +y
    meeting, height_squared, sine = circle_meet(first, 5.0, second, 12.0, 1.0)
    assert abs(meeting - first) == pytest.approx(5.0, abs=1e-12)
    assert abs(meeting - second) == pytest.approx(12.0, abs=1e-12)
    # 5-12-13: the radii meet at a right angle
    assert float(sine) == pytest.approx(1.0, abs=1e-12)
    assert float(side_of(first, second, meeting)) == 1.0
    assert float(height_squared) > 0


def test_circle_meet_reports_circles_that_do_not_meet():
    _, height_squared, _ = circle_meet(np.array([0j, 0j]), np.array([2.0, 20.0]), np.array([10 + 0j, 10 + 0j]),
                                       np.array([3.0, 3.0]), 1.0)
    assert (height_squared < 0).all()  # too far apart, one inside the other
    # coincident centres: no meeting point, no NaN
    _, height_squared, sine = circle_meet(0j, 5.0, 0j, 5.0, 1.0)
    assert float(height_squared) < 0
    assert float(sine) == 0.0


def test_side_of():
    assert float(side_of(0j, 10 + 0j, 5 + 1j)) == 1.0
    assert float(side_of(0j, 10 + 0j, 5 - 1j)) == -1.0
    np.testing.assert_array_equal(side_of(0j, 1j, np.array([-1 + 0j, 1 + 0j])), [1.0, -1.0])


def crank_drive(pivot, x_a, turn_deg, o, samples=120):
    """A crank on ``o`` driving a rotor about ``pivot`` from x_a to x_a turned by ``turn_deg``."""
    x_b = pivot + np.exp(1j * math.radians(turn_deg)) * (x_a - pivot)
    crank, coupler = trimmer_lengths(abs(x_a - o), abs(x_b - o))
    direction_a, direction_b = crank_directions(o, x_a, x_b)
    motor_b = float(np.mod(np.angle(direction_b / direction_a), 2 * math.pi))
    half = samples // 2
    motor = np.concatenate([np.linspace(0, motor_b, half + 1), np.linspace(motor_b, 2 * math.pi, half + 1)[1:]])
    arm_end = o + crank * direction_a * np.exp(1j * motor)
    motion = drive_rotor(np.array([pivot]), np.array([x_a]), np.array([x_b]), arm_end[None, :],
                         np.array([float(coupler)]), half)
    return motion, x_b, half


def test_drive_rotor_crank_rocker():
    motion, _, half = crank_drive(0j, 30 + 0j, 20.0, 10 + 60j)
    assert motion.valid.shape == (1,)
    assert bool(motion.valid[0])
    assert motion.sweep.shape == (1, 2 * half + 1)
    assert motion.sweep[0, 0] == pytest.approx(0.0, abs=1e-9)
    assert motion.sweep[0, half] == pytest.approx(math.radians(20.0), abs=1e-6)
    assert motion.sweep[0, -1] == pytest.approx(0.0, abs=1e-6)  # back in pose a after the full turn
    # monotonic out and back, within the poses
    assert (np.diff(motion.sweep[0, : half + 1]) >= -1e-9).all()
    assert (np.diff(motion.sweep[0, half:]) <= 1e-9).all()
    assert 0 < motion.margin_deg[0] <= 90
    assert motion.branch[0] in (-1.0, 1.0)


def test_drive_rotor_margin_is_the_smallest_transmission_angle():
    pivot, x_a, o = 0j, 30 + 0j, 10 + 60j
    motion, x_b, half = crank_drive(pivot, x_a, 20.0, o)
    sweep = motion.sweep[0]
    x = pivot + np.exp(1j * sweep) * (x_a - pivot)
    # recompute the crank's end and the angle at x between the rotor radius and bar L
    crank, coupler = trimmer_lengths(abs(x_a - o), abs(x_b - o))
    direction_a, direction_b = crank_directions(o, x_a, x_b)
    motor_b = float(np.mod(np.angle(direction_b / direction_a), 2 * math.pi))
    motor = np.concatenate([np.linspace(0, motor_b, half + 1), np.linspace(motor_b, 2 * math.pi, half + 1)[1:]])
    end = o + crank * direction_a * np.exp(1j * motor)
    np.testing.assert_allclose(np.abs(x - end), float(coupler), atol=1e-6)
    radius, bar = x - pivot, x - end
    sines = np.abs((np.conj(radius) * bar).imag) / (np.abs(radius) * np.abs(bar))
    assert motion.margin_deg[0] == pytest.approx(math.degrees(math.asin(sines.min())), abs=1e-6)


def test_drive_rotor_rejects_a_drive_that_does_not_close():
    pivot, x_a, x_b = np.array([0j]), np.array([30 + 0j]), np.array([30 * np.exp(1j * 0.3)])
    samples = 40
    motor = np.linspace(0, 2 * math.pi, samples + 1)
    arm_end = (10 + 60j) + 20 * np.exp(1j * motor)[None, :]
    motion = drive_rotor(pivot, x_a, x_b, arm_end, np.array([5.0]), samples // 2)  # L far too short
    assert not motion.valid[0]


def test_drive_rotor_rejects_a_drive_that_misses_pose_b():
    motion, _, half = crank_drive(0j, 30 + 0j, 20.0, 10 + 60j)
    assert motion.valid[0]
    pivot, x_a = np.array([0j]), np.array([30 + 0j])
    wrong_b = np.array([30 * np.exp(1j * math.radians(35.0))])
    x_b_true = 30 * np.exp(1j * math.radians(20.0))
    crank, coupler = trimmer_lengths(abs(x_a[0] - (10 + 60j)), abs(x_b_true - (10 + 60j)))
    direction_a, direction_b = crank_directions(10 + 60j, x_a[0], x_b_true)
    motor_b = float(np.mod(np.angle(direction_b / direction_a), 2 * math.pi))
    motor = np.concatenate([np.linspace(0, motor_b, half + 1), np.linspace(motor_b, 2 * math.pi, half + 1)[1:]])
    arm_end = ((10 + 60j) + crank * direction_a * np.exp(1j * motor))[None, :]
    assert not drive_rotor(pivot, x_a, wrong_b, arm_end, np.array([float(coupler)]), half).valid[0]


def test_drive_rotor_is_vectorized_over_candidates():
    rng = np.random.default_rng(11)
    count, half = 64, 30
    pivot = np.zeros(count, complex)
    x_a = 30 * np.exp(1j * rng.uniform(0, 2 * math.pi, count))
    turn = np.radians(rng.uniform(-30, 30, count))
    x_b = x_a * np.exp(1j * turn)
    o = 70 * np.exp(1j * rng.uniform(0, 2 * math.pi, count))
    crank, coupler = trimmer_lengths(np.abs(x_a - o), np.abs(x_b - o))
    direction_a, direction_b = crank_directions(o, x_a, x_b)
    motor_b = np.mod(np.angle(direction_b / direction_a), 2 * math.pi)
    forward = np.linspace(0, 1, half + 1)[None, :] * motor_b[:, None]
    backward = motor_b[:, None] + np.linspace(0, 1, half + 1)[None, 1:] * (2 * math.pi - motor_b[:, None])
    motor = np.concatenate([forward, backward], axis=1)
    arm_end = o[:, None] + (crank * direction_a)[:, None] * np.exp(1j * motor)
    motion = drive_rotor(pivot, x_a, x_b, arm_end, coupler, half)
    assert motion.valid.shape == motion.margin_deg.shape == (count,)
    assert motion.sweep.shape == (count, 2 * half + 1)
    assert motion.valid.any()
    # wherever valid, each rotor reaches its own pose b
    valid = motion.valid
    np.testing.assert_allclose(motion.sweep[valid, half], turn[valid], atol=1e-6)
    # and each candidate gives the same answer alone as in the batch
    for k in np.nonzero(valid)[0][:5]:
        alone = drive_rotor(pivot[k:k + 1], x_a[k:k + 1], x_b[k:k + 1], arm_end[k:k + 1], coupler[k:k + 1], half)
        assert alone.valid[0]
        assert alone.margin_deg[0] == pytest.approx(motion.margin_deg[k], abs=1e-12)


def _random_drives(seed: int, count: int, half: int, rocking: bool):
    """Rotors about 0 driven by cranks (full turns) or rockers (a swing out and back) from random pivots.

    Many of them do not close, miss pose b, turn back and forth or keep a thin transmission angle.
    """
    rng = np.random.default_rng(seed)
    pivot = rng.normal(size=count) * 3 + 1j * rng.normal(size=count) * 3
    x_a = pivot + rng.uniform(5, 40, count) * np.exp(1j * rng.uniform(0, 2 * math.pi, count))
    turn = np.radians(rng.uniform(-60, 60, count))
    x_b = pivot + (x_a - pivot) * np.exp(1j * turn)
    o = rng.uniform(20, 90, count) * np.exp(1j * rng.uniform(0, 2 * math.pi, count))
    crank, coupler = trimmer_lengths(np.abs(x_a - o), np.abs(x_b - o))
    coupler = coupler * rng.choice([1.0, 1.0, 0.7, 1.3], count)  # some far off: they miss the poses
    direction_a, direction_b = crank_directions(o, x_a, x_b)
    if rocking:  # the arm swings to its pose-b direction and back, unevenly
        swing = np.angle(direction_b / direction_a)
        out = np.linspace(0, 1, half + 1) ** 1.5
        phase = np.concatenate([out, out[::-1][1:]])[None, :] * swing[:, None]
    else:
        motor_b = np.mod(np.angle(direction_b / direction_a), 2 * math.pi)
        forward = np.linspace(0, 1, half + 1)[None, :] * motor_b[:, None]
        backward = motor_b[:, None] + np.linspace(0, 1, half + 1)[None, 1:] * (2 * math.pi - motor_b[:, None])
        phase = np.concatenate([forward, backward], axis=1)
    arm_end = o[:, None] + (crank * direction_a)[:, None] * np.exp(1j * phase)
    return pivot, x_a, x_b, arm_end, coupler


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 60), half=st.sampled_from([10, 30, 60]),
       rocking=st.booleans(), minimum=st.floats(0.0, 60.0))
def test_drive_rotor_screen_keeps_every_row_that_works(seed, count, half, rocking, minimum):
    """With min_margin_deg, the rows valid with that margin and their sweeps are exactly those without."""
    pivot, x_a, x_b, arm_end, coupler = _random_drives(seed, count, half, rocking)
    full = drive_rotor(pivot, x_a, x_b, arm_end, coupler, half)
    screened = drive_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=minimum)
    works = full.valid & (full.margin_deg >= minimum)
    np.testing.assert_array_equal(screened.valid & (screened.margin_deg >= minimum), works)
    np.testing.assert_array_equal(screened.sweep[works], full.sweep[works])  # bit for bit
    np.testing.assert_array_equal(screened.margin_deg, full.margin_deg)
    np.testing.assert_array_equal(screened.branch, full.branch)
    # rows the screen drops have no sweep
    assert np.isnan(screened.sweep[~screened.valid]).all() or screened.valid.all()


def test_drive_rotor_screen_drops_a_rotor_that_turns_back_before_pose_b():
    """A rotor that closes, starts in pose a and reaches pose b but turns back on the way is not valid."""
    half, o = 20, 10 + 60j
    pivot, x_a = np.array([0j]), np.array([30 + 0j])
    x_b = 30 * np.exp(1j * math.radians(20.0)) * np.ones(1)
    crank, coupler = trimmer_lengths(abs(x_a[0] - o), abs(x_b[0] - o))
    direction_a, direction_b = crank_directions(o, x_a[0], x_b[0])
    motor_b = float(np.mod(np.angle(direction_b / direction_a), 2 * math.pi))
    motor = np.concatenate([np.linspace(0, motor_b, half + 1), np.linspace(motor_b, 2 * math.pi, half + 1)[1:]])
    arm_end = (o + crank * direction_a * np.exp(1j * motor))[None, :]
    coupler = np.array([float(coupler)])
    assert drive_rotor(pivot, x_a, x_b, arm_end, coupler, half).valid[0]
    # the same arm positions, but the drive hesitates: it goes back two samples midway to pose b
    order = np.r_[0:8, 6, 7, 8:half + 1, half + 3:2 * half + 1]
    assert len(order) == 2 * half + 1
    wobbling = arm_end[:, order]
    plain = drive_rotor(pivot, x_a, x_b, wobbling, coupler, half)
    screened = drive_rotor(pivot, x_a, x_b, wobbling, coupler, half, min_margin_deg=0.0)
    assert not plain.valid[0] and not screened.valid[0]
    assert np.isnan(screened.sweep[0]).all()  # dropped before its sweep was computed


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 40), rocking=st.booleans(),
       minimum=st.one_of(st.none(), st.floats(0.0, 50.0)), both_ways=st.booleans())
def test_meet_rotor_then_sweeps_is_drive_rotor(seed, count, rocking, minimum, both_ways):
    """drive_rotor is meet_rotor and the sweeps of its hopeful rows; sweeps of any rows, in any batches, agree."""
    half = 30
    pivot, x_a, x_b, arm_end, coupler = _random_drives(seed, count, half, rocking)
    motion = drive_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=minimum)
    meeting = meet_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=minimum, both_ways=both_ways)
    np.testing.assert_array_equal(meeting.margin_deg, motion.margin_deg)
    np.testing.assert_array_equal(meeting.branch, motion.branch)
    rows = np.flatnonzero(meeting.hopeful)
    for batch in (rows, rows[::-1], rows[: len(rows) // 2]):
        moves, sweep = meeting.sweeps(batch, half)
        np.testing.assert_array_equal(moves, motion.valid[batch])
        np.testing.assert_array_equal(sweep[moves], motion.sweep[batch][moves])
    assert not motion.valid[~meeting.hopeful].any()

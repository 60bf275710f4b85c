"""Tests of chacra.kinematics.workspace: large buffers are reused only once nothing refers to them."""

import numpy as np
import pytest

from chacra.examples import four_bar
from chacra.kinematics import Kinematics, motor_angles, simulate, workspace

SHAPE = (300, 360)  # 1.7 MB of complex numbers: pooled


@pytest.fixture(autouse=True)
def empty_pool():
    workspace.clear()
    yield
    workspace.clear()


def test_a_free_array_is_reused():
    first = workspace.take(SHAPE, complex)
    address = first.__array_interface__["data"][0]
    del first
    again = workspace.take(SHAPE, complex)
    assert again.__array_interface__["data"][0] == address
    assert again.shape == SHAPE and again.dtype == complex


def test_an_array_in_use_is_not_handed_out_twice():
    first = workspace.take(SHAPE, complex)
    second = workspace.take(SHAPE, complex)
    assert not np.shares_memory(first, second)


def test_a_view_keeps_its_array_taken():
    first = workspace.take(SHAPE, complex)
    row = first[7]
    del first
    second = workspace.take(SHAPE, complex)
    assert not np.shares_memory(row, second)


def test_shape_and_type_must_match():
    first = workspace.take(SHAPE, complex)
    del first
    assert workspace.take(SHAPE, float).dtype == float
    assert workspace.take((SHAPE[0] + 1, SHAPE[1]), complex).shape == (SHAPE[0] + 1, SHAPE[1])


def test_small_arrays_are_not_pooled():
    small = workspace.take((3, 4))
    address = small.__array_interface__["data"][0]
    kept = [small]
    assert workspace.take((3, 4)).__array_interface__["data"][0] != address
    assert workspace._pooled_bytes == 0
    del kept


def test_the_pool_stays_within_its_limit(monkeypatch):
    monkeypatch.setattr(workspace, "POOL_BYTES", 3 * np.prod(SHAPE) * 16)
    held = [workspace.take(SHAPE, complex) for _ in range(5)]
    assert workspace._pooled_bytes <= workspace.POOL_BYTES
    del held
    # freed arrays used longest ago make room for a new shape
    workspace.take((SHAPE[0] * 2, SHAPE[1]), complex)
    assert workspace._pooled_bytes <= workspace.POOL_BYTES


def test_results_kept_by_the_caller_are_not_overwritten():
    """Two traces and two motions of different mechanisms, all kept: each keeps its own numbers."""
    crank_rocker, other = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0), four_bar(25.0, 70.0, 60.0, 65.0)
    motor = np.radians(motor_angles(5000))  # steps enough for the arrays to be pooled
    first = Kinematics(crank_rocker).trace(motor)
    angles, positions = first.angles.copy(), first.positions.copy()
    second = Kinematics(crank_rocker).trace(motor + 0.5)
    assert not np.shares_memory(first.positions, second.positions)
    assert np.array_equal(first.angles, angles) and np.array_equal(first.positions, positions)
    assert workspace._pooled_bytes > 0
    motion = simulate(crank_rocker, steps=5000)
    rows = {body: pose.copy() for body, pose in motion.poses.items()}
    simulate(other, steps=5000)
    assert all(np.array_equal(motion.poses[body], rows[body]) for body in rows)


def test_repeated_simulations_give_the_same_numbers():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)
    first = simulate(mechanism, steps=5000)
    expected = {body: pose.copy() for body, pose in first.poses.items()}
    del first
    for _ in range(3):
        again = simulate(mechanism, steps=5000)
        assert all(np.array_equal(again.poses[body], expected[body]) for body in expected)
        del again

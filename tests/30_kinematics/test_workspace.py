"""Tests of chacra.kinematics.workspace: large buffers are reused only once their owner gives them back."""

import threading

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


def address(array: np.ndarray) -> int:
    return array.__array_interface__["data"][0]


def test_a_released_array_is_reused():
    first = workspace.take(SHAPE, complex)
    where = address(first)
    workspace.release(first)
    assert workspace.free_bytes() == first.nbytes
    again = workspace.take(SHAPE, complex)
    assert address(again) == where
    assert again.shape == SHAPE and again.dtype == complex
    assert workspace.free_bytes() == 0


def test_an_array_not_released_is_never_handed_out_again():
    first = workspace.take(SHAPE, complex)
    second = workspace.take(SHAPE, complex)
    assert not np.shares_memory(first, second)
    kept_view = first[7]
    del first  # dropped without release: the pool knows nothing of it
    third = workspace.take(SHAPE, complex)
    assert not np.shares_memory(kept_view, third) and workspace.free_bytes() == 0


def test_views_and_second_releases_are_refused():
    first = workspace.take(SHAPE, complex)
    with pytest.raises(ValueError, match="not a view"):
        workspace.release(first[:, :200])
    workspace.release(first)
    with pytest.raises(ValueError, match="released already"):
        workspace.release(first)
    assert workspace.free_bytes() == first.nbytes


def test_shape_and_type_must_match():
    workspace.release(workspace.take(SHAPE, complex))
    assert workspace.take(SHAPE, float).dtype == float
    assert workspace.take((SHAPE[0] + 1, SHAPE[1]), complex).shape == (SHAPE[0] + 1, SHAPE[1])
    assert workspace.free_bytes() == np.prod(SHAPE) * 16  # the complex array still waits


def test_small_arrays_are_not_pooled():
    small = workspace.take((3, 4))
    workspace.release(small, None)
    assert workspace.free_bytes() == 0


def test_the_pool_stays_within_its_limit(monkeypatch):
    monkeypatch.setattr(workspace, "POOL_BYTES", 3 * np.prod(SHAPE) * 16)
    held = [workspace.take(SHAPE, complex) for _ in range(5)]
    workspace.release(*held)
    assert workspace.free_bytes() == workspace.POOL_BYTES
    # the arrays given back last are kept (the warmest)
    kept = {address(workspace.take(SHAPE, complex)) for _ in range(3)}
    assert kept == {address(array) for array in held[2:]}


def test_threads_never_share_an_array():
    """Eight threads take, fill, check and give back arrays of one shape: none sees another's numbers."""
    clashes = []

    def worker(number):
        for _ in range(30):
            array = workspace.take(SHAPE, complex)
            array.fill(number)
            if not np.all(array == number):
                clashes.append(number)
            workspace.release(array)

    workers = [threading.Thread(target=worker, args=(number,)) for number in range(8)]
    for thread in workers:
        thread.start()
    for thread in workers:
        thread.join(60)
    assert clashes == []
    assert 0 < workspace.free_bytes() <= 8 * np.prod(SHAPE) * 16


def test_a_released_trace_gives_its_arrays_back_and_refuses_use():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)
    trace = Kinematics(mechanism).trace(np.radians(motor_angles(5000)))  # steps enough for pooled arrays
    assert trace.body_angles.shape[1] == 5000
    trace.release()
    assert workspace.free_bytes() > 0
    with pytest.raises(RuntimeError, match="released"):
        _ = trace.positions
    trace.release()  # a second release does nothing


def test_results_kept_by_the_caller_are_not_overwritten():
    """Two traces and two motions of different mechanisms, all kept: each keeps its own numbers."""
    crank_rocker, other = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0), four_bar(25.0, 70.0, 60.0, 65.0)
    motor = np.radians(motor_angles(5000))  # steps enough for the arrays to be pooled
    first = Kinematics(crank_rocker).trace(motor)
    angles, positions = first.angles.copy(), first.positions.copy()
    second = Kinematics(crank_rocker).trace(motor + 0.5)
    assert not np.shares_memory(first.positions, second.positions)
    assert np.array_equal(first.angles, angles) and np.array_equal(first.positions, positions)
    motion = simulate(crank_rocker, steps=5000)
    assert workspace.free_bytes() > 0  # the simulation gave its trace's arrays back
    rows = {body: pose.copy() for body, pose in motion.poses.items()}
    simulate(other, steps=5000)
    assert all(np.array_equal(motion.poses[body], rows[body]) for body in rows)
    assert np.array_equal(first.angles, angles) and np.array_equal(first.positions, positions)


def test_repeated_simulations_reuse_the_arrays_and_give_the_same_numbers():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)
    expected = {body: pose.copy() for body, pose in simulate(mechanism, steps=5000).poses.items()}
    pooled = workspace.free_bytes()
    assert pooled > 0
    for _ in range(3):
        again = simulate(mechanism, steps=5000)
        assert all(np.array_equal(again.poses[body], expected[body]) for body in expected)
        assert workspace.free_bytes() == pooled  # taken from the pool and given back

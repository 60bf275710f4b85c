"""Tests of chacra.geometry.transforms: rigid transforms of the plane (property based)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from chacra.geometry import Transform, rotation_matrix

PROPERTY = settings(max_examples=60, deadline=None, database=None)

angles = st.floats(-1080.0, 1080.0, allow_nan=False, allow_infinity=False)
coordinates = st.floats(-1000.0, 1000.0, allow_nan=False, allow_infinity=False)
transforms = st.builds(lambda r, x, y: Transform(r, (x, y)), angles, coordinates, coordinates)
point_arrays = st.integers(1, 12).flatmap(
    lambda n: arrays(np.float64, (n, 2), elements=st.floats(-500.0, 500.0, allow_nan=False)))


def assert_same(first: Transform, second: Transform, tolerance: float = 1e-9) -> None:
    """Equal as rigid maps: rotation modulo 360 and translation."""
    turn = (first.rotation_deg - second.rotation_deg + 180.0) % 360.0 - 180.0
    assert abs(turn) < tolerance
    assert math.dist(first.translation, second.translation) < tolerance * 1e3


# ------------------------------------------------------------ known answers


def test_rotation_matrix_quarter_turn():
    assert np.allclose(rotation_matrix(90.0), [[0.0, -1.0], [1.0, 0.0]], atol=1e-15)
    assert np.allclose(rotation_matrix(0.0), np.eye(2))


def test_apply_rotates_then_translates():
    transform = Transform(90.0, (10.0, -4.0))
    assert np.allclose(transform.apply([1.0, 0.0]), [10.0, -3.0])
    assert np.allclose(transform.apply([[1.0, 0.0], [0.0, 2.0]]), [[10.0, -3.0], [8.0, -4.0]])
    assert np.allclose(transform.apply_vector([1.0, 0.0]), [0.0, 1.0])


def test_identity_and_rows():
    assert Transform.identity() == Transform(0.0, (0.0, 0.0))
    row = (30.0, 12.5, -4.0)
    transform = Transform.from_row(row)
    assert transform == Transform(30.0, (12.5, -4.0))
    assert transform.as_row() == row


def test_compose_order_is_inner_first():
    rotate = Transform(90.0, (0.0, 0.0))
    shift = Transform(0.0, (5.0, 0.0))
    # first shift then rotate: (1, 0) -> (6, 0) -> (0, 6)
    assert np.allclose(rotate.compose(shift).apply([1.0, 0.0]), [0.0, 6.0])
    # first rotate then shift: (1, 0) -> (0, 1) -> (5, 1)
    assert np.allclose(shift.compose(rotate).apply([1.0, 0.0]), [5.0, 1.0])


def test_is_close_modulo_360():
    assert Transform(370.0, (1.0, 2.0)).is_close(Transform(10.0, (1.0, 2.0)), 1e-9)
    assert Transform(-179.9999, (0.0, 0.0)).is_close(Transform(180.0, (0.0, 0.0)), 1e-3)
    assert Transform(359.9, (0.0, 0.0)).is_close(Transform(-0.05, (0.0, 0.0)), 0.06)
    assert not Transform(10.0, (0.0, 0.0)).is_close(Transform(11.0, (0.0, 0.0)), 0.5)
    assert not Transform(0.0, (0.0, 0.0)).is_close(Transform(0.0, (0.3, 0.4)), 0.49)
    assert Transform(0.0, (0.0, 0.0)).is_close(Transform(0.0, (0.3, 0.4)), 0.5)


# ------------------------------------------------------------ properties


@PROPERTY
@given(transforms)
def test_inverse_round_trip(transform):
    assert_same(transform.compose(transform.inverse()), Transform.identity())
    assert_same(transform.inverse().compose(transform), Transform.identity())
    assert_same(transform.inverse().inverse(), transform)


@PROPERTY
@given(transforms, point_arrays)
def test_inverse_undoes_apply(transform, points):
    back = transform.inverse().apply(transform.apply(points))
    assert np.allclose(back, points, atol=1e-8)


@PROPERTY
@given(transforms, transforms, point_arrays)
def test_compose_is_apply_after_apply(outer, inner, points):
    assert np.allclose(outer.compose(inner).apply(points), outer.apply(inner.apply(points)), atol=1e-8)


@PROPERTY
@given(transforms, transforms, transforms)
def test_compose_is_associative(first, second, third):
    assert_same(first.compose(second).compose(third), first.compose(second.compose(third)), 1e-8)


@PROPERTY
@given(transforms, point_arrays)
def test_apply_on_arrays_matches_one_point_at_a_time(transform, points):
    together = transform.apply(points)
    assert together.shape == points.shape
    for point, placed in zip(points, together):
        assert np.allclose(transform.apply(point), placed, atol=1e-9)
        assert np.allclose(rotation_matrix(transform.rotation_deg) @ point + transform.translation, placed, atol=1e-8)


@PROPERTY
@given(transforms, point_arrays)
def test_apply_keeps_distances(transform, points):
    placed = transform.apply(points)
    original = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=-1)
    moved = np.linalg.norm(placed[:, None, :] - placed[None, :, :], axis=-1)
    assert np.allclose(original, moved, atol=1e-8)


@PROPERTY
@given(transforms, arrays(np.float64, (5, 2), elements=st.floats(-100.0, 100.0)))
def test_apply_vector_ignores_translation(transform, vectors):
    assert np.allclose(transform.apply_vector(vectors), transform.apply(vectors) - transform.apply([0.0, 0.0]),
                       atol=1e-8)


@PROPERTY
@given(transforms, transforms)
def test_relative_to(transform, frame):
    relative = transform.relative_to(frame)
    assert_same(frame.compose(relative), transform, 1e-8)
    assert_same(transform.relative_to(transform), Transform.identity(), 1e-8)
    assert_same(transform.relative_to(Transform.identity()), transform, 1e-8)


@PROPERTY
@given(transforms, st.integers(-3, 3), st.floats(0.01, 10.0))
def test_is_close_ignores_whole_turns(transform, turns, tolerance):
    turned = Transform(transform.rotation_deg + 360.0 * turns, transform.translation)
    assert transform.is_close(turned, tolerance)
    assert turned.is_close(transform, tolerance)
    off = Transform(transform.rotation_deg + 360.0 * turns + 2 * tolerance, transform.translation)
    assert not transform.is_close(off, tolerance)
    shifted = Transform(transform.rotation_deg, (transform.translation[0] + 2 * tolerance, transform.translation[1]))
    assert not transform.is_close(shifted, tolerance)


@pytest.mark.parametrize("points", [[1.0, 2.0], [[1.0, 2.0]], np.zeros((0, 2))])
def test_apply_shapes(points):
    result = Transform(30.0, (1.0, 1.0)).apply(points)
    assert result.shape == np.asarray(points, dtype=float).shape

"""chacra.synthesis.frames: rigid frames as complex pairs (z, t), x -> t + z x."""

import cmath
import math

import numpy as np
import pytest

from chacra.geometry import Transform
from chacra.synthesis.frames import apply, compose, frame_of, invert, to_complex, to_points, transform_of

TRANSFORMS = [Transform(), Transform(30.0, (1.0, 2.0)), Transform(-135.0, (-40.5, 7.25)), Transform(179.0, (0.0, -3.0))]
POINTS = np.array([[0.0, 0.0], [1.0, 0.0], [3.5, -2.0], [-10.0, 42.0]])


def test_frame_of_known_answer():
    rotation, translation = frame_of(Transform(90.0, (1.0, 2.0)))
    assert rotation == pytest.approx(1j, abs=1e-15)
    assert translation == 1 + 2j
    rotation, translation = frame_of(Transform(30.0, (0.0, 0.0)))
    assert rotation == pytest.approx(cmath.exp(1j * math.pi / 6), abs=1e-15)
    assert abs(rotation) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("transform", TRANSFORMS)
def test_transform_of_inverts_frame_of(transform):
    back = transform_of(frame_of(transform))
    assert back.rotation_deg == pytest.approx(transform.rotation_deg, abs=1e-12)
    assert back.translation == pytest.approx(transform.translation, abs=1e-12)


@pytest.mark.parametrize("transform", TRANSFORMS)
def test_apply_matches_transform_apply(transform):
    placed = apply(frame_of(transform), to_complex(POINTS))
    np.testing.assert_allclose(to_points(placed), transform.apply(POINTS), atol=1e-12)


def test_apply_known_answer():
    frame = frame_of(Transform(90.0, (10.0, 0.0)))
    assert apply(frame, 1 + 0j) == pytest.approx(10 + 1j, abs=1e-12)
    assert apply(frame, 0j) == pytest.approx(10 + 0j, abs=1e-12)


@pytest.mark.parametrize("outer", TRANSFORMS)
@pytest.mark.parametrize("inner", TRANSFORMS)
def test_compose_is_first_inner_then_outer(outer, inner):
    composed = compose(frame_of(outer), frame_of(inner))
    expected = outer.apply(inner.apply(POINTS))
    np.testing.assert_allclose(to_points(apply(composed, to_complex(POINTS))), expected, atol=1e-12)
    reference = frame_of(outer.compose(inner))
    assert composed[0] == pytest.approx(reference[0], abs=1e-12)
    assert composed[1] == pytest.approx(reference[1], abs=1e-12)


@pytest.mark.parametrize("transform", TRANSFORMS)
def test_invert(transform):
    frame = frame_of(transform)
    identity = compose(invert(frame), frame)
    assert identity[0] == pytest.approx(1.0, abs=1e-12)
    assert identity[1] == pytest.approx(0.0, abs=1e-12)
    identity = compose(frame, invert(frame))
    assert identity[0] == pytest.approx(1.0, abs=1e-12)
    assert identity[1] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(to_points(apply(invert(frame), to_complex(POINTS))),
                               transform.inverse().apply(POINTS), atol=1e-12)


def test_frames_of_arrays_broadcast():
    angles = np.radians([0.0, 45.0, 90.0])
    frames = (np.exp(1j * angles), np.array([0j, 1 + 1j, -2j]))
    placed = apply(frames, np.array([1 + 0j, 1 + 0j, 1 + 0j]))
    np.testing.assert_allclose(placed, [1, 1 + 1j + cmath.exp(1j * math.pi / 4), 1j - 2j], atol=1e-12)
    inverse = invert(frames)
    np.testing.assert_allclose(apply(inverse, placed), [1, 1, 1], atol=1e-12)
    composed = compose(frames, inverse)
    np.testing.assert_allclose(composed[0], 1.0, atol=1e-12)
    np.testing.assert_allclose(composed[1], 0.0, atol=1e-12)


def test_to_complex_and_back():
    values = to_complex(POINTS)
    assert values.shape == (4,)
    assert values[2] == 3.5 - 2j
    np.testing.assert_array_equal(to_points(values), POINTS)
    assert to_points(np.array([1 + 2j])).shape == (1, 2)

"""Rigid frames as complex pairs ``(z, t)``: a point ``x`` maps to ``t + z x``.

``z`` is a unit complex number (the rotation), ``t`` the translation. Arrays
of frames are pairs of complex arrays of one shape.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from chacra.geometry import Transform

__all__ = ["Frame", "frame_of", "compose", "invert", "apply", "to_complex", "to_points", "transform_of"]

Frame = tuple  # (rotation: complex or ndarray, translation: complex or ndarray)


def frame_of(transform: Transform) -> Frame:
    """The frame ``(exp(i rotation), translation)`` of a :class:`~chacra.geometry.Transform`."""
    return cmath.exp(1j * math.radians(transform.rotation_deg)), complex(*transform.translation)


def transform_of(frame: Frame) -> Transform:
    """The :class:`~chacra.geometry.Transform` of a frame (one frame, not an array of them)."""
    rotation, translation = frame
    return Transform(math.degrees(cmath.phase(rotation)), (translation.real, translation.imag))


def compose(outer: Frame, inner: Frame) -> Frame:
    """``outer ∘ inner``: first ``inner``, then ``outer``."""
    return outer[0] * inner[0], outer[1] + outer[0] * inner[1]


def invert(frame: Frame) -> Frame:
    """The inverse frame: ``invert(f)`` undoes ``f`` (arrays of frames invert element by element)."""
    rotation = np.conj(frame[0])
    return rotation, -rotation * frame[1]


def apply(frame: Frame, points):
    """``t + z x`` for complex points ``x`` of any shape (broadcast with arrays of frames)."""
    return frame[1] + frame[0] * points


def to_complex(points) -> np.ndarray:
    """(n, 2) points as complex numbers, shape (n,)."""
    points = np.asarray(points, dtype=float)
    return points[..., 0] + 1j * points[..., 1]


def to_points(values) -> np.ndarray:
    """Complex numbers of shape (n,) as (n, 2) points."""
    values = np.asarray(values)
    return np.stack([values.real, values.imag], axis=-1)

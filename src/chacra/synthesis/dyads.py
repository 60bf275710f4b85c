"""The rotor dyad, vectorized over candidates and motor samples.

A rotor (a child turning about a pin, or a connector's first bar) is driven
through bar L by the end of a driving arm (a crank or a rocker's arm K).
Its attachment point ``x`` lies on the circle of radius ``|x_a - pivot|``
about ``pivot`` and at distance L from the arm's end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RotorMotion", "drive_rotor", "circle_meet", "finite"]

_LARGEST = np.finfo(float).max


def finite(values: np.ndarray, nan: float = 0.0) -> np.ndarray:
    """``numpy.nan_to_num(values, nan=nan)`` for float arrays, at a fraction of its cost: NaN becomes
    ``nan``, infinities the largest finite floats."""
    result = np.where(values == values, values, nan)  # NaN alone differs from itself
    return np.clip(result, -_LARGEST, _LARGEST, out=result)


def circle_meet(first_centre, first_radius, second_centre, second_radius, branch):
    """Meeting point of two circles, arrays broadcast; also the squared height and the sine at the meeting.

    ``branch`` (+1 / -1) picks the side of the line from the first centre to the second.
    """
    span = second_centre - first_centre
    span_squared = np.abs(span) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        along = 0.5 + 0.5 * (first_radius ** 2 - second_radius ** 2) / span_squared
        height_squared = first_radius ** 2 / span_squared - along ** 2
        height = np.sqrt(np.maximum(height_squared, 0.0))
        meeting = first_centre + span * (along + 1j * branch * height)
        sine = span_squared * height / (first_radius * second_radius)
    return meeting, finite(height_squared, nan=-1.0), finite(sine, nan=0.0)


def side_of(first_centre, second_centre, point):
    """+1 where ``point`` is left of the line from the first centre to the second, else -1."""
    return np.where((np.conj(second_centre - first_centre) * (point - first_centre)).imag >= 0, 1.0, -1.0)


def _unwrapped(angles: np.ndarray) -> np.ndarray:
    """Angles (N, S) made continuous along axis 1 (cheaper than numpy.unwrap)."""
    steps = np.diff(angles, axis=1)
    steps -= (2 * np.pi) * np.round(steps / (2 * np.pi))
    result = np.empty_like(angles)
    result[:, 0] = angles[:, 0]
    np.cumsum(steps, axis=1, out=result[:, 1:])
    result[:, 1:] += angles[:, :1]
    return result


@dataclass(frozen=True, eq=False)
class RotorMotion:
    """Result for N candidates over S motor samples.

    Attributes
    ----------
    valid : ndarray of bool, shape (N,)
        Closes everywhere, reaches pose b on its branch, moves monotonically between the poses.
    margin_deg : ndarray, shape (N,)
        Smallest transmission angle at ``x`` over the cycle.
    sweep : ndarray, shape (N, S)
        Rotor rotation from pose a at each sample (radians).
    branch : ndarray, shape (N,)
    """

    valid: np.ndarray
    margin_deg: np.ndarray
    sweep: np.ndarray
    branch: np.ndarray


def drive_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index: int, monotonic_slack: float = 1e-9) -> RotorMotion:
    """Drive rotors through bars of length ``coupler`` from arm ends ``arm_end``.

    Parameters
    ----------
    pivot, x_a, x_b : complex arrays, shape (N,)
        Rotor pivot and attachment point in poses a and b (parent frame).
    arm_end : complex array, shape (N, S)
        The driving arm's end at every motor sample; sample 0 is pose a.
    coupler : array, shape (N,)
    pose_b_index : int
        The sample at which the motor reaches pose b.
    """
    pivot, x_a, x_b = pivot[:, None], x_a[:, None], x_b[:, None]
    radius = np.abs(x_a - pivot)
    branch = side_of(pivot, arm_end[:, :1], x_a)
    x, height_squared, sine = circle_meet(pivot, radius, arm_end, coupler[:, None], branch)
    closes = height_squared.min(axis=1) > 0
    scale = 1e-6 * (1.0 + np.abs(x_b[:, 0]))
    arrives = np.abs(x[:, pose_b_index] - x_b[:, 0]) < scale
    starts = np.abs(x[:, 0] - x_a[:, 0]) < scale
    sweep = _unwrapped(np.angle((x - pivot) / (x_a - pivot)))
    total = sweep[:, pose_b_index]
    direction = np.sign(total)[:, None]
    forward = np.diff(sweep[:, : pose_b_index + 1], axis=1) * direction
    backward = np.diff(sweep[:, pose_b_index:], axis=1) * direction
    slack = monotonic_slack * np.maximum(np.abs(total), 1e-9)[:, None]
    monotonic = (forward >= -slack).all(axis=1) & (backward <= slack).all(axis=1)
    margin = np.degrees(np.arcsin(np.clip(sine.min(axis=1), 0.0, 1.0)))
    valid = closes & arrives & starts & monotonic & (np.abs(total) > 1e-6)
    return RotorMotion(valid, margin, sweep, branch[:, 0])

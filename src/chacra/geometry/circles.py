"""Intersections of circles, the closed form of a dyad."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["circle_intersection"]


def circle_intersection(centre_a, radius_a: float, centre_b, radius_b: float, branch: float = 1.0) -> np.ndarray | None:
    """The point at ``radius_a`` from ``centre_a`` and ``radius_b`` from ``centre_b``.

    Parameters
    ----------
    centre_a, centre_b : array_like, shape (2,)
    branch : float
        +1 for the intersection to the left of the line a -> b, -1 for the right.

    Returns
    -------
    ndarray of shape (2,), or None when the circles do not meet.
    """
    centre_a, centre_b = np.asarray(centre_a, dtype=float), np.asarray(centre_b, dtype=float)
    span = centre_b - centre_a
    distance_squared = float(span @ span)
    distance = math.sqrt(distance_squared)
    # compare distances before dividing by d^2, which overflows for nearly concentric circles
    if distance == 0.0 or distance > radius_a + radius_b or distance < abs(radius_a - radius_b):
        return None
    along = 0.5 + (radius_a ** 2 - radius_b ** 2) / (2.0 * distance_squared)
    height_squared = radius_a ** 2 / distance_squared - along ** 2
    if height_squared < 0.0:
        return None
    height = math.copysign(math.sqrt(height_squared), branch)
    return centre_a + along * span + height * np.array([-span[1], span[0]])

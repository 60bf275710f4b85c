"""Trimmers (§4.2): two bars K and L that limit a connection's motion to the range between the poses.

Bar K turns about ``o`` on the parent, bar L joins K's end to the point ``x``
of the rotor (the child, or its connector's first bar). Where ``|x - o|``
runs monotonically from ``d_a`` to ``d_b``, K and L are collinear at both
ends: ``d_a = L ± K`` and ``d_b = L ∓ K``, so ``K = |d_a - d_b| / 2`` and
``L = (d_a + d_b) / 2``. Driven by the motor through full turns (the crank),
K is stretched out along ``x - o`` in the far pose and folded back in the
near pose. Driven by a rocker that only swings between two known
directions ``e_a``, ``e_b``, K's length follows from L being equal in both
poses: ``|o + K e_a - x_a| = |o + K e_b - x_b|``, linear in K.
"""

from __future__ import annotations

import numpy as np

__all__ = ["trimmer_lengths", "crank_directions", "rocker_arm_length"]


def trimmer_lengths(distance_a, distance_b):
    """Crank ``K`` and coupler ``L`` for extreme distances ``d_a``, ``d_b`` (arrays broadcast)."""
    distance_a, distance_b = np.asarray(distance_a, dtype=float), np.asarray(distance_b, dtype=float)
    return 0.5 * np.abs(distance_a - distance_b), 0.5 * (distance_a + distance_b)


def crank_directions(o, x_a, x_b):
    """Unit directions of the crank in pose a and pose b (complex arrays broadcast).

    Stretched toward ``x`` in the pose where ``x`` is farther from ``o``,
    folded away from it in the other.
    """
    toward_a, toward_b = x_a - o, x_b - o
    far_is_a = np.abs(toward_a) > np.abs(toward_b)
    direction_a = np.where(far_is_a, 1.0, -1.0) * toward_a / np.abs(toward_a)
    direction_b = np.where(far_is_a, -1.0, 1.0) * toward_b / np.abs(toward_b)
    return direction_a, direction_b


def rocker_arm_length(o, direction_a, direction_b, x_a, x_b):
    """Length of K (may be negative: then K points the other way) making L equal in both poses.

    ``|o + K e_a - x_a|^2 = |o + K e_b - x_b|^2`` gives
    ``K = (|v_a|^2 - |v_b|^2) / (2 (e_a . v_a - e_b . v_b))`` with ``v = x - o``.
    Returns NaN where the denominator vanishes.
    """
    v_a, v_b = x_a - o, x_b - o
    numerator = np.abs(v_a) ** 2 - np.abs(v_b) ** 2
    denominator = 2.0 * ((np.conj(direction_a) * v_a).real - (np.conj(direction_b) * v_b).real)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(denominator) > 1e-12, numerator / denominator, np.nan)

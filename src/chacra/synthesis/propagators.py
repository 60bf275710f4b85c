"""Propagators (§4.3, §5): carry the motion from a part to its child, a safety angle from collinearity.

Bar M turns about ``p`` on the child, bar N about ``r`` on the parent, and
they meet at ``q``. Work in the parent's frame with ``u = (r - p) / d`` the
unit vector from ``p`` to ``r`` and ``d = |r - p|``. In the pose where ``d``
is largest (far, ``F``) M points at the angle ``alpha`` from ``u``; in the
other (near, ``N``) at ``pi - alpha`` (on the same side). With ``q = p + s e``:

    |q - r|^2 = d^2 + s^2 - 2 d s (u . e)
    far:  d_F^2 + s^2 - 2 d_F s cos(alpha)
    near: d_N^2 + s^2 + 2 d_N s cos(alpha)

Equal N in both poses gives ``s (2 cos(alpha) (d_F + d_N)) = d_F^2 - d_N^2``,
i.e. ``s = (d_F - d_N) / (2 cos(alpha))``: the difference of the squares,
not their sum as equation (4) of the copy in shared/ prints it. The moment
arm, the distance from ``q`` to the line ``p r``, is ``s sin(alpha)`` in
both poses.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

__all__ = ["Propagator", "propagator_offset", "propagator"]


def propagator_offset(distance_a: float, distance_b: float, alpha_rad: float) -> float:
    """Length ``s`` of bar M for the extreme distances ``d_a``, ``d_b`` and safety angle ``alpha``."""
    return abs(distance_a - distance_b) / (2.0 * math.cos(alpha_rad))


@dataclass(frozen=True)
class Propagator:
    """A propagator in the parent's frame.

    Attributes
    ----------
    length_m, length_n : float
        Bar lengths (mm): M from ``p`` to ``q``, N from ``r`` to ``q``.
    joint_a, joint_b : complex
        ``q`` in pose a and pose b (parent frame).
    moment_arm : float
        ``s sin(alpha)`` (mm).
    side : float
        +1 or -1: on which side of the line ``p r`` bar M lies.
    """

    length_m: float
    length_n: float
    joint_a: complex
    joint_b: complex
    moment_arm: float
    side: float


def propagator(r: complex, p_a: complex, p_b: complex, alpha_rad: float, side: float) -> Propagator | None:
    """The propagator for pivots ``r`` (parent) and ``p`` (child, at ``p_a``, ``p_b``); None when ``d`` does not change."""
    distance_a, distance_b = abs(r - p_a), abs(r - p_b)
    if abs(distance_a - distance_b) < 1e-9 or min(distance_a, distance_b) < 1e-9:
        return None
    s = propagator_offset(distance_a, distance_b, alpha_rad)
    far_is_a = distance_a > distance_b
    toward_a, toward_b = (r - p_a) / distance_a, (r - p_b) / distance_b
    angle_a, angle_b = (alpha_rad, math.pi - alpha_rad) if far_is_a else (math.pi - alpha_rad, alpha_rad)
    joint_a = p_a + s * toward_a * cmath.exp(1j * side * angle_a)
    joint_b = p_b + s * toward_b * cmath.exp(1j * side * angle_b)
    return Propagator(s, abs(joint_a - r), joint_a, joint_b, s * math.sin(alpha_rad), side)

"""The axial load of every two-pin body over the cycle, and its safety against Euler buckling."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["BarLoad", "bar_loads"]

_SAME_POINT = 1e-3  # mm: as chacra.analysis.mass
_NO_LOAD = 1e-9  # N: a bar never compressed more than this has no buckling to fear


@dataclass(frozen=True)
class BarLoad:
    """The axial load of a two-pin body over the cycle.

    Attributes
    ----------
    body : str
    length_mm, width_mm, thickness_mm : float
    max_tension_n, max_compression_n : float
        Largest pull and push along the line of its pins (0 when it never is).
    critical_load_n : float
        Euler's buckling load, pinned at both ends: ``pi^2 E I / L^2`` with the
        cross-section's smaller second moment of area.
    buckling_safety : float
        ``critical_load / max_compression``; infinite when the bar is never compressed
        (``null`` in the JSON output, which has no infinity).
    tension_motor_deg, compression_motor_deg : float
        Where the largest loads occur.
    """

    body: str
    length_mm: float
    width_mm: float
    thickness_mm: float
    max_tension_n: float
    max_compression_n: float
    critical_load_n: float
    buckling_safety: float
    tension_motor_deg: float
    compression_motor_deg: float


def bar_loads(mechanism, compiled, angles, pin_force, points, shapes, settings, motor_deg) -> dict[str, BarLoad]:
    """Axial loads of every two-pin body (not the ground, not a gear).

    Parameters
    ----------
    mechanism : Mechanism
    compiled : CompiledMechanism
    angles : ndarray, shape (S, B)
    pin_force : ndarray, shape (S, J, 2)
        The force of every pin on its ``body_a`` (the opposite on ``body_b``), N.
    points : dict of str to ndarray (k, 2)
        The distinct pin points of every body.
    shapes : dict of str to PartShape
    settings : AnalysisSettings
        For the thickness, the modulus and the width of a bar without an outline.
    motor_deg : ndarray, shape (S,)
    """
    bars = {}
    seats: dict[int, list[tuple[int, np.ndarray, float]]] = {}  # body -> (joint, point, sign) of its pins
    for j in range(compiled.joint_count):
        seats.setdefault(int(compiled.joint_body_a[j]), []).append((j, compiled.joint_point_a[j], 1.0))
        seats.setdefault(int(compiled.joint_body_b[j]), []).append((j, compiled.joint_point_b[j], -1.0))
    for b, body in enumerate(mechanism.bodies):
        ends = points[body.id]
        if b == compiled.ground or body.role == "gear" or len(ends) != 2:
            continue
        axis = ends[1] - ends[0]
        length = float(np.hypot(*axis))
        if length < _SAME_POINT:
            continue
        # the force on the body at each end: +lambda where it is body a of the joint, -lambda where body b
        end_force = np.zeros((len(motor_deg), 2, 2))
        for j, point, sign in seats.get(b, ()):
            end = 0 if np.hypot(*(point - ends[0])) < np.hypot(*(point - ends[1])) else 1
            end_force[:, end] += sign * pin_force[:, j]
        direction = axis / length
        c, s = np.cos(angles[:, b]), np.sin(angles[:, b])
        world = np.column_stack([c * direction[0] - s * direction[1], s * direction[0] + c * direction[1]])
        # tension: the two ends pulled apart along the bar
        axial = 0.5 * (np.sum(end_force[:, 1] * world, axis=1) - np.sum(end_force[:, 0] * world, axis=1))
        width = _bar_width(shapes[body.id].outline if body.outline is not None else None, ends, settings.bar_width)
        thickness = settings.thickness
        second_moment = min(width * thickness ** 3, thickness * width ** 3) / 12
        critical = math.pi ** 2 * settings.modulus * second_moment / length ** 2
        tension = float(max(axial.max(), 0.0))
        compression = float(max(-axial.min(), 0.0))
        safety = critical / compression if compression > _NO_LOAD else math.inf
        bars[body.id] = BarLoad(body.id, length, width, thickness, tension, compression, critical, safety,
                                float(motor_deg[int(np.argmax(axial))]), float(motor_deg[int(np.argmin(axial))]))
    return bars


def _bar_width(outline, ends: np.ndarray, default: float) -> float:
    """Width of the part across the line of its pins, between them (the default without an outline)."""
    if outline is None or len(outline) < 3:
        return default
    axis = ends[1] - ends[0]
    length = np.hypot(*axis)
    direction = axis / length
    normal = np.array([-direction[1], direction[0]])
    relative = np.asarray(outline, dtype=float) - ends[0]
    along = relative @ direction
    across = relative @ normal
    between = (along >= -1e-6) & (along <= length + 1e-6)
    chosen = across[between] if np.count_nonzero(between) >= 2 else across
    return float(chosen.max() - chosen.min())

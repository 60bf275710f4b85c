"""The mass of a plywood part: its outline less its round pin holes, times thickness and density."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chacra.model import Mechanism

__all__ = ["MassProperties", "PartShape", "mass_properties", "pin_points"]

_SAME_POINT = 1e-3  # mm: joint points of one body closer than this are one hole


@dataclass(frozen=True, eq=False)
class PartShape:
    """The material of a part in its body's frame: an outline less round holes.

    Attributes
    ----------
    outline : ndarray, shape (n, 2)
    holes : ndarray, shape (k, 2)
        Hole centres; a hole whose centre lies outside the outline removes nothing.
    hole_diameter : float
    """

    outline: np.ndarray
    holes: np.ndarray
    hole_diameter: float


@dataclass(frozen=True)
class MassProperties:
    """Mass (g), centroid (body frame, mm) and moment of inertia about the centroid (g*mm^2) of a part."""

    mass_g: float
    centroid: np.ndarray
    inertia_g_mm2: float
    area_mm2: float


def mass_properties(shape: PartShape, thickness: float, density: float) -> MassProperties:
    """Mass, centroid and inertia of a plate cut to ``shape`` (``density`` in g/cm^3, lengths mm)."""
    outline = np.asarray(shape.outline, dtype=float).reshape(-1, 2)
    x, y = outline[:, 0], outline[:, 1]
    x1, y1 = np.concatenate([x[1:], x[:1]]), np.concatenate([y[1:], y[:1]])
    cross = x * y1 - x1 * y
    area = cross.sum() / 2
    sign = 1.0 if area >= 0 else -1.0
    area *= sign
    if area <= 0:
        return MassProperties(0.0, outline.mean(axis=0) if len(outline) else np.zeros(2), 0.0, 0.0)
    first = sign * np.array([((x + x1) * cross).sum(), ((y + y1) * cross).sum()]) / 6  # area x centroid
    polar = sign * ((x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1) * cross).sum() / 12  # about the origin
    radius = shape.hole_diameter / 2
    for centre in _holes_inside(outline, np.asarray(shape.holes, dtype=float).reshape(-1, 2)):
        disc = math.pi * radius ** 2
        area -= disc
        first = first - disc * centre
        polar -= disc * (radius ** 2 / 2 + float(centre @ centre))
    area = max(area, 1e-12)
    centroid = first / area
    per_area = thickness * density * 1e-3  # g per mm^2
    return MassProperties(area * per_area, centroid, max(polar - area * float(centroid @ centroid), 0.0) * per_area,
                          area)


def _holes_inside(outline: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """The centres (k, 2) inside the polygon (even-odd rule)."""
    if not len(centres):
        return centres
    x, y = outline[:, 0], outline[:, 1]
    x1, y1 = np.concatenate([x[1:], x[:1]]), np.concatenate([y[1:], y[:1]])
    px, py = centres[:, 0:1], centres[:, 1:2]
    straddles = (y > py) != (y1 > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing = x + (py - y) * (x1 - x) / (y1 - y)
    inside = np.sum(straddles & (px < crossing), axis=1) % 2 == 1
    return centres[inside]


def pin_points(mechanism: Mechanism) -> dict[str, np.ndarray]:
    """The distinct pin points of every body in its frame, shape (k, 2) each."""
    points: dict[str, list[np.ndarray]] = {body.id: [] for body in mechanism.bodies}
    for joint in mechanism.joints:
        for body, point in ((joint.body_a, joint.point_a), (joint.body_b, joint.point_b)):
            point = np.asarray(point, dtype=float)
            if not any(np.hypot(*(point - other)) < _SAME_POINT for other in points[body]):
                points[body].append(point)
    return {body: np.array(found, dtype=float).reshape(-1, 2) for body, found in points.items()}

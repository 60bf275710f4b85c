"""What to draw for each body, and where it is at each step of a motion."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from shapely.geometry import MultiPoint, Point

from chacra.model import Body, Joint, Mechanism, Motion

__all__ = [
    "BAR_HALF_WIDTH_MM",
    "DISC_RADIUS_MM",
    "body_points",
    "body_shape",
    "body_shapes",
    "pose_rows",
    "place",
    "sweep",
    "world_shapes",
    "joint_positions",
    "pin_trails",
    "frame_bounds",
]

BAR_HALF_WIDTH_MM = 3.0
"""Half the width of a drawn bar, and how far a hull of pins is grown."""
DISC_RADIUS_MM = 4.0
"""Radius of the disc drawn for a body with fewer than two joint points."""
_ARC_SEGMENTS = 8
"""Segments per quarter circle of a rounded end."""


def body_points(body: Body, joints: Iterable[Joint]) -> np.ndarray:
    """The joint points of ``body`` in its own frame, duplicates removed.

    Parameters
    ----------
    body : Body
    joints : iterable of Joint

    Returns
    -------
    ndarray, shape (k, 2)
    """
    points = [joint.point_a for joint in joints if joint.body_a == body.id]
    points += [joint.point_b for joint in joints if joint.body_b == body.id]
    if not points:
        return np.zeros((0, 2))
    rounded = np.round(np.asarray(points, dtype=float).reshape(-1, 2), 6)
    _, first = np.unique(rounded, axis=0, return_index=True)
    return rounded[np.sort(first)]


def _ring(geometry) -> np.ndarray:
    return np.asarray(geometry.exterior.coords, dtype=float)[:-1]


def body_shape(body: Body, joints: Iterable[Joint]) -> np.ndarray:
    """The outline to draw for ``body``, in its own frame.

    Its ``outline`` when it has one; else a rounded bar (a stadium 6 mm wide)
    through its two joint points, the convex hull of three or more joint points
    grown by 3 mm, or a small disc (at its one joint point, or its origin).

    Parameters
    ----------
    body : Body
    joints : iterable of Joint

    Returns
    -------
    ndarray, shape (n, 2)
    """
    if body.outline is not None and len(body.outline) >= 3:
        return np.asarray(body.outline, dtype=float)
    points = body_points(body, joints)
    if len(points) >= 2:
        return _ring(MultiPoint(points).convex_hull.buffer(BAR_HALF_WIDTH_MM, quad_segs=_ARC_SEGMENTS))
    centre = points[0] if len(points) else np.zeros(2)
    return _ring(Point(centre).buffer(DISC_RADIUS_MM, quad_segs=_ARC_SEGMENTS))


def body_shapes(mechanism: Mechanism) -> dict[str, np.ndarray]:
    """:func:`body_shape` of every body, keyed by id; each of shape (n, 2) in the body frame."""
    return {body.id: body_shape(body, mechanism.joints) for body in mechanism.bodies}


def pose_rows(mechanism: Mechanism, motion: Motion) -> dict[str, np.ndarray]:
    """``[rotation_deg, tx, ty]`` of every body at every step, shape (steps, 3) each.

    A body that the motion does not list stays at its ``pose_a``.
    """
    steps = max(motion.steps, 1)
    rows = {}
    for body in mechanism.bodies:
        if body.id in motion.poses:
            rows[body.id] = np.asarray(motion.poses[body.id], dtype=float).reshape(-1, 3)
        else:
            rows[body.id] = np.tile(np.asarray(body.pose_a.as_row(), dtype=float), (steps, 1))
    return rows


def place(points: np.ndarray, row) -> np.ndarray:
    """Map body-frame points of shape (n, 2) to the world by one pose row ``[rotation_deg, tx, ty]``."""
    angle = np.radians(row[0])
    cos, sin = np.cos(angle), np.sin(angle)
    x, y = points[..., 0], points[..., 1]
    return np.stack([cos * x - sin * y + row[1], sin * x + cos * y + row[2]], axis=-1)


def sweep(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Body-frame points of shape (n, 2) placed at every pose row of shape (steps, 3): shape (steps, n, 2)."""
    angle = np.radians(rows[:, 0])[:, None]
    cos, sin = np.cos(angle), np.sin(angle)
    x, y = points[None, :, 0], points[None, :, 1]
    return np.stack([cos * x - sin * y + rows[:, 1:2], sin * x + cos * y + rows[:, 2:3]], axis=-1)


def world_shapes(mechanism: Mechanism, motion: Motion, step: int) -> dict[str, np.ndarray]:
    """World outline of every body at ``step``, keyed by id; each of shape (n, 2)."""
    rows = pose_rows(mechanism, motion)
    return {body_id: place(shape, rows[body_id][step]) for body_id, shape in body_shapes(mechanism).items()}


def joint_positions(mechanism: Mechanism, motion: Motion) -> dict[str, np.ndarray]:
    """World position of every joint (on its ``body_a``) at every step, keyed by id; shape (steps, 2) each."""
    rows = pose_rows(mechanism, motion)
    positions = {}
    for joint in mechanism.joints:
        if joint.body_a in rows:
            point = np.asarray(joint.point_a, dtype=float).reshape(1, 2)
            positions[joint.id] = sweep(point, rows[joint.body_a])[:, 0, :]
    return positions


def pin_trails(mechanism: Mechanism, motion: Motion, min_travel_mm: float = 0.5) -> dict[str, np.ndarray]:
    """Paths of the pins worth tracing: those that move at least ``min_travel_mm``, one per distinct path.

    Returns
    -------
    dict of str to ndarray of shape (steps, 2)
        Keyed by the id of the first joint met on each path.
    """
    trails: dict[str, np.ndarray] = {}
    for joint_id, path in joint_positions(mechanism, motion).items():
        if len(path) < 3 or np.ptp(path, axis=0).max() < min_travel_mm:
            continue
        if any(np.abs(path - other).max() < min_travel_mm for other in trails.values()):
            continue
        trails[joint_id] = path
    return trails


def frame_bounds(mechanism: Mechanism, motion: Motion, margin: float = 0.06) -> tuple[float, float, float, float]:
    """Box holding every body over every step, grown on each side by ``margin`` times its larger side (at least 4 mm).

    Returns
    -------
    tuple of float
        ``(xmin, ymin, xmax, ymax)`` in mm.
    """
    rows = pose_rows(mechanism, motion)
    swept = [sweep(shape, rows[body_id]).reshape(-1, 2) for body_id, shape in body_shapes(mechanism).items()]
    points = np.vstack(swept) if swept else np.zeros((1, 2))
    low, high = points.min(axis=0), points.max(axis=0)
    grow = max(float(np.max(high - low)) * margin, 4.0)
    return (float(low[0] - grow), float(low[1] - grow), float(high[0] + grow), float(high[1] + grow))

"""Polygon checks and sampling, on shapely."""

from __future__ import annotations

import re

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.validation import explain_validity

from chacra.tolerances import POLYGON_MIN_AREA

__all__ = ["polygon_area", "polygon_centroid", "polygon_gap", "polygon_problem", "regular_samples"]


def polygon_area(points) -> float:
    """Unsigned area of a polygon given by its vertices, shape (n, 2)."""
    points = np.asarray(points, dtype=float)
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def polygon_centroid(points) -> np.ndarray:
    """Centroid of the polygon's area, shape (2,)."""
    centre = Polygon(np.asarray(points, dtype=float)).centroid
    return np.array([centre.x, centre.y])


def polygon_problem(points) -> str | None:
    """Say what makes ``points`` not a simple polygon, or return None when it is one.

    Parameters
    ----------
    points : array_like, shape (n, 2)

    Returns
    -------
    str or None
        e.g. ``"polygon intersects itself at (12.0, 40.5)"``.
    """
    points = np.asarray(points, dtype=float)
    if len(points) < 3:
        return f"a polygon needs at least 3 vertices, got {len(points)}"
    polygon = Polygon(points)
    # The shoelace area lets the lobes of a self-intersecting outline cancel (a symmetric bow tie sums to 0),
    # so "zero area" is decided on the area the outline covers, once made valid.
    if polygon_area(points) < POLYGON_MIN_AREA and _covered_area(polygon) < POLYGON_MIN_AREA:
        return "polygon has zero area"
    if polygon.is_valid:
        return None
    explanation = explain_validity(polygon)
    found = re.search(r"\[(-?[\d.eE+-]+) (-?[\d.eE+-]+)\]", explanation)
    where = f" at ({float(found.group(1)):.1f}, {float(found.group(2)):.1f})" if found else ""
    if "Self-intersection" in explanation or "Ring Self-intersection" in explanation:
        return f"polygon intersects itself{where}"
    if "Too few points" in explanation:
        return "polygon has too few distinct vertices"
    return f"polygon is not simple ({explanation.split('[')[0].strip().lower()}){where}"


def polygon_gap(first, second) -> float:
    """The distance between two simple polygons (n, 2) and (m, 2): 0 when they overlap or touch."""
    return float(shapely.distance(Polygon(np.asarray(first, dtype=float)), Polygon(np.asarray(second, dtype=float))))


def _covered_area(polygon: Polygon) -> float:
    """Area covered by a possibly self-intersecting polygon (its lobes added, not signed), mm^2."""
    try:
        return float(shapely.make_valid(polygon).area)
    except shapely.errors.GEOSException:  # degenerate input that GEOS cannot repair covers nothing
        return 0.0


#: Most grid points per sample asked for (a polygon that fills less than 1/64 of its bounding box gets fewer samples).
_GRID_FACTOR = 64


def regular_samples(points, count: int) -> np.ndarray:
    """About ``count`` regularly spaced points inside a polygon, shape (m, 2), m >= 1.

    A square grid is laid over the bounding box and the points inside are kept;
    the vertices' centroid is returned when the polygon is too thin for the grid.
    The grid has at most ``_GRID_FACTOR * count`` points, so a thin polygon
    across a large box (a sliver) costs no more memory than a square one.
    """
    polygon = Polygon(np.asarray(points, dtype=float))
    min_x, min_y, max_x, max_y = polygon.bounds
    box_area = max((max_x - min_x) * (max_y - min_y), 0.0)
    spacing = max(np.sqrt(polygon.area / max(count, 1)), np.sqrt(box_area / (_GRID_FACTOR * max(count, 1))), 1e-6)
    xs = np.arange(min_x + spacing / 2, max_x, spacing)
    ys = np.arange(min_y + spacing / 2, max_y, spacing)
    grid = np.array(np.meshgrid(xs, ys)).reshape(2, -1).T
    if len(grid):
        inside = shapely.contains_xy(polygon, grid[:, 0], grid[:, 1])
        grid = grid[inside]
    if len(grid) == 0:
        centre = polygon.representative_point()
        grid = np.array([[centre.x, centre.y]])
    return grid

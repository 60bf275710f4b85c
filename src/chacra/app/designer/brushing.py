"""Connection regions brushed by hand: where on each part the connector may attach.

The person brushes over a part (in pose a, where the parts are drawn); the
brushed band, clipped to the part, is added to that side's region (or taken
from it when erasing). A region left empty goes back to the default (the
overlap of the two parts).
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient

from chacra.app.designer.documents import check_document, checked_draft
from chacra.errors import FormatError
from chacra.geometry import polygon_problem

__all__ = ["brush_region", "MAX_STROKE_POINTS"]

#: Most points of one brush stroke.
MAX_STROKE_POINTS = 4000
_SIMPLIFY_MM = 0.3


def _stroke(value: Any, source: str) -> np.ndarray:
    if not isinstance(value, list) or not value:
        raise FormatError(source, "stroke", "expected a list of [x, y] points")
    if len(value) > MAX_STROKE_POINTS:
        raise FormatError(source, "stroke", f"too many points: {len(value)}, at most {MAX_STROKE_POINTS}")
    for index, point in enumerate(value):
        if (not isinstance(point, list) or len(point) != 2
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                           for v in point)):
            raise FormatError(source, f"stroke[{index}]", "expected a point [x, y] of two finite numbers")
    return np.asarray(value, dtype=float)


def _largest(geometry) -> Polygon | None:
    polygons = [g for g in getattr(geometry, "geoms", [geometry]) if g.geom_type == "Polygon" and g.area > 0]
    return max(polygons, key=lambda polygon: polygon.area) if polygons else None


def brush_region(document: dict[str, Any], parent: Any, child: Any, side: Any, stroke: Any, radius: Any,
                 erase: bool = False, source: str = "<document>") -> dict[str, Any]:
    """Add the brushed band to (or, with ``erase``, take it from) one side's region of ``parent -> child``.

    Parameters
    ----------
    stroke : list of [x, y]
        The brush's path in the world, in pose a (mm).
    radius : float
        Half the brush's width (mm).
    side : ``"parent"`` or ``"child"``

    Returns
    -------
    dict
        The new document, checked and described (:func:`~chacra.app.designer.documents.check_document`).
    """
    draft = checked_draft(document, source)
    request = "brush"
    if side not in ("parent", "child"):
        raise FormatError(request, "side", "expected 'parent' or 'child'")
    if isinstance(radius, bool) or not isinstance(radius, (int, float)) or not 0.1 <= radius <= 500:
        raise FormatError(request, "radius", "expected a number of millimetres from 0.1 to 500")
    points = _stroke(stroke, request)
    connections = draft.document["connections"]
    index = next((i for i, c in enumerate(connections) if c["parent"] == parent and c["child"] == child), None)
    if index is None or draft.whole is None:
        raise FormatError(source, "connections", f"no connection {parent} -> {child}")
    part = parent if side == "parent" else child
    local = draft.whole.transform(part, "a").inverse().apply(points)
    band = (LineString(local) if len(local) > 1 else Point(local[0])).buffer(float(radius), quad_segs=6)
    outline = Polygon(draft.whole.component(part).outline).buffer(0)
    key = f"{side}_region"
    updated = copy.deepcopy(draft.document)
    connection = updated["connections"][index]
    existing = Polygon(connection[key]).buffer(0) if connection.get(key) else None
    if erase:
        region = existing.difference(band) if existing is not None else None
    else:
        region = band if existing is None else existing.union(band)
    region = _largest(region.intersection(outline)) if region is not None and not region.is_empty else None
    if region is not None:
        region = orient(region.simplify(_SIMPLIFY_MM, preserve_topology=True), 1.0)
        ring = np.round(np.asarray(region.exterior.coords, dtype=float)[:-1], 3)
        if len(ring) >= 3 and polygon_problem(ring) is None:
            connection[key] = ring.tolist()
        else:
            region = None
    if region is None:
        connection.pop(key, None)
    return check_document(updated, source)

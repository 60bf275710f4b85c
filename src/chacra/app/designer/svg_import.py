"""Parts from an SVG drawing: each closed path (or rectangle, circle, ellipse, polygon) becomes a part.

The file is read with svgelements. Its units become millimetres (96 pixels to the
inch, the CSS and Inkscape convention, so a drawing in ``mm`` keeps its size), the
y axis is turned to point up, curves are flattened and the outlines simplified.
Open paths, text and images are skipped; an outline that is not a simple polygon
(it crosses itself) is skipped with a note saying so.
"""

from __future__ import annotations

import io
import math
import re
from typing import Any

import numpy as np
from shapely.geometry import Polygon

from chacra.app.designer.documents import MAX_PARTS, MAX_VERTICES
from chacra.errors import FormatError
from chacra.geometry import polygon_problem
from chacra.limits import MAX_COORDINATE

__all__ = ["parts_from_svg", "MAX_SVG_BYTES"]

#: Largest SVG file read.
MAX_SVG_BYTES = 8 * 1024 * 1024
_MM_PER_PX = 25.4 / 96.0
#: Curves are flattened to about one vertex per this many millimetres.
_FLATTEN_MM = 1.0
#: Outlines are simplified to this tolerance (mm).
_SIMPLIFY_MM = 0.25
_ID = re.compile(r"[^A-Za-z0-9_.\-]+")


def _closed_subpaths(element) -> list:
    from svgelements import Close, Path

    path = Path(element)
    closed = []
    for sub in path.as_subpaths():
        segments = list(sub)
        if len(segments) < 2:
            continue
        first, last = segments[0].end, segments[-1].end
        ends_closed = isinstance(segments[-1], Close) or (
            first is not None and last is not None and abs(first - last) < 1e-6)
        if ends_closed:
            closed.append(segments)
    return closed


def _flatten(segments) -> np.ndarray:
    from svgelements import Close, Line, Move

    points: list[tuple[float, float]] = []
    for segment in segments:
        if isinstance(segment, Move):
            points.append((segment.end.x, segment.end.y))
        elif isinstance(segment, (Line, Close)):
            if segment.end is not None:
                points.append((segment.end.x, segment.end.y))
        else:
            try:
                length_mm = float(segment.length()) * _MM_PER_PX
            except Exception:  # a degenerate curve
                length_mm = 0.0
            count = int(min(max(math.ceil(length_mm / _FLATTEN_MM), 2), 200))
            for t in np.linspace(0.0, 1.0, count + 1)[1:]:
                point = segment.point(float(t))
                points.append((point.x, point.y))
    array = np.asarray(points, dtype=float).reshape(-1, 2) * _MM_PER_PX
    if len(array) > 1 and np.allclose(array[0], array[-1]):
        array = array[:-1]
    return array


def _in_range(points: np.ndarray) -> bool:
    """Whether every coordinate is finite and within the readers' limit (chacra.limits)."""
    return bool(np.all(np.isfinite(points)) and np.max(np.abs(points), initial=0.0) <= MAX_COORDINATE)


def _simplified(points: np.ndarray) -> np.ndarray:
    polygon = Polygon(points)
    if not polygon.is_valid:
        return points
    simple = polygon.simplify(_SIMPLIFY_MM, preserve_topology=True)
    if simple.is_empty or simple.geom_type != "Polygon":
        return points
    return np.asarray(simple.exterior.coords, dtype=float)[:-1]


def _colour(element) -> str | None:
    fill = getattr(element, "fill", None)
    if fill is None or getattr(fill, "value", None) is None:
        return None
    try:
        hex_colour = fill.hexrgb
    except Exception:
        return None
    return hex_colour if isinstance(hex_colour, str) and hex_colour.startswith("#") else None


def parts_from_svg(data: bytes, source: str = "drawing.svg") -> dict[str, Any]:
    """The parts drawn in an SVG file.

    Returns
    -------
    dict
        ``components``: a list of ``{"id", "outline", "color"?}`` in millimetres, y up,
        in the drawing's order; ``notes``: what was skipped and why.

    Raises
    ------
    FormatError
        When the file is too large, not SVG, or has no closed shape.
    """
    if len(data) > MAX_SVG_BYTES:
        raise FormatError(source, "", f"file is larger than {MAX_SVG_BYTES // (1024 * 1024)} MB")
    head = data[:4096].lower()
    if b"<!entity" in data.lower():
        raise FormatError(source, "", "SVG files with entity declarations are not read")
    if b"<svg" not in data.lower() or b"<html" in head:
        raise FormatError(source, "", "not an SVG file")
    from svgelements import SVG, Image, Shape, Text

    try:
        document = SVG.parse(io.BytesIO(data), reify=True, ppi=96.0)
    except Exception as error:
        raise FormatError(source, "", f"not a readable SVG file ({type(error).__name__})") from None
    found: list[tuple[str | None, str | None, np.ndarray]] = []
    notes: list[str] = []
    skipped_open = 0
    for element in document.elements():
        if isinstance(element, (Text, Image)) or not isinstance(element, Shape):
            continue
        try:
            subpaths = _closed_subpaths(element)
        except Exception:
            continue
        if not subpaths:
            skipped_open += 1
            continue
        for index, segments in enumerate(subpaths):
            name = element.id if index == 0 else f"{element.id}-{index + 1}" if element.id else None
            found.append((name, _colour(element), _flatten(segments)))
        if len(found) > MAX_PARTS:
            raise FormatError(source, "", f"too many closed shapes: more than {MAX_PARTS}")
    if skipped_open:
        notes.append(f"skipped {skipped_open} open path{'s' if skipped_open > 1 else ''} (only closed shapes become parts)")
    if not found:
        raise FormatError(source, "", "no closed shape found: draw each part as a closed path")
    usable = [points for _, _, points in found if len(points) and _in_range(points)]
    top = max((float(points[:, 1].max()) for points in usable), default=0.0)
    components, used = [], set()
    for number, (name, colour, points) in enumerate(found, start=1):
        label = name or f"shape {number}"
        if len(points) < 3:
            notes.append(f"skipped {label}: too few points")
            continue
        if not _in_range(points):  # e.g. L1e400: infinite, or far beyond any sheet
            notes.append(f"skipped {label}: a coordinate is out of range (at most {MAX_COORDINATE:g} mm)")
            continue
        outline = np.column_stack([points[:, 0], top - points[:, 1]])  # y up
        outline = _simplified(outline)
        problem = polygon_problem(outline)
        if problem is not None:
            notes.append(f"skipped {label}: {problem}")
            continue
        if len(outline) > MAX_VERTICES:
            notes.append(f"skipped {label}: more than {MAX_VERTICES} vertices")
            continue
        identifier = _ID.sub("-", name).strip("-") if name else ""
        identifier = identifier[:40] or f"part-{number}"
        base, suffix = identifier, 2
        while identifier in used:
            identifier, suffix = f"{base}-{suffix}", suffix + 1
        used.add(identifier)
        component: dict[str, Any] = {"id": identifier, "outline": np.round(outline, 3).tolist()}
        if colour:
            component["color"] = colour
        components.append(component)
    if not components:
        raise FormatError(source, "", "no usable closed shape: " + "; ".join(notes))
    return {"components": components, "notes": notes}

"""Engraved labels: every part carries its id and layer, drawn with the single-stroke font.

A label is laid along the part's long axis, as large as fits inside the part
(away from its edge and its holes), from ``label_height`` down to
``min_label_height``. A long id that does not fit falls back to the part's
number and layer (``"7 L3"``), then to the number alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from chacra.fabrication.font import CAP_HEIGHT, text_strokes, text_width
from chacra.fabrication.parts import Part
from chacra.fabrication.settings import FabricationSettings

__all__ = ["Label", "label_texts", "place_label", "place_beside"]

_MARGIN = 0.8  # mm of material kept between the letters and any cut line
_SHRINK = 0.85  # each try is this much smaller than the last
_CANDIDATES = 400  # positions tried per height


@dataclass(frozen=True, eq=False)
class Label:
    """A placed label.

    Attributes
    ----------
    text : str
    height : float
        Cap height (mm).
    strokes : tuple of ndarray of shape (k, 2)
        Polylines in the part's body frame (mm); for a label ``beside`` the
        part, in the sheet's frame, the leader line to the part included.
    beside : bool
        Whether the label is engraved on the sheet next to the part (too small to hold it), with a leader.
    """

    text: str
    height: float
    strokes: tuple[np.ndarray, ...]
    beside: bool = False


def label_texts(part: Part, number: int, layer: int | None) -> list[str]:
    """Texts to try, longest first: ``"boom:rocker L3"``, ``"7 L3"``, ``"7"``."""
    suffix = f" L{layer}" if layer is not None else ""
    texts = [f"{part.body}{suffix}", f"{number}{suffix}", f"{number}"]
    return list(dict.fromkeys(texts))


def _long_axis(polygon: Polygon) -> float:
    """Angle (radians, in (-pi/2, pi/2]) of the longer side of the smallest rotated rectangle."""
    rectangle = np.asarray(polygon.minimum_rotated_rectangle.exterior.coords)[:4]
    sides = np.diff(np.vstack([rectangle, rectangle[:1]]), axis=0)
    longest = sides[int(np.argmax(np.hypot(sides[:, 0], sides[:, 1])))]
    angle = math.atan2(longest[1], longest[0])
    if angle <= -math.pi / 2:
        angle += math.pi
    elif angle > math.pi / 2:
        angle -= math.pi
    return angle


def _boxes(centres: np.ndarray, width: float, height: float, angle: float):
    corners = np.array([[-width / 2, -height / 2], [width / 2, -height / 2], [width / 2, height / 2],
                        [-width / 2, height / 2]])
    cos, sin = math.cos(angle), math.sin(angle)
    turned = corners @ np.array([[cos, sin], [-sin, cos]])
    return shapely.polygons(centres[:, None, :] + turned[None, :, :])


def place_label(part: Part, texts: list[str], settings: FabricationSettings, turn_deg: float = 0.0) -> Label | None:
    """The largest of ``texts`` that fits in the part, placed nearest to its most interior point.

    ``turn_deg`` is how the part will be turned on the sheet: the text is laid
    so that it reads from left to right there.

    Returns
    -------
    Label or None
        None when not even the last text fits at ``min_label_height``.
    """
    region = Polygon(part.outline).buffer(-_MARGIN)
    for hole in part.holes:
        region = region.difference(Point(hole.centre).buffer(hole.diameter / 2 + _MARGIN, quad_segs=8))
    for slot in part.slots:
        region = region.difference(Polygon(slot.outline).buffer(_MARGIN, quad_segs=8))
    if region.is_empty:
        return None
    angle = _long_axis(Polygon(part.outline))
    on_sheet = (math.degrees(angle) + turn_deg) % 360.0
    if 90.0 < on_sheet <= 270.0:
        angle += math.pi
    centre = shapely.ops.polylabel(region if region.geom_type == "Polygon" else
                                   max(region.geoms, key=lambda g: g.area), tolerance=0.2)
    low_x, low_y, high_x, high_y = region.bounds
    spacing = max(math.sqrt(region.area / _CANDIDATES), 0.25)
    xs = np.arange(low_x, high_x + spacing, spacing)
    ys = np.arange(low_y, high_y + spacing, spacing)
    grid = np.array(np.meshgrid(xs, ys)).reshape(2, -1).T
    grid = grid[shapely.contains_xy(region, grid[:, 0], grid[:, 1])]
    grid = np.vstack([[centre.x, centre.y], grid])
    grid = grid[np.argsort(np.hypot(grid[:, 0] - centre.x, grid[:, 1] - centre.y), kind="stable")]
    shapely.prepare(region)
    for text in texts:
        height = settings.label_height
        while height >= settings.min_label_height - 1e-9:
            width = text_width(text, height)
            boxes = _boxes(grid, width + 0.2 * height, height * (1 + 1.5 / CAP_HEIGHT), angle)
            inside = np.flatnonzero(shapely.contains(region, boxes))
            if len(inside):
                at = grid[inside[0]]
                cos, sin = math.cos(angle), math.sin(angle)
                rotation = np.array([[cos, -sin], [sin, cos]])
                offset = np.array([-width / 2, -height / 2 + 0.5 * height / CAP_HEIGHT])
                strokes = tuple((stroke + offset) @ rotation.T + at for stroke in text_strokes(text, height))
                return Label(text, height, strokes)
            height *= _SHRINK
    return None


def place_beside(outline: np.ndarray, texts: list[str], settings: FabricationSettings, obstacles,
                 bounds: tuple[float, float, float, float]) -> Label | None:
    """A label engraved on the sheet next to a part too small to hold it, with a leader line to the part.

    Parameters
    ----------
    outline : ndarray, shape (n, 2)
        The part's cut line on the sheet (mm).
    texts : list of str
        Tried longest first, each from ``label_height`` down to ``min_label_height``.
    obstacles : shapely geometry
        What the label may not touch: the cut lines of every part on the sheet, grown by a margin, and other labels.
    bounds : (x0, y0, x1, y1)
        Where the label must stay (the sheet less its margin).

    Returns
    -------
    Label or None
        In the sheet's frame; None when there is no room.
    """
    part = Polygon(outline)
    x0, y0, x1, y1 = part.bounds
    centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    size = max(x1 - x0, y1 - y0) / 2
    shapely.prepare(obstacles)
    angles = np.radians(np.arange(0, 360, 22.5))
    for text in texts:
        height = settings.label_height
        while height >= settings.min_label_height - 1e-9:
            width = text_width(text, height) + 0.2 * height
            tall = height * (1 + 1.5 / CAP_HEIGHT)
            for distance in size + np.array([1.0, 2.0, 4.0, 7.0, 11.0]) + max(width, tall) / 2:
                centres = centre + distance * np.column_stack([np.cos(angles), np.sin(angles)])
                boxes = _boxes(centres, width, tall, 0.0)
                for at, box in zip(centres, boxes):
                    low_x, low_y, high_x, high_y = box.bounds
                    if low_x < bounds[0] or low_y < bounds[1] or high_x > bounds[2] or high_y > bounds[3]:
                        continue
                    if obstacles.intersects(box):
                        continue
                    offset = np.array([-(width - 0.2 * height) / 2, -height / 2 + 0.5 * height / CAP_HEIGHT])
                    strokes = [stroke + offset + at for stroke in text_strokes(text, height)]
                    near_part, near_box = shapely.ops.nearest_points(part, box)
                    start = np.array([near_box.x, near_box.y])
                    end = np.array([near_part.x, near_part.y])
                    direction = start - end
                    length = float(np.hypot(*direction))
                    if length > 1.0:  # the leader stops short of the cut line, on the sheet's scrap
                        end = end + direction / length * 0.5
                        strokes.append(np.array([start, end]))
                    return Label(text, height, tuple(strokes), beside=True)
            height *= _SHRINK
    return None

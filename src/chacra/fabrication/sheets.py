"""The drawings of the cut sheets: what to cut and engrave, where, in sheet millimetres (y up).

:func:`sheet_drawings` turns a fabrication plan into one :class:`SheetDrawing`
per sheet, with the kerf applied and the labels placed; the SVG and DXF
writers only translate these drawings into their formats.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon, box

from chacra.fabrication.font import text_strokes
from chacra.fabrication.labels import Label, label_texts, place_beside, place_label
from chacra.fabrication.nesting import REFERENCE_LENGTH, Layout, nest
from chacra.fabrication.parts import Hole, Part, Slot, polygon_of
from chacra.fabrication.plan import FabricationPlan
from chacra.fabrication.problems import Problem
from chacra.fabrication.settings import FabricationSettings

__all__ = ["CutHole", "PartDrawing", "SheetDrawing", "Sheets", "cut_outline", "cut_hole", "cut_slot",
           "sheet_drawings"]


@dataclass(frozen=True, eq=False)
class CutHole:
    """A hole's cut line: a circle (``points`` is None), or a closed polygon such as a D-shaped shaft hole.

    Attributes
    ----------
    centre : ndarray, shape (2,)
    radius : float
        The cut circle's radius (after kerf compensation).
    points : ndarray of shape (n, 2) or None
    """

    centre: np.ndarray
    radius: float
    points: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class PartDrawing:
    """One part on a sheet.

    Attributes
    ----------
    name : str
        The body's id (or the spacer's name).
    number : int or None
        Part number (None for spacer rings).
    layer : int or None
    outline : ndarray, shape (n, 2)
        Closed outer cut line (last vertex not repeated).
    holes : tuple of CutHole
    engrave : tuple of ndarray of shape (k, 2)
        Open polylines of the label.
    label : str or None
    """

    name: str
    number: int | None
    layer: int | None
    outline: np.ndarray
    holes: tuple[CutHole, ...]
    engrave: tuple[np.ndarray, ...]
    label: str | None


@dataclass(frozen=True, eq=False)
class SheetDrawing:
    """Everything on one sheet; ``reference`` are the polylines of the 100 mm reference bar."""

    index: int
    count: int
    width: float
    height: float
    parts: tuple[PartDrawing, ...]
    reference: tuple[np.ndarray, ...]
    title: str


@dataclass(frozen=True, eq=False)
class Sheets:
    """The sheet drawings, the layout they come from, the labels and the sheet of every part (by name).

    ``problems`` lists the parts that found no room for a label of ``min_label_height``.
    """

    drawings: tuple[SheetDrawing, ...]
    layout: Layout
    labels: dict[str, Label | None]
    sheets: dict[str, int]
    problems: tuple[Problem, ...] = ()

    def sheet_of(self, name: str) -> int:
        """The sheet (from 1) that a part or spacer ring is cut from."""
        return self.sheets[name]


def cut_outline(part: Part, settings: FabricationSettings) -> Polygon:
    """The outer cut line of a part in its body frame: the outline grown by half the kerf."""
    polygon = Polygon(part.outline)
    offset = settings.kerf_offset
    if offset <= 0:
        return polygon
    return Polygon(polygon_of(polygon.buffer(offset, join_style="mitre", mitre_limit=3.0)))


def cut_hole(hole: Hole, settings: FabricationSettings, angle: float = 0.0) -> CutHole:
    """A hole's cut line in the body frame: the circle shrunk by half the kerf, or the D of the motor's shaft.

    ``angle`` (radians) turns the D's flat.
    """
    offset = settings.kerf_offset
    radius = hole.diameter / 2 - offset
    if hole.kind != "shaft":
        return CutHole(np.asarray(hole.centre, dtype=float), radius)
    nominal = settings.motor_shaft / 2
    circle = Point(0.0, 0.0).buffer(nominal, quad_segs=settings.arc_segments(nominal) * 2)
    flat = settings.motor_shaft_flat - nominal
    shape = circle.intersection(box(-nominal - 1, -nominal - 1, flat, nominal + 1))
    if offset > 0:
        shape = shape.buffer(-offset, join_style="mitre")
    points = polygon_of(shape)
    cos, sin = math.cos(angle), math.sin(angle)
    points = points @ np.array([[cos, sin], [-sin, cos]]) + np.asarray(hole.centre, dtype=float)
    return CutHole(np.asarray(hole.centre, dtype=float), radius, points)


def cut_slot(slot: Slot, settings: FabricationSettings) -> CutHole:
    """A clearance slot's cut line in the body frame: its outline shrunk by half the kerf (a polygon cut hole)."""
    shape = Polygon(np.asarray(slot.outline, dtype=float))
    if settings.kerf_offset > 0:
        shape = shape.buffer(-settings.kerf_offset, join_style="mitre")
    centroid = shape.centroid
    return CutHole(np.array([centroid.x, centroid.y]), 0.0, polygon_of(shape))


def _reference(bounds) -> tuple[np.ndarray, ...]:
    x0, y0, _, _ = bounds
    lines = [np.array([[x0, y0 + 1.0], [x0 + REFERENCE_LENGTH, y0 + 1.0]])]
    for tick in range(0, int(REFERENCE_LENGTH) + 1, 10):
        height = 4.0 if tick in (0, REFERENCE_LENGTH) else (2.5 if tick % 50 == 0 else 1.5)
        lines.append(np.array([[x0 + tick, y0 + 1.0], [x0 + tick, y0 + 1.0 + height]]))
    text = "100 MM"
    lines += [stroke + np.array([x0 + 38.0, y0 + 4.0]) for stroke in text_strokes(text, 3.0)]
    return tuple(lines)


_STRIP = 8  # spacer rings are laid on the sheets in strips of up to this many


def _items(plan: FabricationPlan):
    """What to nest: every part alone, and the spacer rings in strips; each item lists (part, offset) pairs."""
    settings = plan.settings
    items = [[(part, np.zeros(2))] for part in plan.parts]
    pitch = settings.spacer_diameter + settings.part_spacing + 2 * settings.kerf_offset + 0.01
    for start in range(0, len(plan.spacers), _STRIP):
        chunk = plan.spacers[start:start + _STRIP]
        items.append([(ring, np.array([k * pitch, 0.0])) for k, ring in enumerate(chunk)])
    return items


def _shifted(polygon: Polygon, offset: np.ndarray) -> Polygon:
    return Polygon(np.asarray(polygon.exterior.coords)[:-1] + offset)


def sheet_drawings(plan: FabricationPlan) -> Sheets:
    """Nest the plan's parts (and spacer rings) and draw every sheet.

    Raises
    ------
    FabricationError
        When a part does not fit on a sheet.
    """
    settings = plan.settings
    numbers = {part.body: index + 1 for index, part in enumerate(plan.parts)}
    items = _items(plan)
    outlines = {part.body: cut_outline(part, settings) for item in items for part, _ in item}
    geometries = []
    for item in items:
        pieces = [_shifted(outlines[part.body], offset) for part, offset in item]
        geometries.append(pieces[0] if len(pieces) == 1 else MultiPolygon(pieces))
    names = [item[0][0].body if len(item) == 1 else f"spacer rings {item[0][0].body}" for item in items]
    layout = nest(geometries, names, settings)
    labels: dict[str, Label | None] = {}
    where: dict[str, int] = {}
    drawings_by_sheet: dict[int, list[PartDrawing]] = {sheet.index: [] for sheet in layout.sheets}
    for sheet in layout.sheets:
        for placement in sheet.placements:
            for part, offset in items[placement.item]:
                number = numbers.get(part.body)
                layer = plan.layers.get(part.body)
                label = None
                turn = placement.rotation_deg
                if number is not None:
                    label = place_label(part, label_texts(part, number, layer), settings, turn)
                    labels[part.body] = label
                where[part.body] = sheet.index
                outline = placement.apply(np.asarray(outlines[part.body].exterior.coords)[:-1] + offset)
                holes = []
                for hole in part.holes:
                    cut = cut_hole(hole, settings)
                    centre = placement.apply(cut.centre + offset)[0]
                    points = None if cut.points is None else placement.apply(cut.points + offset)
                    holes.append(CutHole(centre, cut.radius, points))
                for slot in part.slots:
                    cut = cut_slot(slot, settings)
                    holes.append(CutHole(placement.apply(cut.centre + offset)[0], 0.0,
                                         placement.apply(cut.points + offset)))
                engrave = tuple(placement.apply(stroke) for stroke in label.strokes) if label is not None else ()
                drawings_by_sheet[sheet.index].append(PartDrawing(part.body, number, layer, outline, tuple(holes),
                                                                  engrave, label.text if label else None))
    problems = []
    for sheet in layout.sheets:  # parts too small for their label get it beside them, on the sheet
        placed = drawings_by_sheet[sheet.index]
        if all(d.number is None or d.label is not None for d in placed):
            continue
        reference = _reference(sheet.reference) if sheet.reference is not None else ()
        taken = [Polygon(d.outline).buffer(settings.part_spacing / 2) for d in placed]
        taken += [shapely.LineString(stroke).buffer(1.0) for stroke in reference if len(stroke) > 1]
        margin = settings.sheet_margin
        bounds = (margin, margin, sheet.width - margin, sheet.height - margin)
        for index, drawing in enumerate(placed):
            if drawing.number is None or drawing.label is not None:
                continue
            obstacles = shapely.union_all(taken)
            texts = label_texts(plan.part(drawing.name), drawing.number, drawing.layer)[1:]
            label = place_beside(drawing.outline, texts, settings, obstacles, bounds)
            labels[drawing.name] = label
            if label is None:
                problems.append(Problem(
                    f"part {drawing.name}", f"has no room for a label of at least {settings.min_label_height:g} mm, "
                                            f"inside it or beside it on sheet {sheet.index}",
                    "use a larger sheet, or larger parts", kind="label", parts=(drawing.name,)))
                continue
            taken.append(shapely.MultiLineString([s for s in label.strokes if len(s) > 1]).buffer(1.0))
            placed[index] = replace(drawing, engrave=label.strokes, label=label.text)
    count = len(layout.sheets)
    drawings = []
    for sheet in layout.sheets:
        reference = _reference(sheet.reference) if sheet.reference is not None else ()
        title = f"{plan.mechanism.character}: sheet {sheet.index} of {count}"
        parts = sorted(drawings_by_sheet[sheet.index], key=lambda d: (d.number is None, d.number or 0, d.name))
        drawings.append(SheetDrawing(sheet.index, count, sheet.width, sheet.height, tuple(parts), reference, title))
    return Sheets(tuple(drawings), layout, labels, where, tuple(problems))

"""Clearance slots: where no layering keeps a part out of a pin's span, a slot in the part lets the pin pass.

A pin crosses every layer between its back and front parts. When a part of
one of those layers passes over the pin, and no order of the layers avoids
it, the part gets a slot along the pin's path relative to the part (the
path the pin draws in the part's frame over one cycle), wide enough for the
pin and the motion clearance on both sides. The slot keeps ``rim`` of
material to the outline and ``min_wall`` to the part's holes and other
slots; a generated part (a bar, a rocker, a plate) is widened around it, a
sketched one only a little (as it is around a hole too close to its edge), and a
gear holds it inside its tooth roots only. A slot that would cut the part in two (a pin that goes round
inside it) does not fit.
"""

from __future__ import annotations

import math

from dataclasses import replace

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from chacra.fabrication.parts import Part, Slot, polygon_of
from chacra.fabrication.settings import FabricationSettings

__all__ = ["fit_slot", "hole_in_the_way", "slot_cut", "slot_radius"]

_EPSILON = 1e-6  # mm
_MARGIN = 0.1  # mm: the slot's edge stands this much beyond the clearance the check asks for
_SKETCHED_GROWTH = 0.1  # a sketched part grows at most by this share of its area around a slot (as around a hole)
_STEP = 0.05  # mm: the path is simplified to within this (less than the margin)
_SAME = 1e-6  # mm: path points closer than this are one


def slot_radius(diameter: float, settings: FabricationSettings) -> float:
    """Half the slot's width for a pin (or shaft) of ``diameter``: the pin and the motion clearance."""
    return diameter / 2 + settings.motion_clearance


def _swept(points: np.ndarray, radius: float, quarter: int):
    """The region within ``radius`` of a path (shape (S, 2)): one disc-capped stroke per step, joined.

    (GEOS buffers a path that runs back over itself poorly, so every stroke is buffered on its own.)
    The path is first simplified to within ``_STEP`` of every point (less than the slot's margin).
    """
    if np.max(np.hypot(*(points - points[0]).T)) < _SAME:
        return Point(points[0]).buffer(radius, quad_segs=quarter)
    kept = shapely.get_coordinates(shapely.LineString(points).simplify(_STEP, preserve_topology=False))
    strokes = shapely.linestrings(np.stack([kept[:-1], kept[1:]], axis=1))
    return shapely.union_all(shapely.buffer(strokes, radius, quad_segs=quarter))


def _shrunk(outline: Polygon, coordinates: np.ndarray, rim: float, quarter: int, cache: dict | None):
    """``outline`` shrunk by ``rim`` (made once per outline when a ``cache`` is given)."""
    if cache is None:
        return outline.buffer(-rim, quad_segs=quarter)
    key = (np.asarray(coordinates, dtype=float).tobytes(), rim, quarter)
    found = cache.get(key)
    if found is None:
        found = cache[key] = outline.buffer(-rim, quad_segs=quarter)
        shapely.prepare(found)
    return found


def _generated(part: Part) -> bool:
    return part.role not in ("component", "gear")


def slot_cut(path: np.ndarray, radius: float, settings: FabricationSettings):
    """The region a clearance slot cuts along ``path`` and how far the pin travels along it.

    Parameters
    ----------
    path : ndarray, shape (S, 2)
        The pin's centre in the part's frame at every checked step (one cycle, closed).
    radius : float
        Half the slot's width (:func:`slot_radius`).
    settings : FabricationSettings

    Returns
    -------
    cut : shapely Polygon (or MultiPolygon)
        Within the slot's width (circumscribed, with its margin) of the path.
    length : float
        Half the length of the closed path (a path there and back), mm.
    """
    points = np.asarray(path, dtype=float).reshape(-1, 2)
    quarter = settings.arc_segments(radius)
    width = radius / np.cos(np.pi / (4 * quarter)) + _MARGIN  # circumscribed: never narrower than asked
    points = np.vstack([points, points[:1]])  # the cycle closes
    length = float(np.sum(np.hypot(*np.diff(points, axis=0).T))) / 2  # a path there and back
    return _swept(points, width, quarter), length


_SURE = 1e-3  # mm: :func:`hole_in_the_way` leaves this much to the rounding of the cut's arcs


def hole_in_the_way(part: Part, path: np.ndarray, radius: float, settings: FabricationSettings) -> bool:
    """Whether a slot along ``path`` surely leaves too little wall to one of the part's holes.

    A quick test from the path alone, before the slot is cut. The cut is a stroke of its width about
    every piece of the simplified path (:func:`_swept`), whose round ends are polygons inside their
    circles: it holds every point within its width times the cosine of half an arc's angle (less
    ``_SURE`` for rounding) of that path, so it comes at least that near every hole. First the path's own
    points (each within ``_STEP`` of the simplified path), then, where those leave it open, the simplified
    path itself. When this is True, :func:`fit_slot` finds no slot (for this or an earlier reason); when
    False it may still find none.

    Parameters
    ----------
    part : Part
    path : ndarray, shape (S, 2)
        The pin's centre in the part's frame at every checked step.
    radius : float
        Half the slot's width (:func:`slot_radius`).
    settings : FabricationSettings
    """
    if not part.holes:
        return False
    points = np.asarray(path, dtype=float).reshape(-1, 2)
    quarter = settings.arc_segments(radius)
    width = radius / np.cos(np.pi / (4 * quarter)) + _MARGIN
    held = width * np.cos(np.pi / (4 * quarter)) - _SURE  # the cut holds this band about the simplified path
    centres = np.array([hole.centre for hole in part.holes], dtype=float).reshape(-1, 2)
    halves = np.array([hole.diameter / 2 for hole in part.holes])
    need = settings.min_wall - _EPSILON - _SURE
    nearest = np.min(np.hypot(points[None, :, 0] - centres[:, None, 0], points[None, :, 1] - centres[:, None, 1]),
                     axis=1)
    if np.any(np.maximum(nearest - (held - _STEP), 0.0) - halves < need):
        return True  # the disc about a path point (its distance to the simplified path is at most _STEP)
    closed = np.vstack([points, points[:1]])  # the cycle closes, as in slot_cut
    if np.max(np.hypot(*(closed - closed[0]).T)) < _SAME:
        return False  # a path that stays put: its disc, above
    simplified = shapely.LineString(closed).simplify(_STEP, preserve_topology=False)  # as _swept simplifies it
    if not simplified.length > 0:
        return False  # strokes of no length: the discs above
    nearest = shapely.distance(simplified, shapely.points(centres))
    return bool(np.any(np.maximum(nearest - held, 0.0) - halves < need))


def fit_slot(part: Part, path: np.ndarray, radius: float, pin: str,
             settings: FabricationSettings, *, cut=None, inner=None) -> tuple[Part | None, str]:
    """The part with a clearance slot for ``pin`` along ``path``, or None and why it does not fit.

    Parameters
    ----------
    part : Part
    path : ndarray, shape (S, 2)
        The pin's centre in the part's frame at every checked step (one cycle, closed).
    radius : float
        Half the slot's width (:func:`slot_radius`).
    pin : str
    settings : FabricationSettings

    Returns
    -------
    part : Part or None
        With the slot added (and, for a generated part, its outline widened around it).
    reason : str
        Why no slot fits ("" when one does).

    Other Parameters
    ----------------
    cut : tuple, optional
        :func:`slot_cut` of ``path``, ``radius`` and ``settings`` when already made (a plan tries one
        pin's slot in one part several times).
    inner : dict, optional
        A cache of the parts' outlines shrunk by the rim, keyed by the outline's bytes: filled here.
    """
    quarter = settings.arc_segments(radius)
    cut, length = slot_cut(path, radius, settings) if cut is None else cut
    if cut.geom_type != "Polygon" or len(cut.interiors):
        return None, f"{pin} goes round inside it"
    outline = Polygon(part.outline)
    rim = settings.rim / np.cos(np.pi / (4 * quarter)) + _MARGIN
    widen = False  # a generated part always may grow around its slot: it is widened once the walls are known to hold
    if part.role == "gear":
        root = float(np.min(np.hypot(part.outline[:, 0], part.outline[:, 1])))
        if not Point(0.0, 0.0).buffer(root - settings.rim, quad_segs=32).contains(cut):
            return None, f"a slot for {pin} would cut its teeth"
    elif not _shrunk(outline, part.outline, settings.rim, quarter, inner).contains(cut):
        if _generated(part):
            widen = True
        else:
            grown = Polygon(polygon_of(shapely.union(outline, cut.buffer(rim, quad_segs=quarter))))
            if grown.area - outline.area > _SKETCHED_GROWTH * outline.area:
                return None, f"a slot for {pin} leaves less than the {settings.rim:g} mm rim to its outline"
            outline = grown
    for hole in part.holes:
        wall = cut.distance(Point(hole.centre)) - hole.diameter / 2
        if wall < settings.min_wall - _EPSILON:
            shown = math.floor(max(wall, 0.0) * 10.0) / 10.0  # never "2.0 mm (2 mm needed)" for 1.96
            return None, (f"a slot for {pin} leaves {shown:.1f} mm of wall to the hole of {hole.pin} "
                          f"({settings.min_wall:g} mm needed)")
    for slot in part.slots:
        if cut.distance(Polygon(slot.outline)) < settings.min_wall - _EPSILON:
            return None, f"a slot for {pin} comes too close to the slot for {slot.pin}"
    if widen:
        outline = Polygon(polygon_of(shapely.union(outline, cut.buffer(rim, quad_segs=quarter))))
    material = outline.difference(cut)
    if len([piece for piece in shapely.get_parts(material) if piece.area > 1e-6]) != 1:
        return None, f"a slot for {pin} would cut it in two"
    slot = Slot(pin, polygon_of(cut), round(length, 3))
    return replace(part, outline=polygon_of(outline), slots=part.slots + (slot,)), ""

"""Physical parts: the outline to cut for every body and a hole for every pin through it.

Components keep the outline the person sketched. Bars become rounded slots
through their two pins; a body pinned at three or more points (a rocker and
its arms, a connector bar that a trimmer drives) becomes one plate: slots from
its hub to every pin, joined and rounded. Gears keep their teeth. Every hole
gets ``min_wall`` of material around it: where a sketched outline is too thin
there, it is widened by a round boss (and a bridge to the outline when the pin
lies outside it); a gear is never widened (its teeth must mesh), nor are two
holes too close together pulled apart: the fabrication check reports those
(:mod:`chacra.fabrication.check`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import nearest_points

from chacra.fabrication.pins import PinGroup
from chacra.fabrication.problems import Problem
from chacra.fabrication.settings import FabricationSettings
from chacra.model import Body, Mechanism

__all__ = ["Hole", "Slot", "Part", "physical_parts", "generated_outline", "generated_outlines", "driven_body", "ring",
           "polygon_of"]

_WALL_SLACK = 1e-3  # mm^2: a boss that sticks out of the outline by less than this needs no widening


@dataclass(frozen=True, eq=False)
class Hole:
    """A hole of a part, in the body's frame.

    Attributes
    ----------
    centre : ndarray, shape (2,)
    diameter : float
        Nominal diameter (before kerf compensation).
    pin : str
        Id of the pin (or ``"motor shaft"``) through it.
    kind : str
        ``"running"`` (the part turns on the pin), ``"held"`` (a press fit
        that holds the pin) or ``"shaft"`` (a D-shaped hole that the motor's
        shaft turns).
    """

    centre: np.ndarray
    diameter: float
    pin: str
    kind: str = "running"


@dataclass(frozen=True, eq=False)
class Slot:
    """A clearance slot cut through a part where another joint's pin crosses its layer, in the body's frame.

    Attributes
    ----------
    pin : str
        The pin (or ``"motor shaft"``) that runs through it during the motion.
    outline : ndarray, shape (m, 2)
        Counter-clockwise outline of the cut.
    length : float
        How far the pin travels along it over a cycle (mm).
    """

    pin: str
    outline: np.ndarray
    length: float = 0.0


@dataclass(frozen=True, eq=False)
class Part:
    """The physical part of one body.

    Attributes
    ----------
    body : str
    role : str
    outline : ndarray, shape (n, 2)
        Counter-clockwise outline in the body's frame, nominal size.
    holes : tuple of Hole
    widened : tuple of str
        Pins whose holes needed a boss added to the outline.
    slots : tuple of Slot
        Clearance slots for pins of other joints that cross the part's layer
        (:mod:`chacra.fabrication.slots`); derived from the motion when the plan is made.
    """

    body: str
    role: str
    outline: np.ndarray
    holes: tuple[Hole, ...]
    widened: tuple[str, ...] = ()
    slots: tuple[Slot, ...] = ()

    @property
    def polygon(self) -> Polygon:
        """The part's material: its outline less its holes (holes as circles) and slots, in the body's frame."""
        holes = [ring(hole.centre, hole.diameter / 2, 16) for hole in self.holes]
        return Polygon(self.outline, holes=holes + [slot.outline for slot in self.slots])

    @property
    def area(self) -> float:
        return float(Polygon(self.outline).area)


def ring(centre, radius: float, segments: int) -> np.ndarray:
    """A regular polygon of ``4 * segments`` vertices around a circle, shape (4 segments, 2)."""
    angles = np.linspace(0.0, 2 * np.pi, 4 * segments, endpoint=False)
    return np.asarray(centre, dtype=float) + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def _simple(geometry) -> bool:
    """Whether ``geometry`` is one polygon with some area and no holes (:func:`polygon_of`'s usual case)."""
    return isinstance(geometry, Polygon) and not shapely.get_num_interior_rings(geometry) and geometry.area > 0


def polygon_of(geometry) -> np.ndarray:
    """The counter-clockwise exterior of a polygon, closing vertex dropped, shape (n, 2).

    A geometry of several pieces (or with holes, or a collection that also
    holds the lines and points a degenerate union leaves) gives the exterior
    of its largest polygon.

    Raises
    ------
    ValueError
        When the geometry holds no area at all (it collapsed to lines or points).
    """
    if _simple(geometry):
        # one piece, no holes (the usual case): its exterior, as the general way below finds it
        return shapely.get_coordinates(shapely.orient_polygons(geometry).exterior)[:-1]
    pieces = [piece for piece in shapely.get_parts(geometry) if piece.geom_type in ("Polygon", "MultiPolygon")]
    pieces = [part for piece in pieces for part in shapely.get_parts(piece) if part.area > 0]
    if not pieces:
        raise ValueError("the outline has no area (it collapses to a line or a point)")
    largest = max(pieces, key=lambda piece: piece.area)
    largest = orient(Polygon(largest.exterior), 1.0)
    return np.asarray(largest.exterior.coords, dtype=float)[:-1]


def _hub(points: np.ndarray) -> int:
    at_origin = np.flatnonzero(np.hypot(points[:, 0], points[:, 1]) < 1e-6)
    if len(at_origin):
        return int(at_origin[0])
    distances = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1)).sum(axis=1)
    return int(np.argmin(distances))


def generated_outline(points: np.ndarray, settings: FabricationSettings) -> np.ndarray:
    """The part of a bar or a plate through its pins ``points`` (shape (k, 2), body frame).

    One pin: a disc. Two: a rounded slot ``slot_width`` wide. More: one plate,
    slots from the hub (the pin at the body's origin, else the most central)
    to every other pin, joined and rounded with the slot's radius.

    Returns
    -------
    ndarray, shape (n, 2)
    """
    radius = settings.slot_width / 2
    quarter = settings.arc_segments(radius)
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        points = np.zeros((1, 2))
    hub = points[_hub(points)]
    others = [point for point in points if np.hypot(*(point - hub)) > 1e-9]
    disc = Point(hub).buffer(radius, quad_segs=quarter)
    if not others:
        return polygon_of(disc)
    spokes = shapely.buffer(shapely.linestrings([[hub, point] for point in others]), radius, quad_segs=quarter)
    shape = shapely.union_all(np.r_[np.array([disc], dtype=object), spokes])
    if len(others) > 1:
        # round the corners where the arms meet: close the slots (grow by the radius, shrink back). The slots
        # grown by the radius are the spokes' lines grown by twice the radius, far cheaper to make from the lines
        skeleton = shapely.multilinestrings([[hub, point] for point in others])
        closed = skeleton.buffer(2 * radius, quad_segs=quarter).buffer(-radius, quad_segs=quarter)
        shape = shapely.union(closed, shape)  # the slots themselves, whole (their arcs are inscribed)
    return polygon_of(shape)


def generated_outlines(point_sets: list[np.ndarray], settings: FabricationSettings) -> list[np.ndarray]:
    """:func:`generated_outline` of many parts at once (the same outlines), shape (n, 2) each.

    Parameters
    ----------
    point_sets : list of ndarray, shape (k, 2) each
        Every part's pins (body frame).
    settings : FabricationSettings
    """
    radius = settings.slot_width / 2
    quarter = settings.arc_segments(radius)
    hubs, spokes, owners = [], [], []
    for index, points in enumerate(point_sets):
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(points) == 0:
            points = np.zeros((1, 2))
        hub = points[_hub(points)]
        hubs.append(hub)
        for point in points:
            if np.hypot(*(point - hub)) > 1e-9:
                spokes.append([hub, point])
                owners.append(index)
    if not hubs:
        return []
    discs = shapely.buffer(shapely.points(np.array(hubs)), radius, quad_segs=quarter)
    owners = np.array(owners, dtype=np.int64)
    counts = np.bincount(owners, minlength=len(hubs))
    # one row per part: its disc, then its spokes (a row's missing places are None, which a union skips)
    table = np.full((len(hubs), 1 + int(counts.max(initial=0))), None, dtype=object)
    table[:, 0] = discs
    if len(spokes):
        lines = shapely.linestrings(np.array(spokes))
        column = np.arange(len(owners)) - np.repeat(np.cumsum(counts) - counts, counts)[:len(owners)] + 1
        table[owners, column] = shapely.buffer(lines, radius, quad_segs=quarter)
    shapes = np.asarray(shapely.union_all(table, axis=1), dtype=object).reshape(-1)
    plates = np.flatnonzero(counts > 1)
    if len(plates):
        # round the corners where the arms meet, as generated_outline does
        skeletons = np.array([shapely.multilinestrings([spokes[k] for k in np.flatnonzero(owners == plate)])
                              for plate in plates], dtype=object)
        closed = shapely.buffer(shapely.buffer(skeletons, 2 * radius, quad_segs=quarter), -radius, quad_segs=quarter)
        shapes[plates] = shapely.union(closed, shapes[plates])
    return [polygon_of(shape) if count else polygon_of(disc) for shape, count, disc in zip(shapes, counts, discs)]


def driven_body(mechanism: Mechanism) -> str:
    """The body that the motor's shaft turns: the motor joint's body that is not the ground."""
    joint = mechanism.joint(mechanism.motor)
    return joint.body_b if joint.body_a == mechanism.ground else joint.body_a


def _hole_diameter(group: PinGroup, body: str, driven: str, settings: FabricationSettings) -> tuple[float, str]:
    """A D-shaped hole where the motor's shaft turns the part; a running hole elsewhere (on the shaft too)."""
    if group.motor:
        if body == driven:
            return settings.motor_shaft, "shaft"
        return settings.motor_shaft + (settings.hole - settings.pin), "running"
    return settings.hole, "running"


def _widen(outline: Polygon, centre: np.ndarray, radius: float, quarter: int, boss=None):
    """The outline with a boss of ``radius`` at ``centre``, bridged to the outline when apart.

    The boss's polygon circumscribes its circle, so that the wall is never thinner than asked; ``boss``
    is that polygon when already made (:func:`_bosses`).
    """
    radius /= np.cos(np.pi / (4 * quarter))
    if boss is None:
        boss = Point(centre).buffer(radius, quad_segs=quarter)
    pieces = [outline, boss]
    if not outline.intersects(boss):
        near, _ = nearest_points(outline, Point(centre))
        direction = np.asarray(centre) - np.array([near.x, near.y])
        direction /= max(np.hypot(*direction), 1e-12)
        start = np.array([near.x, near.y]) - direction * min(radius, 1.0)  # reach into the outline
        pieces.append(LineString([start, centre]).buffer(radius, quad_segs=quarter))
    return shapely.union_all(pieces)


def _valid(outline: Polygon, subject: str) -> Polygon:
    """A valid counter-clockwise polygon of ``outline`` (its largest piece when it crosses itself)."""
    from chacra.fabrication.errors import FabricationError

    try:
        if not outline.is_valid:
            outline = shapely.make_valid(outline)
        elif _simple(outline):
            # one piece, no holes (the usual case): the polygon of polygon_of's exterior is the polygon turned
            # counter-clockwise, the same coordinates, without taking them out and building it again
            return shapely.orient_polygons(outline)
        return Polygon(polygon_of(outline))
    except ValueError as error:
        raise FabricationError(subject, str(error), "draw the part with some area") from None


def _bosses(centres: np.ndarray, radii: np.ndarray, quarter: int) -> tuple[np.ndarray, np.ndarray]:
    """The discs of ``radii`` (shape (k,)) about ``centres`` (shape (k, 2)) and the bosses :func:`_widen`
    adds there (circumscribed), made at once: the same polygons as one point's buffer at a time."""
    points = shapely.points(np.asarray(centres, dtype=float).reshape(-1, 2))
    discs = shapely.buffer(points, radii, quad_segs=quarter)
    bosses = shapely.buffer(points, radii / np.cos(np.pi / (4 * quarter)), quad_segs=quarter)
    return np.asarray(discs, dtype=object).reshape(-1), np.asarray(bosses, dtype=object).reshape(-1)


def _sketched(body: Body) -> bool:
    return body.outline is not None and len(body.outline) >= 3


def _part(body: Body, seats: list[tuple[PinGroup, np.ndarray]], mechanism: Mechanism,
          settings: FabricationSettings, problems: list[Problem], generated: np.ndarray | None = None,
          driven: str | None = None) -> Part:
    holes = []
    driven = driven_body(mechanism) if driven is None else driven  # looked up once for all the parts
    for group, point in seats:
        diameter, kind = _hole_diameter(group, body.id, driven, settings)
        holes.append(Hole(np.asarray(point, dtype=float), diameter, group.id, kind))
    points = np.array([hole.centre for hole in holes]).reshape(-1, 2)
    subject = f"part {body.id}"
    sketched = _sketched(body)
    if sketched:
        outline = _valid(Polygon(np.asarray(body.outline, dtype=float)), subject)
    else:
        outline = _valid(Polygon(generated_outline(points, settings) if generated is None else generated), subject)
    # a generated slot or plate is at least a slot's radius wide around every one of its pins
    roomy = not sketched and all(h.diameter / 2 + settings.min_wall <= settings.slot_width / 2 for h in holes)
    quarter = settings.arc_segments(settings.boss_radius)
    widened = []
    if holes and body.role != "gear" and not roomy:  # a gear is never widened (its teeth must mesh): the check
        # reports it; the wall every hole needs, and the boss that gives it, made for all the holes at once
        walls = np.array([hole.diameter / 2 + settings.min_wall for hole in holes])
        needed, bosses = _bosses(points, walls, quarter)
        for index, hole in enumerate(holes):
            if needed[index].difference(outline).area <= _WALL_SLACK:
                continue
            outline = _valid(_widen(outline, hole.centre, hole.diameter / 2 + settings.min_wall, quarter,
                                    bosses[index]), subject)
            widened.append(hole.pin)
    if widened:
        problems.append(Problem(subject, f"widened around {', '.join(widened)} to keep {settings.min_wall:g} mm of "
                                         "wall around the holes", severity="note", parts=(body.id,)))
    return Part(body.id, body.role, polygon_of(outline), tuple(holes), tuple(widened))


def physical_parts(mechanism: Mechanism, groups: tuple[PinGroup, ...],
                   settings: FabricationSettings) -> tuple[tuple[Part, ...], tuple[Problem, ...]]:
    """The physical part of every body, in the mechanism's order, and the problems met.

    Parameters
    ----------
    mechanism : Mechanism
    groups : tuple of PinGroup
        The mechanism's pins (:func:`chacra.fabrication.pins.pin_groups`).
    settings : FabricationSettings

    Returns
    -------
    parts : tuple of Part
    problems : tuple of Problem
        Widened parts (notes); what cannot be made is found by :func:`chacra.fabrication.check.check_plan`.
    """
    seats: dict[str, list[tuple[PinGroup, np.ndarray]]] = {body.id: [] for body in mechanism.bodies}
    for group in groups:
        for seat in group.seats:
            seats[seat.body].append((group, seat.point))
    problems: list[Problem] = []
    # the bars and plates the design adds, made all at once
    unsketched = [body for body in mechanism.bodies if not _sketched(body)]
    made = generated_outlines([np.array([np.asarray(point, dtype=float) for _, point in seats[body.id]]).reshape(-1, 2)
                               for body in unsketched], settings)
    generated = dict(zip((body.id for body in unsketched), made))
    driven = driven_body(mechanism)
    parts = tuple(_part(body, seats[body.id], mechanism, settings, problems, generated.get(body.id), driven)
                  for body in mechanism.bodies)
    return parts, tuple(problems)

"""The fabrication check: can the parts, as they will be cut, be assembled and moved through the cycle?

One check, run by ``chacra design``, ``chacra export``, ``chacra verify`` (when
the file has layers) and the designer. It reads the parts as cut (outlines
with their bosses, levers and teeth; holes at their sizes; the kerf left after
compensation) and the motion, and finds:

- ``wall``: two holes of a part with less than ``min_wall`` of material between them;
- ``rim``: a hole with less than ``rim`` of material to the part's outline, or,
  on a gear, to its tooth roots (a crank pin on a gear must sit inside its root
  circle less the rim and half the hole);
- ``solid``: a part that falls apart, or vanishes, once its holes are cut;
- ``pin``: a part in a layer that a pin crosses (between its back and front
  parts, or where its ends stand out) and that passes over the pin at some motor angle;
- ``spacer``: a part that passes over a spacer ring of its layer, or two
  spacer rings (or a ring and a pin end) of one layer that meet;
- ``layer``: two parts of one layer that come closer than ``motion_clearance``
  (meshing gears excepted).

Every motion problem names the parts, the pin and the first motor angle where
it happens (at the ``check_steps`` steps of the plan's motion).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from chacra.fabrication.collisions import _box_pairs, outline_supports, point_bounds, pose_rows, surely_farther, sweep
from chacra.fabrication.layers import meshing_groups
from chacra.fabrication.parts import Part
from chacra.fabrication.pins import Pin, layers_crossed
from chacra.fabrication.plan import FabricationPlan, plan_fabrication
from chacra.fabrication.problems import PROBLEM_KINDS, Problem
from chacra.fabrication.settings import FabricationSettings
from chacra.fabrication.slots import fit_slot, slot_radius
from chacra.model import Mechanism, Motion

#: what to do when spacer rings meet or a part passes over one: the arms' lengths come from the design
_SPACER_HINT = ("the mechanism needs longer arms there so that its pins stand apart: design it again with another "
                "{seed} or {alpha}")

__all__ = ["FabricationCheck", "check_fabrication", "check_plan", "part_problems", "motion_problems"]

_EPSILON = 1e-6  # mm: figures this close to their limit pass
_ARC = 16  # segments per quarter of the circles that stand for holes


@dataclass(frozen=True, eq=False)
class FabricationCheck:
    """What the fabrication check found.

    Attributes
    ----------
    problems : tuple of Problem
        Every problem, errors only, by kind (in the order of :data:`PROBLEM_KINDS`) then by part.
    plan : FabricationPlan
        The parts, layers, pins and motion that were checked.
    seconds : float
    """

    problems: tuple[Problem, ...]
    plan: FabricationPlan
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return not self.problems

    def counts(self) -> dict[str, int]:
        """Problems by kind, every kind of :data:`PROBLEM_KINDS` with a problem."""
        found: dict[str, int] = {}
        for problem in self.problems:
            found[problem.kind] = found.get(problem.kind, 0) + 1
        return {kind: found[kind] for kind in PROBLEM_KINDS if kind in found}

    def figures(self) -> dict[str, int]:
        """Layers, their lower bound, parts, pins and spacer rings of the plan."""
        plan = self.plan
        rings = sum(spacer.rings for pin in plan.pins for spacer in pin.spacers)
        return {"layers": plan.layering.count, "lower_bound": plan.layering.lower_bound, "parts": len(plan.parts),
                "pins": len(plan.pins), "spacer_rings": rings}

    def small_parts(self) -> list[tuple[str, str]]:
        """(part, sentence) for each of the character's parts drawn narrower than one hole's boss (the hole and
        its rim on both sides): too small for its pins, it is cut larger than drawn, which the person should know."""
        hardware = self.plan.settings.hardware
        boss = 2 * hardware.boss_radius
        drawn = {body.id: body.outline for body in self.plan.mechanism.bodies
                 if body.role == "component" and body.outline is not None and len(body.outline)}
        notes = []
        for part in self.plan.parts:
            if part.body not in drawn or not part.holes:
                continue
            width, height = np.ptp(drawn[part.body], axis=0)
            if min(width, height) < boss:
                cut_width, cut_height = np.ptp(part.outline, axis=0)
                notes.append((part.body, f"{part.body} is drawn {width:.0f} x {height:.0f} mm, too small around its pins (a "
                             f"{hardware.hole:g} mm hole needs {boss:g} mm of plywood across): it is cut "
                             f"{cut_width:.0f} x {cut_height:.0f} mm; draw it larger to choose its shape"))
        return notes

    def describe(self, audience: str = "cli") -> str:
        """``"fabrication: buildable (...)"`` or the count and one line per problem; a note for each part too
        small for its pins (:meth:`small_parts`)."""
        figures = self.figures()
        summary = (f"{figures['parts']} parts in {figures['layers']} layers (at least {figures['lower_bound']} "
                   f"needed), {figures['pins']} pins, {figures['spacer_rings']} spacer rings")
        notes = [f"    note: {note}" for _, note in self.small_parts()]
        if self.ok:
            return "\n".join([f"  fabrication: buildable: {summary}", *notes])
        counts = ", ".join(f"{count} {kind}" for kind, count in self.counts().items())
        lines = [f"  fabrication: {len(self.problems)} problem(s) ({counts}): {summary}"]
        lines += [f"    {problem.describe(audience)}" for problem in self.problems]
        return "\n".join(lines + notes)


def _loss(settings: FabricationSettings) -> float:
    """Material the laser takes from every edge beyond what the kerf compensation gives back (mm)."""
    return max(settings.kerf / 2 - settings.kerf_offset, 0.0)


def _wall_problems(part: Part, settings: FabricationSettings) -> list[Problem]:
    found = []
    loss = _loss(settings)
    holes = part.holes
    subject = f"part {part.body}"
    if len(holes) < 2:
        return found
    centres = np.array([hole.centre for hole in holes], dtype=float).reshape(-1, 2)
    apart = np.hypot(*(centres[:, None, :] - centres[None, :, :]).transpose(2, 0, 1))
    diameters = np.array([hole.diameter for hole in holes], dtype=float)
    # the pairs near enough to look at; those far apart by a margin pass whatever the rounding
    near = apart < (diameters[:, None] + diameters[None]) / 2 + settings.min_wall + 2 * loss + 1.0
    for i in range(len(holes)):
        for j in np.flatnonzero(near[i, i + 1:]) + i + 1:
            first, second = holes[i], holes[j]
            distance = float(np.hypot(*(np.asarray(first.centre) - np.asarray(second.centre))))
            radii = (first.diameter + second.diameter) / 2
            need = radii + settings.min_wall + 2 * loss
            if distance >= need - _EPSILON:
                continue
            wall = distance - radii - 2 * loss
            sizes = f"{first.diameter:g} and {second.diameter:g} mm holes with {settings.min_wall:g} mm of wall"
            if wall <= 0:
                reason = (f"the holes of {first.pin} and {second.pin} are {distance:.1f} mm apart: they merge into "
                          f"one ({sizes} between them need {need:.1f} mm)")
            else:
                reason = (f"the holes of {first.pin} and {second.pin} are {distance:.1f} mm apart, leaving "
                          f"{wall:.1f} mm of wall ({sizes} between them need {need:.1f} mm)")
            found.append(Problem(subject, reason, "the mechanism needs a longer arm there, or thinner pins "
                                                  "({pin}, {hole})", kind="wall", parts=(part.body,),
                                 pin=first.pin))
    return found


@dataclass(frozen=True, eq=False)
class _Measures:
    """A part's outline as a polygon and where its holes sit in it, measured for all parts at once.

    Attributes
    ----------
    polygon : Polygon
        The outline (without holes or slots).
    valid : bool
    inside : ndarray of bool, shape (k,)
        Whether each hole's centre lies inside the outline.
    distance : ndarray, shape (k,)
        Each hole's centre's distance to the outline's edge.
    """

    polygon: Polygon
    valid: bool
    inside: np.ndarray
    distance: np.ndarray


def _measures(parts: list[Part]) -> list[_Measures]:
    """:class:`_Measures` of every part: the same predicates and distances as one by one, in a few calls."""
    if not parts:
        return []
    outlines = [np.asarray(part.outline, dtype=float) for part in parts]
    sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
    rings = shapely.linearrings(np.concatenate(outlines), indices=np.repeat(np.arange(len(parts)), sizes))
    polygons = np.asarray(shapely.polygons(rings), dtype=object).reshape(-1)
    valid = shapely.is_valid(polygons)
    owners = np.array([index for index, part in enumerate(parts) for _ in part.holes], dtype=np.int64)
    centres = np.array([hole.centre for part in parts for hole in part.holes], dtype=float).reshape(-1, 2)
    points = shapely.points(centres)
    inside = shapely.contains(polygons[owners], points)
    distance = shapely.distance(shapely.get_exterior_ring(polygons)[owners], points)
    bounds = np.r_[0, np.cumsum([len(part.holes) for part in parts])]
    return [_Measures(polygons[k], bool(valid[k]), inside[bounds[k]:bounds[k + 1]], distance[bounds[k]:bounds[k + 1]])
            for k in range(len(parts))]


def _rim_problems(part: Part, settings: FabricationSettings, measures: _Measures | None = None) -> list[Problem]:
    found = []
    loss = _loss(settings)
    subject = f"part {part.body}"
    outline = np.asarray(part.outline, dtype=float)
    if part.role == "gear":
        root = float(np.min(np.hypot(outline[:, 0], outline[:, 1])))
        for hole in part.holes:
            offset = float(np.hypot(*hole.centre))
            radius = hole.diameter / 2
            rim = root - offset - radius - loss
            if offset < _EPSILON or rim >= settings.rim - _EPSILON:
                continue
            furthest = root - settings.rim - radius - loss
            if rim < 0:
                what = f"cuts {-rim:.1f} mm into the teeth (its edge is {offset + radius:.1f} mm from the centre, " \
                       f"the tooth roots {root:.1f} mm)"
            else:
                what = f"leaves {rim:.1f} mm of material to the tooth roots, less than the {settings.rim:g} mm rim"
            found.append(Problem(subject, f"the hole of {hole.pin} {what}",
                                 f"the crank pin must sit at most {max(furthest, 0.0):.1f} mm from the gear's centre: "
                                 "use a larger gear or a shorter crank", kind="rim", parts=(part.body,), pin=hole.pin))
        return found
    measures = measures or _measures([part])[0]
    for hole, inside, distance in zip(part.holes, measures.inside.tolist(), measures.distance.tolist()):
        radius = hole.diameter / 2
        rim = (distance if inside else -distance) - radius - loss
        if rim >= settings.rim - _EPSILON:
            continue
        if rim < 0:
            what = f"breaks through the outline by {-rim:.1f} mm"
        else:
            what = f"leaves {rim:.1f} mm of material to the outline, less than the {settings.rim:g} mm rim"
        found.append(Problem(subject, f"the hole of {hole.pin} {what}", "draw the part wider around the pin",
                             kind="rim", parts=(part.body,), pin=hole.pin))
    return found


_APART = 1e-3  # mm: holes at least this far from each other and from the outline leave a part whole


def _spacing(parts: list[Part], settings: FabricationSettings) -> tuple[np.ndarray, np.ndarray]:
    """For every part, whether two of its holes come near enough for :func:`_wall_problems` to look at, and
    whether its holes are all apart by :func:`_whole`'s margin: the same sums, all parts with as many holes at once.

    Returns
    -------
    crowded, apart : ndarray of bool, shape (N,) each
    """
    loss = _loss(settings)
    crowded, apart = np.zeros(len(parts), dtype=bool), np.ones(len(parts), dtype=bool)
    by_count: dict[int, list[int]] = {}
    for index, part in enumerate(parts):
        by_count.setdefault(len(part.holes), []).append(index)
    for count, indices in by_count.items():
        if count < 2:
            continue
        centres = np.array([[np.asarray(hole.centre, dtype=float).reshape(2) for hole in parts[k].holes]
                            for k in indices])  # (P, k, 2)
        diameters = np.array([[hole.diameter for hole in parts[k].holes] for k in indices], dtype=float)  # (P, k)
        first, second = np.triu_indices(count, 1)
        gap = centres[:, first] - centres[:, second]  # (P, pairs, 2)
        distance = np.hypot(gap[..., 0], gap[..., 1])
        need = (diameters[:, first] + diameters[:, second]) / 2 + settings.min_wall + 2 * loss + 1.0
        crowded[indices] = np.any(distance < need, axis=1)
        radii = diameters / 2
        apart[indices] = ~np.any(distance - radii[:, first] - radii[:, second] < _APART, axis=1)
    return crowded, apart


def _whole(measures: _Measures, part: Part, apart: bool | None = None) -> bool:
    """Whether the holes of a part surely leave it in one piece: a valid outline, and discs apart from each
    other and inside the outline by a margin (their cut polygons are inscribed in them).

    (A valid outline less discs inside it and apart is one piece, a gear's too.) ``apart`` is
    :func:`_spacing`'s figure for the part, when already known.
    """
    if not part.holes or not measures.valid:
        return False
    if not np.all(measures.inside):
        return False
    radii = np.array([hole.diameter / 2 for hole in part.holes])
    if np.any(measures.distance - radii < _APART):
        return False
    if apart is not None:
        return apart
    centres = np.array([hole.centre for hole in part.holes], dtype=float).reshape(-1, 2)
    for i in range(len(radii) - 1):  # every pair of holes apart
        gaps = np.hypot(*(centres[i + 1:] - centres[i]).T) - radii[i] - radii[i + 1:]
        if np.any(gaps < _APART):
            return False
    return True


def _solid_problems(part: Part, measures: _Measures | None = None, apart: bool | None = None) -> list[Problem]:
    """A part that falls apart or vanishes once its holes are cut (``apart``: see :func:`_whole`)."""
    measures = measures or _measures([part])[0]
    outline = measures.polygon
    if _whole(measures, part, apart):  # no boolean cut needed: the holes only pierce it
        return []
    holes = [Point(hole.centre).buffer(hole.diameter / 2, quad_segs=_ARC) for hole in part.holes]
    material = outline.difference(shapely.union_all(holes)) if holes else outline
    pieces = [piece for piece in shapely.get_parts(material) if piece.geom_type == "Polygon" and piece.area > 1e-6]
    subject = f"part {part.body}"
    if not pieces:
        return [Problem(subject, "nothing is left of it once its holes are cut", "draw the part larger than its holes",
                        kind="solid", parts=(part.body,))]
    if len(pieces) > 1:
        return [Problem(subject, f"falls apart into {len(pieces)} pieces once its holes are cut",
                        "the mechanism needs a longer arm there, or thinner pins ({pin}, {hole})", kind="solid",
                        parts=(part.body,))]
    return []


def part_problems(parts, settings: FabricationSettings) -> list[Problem]:
    """Walls between holes, rims around them and solid parts, for every part.

    Parameters
    ----------
    parts : iterable of Part
    settings : FabricationSettings
    """
    walls, rims, solids = [], [], []
    parts = list(parts)
    crowded, apart = _spacing(parts, settings)  # a part with no two holes near has no wall problem
    for part, measures, near, spaced in zip(parts, _measures(parts), crowded.tolist(), apart.tolist()):
        if near:
            walls += _wall_problems(part, settings)
        found = _rim_problems(part, settings, measures)
        rims += found
        if not found:  # a hole through the edge explains the pieces it cuts off
            solids += _solid_problems(part, measures, spaced)
    return walls + rims + solids


# -- the motion ----------------------------------------------------------------------------------------------------


def _local(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """World points (S, 2) seen in the frame of a body at pose rows (S, 3): shape (S, 2)."""
    angle = np.radians(rows[:, 0])
    cos, sin = np.cos(angle), np.sin(angle)
    dx, dy = points[:, 0] - rows[:, 1], points[:, 1] - rows[:, 2]
    return np.column_stack([cos * dx + sin * dy, -sin * dx + cos * dy])


class _Occupant(NamedTuple):
    """What a pin puts into a layer where it has no part: a spacer ring, or (beyond its stack) its end.

    (A tuple: a long chain has thousands, made far quicker than frozen dataclasses.)
    """

    pin: Pin
    layer: int
    radius: float
    spacer: bool
    path: np.ndarray  # (S, 2) world
    low: np.ndarray  # (2,): the box the path stays in, made once per pin (a pin is in many layers)
    high: np.ndarray  # (2,)
    track: int = -1  # the pin's row in :class:`_Tracks` (its path, low and high there)


class _Tracks(NamedTuple):
    """Every pin's path and box, stacked once: the occupants of a layer are taken from here by row."""

    paths: np.ndarray  # (P, S, 2)
    low: np.ndarray  # (P, 2)
    high: np.ndarray  # (P, 2)


def _pin_paths(plan: FabricationPlan, rows: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Every pin's world position at every step, shape (S, 2): its hole in its first part, swept as
    :func:`chacra.fabrication.collisions.sweep` sweeps it (the same sums), all pins at once."""
    if not plan.pins:
        return {}
    centres, poses = [], []
    for pin in plan.pins:
        body = pin.bodies[0]
        hole = next(h for h in plan.part(body).holes if h.pin == pin.id)
        centres.append(np.asarray(hole.centre, dtype=float).reshape(2))
        poses.append(np.asarray(rows[body], dtype=float))
    centre, pose = np.array(centres), np.stack(poses)  # (P, 2), (P, S, 3)
    angle = np.radians(pose[..., 0])
    cos, sin = np.cos(angle), np.sin(angle)
    x, y = centre[:, 0:1], centre[:, 1:2]
    swept = np.stack([cos * x - sin * y + pose[..., 1], sin * x + cos * y + pose[..., 2]], axis=-1)  # (P, S, 2)
    return {pin.id: swept[index] for index, pin in enumerate(plan.pins)}


def _tracks(paths: dict[str, np.ndarray]) -> tuple[dict[str, int], _Tracks]:
    """The pins' paths (shape (S, 2) each) stacked, with their boxes (:func:`point_bounds`, all at once:
    the same values), and every pin's row there."""
    rows = {pin: index for index, pin in enumerate(paths)}
    stacked = np.stack([np.asarray(path, dtype=float) for path in paths.values()]) if paths else np.zeros((0, 0, 2))
    low, high = point_bounds(stacked) if len(stacked) else (np.zeros((0, 2)), np.zeros((0, 2)))
    return rows, _Tracks(stacked, low, high)


def _occupants(plan: FabricationPlan, paths: dict[str, np.ndarray],
               tracks: tuple[dict[str, int], _Tracks] | None = None) -> dict[int, list[_Occupant]]:
    settings = plan.settings
    by_layer: dict[int, list[_Occupant]] = {}
    rows, stacked = _tracks(paths) if tracks is None else tracks
    for pin in plan.pins:
        taken = {entry.layer for entry in pin.stack if entry.body is not None}
        rings = {entry.layer for entry in pin.stack if entry.body is None and entry.ring}
        shank = (settings.motor_shaft if pin.motor else settings.pin) / 2
        for layer in layers_crossed(pin.back, pin.front, settings):
            if layer in taken:
                continue
            ring = layer in rings  # else the bare pin: beyond its stack, or a free layer inside it
            radius = settings.spacer_diameter / 2 if ring else shank
            track = rows[pin.id]
            by_layer.setdefault(layer, []).append(_Occupant(pin, layer, radius, ring, paths[pin.id],
                                                            stacked.low[track], stacked.high[track], track))
    return by_layer


def _both(mask: np.ndarray) -> np.ndarray:
    """``np.all(mask, axis=-1)`` of an x and a y (last axis of two): the same, many times quicker."""
    return mask[..., 0] & mask[..., 1]


def _first(mask: np.ndarray) -> int | None:
    hits = np.flatnonzero(mask)
    return int(hits[0]) if len(hits) else None


def _pin_hint(plan: FabricationPlan, body: str, pin: Pin, local: np.ndarray) -> str:
    """What would clear a part over a pin, in the user's terms: why no slot fits, and what to change."""
    part = plan.part(body)
    radius = slot_radius(pin.diameter, plan.settings)
    cut = plan.slot_cuts.get((radius, np.ascontiguousarray(local, dtype=float).tobytes()))  # the plan's, if it cut one
    _, why = fit_slot(part, local, radius, pin.id, plan.settings, cut=cut)
    slot = f"no clearance slot fits ({why})" if why else "it has no clearance slot"
    if part.role == "component":
        change = f"draw {body} so that it does not cover the joint of {pin.id}, or move that joint"
    else:  # made by the design: the person changes the options or the joints they drew
        change = f"change {{seed}} or {{alpha}} and design again, or move the joints near {pin.id} in the drawing"
    layers = (f"no order of the layers keeps it off {pin.id}" if plan.layering.orders
              else f"the file's layers put it in the way of {pin.id}")
    return f"{layers} and {slot}: {change}; thinner pins ({{pin}}) need smaller slots"


_OCCUPANTS_AT_ONCE = 256  # occupants of a layer compared with its bodies at once: memory bounded
_RING_PAIRS_AT_ONCE = 1 << 12  # pairs of a layer's rings and pin ends compared at once (their steps): memory bounded


class _Frames(NamedTuple):
    """Every body's origin, its box and its turn at every step, stacked once (a layer's bodies are taken by row)."""

    index: dict[str, int]
    origins: np.ndarray  # (B, S, 2)
    low: np.ndarray  # (B, 2): the box the origin stays in
    high: np.ndarray  # (B, 2)
    cos: np.ndarray  # (B, S)
    sin: np.ndarray  # (B, S)
    origin_x: np.ndarray  # (B, S), contiguous
    origin_y: np.ndarray  # (B, S)


def _frames(bodies: list[str], rows: dict[str, np.ndarray]) -> _Frames:
    """:class:`_Frames` of ``bodies`` at pose ``rows`` (shape (S, 3) each), all at once: the values one
    body at a time gives (the same element-wise sums)."""
    poses = np.stack([np.asarray(rows[body], dtype=float) for body in bodies])  # (B, S, 3)
    origins = np.ascontiguousarray(poses[..., 1:3])
    low, high = point_bounds(origins)
    angle = np.radians(poses[..., 0])
    return _Frames({body: index for index, body in enumerate(bodies)}, origins, low, high, np.cos(angle),
                   np.sin(angle), np.ascontiguousarray(origins[..., 0]), np.ascontiguousarray(origins[..., 1]))


def _chunk_tracks(items: list[_Occupant], tracks: _Tracks | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The occupants' paths (K, S, 2), lows and highs (K, 2): taken by row from ``tracks`` when every
    occupant has one, else stacked from the occupants (the same values)."""
    if tracks is not None and items and all(item.track >= 0 for item in items):
        rows = np.array([item.track for item in items], dtype=np.int64)
        return tracks.paths[rows], tracks.low[rows], tracks.high[rows]
    return (np.stack([item.path for item in items]), np.array([item.low for item in items]),
            np.array([item.high for item in items]))


def _over_pins(bodies: list[str], items: list[_Occupant], rows: dict[str, np.ndarray], reach: dict[str, float],
               polygons: dict[str, Polygon], bounds: dict[str, np.ndarray], clearance: float,
               owners: dict[str, frozenset[str]], tracks: _Tracks | None = None,
               frames: _Frames | None = None, supports: np.ndarray | None = None):
    """The bodies of a layer that pass over its occupants (pins and rings): (body index, occupant, the
    occupant's path in the body's frame, the first step), by occupant then body.

    A body whose box over the motion (a disc of its reach about its origin, with a margin) never meets the
    occupant's, or whose disc never comes near it, is far from it at every step; of the rest, only the steps
    where the occupant is near the outline's box get the exact test. ``owners`` holds every pin's own bodies;
    ``tracks`` the occupants' paths and boxes by their ``track``, ``frames`` the bodies' (taken from there,
    the same values); ``supports`` (:func:`chacra.fabrication.collisions.outline_supports` of the outlines,
    by the rows of ``frames``) leaves out the steps surely beyond an outline's half-planes.
    """
    if not bodies or not items:
        return
    if frames is None:
        frames, supports = _frames(bodies, rows), None  # supports come by the rows of the frames given
    at = np.array([frames.index[body] for body in bodies], dtype=np.int64)
    origins = frames.origins[at]  # (B, S, 2)
    reaches = np.array([reach[body] for body in bodies])
    low, high = frames.low[at], frames.high[at]
    box_low = low - reaches[:, None] - 1.0
    box_high = high + reaches[:, None] + 1.0
    cos, sin = frames.cos[at], frames.sin[at]  # each body's turn at every step, as _local makes it for one body
    outline_boxes = np.array([bounds[body] for body in bodies], dtype=float).reshape(-1, 4)
    origin_x, origin_y = frames.origin_x[at], frames.origin_y[at]  # (B, S)
    for begin in range(0, len(items), _OCCUPANTS_AT_ONCE):
        chunk = items[begin:begin + _OCCUPANTS_AT_ONCE]
        paths, low, high = _chunk_tracks(chunk, tracks)
        radii = np.array([occupant.radius for occupant in chunk])
        margins = (radii + clearance)[:, None, None]
        meets = _both((box_low[None] <= high[:, None] + margins)
                      & (box_high[None] >= low[:, None] - margins))  # (K, B)
        which, index = np.nonzero(meets)
        gap = np.hypot(*(paths[which] - origins[index]).transpose(2, 0, 1)).min(axis=1) - reaches[index]
        near = gap - radii[which] < clearance
        which, index = which[near], index[near]
        own = [owners[occupant.pin.id] for occupant in chunk]
        keep = np.array([bodies[b] not in own[k] for k, b in zip(which.tolist(), index.tolist())], dtype=bool)
        which, index = which[keep], index[keep]
        if not len(which):
            continue
        # the occupants' paths in the bodies' frames, all pairs at once
        dx = np.ascontiguousarray(paths[..., 0])[which] - origin_x[index]
        dy = np.ascontiguousarray(paths[..., 1])[which] - origin_y[index]
        local_x = cos[index] * dx + sin[index] * dy
        local_y = -sin[index] * dx + cos[index] * dy
        limits = radii[which] + clearance - _EPSILON
        box = outline_boxes[index]
        out_x = np.maximum(np.maximum(box[:, 0:1] - local_x, local_x - box[:, 2:3]), 0.0)
        out_y = np.maximum(np.maximum(box[:, 1:2] - local_y, local_y - box[:, 3:4]), 0.0)
        within = np.hypot(out_x, out_y) <= limits[:, None] + 1e-9  # the other steps are farther from the outline
        if supports is not None:  # and so are those surely beyond one of the outline's half-planes
            pair, step = np.nonzero(within)
            beyond = surely_farther(local_x[pair, step], local_y[pair, step], supports[at[index[pair]]],
                                    limits[pair])
            within[pair[beyond], step[beyond]] = False
        for p in np.flatnonzero(within.any(axis=1)).tolist():
            k, b = int(which[p]), int(index[p])
            tested = np.flatnonzero(within[p])
            local = np.column_stack([local_x[p], local_y[p]])
            # the prepared polygon answers "this near?" without measuring every distance
            step = _first(shapely.dwithin(polygons[bodies[b]], shapely.points(local[tested]), limits[p]))
            if step is not None:
                yield b, chunk[k], local, int(tested[step])


def _material(parts: tuple[Part, ...]) -> dict[str, Polygon]:
    """Every part's outline less its clearance slots, by body: the parts without slots made at once (the same
    polygons as ``Polygon(outline)`` one by one), the others one by one."""
    polygons: dict[str, Polygon] = {}
    plain = [part for part in parts if not part.slots]
    if plain:
        outlines = [np.asarray(part.outline, dtype=float).reshape(-1, 2) for part in plain]
        sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
        rings = shapely.linearrings(np.concatenate(outlines), indices=np.repeat(np.arange(len(plain)), sizes))
        made = dict(zip((part.body for part in plain), np.asarray(shapely.polygons(rings), dtype=object).reshape(-1)))
    else:
        made = {}
    for part in parts:
        polygons[part.body] = made[part.body] if not part.slots else Polygon(
            np.asarray(part.outline, dtype=float), holes=[np.asarray(slot.outline, dtype=float) for slot in part.slots])
    return polygons


def _reaches(parts: tuple[Part, ...]) -> dict[str, float]:
    """Every part's farthest outline point from its origin, by body (all at once: the same values)."""
    if not parts:
        return {}
    outlines = [np.asarray(part.outline, dtype=float).reshape(-1, 2) for part in parts]
    sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
    flat = np.concatenate(outlines)
    largest = np.maximum.reduceat(np.hypot(flat[:, 0], flat[:, 1]), np.r_[0, np.cumsum(sizes)[:-1]])
    return {part.body: value for part, value in zip(parts, largest.tolist())}


def motion_problems(plan: FabricationPlan) -> list[Problem]:
    """Parts over pins and spacers, spacer rings that meet, and parts of one layer that collide, over the motion."""
    settings, motion = plan.settings, plan.motion
    clearance = settings.motion_clearance
    rows = pose_rows(plan.mechanism, motion)
    degrees = np.asarray(motion.motor_deg, dtype=float)
    paths = _pin_paths(plan, rows)
    tracks = _tracks(paths)
    occupants = _occupants(plan, paths, tracks)
    layers = plan.layers
    # the material a pin meets: the outline less the part's clearance slots (its own holes hold its own pins)
    polygons = _material(plan.parts)
    shapely.prepare(list(polygons.values()))
    reach = _reaches(plan.parts)
    in_layer: dict[int, list[str]] = {}
    for part in plan.parts:
        in_layer.setdefault(layers[part.body], []).append(part.body)
    pins_found, spacers_found, layers_found = [], [], []

    bounds = dict(zip(polygons, shapely.bounds(list(polygons.values()))))  # (4,) each: the outlines' boxes
    owners = {pin.id: frozenset(pin.bodies) for pin in plan.pins}  # made once: a pin's bodies are worked out
    frames = _frames([part.body for part in plan.parts], rows) if plan.parts else None
    supports = outline_supports([np.asarray(part.outline, dtype=float) for part in plan.parts]) if plan.parts else None
    for layer, items in sorted(occupants.items()):
        bodies = [body for body in in_layer.get(layer, ())]
        for index, occupant, local, step in _over_pins(bodies, items, rows, reach, polygons, bounds, clearance,
                                                       owners, tracks[1], frames, supports):
            body, pin = bodies[index], occupant.pin
            where = f"at motor angle {degrees[step]:.1f} degrees"
            span = f"{pin.id} runs through layers {pin.back} to {pin.front}"
            if occupant.spacer:
                problem = Problem(f"part {body}", f"in layer {layer} passes over the spacer ring of {pin.id} "
                                                  f"{where} ({span})",
                                  _SPACER_HINT,
                                  kind="spacer", parts=(body,) + pin.bodies, pin=pin.id,
                                  motor_deg=float(degrees[step]))
                spacers_found.append(problem)
            else:
                problem = Problem(f"part {body}", f"in layer {layer} passes over {pin.id} {where} ({span})",
                                  _pin_hint(plan, body, pin, local), kind="pin", parts=(body,) + pin.bodies,
                                  pin=pin.id, motor_deg=float(degrees[step]))
                pins_found.append(problem)
        if len(items) > 1:  # rings (and pin ends) of one layer against each other, all pairs at once
            paths, low, high = _chunk_tracks(items, tracks[1])  # (K, S, 2), and the box each path stays in
            radii = np.array([item.radius for item in items])
            spacer = np.array([item.spacer for item in items])
            # only pairs with a ring whose boxes come near (a margin over the need) can meet: the pairs (i, j),
            # i < j, whose boxes grown by their share of it meet, in the order of i then j
            share = (radii + clearance / 2 + 0.5)[:, None]
            boxes = np.column_stack([low - share, high + share])
            candidates_i, candidates_j = _box_pairs(boxes, boxes)
            keep = (candidates_i < candidates_j) & (spacer[candidates_i] | spacer[candidates_j])
            candidates_i, candidates_j = candidates_i[keep], candidates_j[keep]
            for begin in range(0, len(candidates_i), _RING_PAIRS_AT_ONCE):
                first_of = candidates_i[begin:begin + _RING_PAIRS_AT_ONCE]
                second_of = candidates_j[begin:begin + _RING_PAIRS_AT_ONCE]
                need = radii[first_of] + radii[second_of] + clearance
                apart = np.hypot(*(paths[second_of] - paths[first_of]).transpose(2, 0, 1))  # (N, S)
                close = apart < need[:, None] - _EPSILON
                for k in np.flatnonzero(close.any(axis=1)):
                    i, j = int(first_of[k]), int(second_of[k])
                    first, second = items[i], items[j]
                    step = int(np.argmax(close[k]))
                    what = (f"the spacer rings of {first.pin.id} and {second.pin.id}"
                            if first.spacer and second.spacer
                            else f"{(second if first.spacer else first).pin.id} and the spacer ring of "
                                 f"{(first if first.spacer else second).pin.id}")
                    spacers_found.append(Problem(
                        f"layer {layer}", f"{what} meet at motor angle {degrees[step]:.1f} degrees (the pins come "
                                          f"{apart[k, step]:.1f} mm apart, {need[k]:.1f} mm needed)",
                        _SPACER_HINT, kind="spacer",
                        parts=first.pin.bodies + second.pin.bodies, pin=first.pin.id,
                        motor_deg=float(degrees[step])))

    meshing = {frozenset(pair) for group in meshing_groups(plan.mechanism) for pair in
               ((a, b) for a in group for b in group if a != b)}
    for (first, second) in plan.constraints.conflicts:
        if layers[first] != layers[second] or frozenset((first, second)) in meshing:
            continue
        a = sweep(np.asarray(plan.part(first).outline, dtype=float), rows[first])
        b = sweep(np.asarray(plan.part(second).outline, dtype=float), rows[second])
        first_polygons, second_polygons = shapely.polygons(a), shapely.polygons(b)
        step = _first(shapely.dwithin(first_polygons, second_polygons, clearance - _EPSILON))
        if step is None:
            continue
        distance = float(shapely.distance(first_polygons[step], second_polygons[step]))
        touching = "overlap" if distance <= 0 else f"come {distance:.1f} mm apart"
        layers_found.append(Problem(
            f"parts {first} and {second}", f"in layer {layers[first]} {touching} at motor angle "
                                           f"{degrees[step]:.1f} degrees ({clearance:g} mm of clearance needed)",
            "put them in different layers (design again, or export without the file's layers)", kind="layer",
            parts=(first, second), motor_deg=float(degrees[step])))
    return pins_found + spacers_found + layers_found


def _ordered(problems: list[Problem]) -> tuple[Problem, ...]:
    rank = {kind: index for index, kind in enumerate(PROBLEM_KINDS)}
    return tuple(sorted(problems, key=lambda p: rank.get(p.kind, len(rank))))


def check_plan(plan: FabricationPlan) -> FabricationCheck:
    """The fabrication check of a plan's parts, layers, pins and motion."""
    started = time.perf_counter()
    problems = part_problems(plan.parts, plan.settings) + motion_problems(plan)
    return FabricationCheck(_ordered(problems), plan, time.perf_counter() - started)


def check_fabrication(mechanism: Mechanism, settings: FabricationSettings | None = None,
                      motion: Motion | None = None) -> FabricationCheck:
    """Whether ``mechanism`` can be cut, assembled and moved through its cycle.

    A mechanism with layers is checked with its layers as they are; one
    without gets the layers :func:`chacra.fabrication.plan_fabrication` assigns.

    Parameters
    ----------
    mechanism : Mechanism
    settings : FabricationSettings, optional
        Material, pins and clearances (the defaults of :mod:`chacra.hardware`).
    motion : Motion, optional
        A motion of the mechanism to check against; simulated at ``settings.check_steps`` steps when not given.

    Returns
    -------
    FabricationCheck

    Raises
    ------
    chacra.KinematicsError
        When the mechanism cannot be moved through its cycle.
    """
    plan = plan_fabrication(mechanism, settings, motion=motion, keep_layers="always")
    return check_plan(plan)

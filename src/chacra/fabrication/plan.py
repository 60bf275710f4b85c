"""From a mechanism to everything needed to make it: parts, layers, pins, spacers and problems."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from chacra.fabrication.collisions import MotionShapes, collision_outline, pose_rows
from chacra.fabrication.layers import Constraints, Layering, assign_layers, largest_clique, layer_constraints, \
    layering_problems, local_path, pin_crossings, pin_paths
from chacra.fabrication.parts import Hole, Part, physical_parts, ring
from chacra.fabrication.slots import fit_slot, hole_in_the_way, slot_cut, slot_radius
from chacra.fabrication.pins import Pin, PinGroup, pin_groups, plan_pins
from chacra.fabrication.problems import Problem
from chacra.fabrication.settings import FabricationSettings
from chacra.kinematics import simulate
from chacra.model import Mechanism, Motion

__all__ = ["FabricationPlan", "plan_fabrication", "fabricate"]


@dataclass(frozen=True, eq=False)
class FabricationPlan:
    """Everything the cut sheets, the parts and the assembly guide are made from.

    Attributes
    ----------
    mechanism : Mechanism
        The mechanism with every body's ``layer``, and the physical outline
        of every added body (components keep their sketched outline).
    settings : FabricationSettings
    parts : tuple of Part
        One per body, numbered from 1 in this order (by layer, back to front).
    spacers : tuple of Part
        Spacer rings to cut (role ``"spacer"``), when ``settings.cut_spacers``.
    pins : tuple of Pin
    layering : Layering
    constraints : Constraints
    problems : tuple of Problem
    motion : Motion
        The motion the layers were checked against (``settings.check_steps`` steps).
    timings : dict of str to float
        Seconds taken by each stage.
    slot_cuts : dict
        The clearance slots' cuts (:func:`chacra.fabrication.slots.slot_cut`) made while planning, keyed by
        the slot's half width and the bytes of the pin's path in the part's frame: the check, which tries
        slots again to say why none fits, takes them from here when its path is the same.
    """

    mechanism: Mechanism
    settings: FabricationSettings
    parts: tuple[Part, ...]
    spacers: tuple[Part, ...]
    pins: tuple[Pin, ...]
    layering: Layering
    constraints: Constraints
    problems: tuple[Problem, ...]
    motion: Motion
    timings: dict[str, float]
    slot_cuts: dict = field(default_factory=dict, repr=False)

    @property
    def layers(self) -> dict[str, int]:
        return self.layering.layers

    @property
    def errors(self) -> tuple[Problem, ...]:
        return tuple(p for p in self.problems if p.severity == "error")

    @cached_property
    def _numbers(self) -> dict[str, int]:
        numbers: dict[str, int] = {}
        for index, part in enumerate(self.parts):
            numbers.setdefault(part.body, index + 1)  # the first part of a body, as a search in order finds
        return numbers

    def number(self, body: str) -> int:
        """The part number (from 1) of a body."""
        return self._numbers[body]

    def part(self, body: str) -> Part:
        return self.parts[self.number(body) - 1]


def _existing_layers(mechanism: Mechanism) -> dict[str, int] | None:
    layers = {body.id: body.layer for body in mechanism.bodies}
    if any(value is None for value in layers.values()):
        return None
    return layers


def _with_hole_kinds(part: Part, pins: dict[str, Pin], settings: FabricationSettings) -> Part:
    """The part with a press-fit hole where it holds a pin."""
    holes = []
    for hole in part.holes:
        pin = pins[hole.pin]
        if hole.kind == "running" and not pin.motor and pin.holder == part.body:
            holes.append(Hole(hole.centre, settings.held_hole, hole.pin, "held"))
        else:
            holes.append(hole)
    return replace(part, holes=tuple(holes))


def _spacer_parts(pins: tuple[Pin, ...], settings: FabricationSettings) -> tuple[Part, ...]:
    rings = []
    outline = ring((0.0, 0.0), settings.spacer_diameter / 2, settings.arc_segments(settings.spacer_diameter / 2))
    for pin in pins:
        for spacer in pin.spacers:
            for layer in spacer.layers:
                hole = Hole(np.zeros(2), settings.motor_shaft + settings.hole - settings.pin if pin.motor
                            else settings.hole, pin.id)
                rings.append(Part(f"spacer {pin.id} L{layer}", "spacer", outline, (hole,)))
    return tuple(rings)


_HARD = 1000  # weight of a pin crossing that no slot clears, against 1 for one that a slot clears
_ROUNDS = 4  # layer searches at most: the first, then again with the crossings no slot clears weighed heavily
_LARGE = 60  # bodies: as in :mod:`chacra.fabrication.layers`, above this the search is compact first


def _slotted(parts: dict[str, Part], crossings: list[tuple[str, str]], paths: dict[str, np.ndarray],
             rows: dict[str, np.ndarray], motor: set[str], settings: FabricationSettings,
             known: dict | None = None) -> tuple[dict[str, Part], list[tuple[str, str, str]]]:
    """The parts with a clearance slot for every pin crossing that one clears, and the crossings left (with why).

    ``known`` caches the slots tried, by pin, part and the slots the part has already.
    """
    parts = dict(parts)
    known = {} if known is None else known
    # a pin's cut through a part is the same whatever slots the part has already; a part's shrunk outline
    # the same for every pin tried in it
    cuts, inner = known.setdefault("cuts", {}), known.setdefault("inner", {})
    failed = []
    for pin, body in crossings:
        key = (pin, body, tuple(slot.pin for slot in parts[body].slots))
        if key not in known:
            radius = slot_radius(settings.motor_shaft if pin in motor else settings.pin, settings)
            path = local_path(paths[pin], rows[body])
            if hole_in_the_way(parts[body], path, radius, settings):  # no slot fits: no need to cut one
                known[key] = None, f"a slot for {pin} leaves too little wall to a hole"
            else:
                if (pin, body) not in cuts:
                    cuts[(pin, body)] = slot_cut(path, radius, settings)
                    known.setdefault("by_path", {})[(radius, path.tobytes())] = cuts[(pin, body)]
                known[key] = fit_slot(parts[body], path, radius, pin, settings, cut=cuts[(pin, body)], inner=inner)
        part, reason = known[key]
        if part is None:
            failed.append((pin, body, reason))
        else:
            parts[body] = part
    return parts, failed


def _layers_and_slots(constraints: Constraints, layering: Layering | None, parts: dict[str, Part],
                      paths: dict[str, np.ndarray], rows: dict[str, np.ndarray], motor: set[str],
                      settings: FabricationSettings, seed: int,
                      known: dict | None = None) -> tuple[Layering, dict[str, Part], list]:
    """Layers (``layering`` when given, else searched) and the slots that clear the pins they leave crossed.

    A searched layering whose crossings some slot cannot clear is searched
    again with those crossings weighed heavily, keeping the best by crossings
    left, then slots, then layers, then pin span. ``known`` is :func:`_slotted`'s cache.
    """
    known = {} if known is None else known
    if layering is not None:
        slotted, failed = _slotted(parts, pin_crossings(layering.layers, constraints), paths, rows, motor, settings,
                                   known)
        return layering, slotted, failed
    weights: dict[tuple[str, str], int] = {}
    best = None
    # a large mechanism is placed compactly first (few layers); if pins are left that no slot clears, it is
    # placed again so, then letting parts open new layers wherever that blocks fewer pins (more layers)
    large = len(constraints.bodies) > _LARGE
    modes = (None, None, False, False) if large else (None,) * _ROUNDS
    for round_, compact in enumerate(modes):
        found = assign_layers(replace(constraints, weights=dict(weights)), seed=seed, compact=compact)
        crossings = pin_crossings(found.layers, constraints)
        slotted, failed = _slotted(parts, crossings, paths, rows, motor, settings, known)
        score = (len(failed), len(crossings), found.count, found.pin_span)
        improved = best is None or score < best[0]
        if improved:
            best = score, found, slotted, failed
        if not failed or (not improved and round_ >= (2 if large else 1)):
            break  # none left, or no better than the best so far: further rounds seldom help
        for pin, body, _ in failed:
            weights[(pin, body)] = _HARD
    _, found, slotted, failed = best
    return found, slotted, failed


def plan_fabrication(mechanism: Mechanism, settings: FabricationSettings | None = None, *,
                     motion: Motion | None = None, keep_layers: bool | str = True, seed: int = 0) -> FabricationPlan:
    """Parts, layers, pins and spacers of a mechanism.

    Parameters
    ----------
    mechanism : Mechanism
    settings : FabricationSettings, optional
    motion : Motion, optional
        A motion of ``mechanism`` to check the layers against; simulated at
        ``settings.check_steps`` steps when not given.
    keep_layers : bool or "always"
        Keep the layers the mechanism already has when they are sound for
        these settings (else, or when False, layers are assigned anew);
        ``"always"`` keeps them as they are, sound or not (to check a file's layers).
    seed : int
        Seed of the layer search.

    Returns
    -------
    FabricationPlan

    Raises
    ------
    chacra.KinematicsError
        When the mechanism cannot be moved through its cycle.
    FabricationError
        When no layers can be found (meshing gears that collide).
    """
    settings = settings or FabricationSettings()
    timings: dict[str, float] = {}
    started = time.perf_counter()
    groups: tuple[PinGroup, ...] = pin_groups(mechanism)
    parts, problems = physical_parts(mechanism, groups, settings)
    timings["parts"] = time.perf_counter() - started

    mark = time.perf_counter()
    if motion is None:
        motion = simulate(mechanism, steps=settings.check_steps)
    timings["simulate"] = time.perf_counter() - mark

    mark = time.perf_counter()
    rows = pose_rows(mechanism, motion)
    outlines = {part.body: collision_outline(part.outline, part.role) for part in parts}
    reach = settings.spacer_diameter / 2 + settings.motion_clearance
    gears = frozenset(part.body for part in parts if part.role == "gear")
    shapes = MotionShapes.build(outlines, rows, clearance=settings.motion_clearance, reach=reach, round_bodies=gears)
    paths = pin_paths(mechanism, groups, rows)  # every pin's path at the checked steps, made once for all
    constraints = layer_constraints(mechanism, groups, shapes, settings,
                                    outlines={part.body: part.outline for part in parts}, paths=paths)
    timings["collisions"] = time.perf_counter() - mark

    mark = time.perf_counter()
    notes = []
    existing = _existing_layers(mechanism) if keep_layers else None
    layering = None
    if existing is not None:
        found = [] if keep_layers == "always" else layering_problems(existing, constraints, pins=False)
        if not found and keep_layers != "always":
            _, failed = _slotted({part.body: part for part in parts}, pin_crossings(existing, constraints),
                                 paths, rows, {g.id for g in groups if g.motor}, settings)
            found = [f"{body} in layer {existing[body]} passes over {pin}" for pin, body, _ in failed]
        if not found:
            count = len(set(existing.values()))
            search_nodes = list(constraints.bodies)
            neighbours = {b: set() for b in search_nodes}
            for a, b in constraints.conflicts:
                neighbours[a].add(b)
                neighbours[b].add(a)
            span = sum(max(existing[b] for b in seats) - min(existing[b] for b in seats)
                       for seats in constraints.seats.values())
            layering = Layering(dict(existing), count, largest_clique(search_nodes, neighbours), span, 0,
                                time.perf_counter() - mark)
        else:
            notes.append(Problem("layers", f"laid out in new layers: the file's layers do not suit these pins and "
                                           f"plates ({found[0]})", severity="note"))
    # what neither the layers nor a slot can avoid, the check reports
    known: dict = {}  # the slots tried, and their cuts (handed on to the check)
    layering, slotted, failed = _layers_and_slots(constraints, layering, {part.body: part for part in parts}, paths,
                                                  rows, {group.id for group in groups if group.motor}, settings, seed,
                                                  known)
    layers = layering.layers
    layering = replace(layering, problems=tuple(f"{body} in layer {layers[body]} passes over {pin}"
                                                for pin, body, _ in failed), seconds=time.perf_counter() - mark)
    parts = tuple(slotted[part.body] for part in parts)
    for part in parts:
        for slot in part.slots:
            notes.append(Problem(f"part {part.body}", f"slot for {slot.pin} cut through it ({slot.pin} crosses "
                                                      f"its layer; it travels {slot.length:.1f} mm along the slot)",
                                 severity="note", parts=(part.body,), pin=slot.pin))
    timings["layers"] = time.perf_counter() - mark

    pins = plan_pins(mechanism, groups, layers, settings, passes=constraints.passes, paths=paths)
    by_id = {pin.id: pin for pin in pins}
    parts = tuple(_with_hole_kinds(part, by_id, settings) for part in parts)
    position = {body.id: index for index, body in enumerate(mechanism.bodies)}
    parts = tuple(sorted(parts, key=lambda p: (layers[p.body], position[p.body])))
    spacers = _spacer_parts(pins, settings) if settings.cut_spacers else ()

    by_body = {part.body: part for part in parts}
    bodies = []
    for body in mechanism.bodies:
        outline = body.outline if body.role == "component" else by_body[body.id].outline
        bodies.append(replace(body, outline=np.asarray(outline, dtype=float), layer=int(layers[body.id])))
    layered = replace(mechanism, bodies=tuple(bodies), hardware=settings.hardware)  # laid out for these pins
    timings["total"] = time.perf_counter() - started
    return FabricationPlan(layered, settings, parts, spacers, pins, layering, constraints,
                           tuple(problems) + tuple(notes), motion, timings, known.get("by_path", {}))


def fabricate(mechanism: Mechanism, settings: FabricationSettings | None = None, **options) -> Mechanism:
    """The mechanism with a layer for every body and the physical outline of every added body.

    See :func:`plan_fabrication` for the options.
    """
    return plan_fabrication(mechanism, settings, **options).mechanism

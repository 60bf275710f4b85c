"""Layers: which plane every part sits in, so that nothing collides during the motion (§6).

The paper offsets the bars of every connection by a fixed amount; here the
layers come from the motion itself. Two parts *conflict* when they come
closer than ``motion_clearance`` at any checked step; meshing gears must share
a layer; and a pin passes through every layer between its back and front
parts, so a part that ever passes over the pin must not sit in one of those.
The layers are found by a greedy colouring that may also open a new layer
between two others (which keeps every earlier decision valid), run in several
fixed orders (never a time budget: the same mechanism always gets the same
layers); the fewest layers win, then the shortest pins. The ground is layer 0, at the back, where the motor is mounted.

A pin's obstacles are the parts that the fabrication check would find over it
(:func:`pins_inside`, on the parts as cut); a crossing that no clearance slot
can clear weighs more (``Constraints.weights``), so that the plan's later
searches (:mod:`chacra.fabrication.plan`) leave only crossings a slot clears
(:mod:`chacra.fabrication.slots`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from itertools import accumulate, chain, islice
from operator import add
from functools import cached_property

import numpy as np
import shapely

from chacra.fabrication.collisions import MotionShapes, _polygons, outline_supports, surely_farther
from chacra.fabrication.errors import FabricationError
from chacra.fabrication.pins import PinGroup, layers_crossed
from chacra.fabrication.settings import FabricationSettings
from chacra.model import Mechanism

__all__ = ["Constraints", "Layering", "layer_constraints", "pins_inside", "local_path",
           "assign_layers", "layering_problems", "pin_crossings", "largest_clique",
           "meshing_groups"]

_ORDERS = 24  # greedy orders tried at most: a count, not a time, so that the result is reproducible
_LARGE = 60  # bodies: above this each greedy order is costly (its checks grow with the square), so ...
_LARGE_ORDERS = 4  # ... only this many are tried
_REPAIR_MOVES = 50  # moves that unblock pins after a greedy run, at most this and two per part
_REPAIRED = 6  # the best greedy runs that are repaired
_REPAIR_PLACES = 20000  # places a repair tries at most (see _Search.repair) ...
# ... and those of a large mechanism's one repair: enough to run it until no move unblocks a pin. The parts with no
# better place are not scored again, so its places cost next to nothing, and one stopped early leaves crossings
# whose clearance slots (cut in every later round) cost far more than finishing it
_LARGE_REPAIR_PLACES = 5_000_000
_EPSILON = 1e-6  # mm: as the fabrication check's
_PAIRS_AT_ONCE = 2048  # (pin, body) pairs whose steps pins_inside tests at once: memory bounded
_MANY_LAYERS = 24  # layers: above this a part's place is found among the least blocked first (quicker there)


@dataclass(frozen=True, eq=False)
class Constraints:
    """What the layers must respect.

    Attributes
    ----------
    bodies : tuple of str
    ground : str
    conflicts : dict of (str, str) to int
        Pairs that may not share a layer, with the first step where they come too close.
    same : tuple of tuple of str
        Bodies that must share a layer (meshing gears).
    seats : dict of str to tuple of str
        For every pin, the bodies it goes through.
    obstacles : dict of str to set of str
        For every pin, the other bodies that pass over it (the bare pin) at some step.
    reach : int
        How many layers beyond its front and back parts a pin's ends reach into.
    passes : dict of str to set of str
        For every pin, the other bodies that come within a spacer ring's reach
        of it at some step: no ring goes where one of those sits (see :func:`chacra.fabrication.pins.plan_pins`).
    weights : dict of (str, str) to int
        How much a (pin, obstacle) pair weighs when the obstacle sits in the pin's span (1 when not
        given): a pair that no clearance slot can clear weighs more, so the search avoids it first.
    """

    bodies: tuple[str, ...]
    ground: str
    conflicts: dict[tuple[str, str], int]
    same: tuple[tuple[str, ...], ...]
    seats: dict[str, tuple[str, ...]]
    obstacles: dict[str, set[str]]
    reach: int = 0
    passes: dict[str, set[str]] = field(default_factory=dict)
    weights: dict[tuple[str, str], int] = field(default_factory=dict)


@dataclass(frozen=True)
class Layering:
    """Every body's layer and how the search went.

    Attributes
    ----------
    layers : dict of str to int
        0 is the back (the ground's layer).
    count : int
        Number of layers used.
    lower_bound : int
        No assignment can use fewer layers: the largest group of parts that all conflict with each other.
    pin_span : int
        Sum over the pins of the layers between their back and front parts.
    orders : int
        Greedy orders tried.
    seconds : float
        Time the search took.
    problems : tuple of str
        What the layers could not avoid (a part that passes over a pin it
        cannot clear); empty for sound layers.
    """

    layers: dict[str, int]
    count: int
    lower_bound: int
    pin_span: int
    orders: int = 1
    seconds: float = 0.0
    problems: tuple[str, ...] = field(default=())


def meshing_groups(mechanism: Mechanism) -> tuple[tuple[str, ...], ...]:
    """Bodies joined by meshing gear pairs, which must sit in one layer (groups of two or more)."""
    parent = {body.id: body.id for body in mechanism.bodies}

    def find(body):
        while parent[body] != body:
            parent[body] = parent[parent[body]]
            body = parent[body]
        return body

    for pair in mechanism.gears:
        first, second = mechanism.joint(pair.joint_a).body_b, mechanism.joint(pair.joint_b).body_b
        parent[find(first)] = find(second)
    groups: dict[str, list[str]] = {}
    for body in mechanism.bodies:
        groups.setdefault(find(body.id), []).append(body.id)
    return tuple(tuple(group) for group in groups.values() if len(group) > 1)


def pin_paths(mechanism: Mechanism, groups: tuple[PinGroup, ...], rows: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """World position of every pin at every row, shape (S, 2), keyed by pin id.

    Its first seat's point swept as :func:`chacra.fabrication.collisions.sweep` sweeps it (the same sums),
    all pins at once.
    """
    if not groups:
        return {}
    centre = np.array([np.asarray(group.seats[0].point, dtype=float).reshape(2) for group in groups])  # (P, 2)
    pose = np.stack([np.asarray(rows[group.seats[0].body], dtype=float) for group in groups])  # (P, S, 3)
    angle = np.radians(pose[..., 0])
    cos, sin = np.cos(angle), np.sin(angle)
    x, y = centre[:, 0:1], centre[:, 1:2]
    swept = np.stack([cos * x - sin * y + pose[..., 1], sin * x + cos * y + pose[..., 2]], axis=-1)  # (P, S, 2)
    return {group.id: swept[index] for index, group in enumerate(groups)}


def local_path(path: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """World points (S, 2) seen in the frame of a body at pose rows (S, 3): shape (S, 2)."""
    angle = np.radians(rows[:, 0])
    cos, sin = np.cos(angle), np.sin(angle)
    dx, dy = path[:, 0] - rows[:, 1], path[:, 1] - rows[:, 2]
    return np.column_stack([cos * dx + sin * dy, -sin * dx + cos * dy])


def pins_inside(outlines: dict[str, np.ndarray], rows: dict[str, np.ndarray], paths: dict[str, np.ndarray],
                candidates: dict[str, set[str]], radii: dict[str, float]) -> dict[str, set[str]]:
    """Of the candidate bodies of every pin, those whose outline comes within the pin's radius of it at a step.

    The exact test of the fabrication check (:func:`chacra.fabrication.check.motion_problems`) on
    the parts as cut, at the checked steps.

    Parameters
    ----------
    outlines : dict of str to ndarray of shape (n, 2)
        Every body's outline in its frame.
    rows : dict of str to ndarray of shape (S, 3)
    paths : dict of str to ndarray of shape (S, 2)
        Every pin's world position at the steps.
    candidates : dict of str to set of str
    radii : dict of str to float
        For every pin, the distance below which a part is over it (its radius and the clearance).
    """
    found: dict[str, set[str]] = {pin: set() for pin in candidates}
    pairs = [(pin, body) for pin, bodies in candidates.items() for body in sorted(bodies)]
    if not pairs:
        return found
    bodies = sorted({body for _, body in pairs})
    pins = list(candidates)
    polygons = _polygons([np.asarray(outlines[body], dtype=float) for body in bodies])  # made at once, the same
    shapely.prepare(polygons)  # many points are tested against each outline
    bounds = shapely.bounds(polygons)  # (B, 4)
    supports = outline_supports([np.asarray(outlines[body], dtype=float) for body in bodies])
    # every body's pose and every pin's path at all steps; the turns per body, as local_path makes them
    angles = [np.radians(np.asarray(rows[body], dtype=float)[:, 0]) for body in bodies]
    cos, sin = np.stack([np.cos(angle) for angle in angles]), np.stack([np.sin(angle) for angle in angles])
    origins = np.stack([np.asarray(rows[body], dtype=float)[:, 1:3] for body in bodies])  # (B, S, 2)
    tracks = np.stack([np.asarray(paths[pin], dtype=float) for pin in pins])  # (G, S, 2)
    # x and y apart, each contiguous: one index array into two dimensions takes numpy's quick way
    track_x, track_y = np.ascontiguousarray(tracks[..., 0]), np.ascontiguousarray(tracks[..., 1])
    origin_x, origin_y = np.ascontiguousarray(origins[..., 0]), np.ascontiguousarray(origins[..., 1])
    pin_index, body_index = {pin: g for g, pin in enumerate(pins)}, {body: b for b, body in enumerate(bodies)}
    g = np.array([pin_index[pin] for pin, _ in pairs])
    b = np.array([body_index[body] for _, body in pairs])
    limit = np.array([radii[pin] for pin in pins])[g] - _EPSILON  # (P,)
    hit = np.zeros(len(pairs), dtype=bool)
    for begin in range(0, len(pairs), _PAIRS_AT_ONCE):
        part = slice(begin, begin + _PAIRS_AT_ONCE)
        gi, bi = g[part], b[part]
        dx, dy = track_x[gi] - origin_x[bi], track_y[gi] - origin_y[bi]  # (P, S)
        x, y = cos[bi] * dx + sin[bi] * dy, -sin[bi] * dx + cos[bi] * dy
        # a point within the limit of an outline is within it of the outline's box: the others need no test
        box = bounds[bi]
        out_x = np.maximum(np.maximum(box[:, 0:1] - x, x - box[:, 2:3]), 0.0)
        out_y = np.maximum(np.maximum(box[:, 1:2] - y, y - box[:, 3:4]), 0.0)
        gap = np.hypot(out_x, out_y)
        near = gap <= limit[part, None] + 1e-9
        # first the point nearest the box of each pair (most pairs that meet are settled there), then the rest
        rows_near = np.flatnonzero(near.any(axis=1))
        first = np.argmin(np.where(near[rows_near], gap[rows_near], np.inf), axis=1)
        met = shapely.dwithin(polygons[bi[rows_near]], shapely.points(x[rows_near, first], y[rows_near, first]),
                              limit[part][rows_near])
        settled = np.zeros(len(bi), dtype=bool)
        settled[rows_near[met]] = True
        near[settled] = False
        near[rows_near, first] = False
        pair, step = np.nonzero(near)
        if len(pair):
            # the points surely beyond the limit of the outline's half-planes need no exact test
            px, py = x[pair, step], y[pair, step]
            open_ = np.flatnonzero(~surely_farther(px, py, supports[bi[pair]], limit[part][pair]))
            pair = pair[open_]
            met = shapely.dwithin(polygons[bi[pair]], shapely.points(px[open_], py[open_]), limit[part][pair])
            settled[pair[met]] = True
        hit[part] = settled
    for (pin, body), inside in zip(pairs, hit.tolist()):
        if inside:
            found[pin].add(body)
    return found


def layer_constraints(mechanism: Mechanism, groups: tuple[PinGroup, ...], shapes: MotionShapes,
                      settings: FabricationSettings, outlines: dict[str, np.ndarray] | None = None,
                      paths: dict[str, np.ndarray] | None = None) -> Constraints:
    """The conflicts, shared layers and pin obstacles of a mechanism over its checked motion.

    With the parts' ``outlines`` (body frame, shape (n, 2) each), a pin's obstacles are the parts that
    the fabrication check would find over it; without, every part whose grown outline comes near it.
    ``paths`` are :func:`pin_paths` at ``shapes.rows`` when already made.
    """
    same = meshing_groups(mechanism)
    together = {body: group for group in same for body in group}
    conflicts = {pair: step for pair, step in shapes.close_pairs().items()
                 if not (pair[0] in together and pair[1] in together.get(pair[0], ()))}
    paths = pin_paths(mechanism, groups, shapes.rows) if paths is None else paths
    seats = {group.id: group.bodies for group in groups}
    # the bare pin (the motor's shaft is no thicker than a pin at the defaults) blocks a layer; a ring only
    # where no part of its layer passes, so the parts near a ring's reach are kept apart for the pins' plan
    shank = max(settings.pin, settings.motor_shaft) / 2 + settings.motion_clearance / 2
    ring = max(settings.spacer_diameter, settings.pin) / 2 + settings.motion_clearance / 2
    # what comes within the smaller distance of a pin is among what comes within the larger: looked for there only
    far, close = shapes.near_paths_twice(paths, max(shank, ring), min(shank, ring))
    near, around = (close, far) if shank <= ring else (far, close)
    obstacles = {pin: bodies - set(seats[pin]) for pin, bodies in near.items()}
    if outlines is not None:
        radii = {group.id: (settings.motor_shaft if group.motor else settings.pin) / 2 + settings.motion_clearance
                 for group in groups}
        obstacles = pins_inside(outlines, shapes.rows, paths, obstacles, radii)
    passes = {pin: bodies - set(seats[pin]) for pin, bodies in around.items()}
    crossed = layers_crossed(0, 0, settings)
    return Constraints(tuple(body.id for body in mechanism.bodies), mechanism.ground, conflicts, same, seats,
                       obstacles, reach=-crossed.start, passes=passes)


def _span_floor(context: list[tuple]) -> tuple[int, list[tuple[int, int]]]:
    """The least pin span a node's pins can have wherever it goes, and the ranges of its pins' placed seats.

    ``context`` is :meth:`_Search._context`'s. Placed at layer ``v`` (in a layer or a new one), the node's
    pins span at least the first value plus ``v``'s distance to every range.
    """
    base, ranges = 0, []
    for low, high, _, own_seat, _, _ in context:
        if low is None:
            continue
        base += high - low
        if own_seat:
            ranges.append((low, high))
    return base, ranges


def _spans(ranges: list[tuple[int, int]], count: int) -> tuple[list[int], list[int]]:
    """How much a node lengthens the pins of its placed seats' ``ranges`` (``(low, high)``, values 0 .. count - 1)
    at every place: in layer ``v`` (``v`` = 0 .. count), ``sum(max(low - v, 0) + max(v - high, 0))``, and in a
    new layer before ``v`` (``v`` = 1 .. count; 0 there), ``sum(max(low - v + 1, v - high, 1))``.

    Both are piecewise linear in ``v``: their slopes change by one at every range's ends, so running sums
    give every place at once (the same integers as summing the ranges place by place).
    """
    size = len(ranges)
    steps_in, steps_before = [0] * (count + 2), [0] * (count + 2)
    steps_in[0], steps_before[1] = -size, -size
    start_in = start_before = 0
    for low, high in ranges:
        start_in += low  # in layer 0: below every range
        start_before += low if low > 1 else 1
        steps_in[low] += 1  # from v = low the range stops shortening as v grows ...
        steps_in[high] += 1  # ... and from v = high it lengthens
        steps_before[low if low > 1 else 1] += 1
        steps_before[high + 1] += 1
    in_layer = list(accumulate(accumulate(steps_in[:count]), initial=start_in))  # v = 0 .. count
    before = [0] + list(accumulate(accumulate(steps_before[1:count]), initial=start_before))  # v = 0 .. count
    return in_layer, before


class _Search:
    """Greedy placement of super-nodes (bodies that share a layer) into ordered layers."""

    def __init__(self, constraints: Constraints) -> None:
        self.constraints = constraints
        node_of = {body: body for body in constraints.bodies}
        for group in constraints.same:
            for body in group:
                node_of[body] = group[0]
        self.node_of = node_of
        self.members: dict[str, list[str]] = {}
        for body in constraints.bodies:
            self.members.setdefault(node_of[body], []).append(body)
        self.nodes = list(self.members)
        self.neighbours: dict[str, set[str]] = {node: set() for node in self.nodes}
        for (a, b) in constraints.conflicts:
            na, nb = node_of[a], node_of[b]
            if na == nb:
                raise FabricationError(f"parts {a} and {b}", "must share a layer (their gears mesh) but collide")
            self.neighbours[na].add(nb)
            self.neighbours[nb].add(na)
        self.pin_seats = {pin: sorted({node_of[b] for b in bodies}) for pin, bodies in constraints.seats.items()}
        self.pin_obstacles = {pin: sorted({node_of[b] for b in constraints.obstacles.get(pin, ())}
                                          - set(self.pin_seats[pin])) for pin in self.pin_seats}
        self.weight: dict[tuple[str, str], int] = {}
        for (pin, body), weight in constraints.weights.items():
            key = (pin, node_of[body])
            self.weight[key] = max(self.weight.get(key, 1), weight)
        self.pins_of: dict[str, set[str]] = {node: set() for node in self.nodes}
        for pin in self.pin_seats:
            for node in self.pin_seats[pin] + self.pin_obstacles[pin]:
                self.pins_of[node].add(pin)
        self.ground = node_of[constraints.ground]
        self._around_cache: dict[str, list] = {}

    # -- one greedy run --------------------------------------------------------------------------------------------

    def _around(self, node: str) -> list[tuple[list[str], bool, list[tuple[str, int]], int | None]]:
        """Per pin of ``node``: its other seats, whether ``node`` is a seat, its other obstacles with their
        weights, and the weight of ``node`` as an obstacle (None if not one); worked out once per node."""
        found = self._around_cache.get(node)
        if found is None:
            found = []
            for pin in self.pins_of[node]:
                seats = self.pin_seats[pin]
                obstacles = self.pin_obstacles[pin]
                found.append(([seat for seat in seats if seat != node], node in seats,
                              [(obstacle, self.weight.get((pin, obstacle), 1)) for obstacle in obstacles
                               if obstacle != node],
                              self.weight.get((pin, node), 1) if node in obstacles else None))
            self._around_cache[node] = found
        return found

    def _context(self, position: dict, node: str) -> list[tuple]:
        """The placed neighbours of ``node`` along its pins, read once for all the places ``node`` is tried at.

        One entry per pin of ``node``: the lowest and highest value of its other placed seats (None when
        none is placed), their values, whether ``node`` is a seat, the (value, weight) of its other placed
        obstacles outside those values (a part in a layer of the pin's own never blocks it), and the weight
        of ``node`` as an obstacle (None if not one).
        """
        context = []
        get = position.get  # looked up once (this runs for every node placed or moved)
        around = self._around_cache.get(node)
        if around is None:
            around = self._around(node)
        for others, own_seat, obstacles_of, own_weight in around:
            seats = set()
            for seat in others:
                value = get(seat)
                if value is not None:
                    seats.add(value)
            if seats:
                low, high = min(seats), max(seats)
            elif own_seat:
                low = high = None
            else:
                continue  # a pin none of whose parts is placed yet, that the node only passes over: it counts nowhere
            obstacles = []
            for obstacle, weight in obstacles_of:
                value = get(obstacle)
                if value is not None and value not in seats:
                    obstacles.append((value, weight))
            context.append((low, high, seats, own_seat, obstacles, own_weight))
        return context

    def _split(self, context: list[tuple]) -> tuple[int, int, list[tuple], list[tuple]]:
        """:meth:`_context` split into what is the same wherever in an existing layer the node goes, and the rest.

        Returns the pins blocked and the span of the pins the node only passes over (their ends stay put),
        those pins' ``(low, high, seats, weight)`` (``low`` and ``high`` with the reach: the node blocks
        such a pin in a layer between them but its seats'), and the ``(low, high, obstacles)`` of the pins
        the node sits on (``low`` None when no other seat is placed). See :meth:`_evaluate_in`.
        """
        reach = self.constraints.reach
        blocked = span = 0
        passed, seated = [], []
        for low, high, seats, own_seat, obstacles, own_weight in context:
            if own_seat:
                seated.append((low, high, obstacles))
                continue
            span += high - low
            low, high = low - reach, high + reach
            for value, weight in obstacles:
                if low <= value <= high:
                    blocked += weight
            if own_weight is not None:
                passed.append((low, high, seats, own_weight))
        return blocked, span, passed, seated

    def _evaluate_in(self, split: tuple, layer) -> tuple[int, int]:
        """:meth:`_evaluate` in an existing layer (or a place between two, in :meth:`repair`), from :meth:`_split`.

        The same sums: the pins the node only passes over add their fixed part once, and the node's own
        weight where it sits inside their span; the node's own pins are worked out for this layer.
        """
        reach = self.constraints.reach
        blocked, span, passed, seated = split
        for low, high, seats, weight in passed:
            if low <= layer <= high and layer not in seats:
                blocked += weight
        for low, high, obstacles in seated:
            if low is None:
                low = high = layer
            else:
                if layer < low:
                    low = layer
                if layer > high:
                    high = layer
            span += high - low
            low -= reach
            high += reach
            for value, weight in obstacles:
                if value != layer and low <= value <= high:  # in the node's layer, a seat of the pin: not blocked
                    blocked += weight
        return blocked, span

    def _evaluate(self, layer_of: dict[str, int], node: str, layer, insert: bool,
                  context: list | None = None) -> tuple[int, int]:
        """Pins blocked and pin span of ``node``'s pins, with ``node`` placed at ``layer`` (a new layer when ``insert``).

        A pin is blocked when a part other than its own sits in a layer it passes through.
        ``context`` is :meth:`_context` of ``layer_of`` and ``node`` (read here when not given). A new layer
        moves every value from ``layer`` up by one, which keeps their order and leaves none at ``layer``.
        """
        reach = self.constraints.reach
        if context is None:
            context = self._context(layer_of, node)
        blocked = span = 0
        for low, high, seats, own_seat, obstacles, own_weight in context:
            if low is None:
                if not own_seat:
                    continue
                low = high = layer
            else:
                if insert:
                    if low >= layer:
                        low += 1
                    if high >= layer:
                        high += 1
                if own_seat:
                    if layer < low:
                        low = layer
                    if layer > high:
                        high = layer
            span += high - low
            low -= reach
            high += reach
            for value, weight in obstacles:
                if insert and value >= layer:
                    value += 1
                elif own_seat and value == layer:
                    continue  # in the layer of the node, a seat of the pin
                if low <= value <= high:
                    blocked += weight
            if own_weight is not None and low <= layer <= high and (insert or layer not in seats):
                blocked += own_weight
        return blocked, span

    def _quick(self) -> bool:
        """Whether places are scored all at once (:meth:`_place_quick`, :meth:`_blocked_everywhere`): pins that
        reach no layer beyond their parts (the defaults); else one by one (:meth:`_evaluate`)."""
        return self.constraints.reach == 0

    def _place(self, context: list[tuple], classes: list[set[str]], neighbours: set[str], layer_of: dict[str, int],
               node: str, compact: bool) -> tuple[tuple, int, bool]:
        """The cheapest place of ``node``: its cost (as :meth:`run` orders them), layer, and whether a new one.

        Every place is scored by :meth:`_evaluate` (or :meth:`_evaluate_in`) but where its floor shows it cannot win.
        """
        best = None
        base, ranges = _span_floor(context)
        split = self._split(context)
        fixed = split[0]  # pins blocked wherever in an existing layer the node goes: a floor there
        top = len(classes)
        # compact: any existing layer beats every new one, so new ones are scored only when none is free
        for inserts in ((False,), (True,)) if compact else ((False, True),):
            for layer in range(1, len(classes) + 1):
                # no place costs less than its floor (no pin blocked, the span of the pins around it): one
                # whose floor is above the best cost so far cannot win (every cost differs: each names its place)
                span = base
                for low, high in ranges:
                    if layer < low:
                        span += low - layer
                    elif layer > high:
                        span += layer - high
                for insert in inserts:
                    if not insert and (layer == top or not classes[layer].isdisjoint(neighbours)):
                        continue
                    least = 0 if insert else fixed
                    if best is not None and ((insert, least, span, layer) if compact
                                             else (least, insert, span, layer)) > best[0]:
                        continue
                    if insert:
                        blocked, span_here = self._evaluate(layer_of, node, layer, True, context)
                    else:
                        blocked, span_here = self._evaluate_in(split, layer)
                    cost = (insert, blocked, span_here, layer) if compact else (blocked, insert, span_here, layer)
                    if best is None or cost < best[0]:
                        best = (cost, layer, insert)
            if best is not None:
                break
        return best

    def _place_quick(self, context: list[tuple], classes: list[set[str]], neighbours: set[str],
                     layer_of: dict[str, int], node: str, compact: bool) -> tuple[tuple, int, bool]:
        """:meth:`_place` for pins that reach no layer beyond their parts: the same place, all places scored at once.

        With no reach, a pin blocks what sits between its ends, so a new layer before layer ``v`` is the
        node at ``v - 1/2`` among the layers as they are: each obstacle blocks the node's places in a range of
        ``v``, added up over the layers with running sums (linear in the layers and the obstacles, not their
        product). The sums are :meth:`_evaluate`'s, case by case.
        """
        count = len(classes)  # layers 0 .. count - 1; places 1 .. count (``count`` only for a new layer)
        kept, new = [0] * (count + 2), [0] * (count + 2)  # blocked, as running-sum steps: in layer v, new before v
        kept_at = [0] * (count + 1)  # blocked in layer v alone (added to the running sums)
        base = 0  # span of the placed pins as they are
        inside = [0] * (count + 2)  # steps: pins that a new layer before v makes one longer
        ranges = []  # the node's pins with placed seats: its place may lengthen them
        for low, high, seats, own_seat, obstacles, own_weight in context:
            if low is None:
                continue  # the node is the pin's only placed part: it spans nothing and blocks nothing
            base += high - low
            if not own_seat:
                for value, weight in obstacles:  # the pin's ends stay put: blocked wherever the node goes
                    if low <= value <= high:
                        kept[1] += weight
                        new[1] += weight
                if high > low:
                    inside[low + 1] += 1  # low < v <= high
                    inside[high + 1] -= 1
                if own_weight is not None:  # the node blocks it inside its span, but in the layer of a seat
                    kept[max(low, 1)] += own_weight
                    kept[high + 1] -= own_weight
                    for value in seats:
                        if value >= 1:
                            kept_at[value] -= own_weight
                    if high > low:
                        new[low + 1] += own_weight
                        new[high + 1] -= own_weight
                continue
            ranges.append((low, high))
            for value, weight in obstacles:
                if low < value < high:  # between the seats: blocked but in its own layer
                    kept[1] += weight
                    new[1] += weight
                    if value >= 1:
                        kept_at[value] -= weight
                elif value < low:  # below the seats: blocked when the node goes below it
                    if value >= 2:
                        kept[1] += weight
                        kept[value] -= weight
                    if value >= 1:
                        new[1] += weight
                        new[value + 1] -= weight
                else:  # above the seats: blocked when the node goes above it
                    if value + 1 <= count:
                        kept[value + 1] += weight
                        new[value + 1] += weight
        kept, new, inside = list(accumulate(kept)), list(accumulate(new)), list(accumulate(inside))
        taken = {layer_of[other] for other in neighbours if other in layer_of}  # layers of the parts it meets
        if count > _MANY_LAYERS:
            return self._cheapest_of_many(count, kept, kept_at, new, inside, base, ranges, taken, compact)
        at = 1 if compact else 0  # where the pins blocked stand in a cost
        best = None
        for layer in range(1, count):  # the existing layers
            if layer in taken:
                continue
            blocked = kept[layer] + kept_at[layer]
            if best is not None and blocked > best[0][at]:
                continue  # blocks more than the best so far: cannot win
            span = base
            for low, high in ranges:
                if layer < low:
                    span += low - layer
                elif layer > high:
                    span += layer - high
            cost = (False, blocked, span, layer) if compact else (blocked, False, span, layer)
            if best is None or cost < best[0]:
                best = (cost, layer, False)
        if compact and best is not None:
            return best  # any existing layer beats every new one
        for layer in range(1, count + 1):  # a new layer before ``layer``
            blocked = new[layer]
            if best is not None and blocked > best[0][at]:
                continue
            span = base + inside[layer]
            for low, high in ranges:
                if layer <= low:
                    span += low - layer + 1
                elif layer > high:
                    span += layer - high
                else:
                    span += 1
            cost = (True, blocked, span, layer) if compact else (blocked, True, span, layer)
            if best is None or cost < best[0]:
                best = (cost, layer, True)
        return best

    @staticmethod
    def _cheapest_of_many(count: int, kept: list[int], kept_at: list[int], new: list[int], inside: list[int],
                          base: int, ranges: list[tuple[int, int]], taken: set[int], compact: bool) -> tuple:
        """:meth:`_place_quick`'s place among many layers, from its sums: the same place as scoring every place
        in turn. The least pins blocked first (in an existing layer rather than a new one at the same count;
        with ``compact`` any existing layer first), then the shortest pins, then the lowest place: the span is
        worked out only where the count is least (with many layers, most places are passed over so)."""
        free = [layer for layer in range(1, count) if layer not in taken]  # the existing layers it may go to
        least = min([kept[layer] + kept_at[layer] for layer in free]) if free else None
        fewest = None if compact and free else min(new[1:count + 1])  # a new layer before 1 .. count
        in_layer, before = _spans(ranges, count)
        if free and (compact or least <= fewest):
            span, layer = min((in_layer[layer], layer) for layer in free if kept[layer] + kept_at[layer] == least)
            span += base
            return ((False, least, span, layer) if compact else (least, False, span, layer)), layer, False
        span, layer = min((inside[layer] + before[layer], layer) for layer in range(1, count + 1)
                          if new[layer] == fewest)
        span += base
        return ((True, fewest, span, layer) if compact else (fewest, True, span, layer)), layer, True

    def run(self, order: list[str], compact: bool = False, start: tuple | None = None,
            keep: dict[int, tuple] | None = None) -> tuple[dict[str, int], int, int, int]:
        """Place the nodes in ``order``; returns layers by node, layer count, pin span and pins blocked.

        A node goes where it blocks the fewest pins, then into an existing
        layer rather than a new one, then where the pins stay shortest; with
        ``compact``, into an existing layer first (fewer layers, and a search
        that stays fast on large mechanisms, whose blocked pins the repair then moves).

        ``start`` is a state ``keep`` took (``(k, layer_of, classes, blocked)`` after the first ``k`` nodes of an
        order that begins as this one does): placing goes on from there, as it would have gone (a node's place
        depends on nothing but the nodes placed before it). ``keep``, keyed by such ``k``, gets the state after
        the first ``k`` nodes of this order.
        """
        layer_of = {self.ground: 0}
        classes: list[set[str]] = [{self.ground}]
        blocked_total = 0
        begin = 0
        if start is not None:
            begin, layer_of, classes, blocked_total = start
            layer_of, classes = dict(layer_of), [set(members) for members in classes]
        # with pins that reach no layer beyond their parts (the defaults), every place is scored at once
        place = self._place_quick if self._quick() else self._place
        for index in range(begin, len(order)):
            if keep is not None and index in keep:
                keep[index] = (index, dict(layer_of), [set(members) for members in classes], blocked_total)
            node = order[index]
            if node == self.ground:
                continue
            best = place(self._context(layer_of, node), classes, self.neighbours[node], layer_of, node, compact)
            cost, layer, insert = best
            blocked_total += cost[0]
            if insert:
                for other in layer_of:
                    if layer_of[other] >= layer:
                        layer_of[other] += 1
                classes.insert(layer, set())
            classes[layer].add(node)
            layer_of[node] = layer
        span = 0
        for pin, seats in self.pin_seats.items():
            values = [layer_of[s] for s in seats]
            span += max(values) - min(values)
        return layer_of, len(classes), span, blocked_total

    # -- repair ----------------------------------------------------------------------------------------------------

    def _pin_violations(self, pin: str, position: dict[str, float]) -> list[tuple[str, str]]:
        """The (pin, obstacle) pairs of one pin: obstacles inside the layers it crosses, not in one of its own."""
        obstacles = self.pin_obstacles[pin]
        if not obstacles:
            return []
        seats = [position[s] for s in self.pin_seats[pin]]
        low, high = min(seats) - self.constraints.reach, max(seats) + self.constraints.reach
        taken = set(seats)
        return [(pin, o) for o in obstacles if low <= position[o] <= high and position[o] not in taken]

    def _violations(self, position: dict[str, float]) -> list[tuple[str, str]]:
        found = []
        for pin in self.pin_obstacles:
            found += self._pin_violations(pin, position)
        return found

    def _weight(self, violations: list[tuple[str, str]]) -> int:
        return sum(self.weight.get(pair, 1) for pair in violations)

    @staticmethod
    def _blocked_everywhere(context: list[tuple], rank: dict[float, int]) -> list[int]:
        """:meth:`_evaluate_in`'s pins blocked at every place :meth:`repair` tries, for pins with no reach.

        ``rank`` gives each level (every placed value) its index ``k``; the places are level ``k`` at
        ``2 k`` and the place just above it (between it and the next, or above the top) at ``2 k + 1``.
        Each obstacle blocks a range of places: added up with running sums.
        """
        size = 2 * len(rank)
        steps, alone, always = [0] * (size + 1), [0] * size, 0  # running-sum steps, single places, everywhere
        for low, high, seats, own_seat, obstacles, own_weight in context:
            if low is None:
                continue  # the node is the pin's only placed part: it blocks nothing
            if not own_seat:  # the pin's ends stay put
                for value, weight in obstacles:
                    if low <= value <= high:
                        always += weight
                if own_weight is not None:  # the node blocks it inside its span, but in the layer of a seat
                    steps[2 * rank[low]] += own_weight
                    steps[2 * rank[high] + 1] -= own_weight
                    for value in seats:
                        alone[2 * rank[value]] -= own_weight
                continue
            for value, weight in obstacles:
                place = 2 * rank[value]
                if low < value < high:  # between the seats: blocked but in its own layer
                    always += weight
                    alone[place] -= weight
                elif value < low:  # below the seats: blocked when the node goes below it
                    steps[0] += weight
                    steps[place] -= weight
                else:  # above the seats: blocked when the node goes above it
                    steps[place + 1] += weight
        # the running sums from ``always`` on, each with its place's own part (the same sums, made in C)
        return list(map(add, accumulate(steps[:size], initial=always), chain((0,), alone)))[1:]

    def repair(self, layer_of: dict[str, int], moves: int, budget: int = _REPAIR_PLACES) -> dict[str, int]:
        """Move parts (to another layer, or a new one between two) until no pin crosses a part that passes over it.

        Each move takes a part of a blocked pin (the obstacle, or the pin's back or
        front part, which moves the pin's end to the other side) to the place
        that leaves the fewest blocked pins, then the fewest layers; moves that
        leave as many blocked pins are not taken, so the repair always ends.
        ``budget`` bounds the places tried in all (a count, not a time: the same
        input gives the same layers).
        """
        position = {node: float(layer) for node, layer in layer_of.items()}
        occupants: dict[float, set[str]] = {}
        for node, value in position.items():
            occupants.setdefault(value, set()).add(node)
        ground = position[self.ground]
        tried_places = 0
        quick = self._quick()
        # the violations by pin, in the pins' order; a move changes only those of the moved node's pins
        by_pin = {pin: self._pin_violations(pin, position) for pin in self.pin_obstacles}
        # the pins with violations and their weights, kept as moves change them (the same list and sum as
        # going through every pin at every move)
        rank_of_pin = self._pin_ranks
        weight_of = {pin: self._weight(found) for pin, found in by_pin.items() if found}
        # nodes found where no place they may go to blocks fewer pins: they stay so until they move or a part
        # they share a pin with or meet moves (which places block how much depends only on where they lie among
        # those parts' values, and every such lie stays free however the other parts move), so they are not
        # scored again until then
        quiet: set[str] = set()
        for _ in range(moves):
            if tried_places >= budget:
                break
            if not weight_of:
                break
            violations = [pair for pin in sorted(weight_of, key=rank_of_pin.__getitem__) for pair in by_pin[pin]]
            total = sum(weight_of.values())
            levels = sorted(occupants)
            slots = [(a + b) / 2 for a, b in zip(levels, levels[1:])] + [levels[-1] + 1.0]
            # with no reach, every place is scored at once: a level's rank, each place's index among all places
            rank = {value: index for index, value in enumerate(levels)}
            places = {value: 2 * index for index, value in enumerate(levels)}
            places.update({value: 2 * index + 1 for index, value in enumerate(slots)})
            # the places a node is tried at: all but its own (never below the ground, which stays at the back)
            counted = len(levels) + len(slots) - 1 - sum(1 for value in levels + slots if value < ground)
            best = None
            tried = set()
            for pin, obstacle in violations:
                seats = self.pin_seats[pin]  # its back and front parts: the first lowest and the last highest
                back, front = min(seats, key=position.__getitem__), max(reversed(seats), key=position.__getitem__)
                for node in (obstacle, back, front):
                    if node == self.ground or node in tried:
                        continue
                    tried.add(node)
                    if node in quiet:
                        tried_places += counted
                        continue
                    here = position[node]
                    context = self._context(position, node)
                    if quick:
                        everywhere = self._blocked_everywhere(context, rank)
                    else:
                        split = self._split(context)
                    before = everywhere[places[here]] if quick else self._evaluate_in(split, here)[0]
                    met = {position[other] for other in self.neighbours[node]}  # the values of the parts it meets
                    if quick and min(everywhere[1::2]) >= before and min(
                            (everywhere[places[value]] for value in levels
                             if value != here and value >= ground and value not in met), default=before) >= before:
                        # no place it may go to (a new layer anywhere, or a layer free of the parts it meets) blocks
                        # fewer pins: none of its moves unblocks one, and only such a move is ever taken; its places
                        # count as tried all the same
                        tried_places += counted
                        quiet.add(node)
                        continue
                    alone = len(occupants[here]) == 1
                    for value in levels + slots:
                        if value == here or value < ground:
                            continue
                        tried_places += 1
                        existing = value in occupants
                        if existing and value in met:
                            continue
                        after = everywhere[places[value]] if quick else self._evaluate_in(split, value)[0]
                        count = len(levels) + (0 if existing else 1) - (1 if alone else 0)
                        cost = (total - before + after, count, abs(value - here))
                        if best is None or cost < best[0]:
                            best = (cost, node, value)
                if best is not None and best[0][0] < total:
                    break  # a move that unblocks a pin: take it
                if tried_places >= budget:
                    break
            if best is None or best[0][0] >= total:
                break
            _, node, value = best
            occupants[position[node]].discard(node)
            if not occupants[position[node]]:
                del occupants[position[node]]
            position[node] = value
            occupants.setdefault(value, set()).add(node)
            for pin in self.pins_of[node]:
                found = by_pin[pin] = self._pin_violations(pin, position)
                if found:
                    weight_of[pin] = self._weight(found)
                else:
                    weight_of.pop(pin, None)
            quiet -= self._related[node]
        levels = {value: index for index, value in enumerate(sorted(occupants))}
        return {node: levels[value] for node, value in position.items()}

    @cached_property
    def _pin_ranks(self) -> dict[str, int]:
        """Every pin's place in the pins' order (that of :attr:`pin_obstacles`)."""
        return {pin: rank for rank, pin in enumerate(self.pin_obstacles)}

    @cached_property
    def _related(self) -> dict[str, set[str]]:
        """Every node with the nodes it shares a pin with (as a seat or an obstacle) or meets, itself among them."""
        related = {node: {node} | self.neighbours[node] for node in self.nodes}
        for pin, seats in self.pin_seats.items():
            members = set(seats) | set(self.pin_obstacles[pin])
            for node in members:
                related[node] |= members
        return related

    @cached_property
    def _blocking(self) -> list[tuple[list[str], list[tuple[str, int]]]]:
        """Every pin with obstacles: its seats and its obstacles with their weights (made once)."""
        return [(self.pin_seats[pin], [(obstacle, self.weight.get((pin, obstacle), 1)) for obstacle in obstacles])
                for pin, obstacles in self.pin_obstacles.items() if obstacles]

    def blocked(self, layer_of: dict[str, int]) -> int:
        """Pins blocked (weighed) of layers by node: the first figure of :meth:`score`.

        The weights of :meth:`_violations`' pairs, summed without listing them.
        """
        reach, total = self.constraints.reach, 0
        for seats, obstacles in self._blocking:
            values = [layer_of[seat] for seat in seats]
            low, high = min(values) - reach, max(values) + reach
            for obstacle, weight in obstacles:
                value = layer_of[obstacle]
                if low <= value <= high and value not in values:
                    total += weight
        return total

    def score(self, layer_of: dict[str, int]) -> tuple[int, int, int]:
        """Pins blocked, layers and pin span of layers by node."""
        blocked = self.blocked(layer_of)
        span = sum(max(layer_of[s] for s in seats) - min(layer_of[s] for s in seats)
                   for seats in self.pin_seats.values())
        return blocked, len(set(layer_of.values())), span

    # -- orders ----------------------------------------------------------------------------------------------------

    def orders(self, rng: np.random.Generator):
        """Breadth first from the ground along the pins (short pins), then by most conflicts, then shuffled."""
        adjacency: dict[str, set[str]] = {node: set() for node in self.nodes}
        for seats in self.pin_seats.values():
            for a in seats:
                adjacency[a].update(s for s in seats if s != a)
        degree = {node: len(self.neighbours[node]) for node in self.nodes}

        def breadth_first(key):
            seen, order, frontier = {self.ground}, [self.ground], [self.ground]
            while frontier:
                following = []
                for node in frontier:
                    for other in sorted(adjacency[node] - seen, key=key):
                        seen.add(other)
                        order.append(other)
                        following.append(other)
                frontier = following
            order += sorted(set(self.nodes) - seen, key=key)
            return order

        yield breadth_first(lambda n: (-degree[n], n))
        yield [self.ground] + sorted(set(self.nodes) - {self.ground}, key=lambda n: (-degree[n], n))
        while True:
            noise = {node: rng.random() for node in self.nodes}
            yield breadth_first(lambda n: (-degree[n] + 3 * noise[n], n))
            yield [self.ground] + sorted(set(self.nodes) - {self.ground}, key=lambda n: -degree[n] - 4 * noise[n])


def largest_clique(nodes: list[str], neighbours: dict[str, set[str]]) -> int:
    """Size of the largest set of nodes that are all neighbours of each other (Bron-Kerbosch with pivots)."""
    best = 0

    def expand(clique: int, candidates: set[str], excluded: set[str]) -> None:
        nonlocal best
        if not candidates and not excluded:
            best = max(best, clique)
            return
        if clique + len(candidates) <= best:
            return
        pivot = max(candidates | excluded, key=lambda n: len(neighbours[n] & candidates))
        for node in list(candidates - neighbours[pivot]):
            expand(clique + 1, candidates & neighbours[node], excluded & neighbours[node])
            candidates = candidates - {node}
            excluded = excluded | {node}

    expand(0, set(nodes), set())
    return best


def _shared_beginnings(orders: list[list[str]]) -> list[tuple[int | None, int]]:
    """For every order, the earlier order it shares the longest beginning with and that beginning's length
    (the first such order; ``(None, 0)`` for none). An order met before shares all of it (its run is looked up)."""
    found: list[tuple[int | None, int]] = []
    for number, order in enumerate(orders):
        best: tuple[int | None, int] = (None, 0)
        for earlier in range(number):
            other, length = orders[earlier], 0
            limit = min(len(order), len(other))
            while length < limit and order[length] == other[length]:
                length += 1
            if length > best[1]:
                best = (earlier, length)
        found.append(best)
    return found


def assign_layers(constraints: Constraints, seed: int = 0, orders: int | None = None,
                  compact: bool | None = None) -> Layering:
    """The fewest layers (then the shortest pins) found that meet the constraints.

    Parameters
    ----------
    constraints : Constraints
    seed : int
        Seed of the shuffled orders: the same constraints and seed give the same layers.
    orders : int, optional
        How many greedy orders to try at most (fewer when one meets the lower bound);
        by default 24, or 4 for mechanisms of more than 60 bodies.
    compact : bool, optional
        Place every part into an existing layer where one is free of conflicts, and leave the blocked
        pins to the repair (fewer layers, fast); by default only for mechanisms of more than 60 bodies.
        Else a part opens a new layer wherever that blocks fewer pins.

    Returns
    -------
    Layering

    Raises
    ------
    FabricationError
        When meshing gears collide with each other.
    """
    started = time.perf_counter()
    if orders is None:
        orders = _ORDERS if len(constraints.bodies) <= _LARGE else _LARGE_ORDERS
    search = _Search(constraints)
    rng = np.random.default_rng(seed)
    lower = max(largest_clique(search.nodes, search.neighbours), 1)
    results, tried = [], 0
    large = len(constraints.bodies) > _LARGE
    compact = large if compact is None else compact
    # a greedy run and a repair depend on nothing but their order or layers: one met again (small mechanisms
    # draw the same shuffled order now and then) is looked up, not worked out again
    runs: dict[tuple[str, ...], tuple[dict[str, int], int, int, int]] = {}
    # the orders drawn up front (the same draws as one at a time): an order that begins as an earlier one
    # goes on from the state that one had there (the same places), found by their longest common beginning
    drawn = list(islice(search.orders(rng), orders))
    shared = _shared_beginnings(drawn) if not large else [(None, 0)] * len(drawn)
    states: list[dict[int, tuple]] = [{} for _ in drawn]
    for earlier, length in shared:
        if earlier is not None and length > 0:
            states[earlier].setdefault(length, None)
    for number, order in enumerate(drawn):
        key = tuple(order)
        if key not in runs:
            earlier, length = shared[number]
            start = states[earlier].get(length) if earlier is not None and length > 0 else None
            layer_of, count, span, _ = search.run(order, compact=compact, start=start,
                                                  keep=states[number] or None)
            # the pins blocked in the end (a later new layer can move a part)
            runs[key] = layer_of, count, span, search.blocked(layer_of)
        layer_of, count, span, blocked = runs[key]
        tried += 1
        results.append(((blocked, count, span), tried, layer_of))
        if tried >= orders or ((blocked, count) == (0, lower) and tried >= 4):
            break
    results.sort(key=lambda item: item[:2])
    best = results[0][0], results[0][2]
    repairs: dict[tuple, tuple[tuple[int, int, int], dict[str, int]]] = {}
    for score, _, layer_of in results[:_REPAIRED if len(constraints.bodies) <= _LARGE else 1]:
        if score[0] == 0:
            break
        key = tuple(sorted(layer_of.items()))
        if key not in repairs:
            repaired = search.repair(layer_of, _REPAIR_MOVES + 2 * len(search.nodes),
                                     _REPAIR_PLACES if len(constraints.bodies) <= _LARGE else _LARGE_REPAIR_PLACES)
            repairs[key] = search.score(repaired), repaired
        found, repaired = repairs[key]
        if found < best[0]:
            best = found, repaired
    (blocked, count, span), layer_of = best
    layers = {body: layer_of[search.node_of[body]] for body in constraints.bodies}
    return Layering(layers, count, lower, span, tried, time.perf_counter() - started,
                    tuple(layering_problems(layers, constraints)))


def layering_problems(layers: dict[str, int], constraints: Constraints, pins: bool = True) -> list[str]:
    """What is wrong with given layers: shared layers of conflicting parts, parts over a pin, split gears.

    With ``pins`` False, parts over a pin are left out (a clearance slot may clear them).

    Returns
    -------
    list of str
        Empty when the layers are sound.
    """
    found = []
    missing = [body for body in constraints.bodies if layers.get(body) is None]
    if missing:
        return [f"{', '.join(missing[:3])}{' ...' if len(missing) > 3 else ''} have no layer"]
    for (a, b), step in constraints.conflicts.items():
        if layers[a] == layers[b]:
            found.append(f"{a} and {b} share layer {layers[a]} and collide at step {step}")
    for group in constraints.same:
        if len({layers[body] for body in group}) > 1:
            found.append(f"meshing gears {', '.join(group)} are not in one layer")
    if pins:
        found += [f"{body} in layer {layers[body]} passes over {pin}" for pin, body in pin_crossings(layers, constraints)]
    return found


def pin_crossings(layers: dict[str, int], constraints: Constraints) -> list[tuple[str, str]]:
    """The (pin, body) pairs where a body sits in a layer that the pin crosses and passes over the pin."""
    found = []
    for pin, seats in constraints.seats.items():
        values = [layers[b] for b in seats]
        low, high = min(values) - constraints.reach, max(values) + constraints.reach
        for body in sorted(constraints.obstacles.get(pin, ())):
            if low <= layers[body] <= high and layers[body] not in values:
                found.append((pin, body))
    return found

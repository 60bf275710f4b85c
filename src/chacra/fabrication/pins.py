"""Pins: which parts share each pin, its length through the stack, and the spacers on it.

A physical pin goes through every part whose joint points meet at one place:
joints that share a body at the same point of that body are one pin (the
child's rocker turning on the same point where bar L drives the child, for
instance). The motor's joint is the motor's shaft.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chacra.fabrication.settings import FabricationSettings
from chacra.model import Mechanism

__all__ = ["Seat", "PinGroup", "Spacer", "StackEntry", "Pin", "pin_groups", "plan_pins", "layers_crossed"]

_SAME_POINT = 1e-3  # mm: two joint points of one body closer than this are one hole


@dataclass(frozen=True, eq=False)
class Seat:
    """A part on a pin: the body and the pin's point in the body's frame, shape (2,)."""

    body: str
    point: np.ndarray


@dataclass(frozen=True, eq=False)
class PinGroup:
    """The parts that one physical pin goes through, before layers are known.

    Attributes
    ----------
    id : str
        ``"pin 1"``, ``"pin 2"``, ... in the order of the mechanism's joints; the motor's is ``"motor shaft"``.
    joints : tuple of str
        The mechanism's joints that this pin realizes.
    seats : tuple of Seat
    motor : bool
        Whether this is the motor's shaft.
    """

    id: str
    joints: tuple[str, ...]
    seats: tuple[Seat, ...]
    motor: bool = False

    @property
    def bodies(self) -> tuple[str, ...]:
        return tuple(seat.body for seat in self.seats)


@dataclass(frozen=True)
class Spacer:
    """A spacer filling empty layers on a pin.

    Attributes
    ----------
    layers : tuple of int
        The empty layers it fills, back to front.
    length : float
        From the front face of the part behind it to the back face of the part in front (mm).
    rings : int
        Laser-cut rings of the material's thickness that make it up (with a washer between each).
    """

    layers: tuple[int, ...]
    length: float
    rings: int


@dataclass(frozen=True)
class StackEntry:
    """One layer of a pin's stack: a part (``body``), or an empty layer (``body`` is None).

    An empty layer holds a spacer ring (``ring``), or is left bare where a
    part of that layer passes the pin (a ring there would be in its way).
    """

    layer: int
    body: str | None
    holds_pin: bool = False
    ring: bool = False


@dataclass(frozen=True, eq=False)
class Pin:
    """A pin with its length and its stack of parts, from back to front.

    Attributes
    ----------
    id : str
    joints : tuple of str
    motor : bool
    diameter : float
        The pin's (or the motor shaft's) diameter.
    length : float
        For a pin: from ``pin_overhang`` behind the back part to ``pin_overhang`` in front of the front part.
        For the motor shaft: the length that must stand out of the back of the ground part.
    stack : tuple of StackEntry
        Every layer from the back part to the front part.
    spacers : tuple of Spacer
    holder : str or None
        The part that holds the pin tight (press fit), or for the motor the part the shaft turns.
    position : ndarray, shape (2,)
        Where the pin is in pose A (world).
    washers : int
        Washers of ``layer_gap`` thickness between neighbouring parts and rings on the pin.
    """

    id: str
    joints: tuple[str, ...]
    motor: bool
    diameter: float
    length: float
    stack: tuple[StackEntry, ...]
    spacers: tuple[Spacer, ...]
    holder: str | None
    position: np.ndarray
    washers: int

    @property
    def back(self) -> int:
        return self.stack[0].layer

    @property
    def front(self) -> int:
        return self.stack[-1].layer

    @property
    def bodies(self) -> tuple[str, ...]:
        return tuple(entry.body for entry in self.stack if entry.body is not None)

    def describe_stack(self) -> str:
        """``"L0 cab (holds the pin) | L1 spacer | L2 cab/boom:crank"``."""
        words = []
        for entry in self.stack:
            name = entry.body if entry.body is not None else ("spacer" if entry.ring else "free")
            held = " (holds it)" if entry.holds_pin else ""
            words.append(f"L{entry.layer} {name}{held}")
        return " | ".join(words)


class _Keys:
    """Union-find over the holes (body, point index)."""

    def __init__(self) -> None:
        self.points: dict[str, list[np.ndarray]] = {}
        self.parent: dict[tuple[str, int], tuple[str, int]] = {}

    def key(self, body: str, point) -> tuple[str, int]:
        point = np.asarray(point, dtype=float).reshape(2)
        known = self.points.setdefault(body, [])
        for index, other in enumerate(known):
            if np.hypot(*(other - point)) < _SAME_POINT:
                return body, index
        known.append(point)
        key = (body, len(known) - 1)
        self.parent[key] = key
        return key

    def find(self, key):
        while self.parent[key] != key:
            self.parent[key] = self.parent[self.parent[key]]
            key = self.parent[key]
        return key

    def join(self, first, second) -> None:
        self.parent[self.find(first)] = self.find(second)


def pin_groups(mechanism: Mechanism) -> tuple[PinGroup, ...]:
    """The physical pins of a mechanism: joints meeting at one point of a body share one pin.

    Returns
    -------
    tuple of PinGroup
        The motor's shaft first (id ``"motor shaft"``), then ``"pin 1"``, ``"pin 2"``, ... by first joint.
    """
    keys = _Keys()
    joint_keys = []
    for joint in mechanism.joints:
        first, second = keys.key(joint.body_a, joint.point_a), keys.key(joint.body_b, joint.point_b)
        keys.join(first, second)
        joint_keys.append((joint.id, first, second))
    groups: dict[tuple[str, int], tuple[list[str], list[tuple[str, int]]]] = {}
    for joint_id, first, second in joint_keys:
        joints, members = groups.setdefault(keys.find(first), ([], []))
        joints.append(joint_id)
        for key in (first, second):
            if key not in members:
                members.append(key)
    result, number = [], 0
    motor_group = None
    for joints, members in groups.values():
        seats = tuple(Seat(body, keys.points[body][index]) for body, index in members)
        if mechanism.motor in joints:
            motor_group = PinGroup("motor shaft", tuple(joints), seats, motor=True)
            continue
        number += 1
        result.append(PinGroup(f"pin {number}", tuple(joints), seats))
    return ((motor_group,) if motor_group is not None else ()) + tuple(result)


def layers_crossed(back: int, front: int, settings: FabricationSettings) -> range:
    """The layers whose plane a pin from layer ``back`` to layer ``front`` passes through.

    Those between the two, and the neighbours beyond when the pin's overhang
    reaches past the gap between layers.
    """
    reach = 0
    while (reach + 1) * settings.pitch < settings.thickness + settings.pin_overhang:
        reach += 1
    return range(back - reach, front + reach + 1)


def _holder(group: PinGroup, layers: dict[str, int], ground: str) -> str:
    bodies = group.bodies
    if ground in bodies:
        return ground
    return min(bodies, key=lambda body: (layers[body], body))


def _runs(by_layer: dict[int, str]) -> list[tuple[int, ...]]:
    """The runs of empty layers between the parts of one pin, back to front."""
    back, front = min(by_layer), max(by_layer)
    runs, run = [], []
    for layer in range(back, front + 1):
        if layer in by_layer:
            if run:
                runs.append(tuple(run))
            run = []
        else:
            run.append(layer)
    return runs


def _closest_approaches(pairs: list[tuple[str, str]], paths: dict[str, np.ndarray],
                        apart: dict[tuple[str, str], float], tracks: _Tracks | None = None) -> None:
    """Fill ``apart`` with the closest approach of every pair of pins not in it yet, all pairs at once.

    The same figures as one pair at a time: the least distance between their positions (paths of shape (S, 2)).
    With ``tracks`` (the same paths), a pair whose paths' boxes lie farther apart than ``tracks.reach`` gets
    ``inf`` instead (it never comes that near); the others their figure, as without.
    """
    missing = list(dict.fromkeys(pair for pair in pairs if pair not in apart))
    if not missing:
        return
    if tracks is None:
        first = np.stack([paths[a] for a, _ in missing])  # (K, S, 2)
        second = np.stack([paths[b] for _, b in missing])
    else:
        index = tracks.index
        a = np.array([index[pin] for pin, _ in missing], dtype=np.int64)
        b = np.array([index[pin] for _, pin in missing], dtype=np.int64)
        low_a, high_a, low_b, high_b = tracks.low[a], tracks.high[a], tracks.low[b], tracks.high[b]
        gap = np.maximum(np.maximum(low_a - high_b, low_b - high_a), 0.0)  # (K, 2): how far apart the boxes are
        far = np.hypot(gap[:, 0], gap[:, 1]) > tracks.reach
        apart.update((pair, math.inf) for pair, beyond in zip(missing, far.tolist()) if beyond)
        near = np.flatnonzero(~far)
        if not len(near):
            return
        missing = [missing[k] for k in near.tolist()]
        first, second = tracks.paths[a[near]], tracks.paths[b[near]]  # the same values as stacked one by one
    gap = first - second
    closest = np.min(np.hypot(gap[..., 0], gap[..., 1]), axis=1)
    apart.update(zip(missing, closest.tolist()))


@dataclass(frozen=True, eq=False)
class _Tracks:
    """Every pin's path stacked, shape (P, S, 2), its row by pin, and the box of each path (shape (P, 2) each)."""

    paths: np.ndarray
    index: dict[str, int]
    low: np.ndarray
    high: np.ndarray
    reach: float

    @classmethod
    def of(cls, paths: dict[str, np.ndarray], reach: float) -> _Tracks:
        names = list(paths)
        stacked = np.stack([np.asarray(paths[name], dtype=float) for name in names]) if names else np.zeros((0, 1, 2))
        return cls(stacked, {name: row for row, name in enumerate(names)}, stacked.min(axis=1), stacked.max(axis=1),
                   reach)


_BEYOND = 1e-6  # mm: pins whose paths' boxes are farther apart than a ring's reach and this never come that near


_PAIRS_AT_ONCE = 1 << 12  # pairs of pins whose closest approach is worked out at once (their steps): memory bounded


def _first_close_pair(pins: list[str], tracks: _Tracks, need: float) -> int | None:
    """Of the pairs ``(i, j)``, ``i < j``, of ``pins`` in the order of ``i`` then ``j``, the first whose
    closest approach is less than ``need``: its ``j`` (None when none).

    The figures of :func:`_closest_approaches` with ``tracks`` (``inf`` for a pair whose boxes lie farther
    apart than ``tracks.reach``, which is at least ``need``), all pairs at once.
    """
    if len(pins) < 2:
        return None
    rows = np.array([tracks.index[pin] for pin in pins], dtype=np.int64)
    first, second = np.triu_indices(len(pins), 1)  # in the order of i then j
    a, b = rows[first], rows[second]
    gap = np.maximum(np.maximum(tracks.low[a] - tracks.high[b], tracks.low[b] - tracks.high[a]), 0.0)
    near = np.flatnonzero(~(np.hypot(gap[:, 0], gap[:, 1]) > tracks.reach))
    for begin in range(0, len(near), _PAIRS_AT_ONCE):
        pairs = near[begin:begin + _PAIRS_AT_ONCE]
        offset = tracks.paths[a[pairs]] - tracks.paths[b[pairs]]
        close = np.flatnonzero(np.min(np.hypot(offset[..., 0], offset[..., 1]), axis=1) < need)
        if len(close):
            return int(second[pairs[close[0]]])
    return None


def _rings_that_meet(runs: dict[str, list[tuple[int, ...]]], ringed: dict[tuple[str, int], bool],
                     paths: dict[str, np.ndarray], settings: FabricationSettings,
                     apart: dict[tuple[str, str], float], tracks: _Tracks | None = None) -> tuple[str, int] | None:
    """A ring run whose rings meet another pin's rings in some layer (the later pin's), or None.

    ``apart`` caches the closest approach of two pins (``inf`` for two that ``tracks`` shows far apart);
    with ``tracks`` every layer's pairs are compared at once instead (:func:`_first_close_pair`, the same run).
    """
    need = settings.spacer_diameter + settings.motion_clearance
    in_layer: dict[int, list[tuple[str, int]]] = {}
    for pin, pin_runs in runs.items():
        for index, run in enumerate(pin_runs):
            if ringed[(pin, index)]:
                for layer in run:
                    in_layer.setdefault(layer, []).append((pin, index))
    for layer in sorted(in_layer):
        items = in_layer[layer]
        if tracks is not None:  # every pair of the layer at once, as the pairs one by one below find them
            first = _first_close_pair([pin for pin, _ in items], tracks, need)
            if first is not None:
                return items[first]
            continue
        _closest_approaches([(items[i][0], items[j][0]) for i in range(len(items)) for j in range(i + 1, len(items))],
                            paths, apart, tracks)
        for i in range(len(items)):
            for j in range(i + 1, len(items)):
                key = (items[i][0], items[j][0])
                if key not in apart:
                    apart[key] = float(np.min(np.hypot(*(paths[key[0]] - paths[key[1]]).T)))
                if apart[key] < need:
                    return items[j]
    return None


def plan_pins(mechanism: Mechanism, groups: tuple[PinGroup, ...], layers: dict[str, int],
              settings: FabricationSettings, passes: dict[str, set[str]] | None = None,
              paths: dict[str, np.ndarray] | None = None) -> tuple[Pin, ...]:
    """Lengths, stacks and spacers of every pin, from the layers of its parts.

    A run of empty layers between two parts of a pin is filled with spacer
    rings, unless a part of one of those layers passes where a ring would be
    (``passes``), or the rings would meet another pin's rings (``paths``):
    then the run is left bare, the neighbouring parts on the pin keep their
    gap through their other pins, and the check tests the bare pin against the parts.

    Parameters
    ----------
    mechanism : Mechanism
    groups : tuple of PinGroup
        From :func:`pin_groups`.
    layers : dict of str to int
        Every body's layer.
    settings : FabricationSettings
    passes : dict of str to set of str, optional
        For every pin, the other bodies that come within a ring's reach of it during the motion.
    paths : dict of str to ndarray of shape (S, 2), optional
        Every pin's world position at the checked steps.

    Returns
    -------
    tuple of Pin
    """
    passes = passes or {}
    layouts = {group.id: {layers[seat.body]: seat.body for seat in group.seats} for group in groups}
    runs = {pin: _runs(by_layer) for pin, by_layer in layouts.items()}
    ringed = {}
    for pin, pin_runs in runs.items():
        near_layers = {layers[body] for body in passes.get(pin, ())}
        for index, run in enumerate(pin_runs):
            ringed[(pin, index)] = not near_layers.intersection(run)
    if paths is not None:
        apart: dict[tuple[str, str], float] = {}
        # the paths stacked once, with their boxes: two pins whose boxes lie farther apart than the rings' reach
        # need no figure
        tracks = _Tracks.of(paths, settings.spacer_diameter + settings.motion_clearance + _BEYOND)
        while (meeting := _rings_that_meet(runs, ringed, paths, settings, apart, tracks)) is not None:
            ringed[meeting] = False
    pins = []
    bodies = {body.id: body for body in mechanism.bodies}
    for group in groups:
        by_layer = layouts[group.id]
        back, front = min(by_layer), max(by_layer)
        driven = None
        if group.motor:
            joint = mechanism.joint(mechanism.motor)
            driven = joint.body_b if joint.body_a == mechanism.ground else joint.body_a
        holder = driven if group.motor else (_holder(group, layers, mechanism.ground) if settings.press_fit else None)
        with_rings = {layer for index, run in enumerate(runs[group.id]) if ringed[(group.id, index)] for layer in run}
        stack = []
        for layer in range(back, front + 1):
            body = by_layer.get(layer)
            stack.append(StackEntry(layer, body, body is not None and body == holder and not group.motor,
                                    layer in with_rings))
        spacers = tuple(Spacer(run, len(run) * settings.thickness + (len(run) + 1) * settings.layer_gap, len(run))
                        for index, run in enumerate(runs[group.id]) if ringed[(group.id, index)])
        depth = (front - back) * settings.pitch + settings.thickness
        if group.motor:
            length = depth + settings.pin_overhang
            diameter = settings.motor_shaft
        else:
            length = depth + 2 * settings.pin_overhang
            diameter = settings.pin
        seat = group.seats[0]
        position = bodies[seat.body].pose_a.apply(seat.point)
        washers = (len(stack) - 1) if settings.layer_gap > 0 else 0
        pins.append(Pin(group.id, group.joints, group.motor, diameter, round(length, 3), tuple(stack),
                        spacers, holder, position, washers))
    return tuple(pins)

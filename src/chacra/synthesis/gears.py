"""Gear trains on the root: one motor drives the crank of every limb (issue: branching characters).

The motor turns the first limb's crank, which is a spur gear. Every other
limb's crank is a gear of the same size, so it turns once per motor turn;
idler gears carry the motion between them: one idler keeps the direction of
the motor, none or two reverse it. Idlers are placed where their pitch
circles touch both neighbours (the intersection of two circles), and every
pair of gears that do not mesh must stay apart.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from chacra.geometry import MIN_TEETH, mesh_phase, pitch_radius

__all__ = ["GearSpec", "Gear", "GearTrain", "plan_gear_train", "tip_radius"]

_CLEARANCE_MODULES = 2.5  # non-meshing gears keep their tips this many modules apart


@dataclass(frozen=True)
class GearSpec:
    """Sizes of the gears: the module (mm) and the teeth of the motor and crank gears."""

    module: float = 1.5
    crank_teeth: int = 24

    @property
    def crank_radius(self) -> float:
        return pitch_radius(self.crank_teeth, self.module)


@dataclass(frozen=True)
class Gear:
    """A gear on the root: centre (root frame), teeth, rotation in pose A (radians), turning sense, limb driven."""

    centre: complex
    teeth: int
    module: float
    rotation: float
    turn: float
    limb: str | None

    @property
    def radius(self) -> float:
        return pitch_radius(self.teeth, self.module)


@dataclass(frozen=True)
class GearTrain:
    """Gears (``gears[0]`` is the motor's) and meshing pairs (driver index, driven index)."""

    gears: tuple[Gear, ...]
    meshes: tuple[tuple[int, int], ...]

    def ratio(self, mesh: tuple[int, int]) -> float:
        driver, driven = self.gears[mesh[0]], self.gears[mesh[1]]
        return -driver.teeth / driven.teeth


def tip_radius(teeth: int, module: float) -> float:
    """The radius of a spur gear's tips: its pitch radius and one module (the addendum)."""
    return pitch_radius(teeth, module) + module


def _idler_position(first: complex, first_reach: float, second: complex, second_reach: float, side: float):
    """Where a gear touches both neighbours: ``first_reach`` from ``first`` and ``second_reach`` from ``second``."""
    span = second - first
    distance = abs(span)
    if distance == 0 or distance > first_reach + second_reach or distance < abs(first_reach - second_reach):
        return None
    along = (first_reach ** 2 - second_reach ** 2 + distance ** 2) / (2 * distance)
    height = math.sqrt(max(first_reach ** 2 - along ** 2, 0.0))
    unit = span / distance
    return first + unit * (along + 1j * side * height)


def _chain(start: complex, start_radius: float, end: complex, reverse: bool, spec: GearSpec, side: float):
    """Idlers (centre, teeth) from a gear at ``start`` to a crank gear at ``end``.

    One idler keeps the sense of rotation; two reverse it. Returns None when no idler size fits.
    """
    radius, module = spec.crank_radius, spec.module
    distance = abs(end - start)
    unit = (end - start) / distance if distance else 1.0
    for teeth in range(MIN_TEETH, 90):
        idler = pitch_radius(teeth, module)
        if not reverse:
            centre = _idler_position(start, start_radius + idler, end, radius + idler, side)
            if centre is not None:
                return [(centre, teeth)]
            continue
        for lean in np.linspace(0.25, 1.35, 12):  # angle of the first idler off the line of centres
            first = start + (start_radius + idler) * unit * cmath.exp(1j * side * lean)
            second = _idler_position(first, 2 * idler, end, radius + idler, side)
            if second is not None and abs(second - start) > start_radius + idler:
                return [(first, teeth), (second, teeth)]
    return None


def _clear(gears: list[Gear], meshes: set[tuple[int, int]], module: float) -> bool:
    for i in range(len(gears)):
        for j in range(i + 1, len(gears)):
            if (i, j) in meshes or (j, i) in meshes:
                continue
            gap = abs(gears[i].centre - gears[j].centre) - gears[i].radius - gears[j].radius
            if gap < _CLEARANCE_MODULES * module:
                return False
    return True


def _extend(gears: list[Gear], meshes: list[tuple[int, int]], source: int, chain, child: str, centre: complex,
            spec: GearSpec):
    gears, meshes = list(gears), list(meshes)
    previous = source
    for position, teeth in chain + [(centre, spec.crank_teeth)]:
        driver = gears[previous]
        rotation = mesh_phase(driver.rotation, driver.teeth, driver.centre, teeth, position)
        is_crank = position == centre
        gears.append(Gear(position, teeth, spec.module, rotation, -driver.turn, child if is_crank else None))
        meshes.append((previous, len(gears) - 1))
        previous = len(gears) - 1
    return gears, meshes


def plan_gear_train(motor_centre: complex, motor_limb: str, limbs: list[tuple[str, complex, float]],
                    spec: GearSpec = GearSpec(), motor_rotation: float = 0.0,
                    on_root: Callable[[complex, float], bool] | None = None) -> GearTrain | None:
    """Gears from the motor crank to every other limb's crank.

    Each new crank gear is reached from the nearest gear already laid out (the
    motor's or any other) that lets its chain of idlers fit without clashing.

    Parameters
    ----------
    motor_centre : complex
        The motor's axle (root frame); its gear carries ``motor_limb``'s crank.
    limbs : list of (child id, crank centre, turn)
        ``turn`` is +1 when that crank must turn like the motor, -1 against it.
    on_root : callable, optional
        ``on_root(centre, tip_radius)``: True where the root can carry an idler of that tip radius
        on an axle at ``centre`` (root frame); idlers elsewhere are refused.

    Returns
    -------
    GearTrain, or None when the gears cannot be laid out without clashing.
    """
    gears = [Gear(motor_centre, spec.crank_teeth, spec.module, motor_rotation, 1.0, motor_limb)]
    meshes: list[tuple[int, int]] = []
    for child, centre, turn in limbs:
        sources = sorted(range(len(gears)), key=lambda k: abs(gears[k].centre - centre))
        for source, side in ((k, side) for k in sources for side in (1.0, -1.0)):
            reverse = gears[source].turn != turn  # each mesh reverses: two meshes (one idler) keep the sense
            chain = _chain(gears[source].centre, gears[source].radius, centre, reverse, spec, side)
            if chain is None or (on_root is not None and not all(on_root(c, tip_radius(t, spec.module))
                                                                 for c, t in chain)):
                continue
            trial_gears, trial_meshes = _extend(gears, meshes, source, chain, child, centre, spec)
            if trial_gears[-1].turn == turn and _clear(trial_gears, set(trial_meshes), spec.module):
                gears, meshes = trial_gears, trial_meshes
                break
        else:
            return None
    return GearTrain(tuple(gears), tuple(meshes))



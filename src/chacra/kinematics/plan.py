"""Order a mechanism into closed-form units: crank, gear and dyad.

The mechanisms chacra builds are chains of small loops. Each loop adds either
a body turned by the motor (a crank), a body turned through a gear pair, or
two bodies joined to each other and each pinned to a body already placed (a
dyad, solved in closed form as the intersection of two circles). When every
body can be placed this way, the motion of all steps is computed at once with
vectorized numpy; otherwise the general Newton solver takes over.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from chacra.kinematics.compiled import CompiledMechanism

__all__ = ["CrankUnit", "GearUnit", "DyadUnit", "Plan", "make_plan"]

_SHORT = 1e-9  # mm: a dyad side shorter than this does not fix its body's angle


@dataclass(frozen=True)
class CrankUnit:
    """The body turned by the motor: angle = ground angle + offset + sign * motor."""

    body: int
    ground: int
    offset: float  # body angle minus ground angle at motor 0 (radians)
    sign: float
    ground_point: complex  # motor pin on the ground, ground frame
    body_point: complex  # motor pin on the body, body frame


@dataclass(frozen=True)
class GearUnit:
    """A body whose angle follows a linear body through a gear pair (angle is linear in the motor)."""

    body: int
    known: int  # the body it is pinned to
    known_point: complex
    body_point: complex
    reference: tuple[int, int]  # (body_a, body_b) of the driving joint, both linear
    reference_relative_a: float
    ratio: float
    relative_a: float  # relative rotation at the driven joint in pose A
    body_is_b: bool  # the driven body is body_b of its joint


@dataclass(frozen=True)
class DyadUnit:
    """Two bodies pinned to each other, each pinned to a placed body.

    ``first`` is pinned at ``first_point`` to ``first_known`` (at ``first_known_point``),
    ``second`` likewise; ``first`` and ``second`` meet at ``joint``, found at
    ``first_joint_point`` / ``second_joint_point`` in their own frames.
    """

    first: int
    first_known: int
    first_known_point: complex
    first_point: complex
    first_joint_point: complex
    second: int
    second_known: int
    second_known_point: complex
    second_point: complex
    second_joint_point: complex
    joint: int
    branch: float  # +1 or -1: on which side of the line first->second pin the joint lies

    @property
    def first_length(self) -> float:
        return abs(self.first_joint_point - self.first_point)

    @property
    def second_length(self) -> float:
        return abs(self.second_joint_point - self.second_point)


@dataclass(frozen=True, eq=False)
class Plan:
    """Units in the order they are solved; ``complete`` when every body is placed and every constraint used."""

    units: tuple
    linear: frozenset[int]
    unplaced: tuple[int, ...]
    unused_joints: tuple[int, ...]
    unused_gears: tuple[int, ...]

    @property
    def complete(self) -> bool:
        return not self.unplaced and not self.unused_joints and not self.unused_gears


class _Planner:
    def __init__(self, compiled: CompiledMechanism) -> None:
        self.compiled = compiled
        self.known = {compiled.ground}
        self.linear = {compiled.ground}
        self.used_joints: set[int] = set()
        self.used_gears: set[int] = set()
        self.units: list = []
        self.neighbours: list[list[int]] = [[] for _ in range(compiled.body_count)]
        for j in range(compiled.joint_count):
            self.neighbours[compiled.joint_body_a[j]].append(j)
            self.neighbours[compiled.joint_body_b[j]].append(j)
        self.queue: deque[int] = deque([compiled.ground])

    def other(self, joint: int, body: int) -> int:
        a, b = self.compiled.joint_body_a[joint], self.compiled.joint_body_b[joint]
        return int(b if a == body else a)

    def point(self, joint: int, body: int) -> complex:
        compiled = self.compiled
        point = compiled.joint_point_a[joint] if compiled.joint_body_a[joint] == body else compiled.joint_point_b[joint]
        return complex(point[0], point[1])

    def place(self, body: int, unit, *joints: int, linear: bool = False) -> None:
        self.known.add(body)
        if linear:
            self.linear.add(body)
        self.used_joints.update(joints)
        self.units.append(unit)
        self.queue.append(body)

    def run(self) -> Plan:
        self.try_motor()
        while self.queue:
            body = self.queue.popleft()
            self.try_gears()
            for joint in self.neighbours[body]:
                if joint not in self.used_joints:
                    self.try_dyads_from(body, joint)
        compiled = self.compiled
        unplaced = tuple(i for i in range(compiled.body_count) if i not in self.known)
        unused = tuple(j for j in range(compiled.joint_count) if j not in self.used_joints)
        unused_gears = tuple(g for g in range(len(compiled.gear_ratio)) if g not in self.used_gears)
        return Plan(tuple(self.units), frozenset(self.linear), unplaced, unused, unused_gears)

    def try_motor(self) -> None:
        compiled = self.compiled
        joint = compiled.motor
        ground = compiled.ground
        body = self.other(joint, ground)
        if body == ground:
            return
        sign = 1.0 if compiled.joint_body_a[joint] == ground else -1.0
        offset = compiled.angle_a[body] - compiled.angle_a[ground]
        unit = CrankUnit(body, ground, float(offset), sign, self.point(joint, ground), self.point(joint, body))
        self.place(body, unit, joint, linear=True)

    def try_gears(self) -> None:
        compiled = self.compiled
        for g in range(len(compiled.gear_ratio)):
            if g in self.used_gears:
                continue
            joints = (compiled.gear_joint_a[g], compiled.gear_joint_b[g])
            ratio = compiled.gear_ratio[g]
            for driving, driven, factor in ((joints[0], joints[1], ratio), (joints[1], joints[0], 1.0 / ratio)):
                if self.try_gear(g, int(driving), int(driven), float(factor)):
                    break

    def try_gear(self, gear: int, driving: int, driven: int, ratio: float) -> bool:
        compiled = self.compiled
        reference = (int(compiled.joint_body_a[driving]), int(compiled.joint_body_b[driving]))
        if not all(b in self.linear for b in reference) or driven in self.used_joints:
            return False
        a, b = int(compiled.joint_body_a[driven]), int(compiled.joint_body_b[driven])
        if (a in self.known) == (b in self.known):
            return False
        body, known = (b, a) if a in self.known else (a, b)
        unit = GearUnit(body, known, self.point(driven, known), self.point(driven, body), reference,
                        float(compiled.joint_relative_a[driving]), ratio,
                        float(compiled.joint_relative_a[driven]), body == b)
        self.used_gears.add(gear)
        self.place(body, unit, driven, linear=True)
        return True

    def try_dyads_from(self, known: int, joint: int) -> None:
        first = self.other(joint, known)
        if first in self.known:
            return
        for middle in self.neighbours[first]:
            if middle == joint or middle in self.used_joints:
                continue
            second = self.other(middle, first)
            if second in self.known or second == first:
                continue
            for outer in self.neighbours[second]:
                if outer in (middle, joint) or outer in self.used_joints:
                    continue
                second_known = self.other(outer, second)
                if second_known in self.known and self.add_dyad(known, joint, first, middle, second, outer, second_known):
                    return

    def add_dyad(self, known, joint, first, middle, second, outer, second_known) -> bool:
        first_point, first_joint_point = self.point(joint, first), self.point(middle, first)
        second_point, second_joint_point = self.point(outer, second), self.point(middle, second)
        if abs(first_joint_point - first_point) < _SHORT or abs(second_joint_point - second_point) < _SHORT:
            return False
        unit = DyadUnit(first, known, self.point(joint, known), first_point, first_joint_point,
                        second, second_known, self.point(outer, second_known), second_point, second_joint_point,
                        middle, self.branch_at_pose_a(joint, known, outer, second_known, middle, first))
        self.known.update((first, second))
        self.used_joints.update((joint, middle, outer))
        self.units.append(unit)
        self.queue.extend((first, second))
        return True

    def branch_at_pose_a(self, joint, known, outer, second_known, middle, first) -> float:
        compiled = self.compiled
        angles, positions = compiled.angle_a, compiled.position_a

        def world(j, body):
            point = self.point(j, body)
            return complex(*positions[body]) + complex(math.cos(angles[body]), math.sin(angles[body])) * point

        first_pin = world(joint, known)
        second_pin = world(outer, second_known)
        meeting = world(middle, first)
        cross = ((second_pin - first_pin).conjugate() * (meeting - first_pin)).imag
        return 1.0 if cross >= 0 else -1.0


def make_plan(compiled: CompiledMechanism) -> Plan:
    """Order the mechanism's bodies into closed-form units, as far as they go."""
    return _Planner(compiled).run()


def linear_angle(compiled: CompiledMechanism, plan: Plan) -> dict[int, tuple[float, float]]:
    """For bodies turned by the motor or by gears: ``angle = c0 + c1 * motor`` as ``{body: (c0, c1)}``."""
    coefficients = {compiled.ground: (float(compiled.angle_a[compiled.ground]), 0.0)}
    for unit in plan.units:
        if isinstance(unit, CrankUnit):
            c0, c1 = coefficients[unit.ground]
            coefficients[unit.body] = (c0 + unit.offset, c1 + unit.sign)
        elif isinstance(unit, GearUnit):
            (a0, a1), (b0, b1) = coefficients[unit.reference[0]], coefficients[unit.reference[1]]
            # relative turn at the driving joint, from pose A: (b - a) - reference_relative_a
            turn0, turn1 = (b0 - a0) - unit.reference_relative_a, b1 - a1
            k0, k1 = coefficients[unit.known]
            relative0 = unit.relative_a + unit.ratio * turn0
            relative1 = unit.ratio * turn1
            if unit.body_is_b:
                coefficients[unit.body] = (k0 + relative0, k1 + relative1)
            else:
                coefficients[unit.body] = (k0 - relative0, k1 - relative1)
    return coefficients

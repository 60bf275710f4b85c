"""Order a mechanism into closed-form units: crank, gear and dyad.

The mechanisms chacra builds are chains of small loops. Each loop adds either
a body turned by the motor (a crank), a body turned through a gear pair, or
two bodies joined to each other and each pinned to a body already placed (a
dyad, solved in closed form as the intersection of two circles). When every
body can be placed this way, the motion of all steps is computed at once with
vectorized numpy; otherwise the general Newton solver takes over.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from chacra.kinematics.compiled import CompiledMechanism

__all__ = ["CrankUnit", "GearUnit", "DyadUnit", "Plan", "make_plan", "angle_coefficients", "linear_angle"]

_SHORT = 1e-9  # mm: a dyad side shorter than this does not fix its body's angle


@dataclass(frozen=True, slots=True)
class CrankUnit:
    """The body turned by the motor: angle = ground angle + offset + sign * motor."""

    body: int
    ground: int
    offset: float  # body angle minus ground angle at motor 0 (radians)
    sign: float
    ground_point: complex  # motor pin on the ground, ground frame
    body_point: complex  # motor pin on the body, body frame


@dataclass(frozen=True, slots=True)
class GearUnit:
    """A body turned through a gear pair, relative to the placed body it is pinned to.

    The driving joint's two bodies turn linearly with the motor, so the
    driven joint's relative rotation is linear in the motor too. The body's
    own angle is linear when ``known`` is (then it joins ``Plan.linear``);
    otherwise, e.g. for a gear carried by a coupler, it is ``known``'s angle
    plus that linear relative rotation.
    """

    body: int
    known: int  # the body it is pinned to
    known_point: complex
    body_point: complex
    reference: tuple[int, int]  # (body_a, body_b) of the driving joint, both linear
    reference_relative_a: float
    ratio: float
    relative_a: float  # relative rotation at the driven joint in pose A
    body_is_b: bool  # the driven body is body_b of its joint


@dataclass(frozen=True, slots=True)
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
        # plain Python lists: the planner looks joints up one at a time, and numpy scalars are slow at that
        self.body_a: list[int] = compiled.joint_body_a.tolist()
        self.body_b: list[int] = compiled.joint_body_b.tolist()
        self.point_a: list[complex] = (compiled.joint_point_a[:, 0] + 1j * compiled.joint_point_a[:, 1]).tolist()
        self.point_b: list[complex] = (compiled.joint_point_b[:, 0] + 1j * compiled.joint_point_b[:, 1]).tolist()
        self.rotation_a: list[complex] = np.exp(1j * compiled.angle_a).tolist()
        self.position_a: list[complex] = (compiled.position_a[:, 0] + 1j * compiled.position_a[:, 1]).tolist()
        # the joints of body b are joint_order[joint_start[b]:joint_start[b + 1]]: two flat lists rather than a
        # list per body, for every container made here is more work for the garbage collector
        ends = np.concatenate([compiled.joint_body_a, compiled.joint_body_b])
        order = np.argsort(ends, kind="stable")
        self.joint_order: list[int] = (order % max(compiled.joint_count, 1)).tolist()
        self.joint_start: list[int] = np.searchsorted(ends[order], np.arange(compiled.body_count + 1)).tolist()
        self.queue: deque[int] = deque([compiled.ground])

    def other(self, joint: int, body: int) -> int:
        a = self.body_a[joint]
        return self.body_b[joint] if a == body else a

    def point(self, joint: int, body: int) -> complex:
        return self.point_a[joint] if self.body_a[joint] == body else self.point_b[joint]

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
            for index in range(self.joint_start[body], self.joint_start[body + 1]):
                joint = self.joint_order[index]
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
        """Place the unknown body of the ``driven`` joint when both bodies of ``driving`` turn linearly.

        Only the driving side has to be linear (its relative rotation times the
        ratio must be a known function of the motor); the driven body's own
        angle is then its known neighbour's plus a linear term, and it is
        linear itself only when that neighbour is.
        """
        compiled = self.compiled
        reference = (self.body_a[driving], self.body_b[driving])
        if not all(b in self.linear for b in reference) or driven in self.used_joints:
            return False
        a, b = self.body_a[driven], self.body_b[driven]
        if (a in self.known) == (b in self.known):
            return False
        body, known = (b, a) if a in self.known else (a, b)
        unit = GearUnit(body, known, self.point(driven, known), self.point(driven, body), reference,
                        float(compiled.joint_relative_a[driving]), ratio,
                        float(compiled.joint_relative_a[driven]), body == b)
        self.used_gears.add(gear)
        self.place(body, unit, driven, linear=known in self.linear)
        return True

    def try_dyads_from(self, known: int, joint: int) -> None:
        first = self.other(joint, known)
        if first in self.known:
            return
        order, starts = self.joint_order, self.joint_start
        for middle_index in range(starts[first], starts[first + 1]):
            middle = order[middle_index]
            if middle == joint or middle in self.used_joints:
                continue
            second = self.other(middle, first)
            if second in self.known or second == first:
                continue
            for outer_index in range(starts[second], starts[second + 1]):
                outer = order[outer_index]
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
        self.known.add(first)
        self.known.add(second)
        self.used_joints.add(joint)
        self.used_joints.add(middle)
        self.used_joints.add(outer)
        self.units.append(unit)
        self.queue.append(first)
        self.queue.append(second)
        return True

    def world(self, joint: int, body: int) -> complex:
        """Pose-A world position of ``joint``'s point on ``body``."""
        return self.position_a[body] + self.rotation_a[body] * self.point(joint, body)

    def branch_at_pose_a(self, joint, known, outer, second_known, middle, first) -> float:
        first_pin = self.world(joint, known)
        second_pin = self.world(outer, second_known)
        meeting = self.world(middle, first)
        cross = ((second_pin - first_pin).conjugate() * (meeting - first_pin)).imag
        return 1.0 if cross >= 0 else -1.0


def make_plan(compiled: CompiledMechanism) -> Plan:
    """Order the mechanism's bodies into closed-form units, as far as they go."""
    return _Planner(compiled).run()


def angle_coefficients(compiled: CompiledMechanism, plan: Plan
                       ) -> tuple[dict[int, tuple[float, float]], dict[int, tuple[int, float, float]]]:
    """How the bodies placed by cranks and gears turn with the motor (radians).

    Returns
    -------
    linear : dict
        ``{body: (c0, c1)}`` with ``angle = c0 + c1 * motor``, for the ground
        and every body turned by the motor or by gears from linear bodies.
    relative : dict
        ``{body: (known, c0, c1)}`` with ``angle = angle(known) + c0 + c1 * motor``,
        for geared bodies carried by a body that is not linear (e.g. a coupler).
    """
    linear = {compiled.ground: (float(compiled.angle_a[compiled.ground]), 0.0)}
    relative: dict[int, tuple[int, float, float]] = {}
    for unit in plan.units:
        if isinstance(unit, CrankUnit):
            c0, c1 = linear[unit.ground]
            linear[unit.body] = (c0 + unit.offset, c1 + unit.sign)
        elif isinstance(unit, GearUnit):
            (a0, a1), (b0, b1) = linear[unit.reference[0]], linear[unit.reference[1]]
            # relative turn at the driving joint, from pose A: (b - a) - reference_relative_a
            turn0, turn1 = (b0 - a0) - unit.reference_relative_a, b1 - a1
            # the driven joint's relative rotation (its body_b minus its body_a) ...
            relative0 = unit.relative_a + unit.ratio * turn0
            relative1 = unit.ratio * turn1
            # ... is the body's angle minus its neighbour's when the body is body_b, the opposite otherwise
            if not unit.body_is_b:
                relative0, relative1 = -relative0, -relative1
            if unit.known in linear:
                k0, k1 = linear[unit.known]
                linear[unit.body] = (k0 + relative0, k1 + relative1)
            else:
                relative[unit.body] = (unit.known, relative0, relative1)
    return linear, relative


def linear_angle(compiled: CompiledMechanism, plan: Plan) -> dict[int, tuple[float, float]]:
    """For bodies turned linearly by the motor or by gears: ``angle = c0 + c1 * motor`` as ``{body: (c0, c1)}``."""
    return angle_coefficients(compiled, plan)[0]

"""Execute a closed-form plan for many motor angles at once.

Poses are held as complex numbers: a body's rotation is ``z = exp(i theta)``
and its translation ``t``, so a point ``p`` of the body is at ``t + z p``.
Every unit computes all steps in a handful of vectorized numpy operations;
each dyad keeps the assembly branch it has in pose A. The plan is compiled
once into tuples of plain numbers so that the hot loop does no look-ups.
"""

from __future__ import annotations

import math

import numpy as np

from chacra.kinematics.compiled import CompiledMechanism
from chacra.kinematics.plan import CrankUnit, DyadUnit, Plan, linear_angle
from chacra.kinematics.trace import DyadMargin, Trace
from chacra.model import Finding
from chacra.tolerances import LOCK_ANGLE_DEG, SINGULAR_SINE

__all__ = ["Evaluation", "ClosedFormSolver"]

_LOCK_SLACK = 1e-12  # a dyad whose normalised squared height is below -this cannot close


class Evaluation:
    """Closed-form poses for S motor angles.

    Attributes
    ----------
    rotation, translation : ndarray of complex, shape (B, S)
    heights : ndarray, shape (D, S)
        Normalised squared half-chord of each dyad's circle intersection;
        negative where the dyad cannot close.
    sines : ndarray, shape (D, S)
        Sine of each dyad's transmission angle.
    """

    __slots__ = ("rotation", "translation", "heights", "sines")

    def __init__(self, rotation, translation, heights, sines) -> None:
        self.rotation = rotation
        self.translation = translation
        self.heights = heights
        self.sines = sines


class ClosedFormSolver:
    """A complete :class:`~chacra.kinematics.plan.Plan` compiled for fast vectorized evaluation."""

    def __init__(self, compiled: CompiledMechanism, plan: Plan) -> None:
        self.compiled = compiled
        self.plan = plan
        self.dyads = [u for u in plan.units if isinstance(u, DyadUnit)]
        coefficients = linear_angle(compiled, plan)
        self.linear_bodies = np.array(sorted(coefficients), dtype=int)
        self.linear_offset = np.array([coefficients[b][0] for b in self.linear_bodies])[:, None]
        self.linear_rate = np.array([coefficients[b][1] for b in self.linear_bodies])[:, None]
        self.turning = np.array([b for b in range(compiled.body_count) if b not in coefficients], dtype=int)
        self.placed_at_rest = {compiled.ground}
        self.program = [self._compile(unit, coefficients) for unit in plan.units]

    def _pin(self, body: int, point: complex):
        """A pin's world position: a constant when the body never moves, else (body, point)."""
        if body in self.placed_at_rest:
            angle, position = self.compiled.angle_a[body], self.compiled.position_a[body]
            return complex(*position) + complex(math.cos(angle), math.sin(angle)) * point
        return (body, point)

    def _compile(self, unit, coefficients):
        if isinstance(unit, DyadUnit):
            first, second = unit.first_length, unit.second_length
            return ("dyad", self._pin(unit.first_known, unit.first_known_point),
                    self._pin(unit.second_known, unit.second_known_point),
                    0.5 * (first * first - second * second), first * first, 1j * unit.branch,
                    unit.first, 1.0 / (unit.first_joint_point - unit.first_point), unit.first_point,
                    unit.second, 1.0 / (unit.second_joint_point - unit.second_point), unit.second_point,
                    1.0 / (first * second))
        known = unit.ground if isinstance(unit, CrankUnit) else unit.known
        point = unit.ground_point if isinstance(unit, CrankUnit) else unit.known_point
        offset, rate = coefficients[unit.body]
        return ("linear", unit.body, self._pin(known, point), unit.body_point,
                complex(math.cos(offset), math.sin(offset)), rate)

    def evaluate(self, motor_rad: np.ndarray) -> Evaluation:
        """Place every body for each motor angle of ``motor_rad`` (S,)."""
        compiled = self.compiled
        steps = motor_rad.shape[0]
        rotation = np.empty((compiled.body_count, steps), dtype=complex)
        translation = np.empty((compiled.body_count, steps), dtype=complex)
        ground = compiled.ground
        rotation[ground] = complex(math.cos(compiled.angle_a[ground]), math.sin(compiled.angle_a[ground]))
        translation[ground] = complex(*compiled.position_a[ground])
        turn = np.exp(1j * motor_rad)
        heights = np.empty((len(self.dyads), steps))
        sines = np.empty((len(self.dyads), steps))
        d = 0
        with np.errstate(invalid="ignore"):
            for step in self.program:
                if step[0] == "dyad":
                    _dyad(step, rotation, translation, heights[d], sines[d])
                    d += 1
                else:
                    _linear(step, rotation, translation, turn, motor_rad)
        return Evaluation(rotation, translation, heights, sines)

    def angles(self, rotation: np.ndarray, motor_rad: np.ndarray) -> np.ndarray:
        """Continuous body angles (S, B) in radians, starting next to pose A."""
        angles = np.empty(rotation.shape)
        angles[self.linear_bodies] = self.linear_offset + self.linear_rate * motor_rad
        if len(self.turning):
            raw = np.angle(rotation[self.turning])
            turns = np.diff(raw, axis=1)
            turns -= (2 * math.pi) * np.round(turns * (1 / (2 * math.pi)))
            start = raw[:, 0] + (2 * math.pi) * np.round((self.compiled.angle_a[self.turning] - raw[:, 0])
                                                         / (2 * math.pi))
            moving = np.empty(raw.shape)
            moving[:, 0] = start
            np.cumsum(turns, axis=1, out=moving[:, 1:])
            moving[:, 1:] += start[:, None]
            angles[self.turning] = moving
        return angles.T

    def trace(self, motor_rad: np.ndarray) -> Trace:
        """Trace through the motor angles (S,), all steps at once; a lock ends the trace."""
        motor_rad = np.asarray(motor_rad, dtype=float)
        evaluation = self.evaluate(motor_rad)
        findings = []
        solved = len(motor_rad)
        if len(self.dyads) and not evaluation.heights.min() >= -_LOCK_SLACK:  # NaN counts as a lock
            solved, lock = self._lock(motor_rad, evaluation.heights)
            findings.append(lock)
        sines, motor_rad = evaluation.sines[:, :solved], motor_rad[:solved]
        if solved and len(self.dyads) and sines.min() < SINGULAR_SINE:
            findings.extend(self._singular(sines, motor_rad))
            findings.sort(key=lambda f: f.motor_deg)
        rotation = evaluation.rotation[:, :solved]
        translation = evaluation.translation[:, :solved]
        return Trace(motor_rad, tuple(findings), "closed-form",
                     angles=lambda: self.angles(rotation, motor_rad),
                     positions=lambda: np.stack([translation.real.T, translation.imag.T], axis=-1),
                     margins=lambda: self._margins(sines, motor_rad))

    def _names(self, dyad: int) -> tuple[str, str]:
        unit = self.dyads[dyad]
        return self.compiled.body_ids[unit.first], self.compiled.body_ids[unit.second]

    def _lock(self, motor_rad: np.ndarray, heights: np.ndarray) -> tuple[int, Finding]:
        blocked = np.any(~(heights >= -_LOCK_SLACK), axis=0)
        step = int(np.argmax(blocked))
        if step == 0:
            return 0, Finding("lock", math.degrees(motor_rad[0]), self._names(int(np.argmax(~(heights[:, 0] >= -_LOCK_SLACK)))))
        low, high = float(motor_rad[step - 1]), float(motor_rad[step])
        while math.degrees(abs(high - low)) > LOCK_ANGLE_DEG:
            middle = 0.5 * (low + high)
            if not self.evaluate(np.array([middle])).heights.min() >= -_LOCK_SLACK:
                high = middle
            else:
                low = middle
        dyad = int(np.argmax(~(self.evaluate(np.array([high])).heights[:, 0] >= -_LOCK_SLACK)))
        return step, Finding("lock", math.degrees(low), self._names(dyad))

    def _margins(self, sines: np.ndarray, motor_rad: np.ndarray) -> tuple[DyadMargin, ...]:
        if sines.shape[0] == 0 or sines.shape[1] == 0:
            return ()
        where = np.argmin(sines, axis=1)
        smallest = sines[np.arange(len(where)), where]
        degrees = np.degrees(np.arcsin(np.clip(smallest, 0.0, 1.0))).tolist()
        at = np.degrees(motor_rad[where]).tolist()
        joints = self.compiled.joint_ids
        return tuple(DyadMargin(self._names(d), joints[unit.joint], degrees[d], at[d])
                     for d, unit in enumerate(self.dyads))

    def _singular(self, sines: np.ndarray, motor_rad: np.ndarray) -> list[Finding]:
        where = np.argmin(sines, axis=1)
        smallest = sines[np.arange(len(where)), where]
        return [Finding("singular", float(np.degrees(motor_rad[where[d]])), self._names(d), float(smallest[d]))
                for d in np.nonzero(smallest < SINGULAR_SINE)[0]]


def _pin_position(pin, rotation, translation):
    if isinstance(pin, complex):
        return pin
    body, point = pin
    if point == 0:
        return translation[body]
    return translation[body] + rotation[body] * point


def _linear(step, rotation, translation, turn, motor_rad) -> None:
    _, body, pin, body_point, start, rate = step
    if rate == 1.0:
        np.multiply(turn, start, out=rotation[body])
    elif rate == -1.0:
        np.multiply(turn.conj(), start, out=rotation[body])
    elif rate == 0.0:
        rotation[body] = start
    else:
        rotation[body] = start * np.exp((1j * rate) * motor_rad)
    position = _pin_position(pin, rotation, translation)
    if body_point == 0:
        translation[body] = position
    else:
        np.subtract(position, rotation[body] * body_point, out=translation[body])


def _dyad(step, rotation, translation, heights, sines) -> None:
    (_, first_pin, second_pin, half_difference, first_squared, branch, first, first_inverse, first_point,
     second, second_inverse, second_point, inverse_lengths) = step
    first_pin = _pin_position(first_pin, rotation, translation)
    second_pin = _pin_position(second_pin, rotation, translation)
    span = second_pin - first_pin
    span_squared = np.abs(span)
    span_squared *= span_squared
    inverse = 1.0 / span_squared
    along = half_difference * inverse
    along += 0.5
    np.subtract(first_squared * inverse, along * along, out=heights)
    height = np.sqrt(heights)
    np.multiply(span_squared * height, inverse_lengths, out=sines)
    reach = span * (along + branch * height)  # from the first pin to the meeting joint
    turn = rotation[first]
    np.multiply(reach, first_inverse, out=turn)
    if first_point == 0:
        translation[first] = first_pin
    else:
        np.subtract(first_pin, turn * first_point, out=translation[first])
    reach -= span  # from the second pin to the meeting joint
    turn = rotation[second]
    np.multiply(reach, second_inverse, out=turn)
    if second_point == 0:
        translation[second] = second_pin
    else:
        np.subtract(second_pin, turn * second_point, out=translation[second])

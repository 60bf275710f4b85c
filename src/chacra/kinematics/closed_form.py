"""Execute a closed-form plan for many motor angles at once.

Poses are held as complex numbers: a body's rotation is ``z = exp(i theta)``
and its translation ``t``, so a point ``p`` of the body is at ``t + z p``.
Every unit computes all steps in a handful of vectorized numpy operations
written into preallocated rows; each dyad keeps the assembly branch it has in
pose A. The plan is compiled once into one tuple of plain numbers per unit,
run by :func:`_dyad` or :func:`_turned`, so that the hot loop does no
look-ups; the large arrays come from :mod:`chacra.kinematics.workspace`.

Sampled steps alone miss what happens between them: a dyad that passes its
collinear (singular) configuration between two steps, or that cannot close
over a motor range narrower than a step. After the sampled pass, every
interval where a dyad's transmission sine could dip below
:data:`~chacra.tolerances.SINGULAR_SINE` (judged from the sampled values and
their local slope) is refined on finer grids, all flagged intervals at once.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from chacra.kinematics.compiled import CompiledMechanism
from chacra.kinematics.plan import CrankUnit, DyadUnit, GearUnit, Plan, angle_coefficients
from chacra.kinematics.trace import DyadMargin, Trace
from chacra.kinematics.workspace import release, take
from chacra.model import Finding
from chacra.tolerances import (
    LOCK_ANGLE_DEG,
    LOCK_SLACK,
    REFINE_GRID,
    REFINE_ROUNDS,
    REFINE_SLOPE_SAFETY,
    SINGULAR_LOCATION_DEG,
    SINGULAR_SINE,
)

__all__ = ["Evaluation", "ClosedFormSolver"]

_TAU = 2.0 * math.pi
_SMALL = 64 * 1024  # body-steps up to which body_angles takes its few-calls way
_WRAP = 0.5 * math.pi  # a row of angles from pose A within +-this cannot have wrapped between two steps
_FLAG_BLOCK = 64  # rows of sines whose steps are checked at once (64 x 360 numbers: well within a cache)


class Evaluation:
    """Closed-form poses for S motor angles.

    Attributes
    ----------
    rotation, translation : ndarray of complex, shape (B, S)
        ``exp(i theta)`` and ``tx + i ty`` of every body.
    heights : ndarray, shape (D, S)
        Normalised squared half-chord of each dyad's circle intersection;
        negative where the dyad cannot close (the poses there are those of
        the collinear dyad, finite).
    unscaled_sines : ndarray, shape (D, S)
        Each dyad's transmission sine times its two lengths (mm^2): the
        squared distance between its outer pins times the normalised half
        chord, 0 where it cannot close. ``sines / inverse_lengths``: the checks
        along the motion compare it with per-dyad thresholds, which saves
        scaling every step of every dyad.
    inverse_lengths : ndarray, shape (D,)
        ``1 / (first_length * second_length)`` of each dyad, mm^-2.
    """

    __slots__ = ("rotation", "translation", "heights", "unscaled_sines", "inverse_lengths", "_sines")

    def __init__(self, rotation, translation, heights, unscaled_sines, inverse_lengths) -> None:
        self.rotation = rotation
        self.translation = translation
        self.heights = heights
        self.unscaled_sines = unscaled_sines
        self.inverse_lengths = inverse_lengths[: len(heights)]
        self._sines = None

    @property
    def sines(self) -> np.ndarray:
        """Sine of each dyad's transmission angle, shape (D, S); 0 where it cannot close."""
        if self._sines is None:
            self._sines = np.multiply(self.unscaled_sines, self.inverse_lengths[:, None], out=take(self.heights.shape))
        return self._sines

    def signed_sines(self) -> np.ndarray:
        """The transmission sine, -0 where the dyad cannot close, (D, S): for refining the motion between steps."""
        signed = np.copysign(self.unscaled_sines, self.heights)
        signed *= self.inverse_lengths[:, None]
        return signed

    def blocked(self) -> np.ndarray:
        """Where a dyad cannot close (or the numbers broke down), shape (D, S) of bool."""
        return ~(self.heights >= -LOCK_SLACK)  # NaN counts as blocked

    def release(self) -> None:
        """Give the arrays back to the workspace pool: the evaluation, and any view of it, must not be used after."""
        release(self.rotation, self.translation, self.heights, self.unscaled_sines, self._sines)
        self.rotation = self.translation = self.heights = self.unscaled_sines = self._sines = None


class ClosedFormSolver:
    """A complete :class:`~chacra.kinematics.plan.Plan` compiled for fast vectorized evaluation.

    Parameters
    ----------
    compiled : CompiledMechanism
    plan : Plan
        Must be complete.
    """

    def __init__(self, compiled: CompiledMechanism, plan: Plan) -> None:
        self.compiled = compiled
        self.plan = plan
        self.dyads = [u for u in plan.units if isinstance(u, DyadUnit)]
        linear, relative = angle_coefficients(compiled, plan)
        self.linear_bodies = np.array(sorted(linear), dtype=int)
        self.linear_offset = np.array([linear[b][0] for b in self.linear_bodies])[:, None]
        self.linear_rate = np.array([linear[b][1] for b in self.linear_bodies])[:, None]
        # geared bodies carried by a non-linear body, in plan order (a carrier comes before what it carries)
        self.relative = [(unit.body, *relative[unit.body]) for unit in plan.units
                         if isinstance(unit, GearUnit) and unit.body in relative]
        placed_linearly = set(linear) | set(relative)
        self.turning = np.array([b for b in range(compiled.body_count) if b not in placed_linearly], dtype=int)
        self._turning_angle_a = compiled.angle_a[self.turning]
        self._turning_rotation_a_conjugate = np.exp(-1j * self._turning_angle_a)[:, None]
        self.inverse_lengths = np.array([1.0 / (u.first_length * u.second_length) for u in self.dyads], dtype=float)
        # SINGULAR_SINE on the scale of Evaluation.unscaled_sines, dyad by dyad
        self._singular_unscaled = SINGULAR_SINE / self.inverse_lengths
        self._at_rest = {compiled.ground}
        ground = compiled.ground
        self._ground_rotation = complex(math.cos(compiled.angle_a[ground]), math.sin(compiled.angle_a[ground]))
        self._ground_translation = complex(*compiled.position_a[ground])
        self._spare_scratch: list[tuple] = []
        # One tuple of plain numbers per unit, run by _dyad or _turned: tuples of numbers are the one
        # container the garbage collector stops tracking, so a large mechanism adds no collection work.
        self.program: list[tuple] = []
        self.dyad_ends: list[int] = []  # program length after each dyad: where to stop to evaluate dyads 0..d
        for unit in plan.units:
            if isinstance(unit, DyadUnit):
                self.program.append(self._compile_dyad(unit, len(self.dyad_ends)))
                self.dyad_ends.append(len(self.program))
            else:
                self.program.append(self._compile_turned(unit, linear, relative))

    # -- compilation -----------------------------------------------------
    def _pin(self, body: int, point: complex) -> tuple[int, int, complex]:
        """How a pin is placed: ``(_FIXED, -1, world point)`` on a body at rest, else on a moving body,
        at its origin ``(_ORIGIN, body, 0)`` or elsewhere ``(_MOVING, body, point)``."""
        if body in self._at_rest:
            angle, position = self.compiled.angle_a[body], self.compiled.position_a[body]
            return _FIXED, -1, complex(*position) + complex(math.cos(angle), math.sin(angle)) * point
        return (_ORIGIN if point == 0 else _MOVING), int(body), complex(point)

    def _compile_turned(self, unit, linear, relative) -> tuple:
        """A crank or a geared body: its rotation is a known function of the motor, its pin places it."""
        known = unit.ground if isinstance(unit, CrankUnit) else unit.known
        point = unit.ground_point if isinstance(unit, CrankUnit) else unit.known_point
        carrier = -1
        if unit.body in linear:
            offset, rate = linear[unit.body]
        else:
            carrier, offset, rate = relative[unit.body]
        return (_turned, *self._pin(known, point), int(unit.body), complex(unit.body_point),
                complex(math.cos(offset), math.sin(offset)), float(rate), int(carrier))

    def _compile_dyad(self, unit: DyadUnit, index: int) -> tuple:
        """Two bodies meeting at a pin, each pinned to a placed body: the intersection of two circles."""
        first_length, second_length = unit.first_length, unit.second_length
        # a body's rotation is the direction from its outer pin to the meeting pin over that direction in its frame
        return (_dyad, *self._pin(unit.first_known, unit.first_known_point),
                *self._pin(unit.second_known, unit.second_known_point),
                0.5 * (first_length * first_length - second_length * second_length), first_length * first_length,
                float(unit.branch), index,
                int(unit.first), 1.0 / (unit.first_joint_point - unit.first_point), complex(unit.first_point),
                int(unit.second), 1.0 / (unit.second_joint_point - unit.second_point), complex(unit.second_point))

    # -- evaluation ------------------------------------------------------
    def evaluate(self, motor_rad: np.ndarray, dyads: int | None = None) -> Evaluation:
        """Place every body for each motor angle of ``motor_rad`` (S,).

        Parameters
        ----------
        motor_rad : ndarray, shape (S,)
        dyads : int, optional
            Stop after this many dyads (and the units before them): the bodies
            placed later are left unset. For refining one part of the motion.
        """
        compiled = self.compiled
        motor_rad = np.ascontiguousarray(motor_rad, dtype=float)
        steps = motor_rad.shape[0]
        dyad_count = len(self.dyads) if dyads is None else dyads
        end = len(self.program) if dyads is None else (self.dyad_ends[dyads - 1] if dyads else 0)
        rotation = take((compiled.body_count, steps), complex)
        translation = take((compiled.body_count, steps), complex)
        rotation[compiled.ground] = self._ground_rotation
        translation[compiled.ground] = self._ground_translation
        heights = take((dyad_count, steps))
        unscaled = take((dyad_count, steps))
        scratch = self._scratch(steps)
        turn = scratch[8]  # see _scratch: the unit rotations exp(i motor)
        np.cos(motor_rad, out=turn.real)
        np.sin(motor_rad, out=turn.imag)
        try:
            with np.errstate(invalid="ignore", divide="ignore"):
                for step in self.program[:end] if end < len(self.program) else self.program:
                    step[0](step, rotation, translation, heights, unscaled, turn, motor_rad, scratch)
        finally:
            self._spare_scratch.append(scratch)
        return Evaluation(rotation, translation, heights, unscaled, self.inverse_lengths)

    def _scratch(self, steps: int) -> tuple:
        """Work rows of ``steps`` numbers for the units, reused from call to call (they never leave evaluate).

        Each call takes a set off the spare list and puts it back when done, so
        that threads evaluating at once each have their own.
        """
        spare = self._spare_scratch
        while spare:
            try:
                scratch = spare.pop()
            except IndexError:  # another thread took the last one
                break
            if scratch[0].shape[0] == steps:
                return scratch
        coefficient = np.empty(steps, dtype=complex)
        # along and height are written straight into the real and imaginary parts of the span coefficient
        return (np.empty(steps, dtype=complex), np.empty(steps, dtype=complex), coefficient,
                coefficient.real, coefficient.imag, np.empty(steps), np.empty(steps, dtype=complex),
                np.empty(steps, dtype=complex), np.empty(steps, dtype=complex), np.empty(steps))

    def angles(self, rotation: np.ndarray, motor_rad: np.ndarray) -> np.ndarray:
        """Continuous body angles (S, B) in radians, starting next to pose A (a transposed view)."""
        return self.body_angles(rotation, motor_rad).T

    def body_angles(self, rotation: np.ndarray, motor_rad: np.ndarray) -> np.ndarray:
        """Continuous body angles (B, S) in radians, starting next to pose A."""
        angles = take(rotation.shape)
        steps = rotation.shape[1]
        turning = self.turning
        if len(turning) and steps:
            if len(turning) * steps <= _SMALL:
                # Few numbers: the angle from pose A, which needs no unwrapping while a body turns less than
                # half a turn either way from it (every rocking body), in the fewest numpy calls.
                raw = rotation[turning]
                raw *= self._turning_rotation_a_conjugate
                raw = np.arctan2(raw.imag, raw.real)
                wrapping = np.nonzero(np.abs(raw).max(axis=1) > _WRAP)[0]
                if len(wrapping):
                    raw[wrapping] = _unwrapped(raw[wrapping])
                raw += self._turning_angle_a[:, None]
                angles[turning] = raw
            else:
                self._large_angles(rotation, angles)
        if len(self.linear_bodies):
            angles[self.linear_bodies] = self.linear_offset + self.linear_rate * motor_rad
        for body, carrier, offset, rate in self.relative:
            angles[body] = angles[carrier] + offset + rate * motor_rad
        return angles

    def _large_angles(self, rotation: np.ndarray, angles: np.ndarray) -> None:
        """The turning bodies' angles of body_angles for many bodies, in as few passes over memory as can be."""
        turning = self.turning
        if 2 * len(turning) < len(rotation):
            moving = rotation[turning]
            raw = np.arctan2(moving.imag, moving.real)
        else:  # every body at once (the few placed linearly are overwritten after): no fancy-indexed copies
            raw = np.arctan2(rotation.imag, rotation.real, out=angles)
            turning = None
        # Each step turns by less than half a turn, so only a row whose angles span more than half a turn
        # can wrap across +-pi between two steps; in the mechanisms chacra builds nearly every body rocks
        # well within that, and only the few others are unwrapped.
        wrapping = np.nonzero(raw.max(axis=1) - raw.min(axis=1) > math.pi)[0]
        if len(wrapping):
            raw[wrapping] = _unwrapped(raw[wrapping])
        # whole turns so that every body starts next to its pose A angle
        start = self.compiled.angle_a if turning is None else self._turning_angle_a
        whole = np.rint((start - raw[:, 0]) * (1 / _TAU))
        shifted = np.nonzero(whole)[0]
        if len(shifted):
            raw[shifted] += (_TAU * whole[shifted])[:, None]
        if turning is not None:
            angles[turning] = raw

    def trace(self, motor_rad: np.ndarray) -> Trace:
        """Trace through the motor angles (S,), all steps at once; a lock ends the trace."""
        motor_rad = np.asarray(motor_rad, dtype=float)
        evaluation = self.evaluate(motor_rad)
        steps = solved = len(motor_rad)
        lock = None
        smallest: dict[int, tuple[float, float]] = {}
        if self.dyads and steps:
            unscaled = evaluation.unscaled_sines
            lowest = unscaled.min(axis=1)
            # a dyad that cannot close somewhere has a zero (clamped) sine there, or NaN: only then look for a lock
            if not (lowest >= self._singular_unscaled).all() and not evaluation.heights.min() >= -LOCK_SLACK:
                solved, lock = self._sampled_lock(motor_rad, evaluation)
                if solved:
                    unscaled = unscaled[:, :solved]
                    lowest = unscaled.min(axis=1)
            if solved:
                for d in np.nonzero(lowest < self._singular_unscaled)[0].tolist():
                    at = int(np.argmin(unscaled[d]))
                    smallest[d] = (float(unscaled[d, at] * self.inverse_lengths[d]), float(motor_rad[at]))
                if solved > 1:
                    smallest, solved, lock = self._merge_between_steps(motor_rad[:solved], unscaled, lowest,
                                                                       smallest, solved, lock)
        findings = [lock] if lock is not None else []
        if smallest:
            findings += [Finding("singular", math.degrees(motor), self._names(d), value)
                         for d, (value, motor) in smallest.items()]
            findings.sort(key=lambda f: f.motor_deg)
        if solved < steps:
            motor_rad = motor_rad[:solved]
            rotation, translation = evaluation.rotation[:, :solved], evaluation.translation[:, :solved]
        else:
            rotation, translation = evaluation.rotation, evaluation.translation
        body_angles = _Once(lambda: self.body_angles(rotation, motor_rad))

        def give_back():
            release(body_angles.value)
            evaluation.release()

        return Trace(motor_rad, tuple(findings), "closed-form",
                     angles=lambda: body_angles().T,
                     positions=lambda: _positions(translation),
                     margins=lambda: self._margins(evaluation.sines[:, :solved], motor_rad, smallest),
                     body_angles=body_angles, release=give_back)

    def _merge_between_steps(self, motor_rad, unscaled, lowest, smallest, solved, lock):
        """Add what happens between the sampled steps: an earlier lock, singular configurations."""
        between_lock, between = self._between_steps(motor_rad, unscaled, lowest)
        if between_lock is not None:
            solved, lock = between_lock
            limit = math.radians(lock.motor_deg)
            smallest = {d: value for d, value in smallest.items() if value[1] <= limit}
        for d, (value, motor) in between.items():
            if d not in smallest or value < smallest[d][0]:
                smallest[d] = (value, motor)
        return smallest, solved, lock

    # -- findings --------------------------------------------------------
    def _names(self, dyad: int) -> tuple[str, str]:
        unit = self.dyads[dyad]
        return self.compiled.body_ids[unit.first], self.compiled.body_ids[unit.second]

    def _sampled_lock(self, motor_rad: np.ndarray, evaluation: Evaluation) -> tuple[int, Finding]:
        """The first sampled step where a dyad cannot close, located between it and the step before."""
        blocked = evaluation.blocked()
        step = int(np.argmax(blocked.any(axis=0)))
        if step == 0:
            dyad = int(np.argmax(blocked[:, 0]))
            return 0, Finding("lock", math.degrees(motor_rad[0]), self._names(dyad))
        return step, self._locate_lock(float(motor_rad[step - 1]), float(motor_rad[step]))

    def _locate_lock(self, low: float, high: float) -> Finding:
        """Narrow ``(low, high]`` (radians; ``low`` closes, ``high`` does not) to LOCK_ANGLE_DEG, on grids."""
        dyad = 0
        while True:
            grid = np.linspace(low, high, REFINE_GRID + 1)
            blocked = self.evaluate(grid).blocked()
            first = int(np.argmax(blocked.any(axis=0)))
            if first == 0:  # ``low`` itself blocks by a rounding hair: keep the bracket, report low
                first = 1
            dyad = int(np.argmax(blocked[:, first]))
            low, high = float(grid[first - 1]), float(grid[first])
            if math.degrees(high - low) <= LOCK_ANGLE_DEG:
                return Finding("lock", math.degrees(low), self._names(dyad))

    def _between_steps(self, motor_rad: np.ndarray, unscaled: np.ndarray, lowest: np.ndarray):
        """Refine the intervals where a dyad's sine may dip below SINGULAR_SINE between two steps.

        Parameters
        ----------
        motor_rad : ndarray, shape (S,)
            The sampled motor angles that close.
        unscaled : ndarray, shape (D, S)
            Unscaled transmission sines (see :attr:`Evaluation.unscaled_sines`).
        lowest : ndarray, shape (D,)
            Their smallest value along each row.

        Returns
        -------
        lock : tuple (int, Finding) or None
            Number of steps solved before the first lock found between steps, and the lock.
        singular : dict
            ``{dyad: (smallest sine, motor_rad)}`` found between steps.
        """
        flagged = _flagged_intervals(unscaled, lowest, self._singular_unscaled)
        if flagged is None:
            return None, {}
        dyads, intervals = flagged
        low = motor_rad[intervals].astype(float)
        high = motor_rad[intervals + 1].astype(float)
        best = np.full(len(dyads), np.inf)
        best_motor = low.copy()
        active = np.ones(len(dyads), dtype=bool)
        lock_interval, lock_bracket = None, None
        fractions = np.linspace(0.0, 1.0, REFINE_GRID + 1)
        for _ in range(REFINE_ROUNDS):
            rows = np.nonzero(active)[0]
            if not len(rows):
                break
            grid = low[rows, None] + (high - low)[rows, None] * fractions  # (R, G+1)
            evaluation = self.evaluate(grid.reshape(-1), dyads=int(dyads[rows].max()) + 1)
            signed = evaluation.signed_sines().reshape(len(evaluation.heights), len(rows), -1)
            blocked = evaluation.blocked().reshape(signed.shape).any(axis=0)  # (R, G+1), any dyad evaluated
            values = signed[dyads[rows], np.arange(len(rows))]  # (R, G+1)
            for r, row in enumerate(rows):
                if blocked[r].any() and (lock_interval is None or intervals[row] < lock_interval):
                    first = int(np.argmax(blocked[r]))
                    if first > 0:
                        lock_interval, lock_bracket = int(intervals[row]), (grid[r, first - 1], grid[r, first])
            at = np.argmin(values, axis=1)
            smallest = values[np.arange(len(rows)), at]
            better = smallest < best[rows]
            best[rows[better]] = smallest[better]
            best_motor[rows[better]] = grid[np.arange(len(rows)), at][better]
            # zoom in on the smallest value: the cells on either side of it
            left = np.maximum(at - 1, 0)
            right = np.minimum(at + 1, REFINE_GRID)
            cleared = _grid_bound(values) >= SINGULAR_SINE
            low[rows], high[rows] = grid[np.arange(len(rows)), left], grid[np.arange(len(rows)), right]
            # a row is done when it cannot dip below the threshold, or when its dip is located finely enough
            located = (smallest < SINGULAR_SINE) & (np.degrees(high[rows] - low[rows]) <= SINGULAR_LOCATION_DEG)
            active[rows[located | cleared]] = False
        singular: dict[int, tuple[float, float]] = {}
        for row in np.nonzero(best < SINGULAR_SINE)[0]:
            if lock_interval is not None and intervals[row] >= lock_interval:
                continue
            d = int(dyads[row])
            value = max(float(best[row]), 0.0)
            if d not in singular or value < singular[d][0]:
                singular[d] = (value, float(best_motor[row]))
        if lock_interval is None:
            return None, singular
        return (lock_interval + 1, self._locate_lock(*map(float, lock_bracket))), singular

    def _margins(self, sines: np.ndarray, motor_rad: np.ndarray,
                 refined: dict[int, tuple[float, float]]) -> tuple[DyadMargin, ...]:
        """Each dyad's smallest transmission angle: over the steps, or between them where it was refined."""
        if sines.shape[0] == 0 or sines.shape[1] == 0:
            return ()
        where = np.argmin(sines, axis=1)
        smallest = sines[np.arange(len(where)), where]
        at_rad = motor_rad[where]
        for dyad, (value, motor) in refined.items():
            if value < smallest[dyad]:
                smallest[dyad], at_rad[dyad] = value, motor
        degrees = np.degrees(np.arcsin(np.clip(smallest, 0.0, 1.0))).tolist()
        at = np.degrees(at_rad).tolist()
        joints = self.compiled.joint_ids
        return tuple(DyadMargin(self._names(d), joints[unit.joint], degrees[d], at[d])
                     for d, unit in enumerate(self.dyads))


class _Once:
    """A computation run on first call, its result kept."""

    __slots__ = ("_compute", "_value")

    def __init__(self, compute: Callable[[], np.ndarray]) -> None:
        self._compute = compute
        self._value = None

    def __call__(self) -> np.ndarray:
        if self._value is None:
            self._value = self._compute()
        return self._value

    @property
    def value(self) -> np.ndarray | None:
        """The result if it was computed, else None."""
        return self._value


def _unwrapped(rows: np.ndarray) -> np.ndarray:
    """Angle rows (R, S) made continuous along the steps, each step less than half a turn; the first kept."""
    turns = np.diff(rows, axis=1)
    turns -= _TAU * np.rint(turns * (1 / _TAU))
    result = np.empty(rows.shape)
    result[:, 0] = rows[:, 0]
    np.cumsum(turns, axis=1, out=result[:, 1:])
    result[:, 1:] += rows[:, :1]
    return result


def _positions(translation: np.ndarray) -> np.ndarray:
    """Body translations (S, B, 2) as a view on the complex (B, S) array: no copy."""
    return translation.view(float).reshape(translation.shape[0], translation.shape[1], 2).transpose(1, 0, 2)


def _flagged_intervals(values: np.ndarray, lowest: np.ndarray, threshold: np.ndarray):
    """Rows and intervals (both (F,) int) where ``values`` (R, S) may dip below ``threshold`` (R,) between samples.

    Between samples ``a`` and ``b`` a function whose change per step is at most
    ``L`` stays above ``(a + b - L) / 2``. ``L`` is estimated as the largest
    change over the interval and its two neighbours, times a safety factor:
    a dyad passing its collinear configuration has a V-shaped sine whose
    sampled slope gives it away. ``lowest`` (R,) is each row's minimum.
    """
    if values.shape[1] < 2:
        return None
    # A first look row by row: a row whose smallest value is large compared with its largest step cannot
    # dip. The steps are taken a block of rows at a time, in a buffer that stays in the processor's cache.
    steepest = np.empty(len(values))
    buffer = np.empty((min(_FLAG_BLOCK, len(values)), values.shape[1] - 1))
    for first in range(0, len(values), _FLAG_BLOCK):
        block = values[first:first + _FLAG_BLOCK]
        change = buffer[: len(block)]
        np.subtract(block[:, 1:], block[:, :-1], out=change)
        np.abs(change, out=change)
        change.max(axis=1, out=steepest[first:first + len(block)])
    candidates = np.nonzero(lowest - REFINE_SLOPE_SAFETY * steepest < threshold)[0]
    if not len(candidates):
        return None
    rows = values[candidates]
    change = np.abs(np.diff(rows, axis=1))
    slope = change.copy()
    np.maximum(slope[:, 1:], change[:, :-1], out=slope[:, 1:])
    np.maximum(slope[:, :-1], change[:, 1:], out=slope[:, :-1])
    bound = 0.5 * (rows[:, :-1] + rows[:, 1:] - REFINE_SLOPE_SAFETY * slope)
    row, interval = np.nonzero(bound < threshold[candidates, None])
    if not len(row):
        return None
    return candidates[row], interval


def _grid_bound(values: np.ndarray) -> np.ndarray:
    """A lower bound (R,) of each row's function between its grid points (R, G+1), as in _flagged_intervals."""
    change = np.abs(np.diff(values, axis=1))
    slope = change.copy()
    np.maximum(slope[:, 1:], change[:, :-1], out=slope[:, 1:])
    np.maximum(slope[:, :-1], change[:, 1:], out=slope[:, :-1])
    return (0.5 * (values[:, :-1] + values[:, 1:] - REFINE_SLOPE_SAFETY * slope)).min(axis=1)


_FIXED, _ORIGIN, _MOVING = 0, 1, 2


def _turned(step, rotation, translation, heights, unscaled, turn, motor_rad, scratch) -> None:
    """Run a compiled crank or geared unit on every step (see ClosedFormSolver._compile_turned)."""
    _, kind, known, point, body, body_point, start, rate, carrier = step
    row = rotation[body]
    if rate == 1.0:
        np.multiply(turn, start, out=row)
    elif rate == -1.0:
        np.multiply(turn.conj(), start, out=row)
    elif rate == 0.0:
        row[:] = start
    else:
        np.multiply(motor_rad, 1j * rate, out=row)
        np.exp(row, out=row)
        row *= start
    if carrier >= 0:
        row *= rotation[carrier]
    place = translation[body]
    if kind == _MOVING:
        position = rotation[known] * point
        position += translation[known]
    elif kind == _ORIGIN:
        position = translation[known]
    else:
        position = point
    if body_point == 0:
        place[:] = position
    else:
        np.multiply(row, body_point, out=place)
        np.subtract(position, place, out=place)


def _dyad(step, rotation, translation, heights, unscaled, turn, motor_rad, scratch,
          multiply=np.multiply, subtract=np.subtract, divide=np.divide, absolute=np.absolute,
          maximum=np.maximum, sqrt=np.sqrt) -> None:
    """Run a compiled dyad on every step (see ClosedFormSolver._compile_dyad).

    The ufuncs are default arguments: each is used some twenty times per call,
    and a local is found faster than a module attribute.
    """
    (_, start_kind, start_body, start_point, end_kind, end_body, end_point, half_difference, first_squared,
     branch, index, first, first_inverse, first_point, second, second_inverse, second_point) = step
    span, reach, coefficient, along, height, work, start, end, _, squared = scratch
    if start_kind == _MOVING:
        multiply(rotation[start_body], start_point, out=start)
        start += translation[start_body]
    elif start_kind == _ORIGIN:
        start = translation[start_body]
    else:
        start = start_point
    if end_kind == _MOVING:
        multiply(rotation[end_body], end_point, out=end)
        end += translation[end_body]
    elif end_kind == _ORIGIN:
        end = translation[end_body]
    else:
        end = end_point
    subtract(end, start, out=span)
    absolute(span, out=squared)
    squared *= squared
    # the meeting pin is start + span * (along + i * branch * height), along the span and square to it
    divide(half_difference, squared, out=along)
    along += 0.5
    row = heights[index]
    divide(first_squared, squared, out=row)
    multiply(along, along, out=work)
    row -= work
    # a dyad that cannot close (row < 0) is placed collinear; the lock is reported from ``heights``
    maximum(row, 0.0, out=height)
    sqrt(height, out=height)
    multiply(squared, height, out=unscaled[index])  # the transmission sine times both lengths
    if branch != 1.0:
        height *= branch
    multiply(span, coefficient, out=reach)
    turned = rotation[first]
    multiply(reach, first_inverse, out=turned)
    place = translation[first]
    if first_point == 0:
        place[:] = start
    else:
        multiply(turned, first_point, out=place)
        subtract(start, place, out=place)
    reach -= span  # from the second pin to the meeting pin
    turned = rotation[second]
    multiply(reach, second_inverse, out=turned)
    place = translation[second]
    if second_point == 0:
        place[:] = end
    else:
        multiply(turned, second_point, out=place)
        subtract(end, place, out=place)


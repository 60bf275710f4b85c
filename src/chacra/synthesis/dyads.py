"""The rotor dyad, vectorized over candidates and motor samples.

A rotor (a child turning about a pin, or a connector's first bar) is driven
through bar L by the end of a driving arm (a crank or a rocker's arm K).
Its attachment point ``x`` lies on the circle of radius ``|x_a - pivot|``
about ``pivot`` and at distance L from the arm's end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["RotorMotion", "RotorMeeting", "drive_rotor", "meet_rotor", "circle_meet", "circle_meet_raw", "finite", "elided", "times",
           "CHUNK_ROWS"]

_LARGEST = np.finfo(float).max


def finite(values: np.ndarray, nan: float = 0.0) -> np.ndarray:
    """``numpy.nan_to_num(values, nan=nan)`` for float arrays, at a fraction of its cost: NaN becomes
    ``nan``, infinities the largest finite floats."""
    result = np.where(values == values, values, nan)  # NaN alone differs from itself
    return np.clip(result, -_LARGEST, _LARGEST, out=result)


def circle_meet(first_centre, first_radius, second_centre, second_radius, branch):
    """Meeting point of two circles, arrays broadcast; also the squared height and the sine at the meeting.

    ``branch`` (+1 / -1) picks the side of the line from the first centre to the second.
    """
    meeting, height_squared, sine = circle_meet_raw(first_centre, first_radius, second_centre, second_radius, branch)
    return meeting, finite(height_squared, nan=-1.0), finite(sine, nan=0.0)


def circle_meet_raw(first_centre, first_radius, second_centre, second_radius, branch):
    """:func:`circle_meet` before its squared height and sine are made finite (NaN or infinite where the circles
    never meet or the centres coincide): for a caller whose tests give the same verdicts on those values."""
    span = second_centre - first_centre
    span_squared = np.abs(span) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        along = 0.5 + 0.5 * (first_radius ** 2 - second_radius ** 2) / span_squared
        height_squared = first_radius ** 2 / span_squared - along ** 2
        height = np.sqrt(np.maximum(height_squared, 0.0))
        meeting = first_centre + span * (along + 1j * branch * height)
        sine = span_squared * height / (first_radius * second_radius)
    return meeting, height_squared, sine


def side_of(first_centre, second_centre, point):
    """+1 where ``point`` is left of the line from the first centre to the second, else -1."""
    return np.where((np.conj(second_centre - first_centre) * (point - first_centre)).imag >= 0, 1.0, -1.0)


def _unwrapped(angles: np.ndarray) -> np.ndarray:
    """Angles (N, S) made continuous along axis 1 (cheaper than numpy.unwrap)."""
    steps = angles[:, 1:] - angles[:, :-1]
    turns = steps / (2 * np.pi)
    np.rint(turns, out=turns)
    turns *= 2 * np.pi
    steps -= turns
    result = np.empty_like(angles)
    result[:, 0] = angles[:, 0]
    np.cumsum(steps, axis=1, out=result[:, 1:])
    result[:, 1:] += angles[:, :1]
    return result


@dataclass(frozen=True, eq=False)
class RotorMotion:
    """Result for N candidates over S motor samples.

    Attributes
    ----------
    valid : ndarray of bool, shape (N,)
        Closes everywhere, reaches pose b on its branch, moves monotonically between the poses.
    margin_deg : ndarray, shape (N,)
        Smallest transmission angle at ``x`` over the cycle.
    sweep : ndarray, shape (N, S)
        Rotor rotation from pose a at each sample (radians).
    branch : ndarray, shape (N,)
    """

    valid: np.ndarray
    margin_deg: np.ndarray
    sweep: np.ndarray
    branch: np.ndarray


@dataclass(frozen=True, eq=False)
class RotorMeeting:
    """Where bar L holds N rotors at every motor sample: the first half of :func:`drive_rotor`.

    Attributes
    ----------
    hopeful : ndarray of bool, shape (N,)
        Closes at every sample, starts in pose a and reaches pose b (with a minimum margin, also keeps
        it and, unless asked not to check, does not clearly turn both ways): the rows whose sweep may
        make them valid.
    margin_deg : ndarray, shape (N,)
        Smallest transmission angle at ``x`` over the cycle.
    branch : ndarray, shape (N,)
    offsets : complex ndarray, shape (N, S)
        The attachment point less the rotor's pivot at every sample.
    start : complex ndarray, shape (N, 1)
        The same in pose a, ``x_a - pivot``.
    """

    hopeful: np.ndarray
    margin_deg: np.ndarray
    branch: np.ndarray
    offsets: np.ndarray
    start: np.ndarray

    def sweeps(self, rows: np.ndarray, pose_b_index: int, monotonic_slack: float = 1e-9):
        """The sweep of the rotors ``rows`` (int array, (n,)) and whether each moves monotonically between the poses.

        Returns
        -------
        moves : ndarray of bool, shape (n,)
            Its rotation from pose a runs one way to pose b (and more than a microradian), then back.
        sweep : ndarray, shape (n, S)
            Rotor rotation from pose a at each sample (radians), row by row the same for any ``rows``.
        """
        turned = self.offsets[rows] / self.start[rows]
        sweep = _unwrapped(np.arctan2(turned.imag, turned.real))
        total = sweep[:, pose_b_index]
        steps = sweep[:, 1:] - sweep[:, :-1]
        steps *= np.sign(total)[:, None]
        slack = monotonic_slack * np.maximum(np.abs(total), 1e-9)[:, None]
        monotonic = (np.logical_and.reduce(steps[:, :pose_b_index] >= -slack, axis=1)
                     & np.logical_and.reduce(steps[:, pose_b_index:] <= slack, axis=1))
        return monotonic & (np.abs(total) > 1e-6), sweep


def meet_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index: int, monotonic_slack: float = 1e-9,
               min_margin_deg: float | None = None, both_ways: bool = True,
               call_rows: int | None = None) -> RotorMeeting:
    """The first half of :func:`drive_rotor` (same parameters): where bar L holds each rotor, and its margin.

    :func:`drive_rotor` is ``meet_rotor`` and then :meth:`RotorMeeting.sweeps` of the hopeful rows; a
    caller that needs the sweeps of a few rows only (the best by margin, say) asks for those, and may
    pass ``both_ways=False``: rows that turn both ways are then left hopeful (their sweeps say they do
    not move monotonically), which saves the screen when most rows are never swept. ``call_rows``: the
    rows are some of a call of that many, whose numbers they get (numpy computes a large call's products
    in another order, see :func:`elided`).
    """
    rows = arm_end.shape[0]
    swapped = elided((rows if call_rows is None else call_rows, arm_end.shape[1]))
    if not swapped or rows <= CHUNK_ROWS:
        return _meet(pivot, x_a, x_b, arm_end, coupler, pose_b_index, monotonic_slack, min_margin_deg, both_ways,
                     swapped)
    # a large call a few rows at a time (each row's numbers are its own): its temporaries stay small, where
    # whole they would each take fresh pages from the system; the numbers are those of the whole call
    offsets = np.empty(arm_end.shape, dtype=complex)
    parts = []
    for first in range(0, rows, CHUNK_ROWS):
        part = slice(first, first + CHUNK_ROWS)
        met = _meet(pivot[part], x_a[part], x_b[part], arm_end[part], coupler[part], pose_b_index, monotonic_slack,
                    min_margin_deg, both_ways, swapped)
        offsets[part] = met.offsets
        parts.append(met)
    hopeful, margin, branch, start = (np.concatenate([getattr(met, name) for met in parts])
                                      for name in ("hopeful", "margin_deg", "branch", "start"))
    return RotorMeeting(hopeful, margin, branch, offsets, start)


#: numpy multiplies a temporary array of at least this many bytes in place (``a * temporary`` as
#: ``temporary *= a``, NPY_MIN_ELIDE_BYTES, when ``a`` has the temporary's shape); for complex numbers the
#: product's last bits depend on the order
_ELIDE_BYTES = 256 * 1024
#: rows a large :func:`meet_rotor` call meets at once (complex temporaries of 64 x 121 samples: 124 kB, below
#: the 128 kB beyond which an allocation takes fresh pages from the system)
CHUNK_ROWS = 64


def elided(shape) -> bool:
    """Whether numpy computes ``a * b`` for a temporary complex ``b`` of this shape as ``b * a`` (in place)."""
    return math.prod(shape) * 16 >= _ELIDE_BYTES


def times(first, temporary, swapped: bool):
    """``first * temporary`` (both of one shape) as numpy computes it for a temporary of the whole call's size
    (``swapped``: see :func:`elided`), on a part of its rows."""
    return np.multiply(temporary, first, out=temporary) if swapped else first * temporary


def _meet(pivot, x_a, x_b, arm_end, coupler, pose_b_index, monotonic_slack, min_margin_deg, both_ways,
          swapped: bool) -> RotorMeeting:
    """:func:`meet_rotor` of some rows, computing as numpy does for a call whose temporaries are elided
    (``swapped``) or not."""
    pivot, x_a, x_b = pivot[:, None], x_a[:, None], x_b[:, None]
    start = x_a - pivot
    radius = np.abs(start)
    span = arm_end - pivot
    # side_of(pivot, arm_end[:, :1], x_a), then circle_meet without its arrays made finite: NaN and
    # infinities give the same verdicts (a NaN height fails to close either way; sines are >= 0 or NaN,
    # and a NaN minimum becomes 0 as before)
    branch = np.where((np.conj(span[:, :1]) * start).imag >= 0, 1.0, -1.0)
    span_squared = np.abs(span)
    span_squared *= span_squared
    radius_squared = radius ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        along = (0.5 * (radius_squared - coupler[:, None] ** 2)) / span_squared
        along += 0.5
        height_squared = radius_squared / span_squared
        height_squared -= along ** 2
        height = np.maximum(height_squared, 0.0)
        np.sqrt(height, out=height)
        x = pivot + times(span, along + 1j * branch * height, swapped)
        sine = span_squared * height  # times the sine: its rows' own factors divide it below
    closes = np.minimum.reduce(height_squared, axis=1) > 0  # (the ndarray.min of the same reduction)
    scale = 1e-6 * (1.0 + np.abs(x_b[:, 0]))
    arrives = np.abs(x[:, pose_b_index] - x_b[:, 0]) < scale
    starts = np.abs(x[:, 0] - x_a[:, 0]) < scale
    factor = radius[:, 0] * coupler
    if np.logical_and.reduce((factor > 0) & (factor < np.inf)):
        # dividing by a positive finite number is monotonic, rounding included: the least of the quotients is
        # the quotient of the least (NaN stays NaN; nothing here divides by zero)
        least = np.minimum.reduce(sine, axis=1) / factor
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            least = np.minimum.reduce(sine / factor[:, None], axis=1)
    least[least != least] = 0.0  # NaN (a row that never closes): as finite(sine) did before the minimum
    margin = np.degrees(np.arcsin(np.minimum(np.maximum(least, 0.0), 1.0)))
    hopeful = closes & arrives & starts
    offsets = x - pivot
    if min_margin_deg is not None:
        hopeful &= margin >= min_margin_deg
    if min_margin_deg is not None and both_ways and np.count_nonzero(hopeful):
        if hopeful.all():  # (every row: the same values without a copy)
            hopeful[:] = ~_turns_both_ways(offsets, radius[:, 0], pose_b_index, monotonic_slack)
        else:
            hopeful[hopeful] = ~_turns_both_ways(offsets[hopeful], radius[hopeful, 0], pose_b_index,
                                                 monotonic_slack)
    return RotorMeeting(hopeful, margin, branch[:, 0], offsets, start)


def drive_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index: int, monotonic_slack: float = 1e-9,
                min_margin_deg: float | None = None) -> RotorMotion:
    """Drive rotors through bars of length ``coupler`` from arm ends ``arm_end``.

    Parameters
    ----------
    pivot, x_a, x_b : complex arrays, shape (N,)
        Rotor pivot and attachment point in poses a and b (parent frame).
    arm_end : complex array, shape (N, S)
        The driving arm's end at every motor sample; sample 0 is pose a.
    coupler : array, shape (N,)
    pose_b_index : int
        The sample at which the motor reaches pose b.
    min_margin_deg : float, optional
        When given, only rows that may be valid with at least this margin get their sweep (the others
        are marked not valid, their sweep NaN): rows that fail to close, miss a pose, keep a smaller
        margin, or whose rotor clearly turns both ways on its way to pose b (or back) are not unwrapped.
        ``valid & (margin_deg >= min_margin_deg)`` and the sweep of those rows are the same as without.
    """
    meeting = meet_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index, monotonic_slack, min_margin_deg)
    valid = meeting.hopeful
    if min_margin_deg is None or valid.all():
        moves, sweep = meeting.sweeps(slice(None), pose_b_index, monotonic_slack)
        return RotorMotion(valid & moves, meeting.margin_deg, sweep, meeting.branch)
    rows = np.flatnonzero(valid)
    moves, sweep = meeting.sweeps(rows, pose_b_index, monotonic_slack)
    valid[rows] = moves
    full = np.full(arm_end.shape, np.nan)
    full[rows] = sweep
    return RotorMotion(valid, meeting.margin_deg, full, meeting.branch)


def _turns_both_ways(offsets: np.ndarray, radius: np.ndarray, pose_b_index: int, slack: float) -> np.ndarray:
    """Rows (N,) whose rotor clearly turns one way and the other way between pose a and pose b (or back).

    ``offsets`` (N, S) are the attachment point less the pivot, ``radius`` (N,) their length. A step's
    cross product has the sign of its turn and is at most ``|turn| radius^2``. :func:`drive_rotor`'s
    monotonic test allows steps against the motion of ``slack |total|``, and ``|total|`` (the unwrapped
    turn to pose b, each step below half a turn) is below ``pi (S - 1)``: a row with one step whose cross
    product exceeds twice that bound times ``radius^2`` and another as far below it turns clearly both
    ways, whichever way its total goes, and can never pass that test.
    """
    real, imag = offsets.real, offsets.imag
    cross = real[:, :-1] * imag[:, 1:]
    cross -= imag[:, :-1] * real[:, 1:]
    clear = (2.0 * slack * math.pi * offsets.shape[1] + 1e-12) * (1.0 + 1e-9) * (radius * radius)
    if not 0 < pose_b_index < cross.shape[1]:  # no way out or no way back: one direction throughout
        return (cross.max(axis=1, initial=-np.inf) > clear) & (cross.min(axis=1, initial=np.inf) < -clear)
    out, back = cross[:, :pose_b_index], cross[:, pose_b_index:]  # on the way back the rotor turns the other way
    ahead = (np.maximum.reduce(out, axis=1) > clear) | (np.minimum.reduce(back, axis=1) < -clear)
    astern = (np.minimum.reduce(out, axis=1) < -clear) | (np.maximum.reduce(back, axis=1) > clear)
    return ahead & astern

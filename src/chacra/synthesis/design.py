"""Automatic structure design (§4, §5): from a twice-posed character to a mechanism.

For every connection, parent to child, chacra picks a connector (pin or two
bars), then a trimmer whose bar L pulls the connector's rotor (the child
about its pin, or the connector's first bar) between the poses, driven
either by the motor's crank on the root or by an arm K fixed to the
parent's rocker. A part with children carries such a rocker: a propagator
(M, N) that turns it from the motion between the part and its own parent,
alpha away from collinearity. Every candidate is simulated over the whole
motor turn (vectorized over candidates and motor samples) and the one with
the largest margins is kept; the result is verified before it is returned.
"""

from __future__ import annotations

import copy
import functools
import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from chacra.errors import DesignError
from chacra.geometry import regular_samples
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.model import Character, Connection
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis.batches import ranked_batches
from chacra.synthesis.buildable import cheapest_fix
from chacra.synthesis.connectors import Connector, connector_frames, find_connectors, relative_frames
from chacra.synthesis.dyads import CHUNK_ROWS, circle_meet_raw, elided, meet_rotor, side_of
from chacra.synthesis.frames import Frame, apply, compose, invert, to_complex
from chacra.synthesis.gears import GearSpec, GearTrain, plan_gear_train
from chacra.synthesis.propagators import Propagator, propagator
from chacra.synthesis.regions import DEFAULT_REACH, connection_regions
from chacra.synthesis.trimmers import crank_directions, offset_bounds, offset_bounds_toward, trimmer_lengths

__all__ = ["DesignOptions", "Placement", "Rocker", "Structure", "synthesize"]

_RELAXED_ARM = 1.0  # mm: with allow_unbuildable, the shortest arm the search still keeps
_COMFORTABLE = 2.0  # arms this many times the hardware's minimum are long enough: margins count more beyond
_SATISFIED = 1.1  # once an option's arms are all this many times the minimum, no further options are tried
_LEVER_COST = 0.3  # mm of arm a lever must win for each mm it sticks out of its part
_LAG_COST = 30.0  # score lost per unit of the largest lag of a child's progress behind (or ahead of) its parent's
_LEVER_PER_MM = 0.06  # score a trimmer's lever costs per mm beyond its part: 10 mm shorter outweighs the margins
_OPTIONS_BATCH = 8  # rocker options compared before the best of them is tried (more only if it fails)
_ROCKER_PIVOTS = 2  # pairs of propagator pivots tried for a rocker besides bar L's pin and the arm's pivot
_LEVER_DIRECTIONS = 16
_SMALL_TURN = 10.0  # degrees: a child turning less gets no trimmer because it hardly moves, not because it turns far
_LEVER_REACH = (0.6, 0.8, 1.0, 1.35)  # levers reach this many times the radius a long enough arm needs
_LEVER_UNITS = np.exp(1j * np.linspace(0.0, 2 * math.pi, _LEVER_DIRECTIONS, endpoint=False))  # levers' directions
_LEVER_LONGEST = (15.0, 0.3)  # a lever sticks out at most the larger of 15 mm and 0.3 times its part's size
_AROUND_UNITS = np.exp(1j * np.linspace(0, 2 * math.pi, 12, endpoint=False))  # rocker pivots around a part's pin
_ATTACH_SAMPLES = 40
_PIVOT_SAMPLES = 60
_ARM_ANGLES = 36  # offsets tried all around when no interval of offsets works whole
_ARM_FRACTIONS = (0.5, 0.25, 0.75)  # where in the interval of offsets (low to high) arm K is tried
_TWO_BAR_CANDIDATES = 3
# the offsets of arm K from bar M tried all around, (offsets, 1): half a step off bar M's direction, so that an arm
# never lies exactly along M or against it (a rocker whose three holes are in line is a degenerate plate)
_OFFSETS = ((np.arange(_ARM_ANGLES) + 0.5) * (2 * math.pi / _ARM_ANGLES))[:, None]
_OFFSET_TURNS = np.exp(1j * _OFFSETS)
_FRACTIONS = np.array(_ARM_FRACTIONS)[:, None]
_SMALL_GEARS = GearSpec(1.25, 20)  # the gears of a crowded root


@dataclass(frozen=True)
class DesignOptions:
    """Options of :func:`chacra.design`.

    Attributes
    ----------
    alpha_deg : float
        Safety angle of the propagators (the paper found 20 to 50 degrees good).
    seed : int
        Seed of the sampling: the same input and seed give the same mechanism.
    min_transmission_deg : float
        No passively driven dyad of an accepted design has a smaller transmission angle.
    samples : int
        Motor samples per turn used while searching (the result is verified at 360).
    breadth : int
        How many candidates per connection are kept for backtracking.
    out_of_phase : tuple of str
        Children of the root whose limb runs half a turn out of phase: it starts in
        its pose b and reaches pose a when the others reach pose b (applied by
        :func:`chacra.synthesis.report.design_with_report`).
    gears : GearSpec
        Module and crank-gear teeth of the gear train of a root with several children.
    hardware : Hardware
        Pins and holes: every arm, bar and part keeps its holes at least
        ``hardware.min_hole_distance`` apart.
    alpha_min_deg, alpha_max_deg : float
        The range within which each rocker's safety angle is chosen (``alpha_deg`` is tried first).
    levers : bool
        Whether a part too short for a long enough arm may get a lever: an attachment point beyond
        its outline, on a tab of its physical part.
    allow_unbuildable : bool
        When no design keeps every hole far enough apart, return the best one anyway (with the
        problems listed in the report) instead of raising :class:`DesignError`.
    rocker_pivots : bool
        Whether a part's rocker may turn on its own pin, away from where bar L holds the part
        (False: always on bar L's pin).
    """

    alpha_deg: float = DESIGN_DEFAULTS.alpha
    seed: int = 0
    min_transmission_deg: float = DESIGN_DEFAULTS.min_transmission
    samples: int = 120
    breadth: int = 3
    out_of_phase: tuple[str, ...] = ()
    gears: GearSpec = field(default_factory=GearSpec)
    hardware: Hardware = DEFAULT_HARDWARE
    alpha_min_deg: float = DESIGN_DEFAULTS.alpha_min
    alpha_max_deg: float = DESIGN_DEFAULTS.alpha_max
    levers: bool = True
    allow_unbuildable: bool = False
    rocker_pivots: bool = True

    def alphas(self) -> list[float]:
        """The safety angles tried for a rocker, degrees: ``alpha_deg`` first, then across the range."""
        low, high = min(self.alpha_min_deg, self.alpha_deg), max(self.alpha_max_deg, self.alpha_deg)
        tried = [self.alpha_deg, high, 0.5 * (self.alpha_deg + high), low]
        # a propagator keeps about alpha as its transmission angle: below the minimum it is refused anyway
        usable = [a for a in tried if low <= a <= high and (a >= self.min_transmission_deg or a == self.alpha_deg)]
        return list(dict.fromkeys(round(a, 6) for a in usable))


@dataclass(frozen=True, eq=False)
class Placement:
    """How one child is connected to and driven from its parent (points in the parent's frame unless noted).

    Attributes
    ----------
    connection : Connection
    connector : Connector
    attach_a, attach_b : complex
        Where bar L attaches to the rotor (the child, or the connector's first bar), in poses a and b.
    rocker_pivot : complex
        Where the child's own rocker turns, in the child's frame (for a pin, the same point as L's;
        for two bars, the first bar's tip).
    driver_pivot : complex
        Pivot of the driving arm on the parent: the crank's axle or the parent's rocker pivot.
    arm_length : float
        Crank or arm K (mm).
    arm_direction_a : complex
        Unit direction of the arm in pose a (parent frame).
    arm_offset : float or None
        For an arm on a rocker, its angle from the rocker's bar M (radians); None for the crank.
    arm_turn : float
        For a crank, +1 when it turns with the motor, -1 against it (through gears).
    coupler_length : float
        Bar L (mm).
    frames : tuple of complex arrays, shape (S+1,)
        The child's frame in the parent's frame at every motor sample.
    margin_deg : float
        Smallest transmission angle of the rotor dyad over the turn.
    progress : ndarray, shape (S+1,)
        How far the child has moved from pose a (0) to pose b (1) at every motor sample.
    score : float
    """

    connection: Connection
    connector: Connector
    attach_a: complex
    attach_b: complex
    rocker_pivot: complex
    driver_pivot: complex
    arm_length: float
    arm_direction_a: complex
    arm_offset: float | None
    coupler_length: float
    frames: Frame
    margin_deg: float
    progress: np.ndarray
    score: float
    arm_turn: float = 1.0
    shortest_arm: float = math.inf
    lever_mm: float = 0.0
    attach_child: complex | None = None  # where bar L holds the child, child frame (None: on a connector bar)


@dataclass(frozen=True, eq=False)
class Rocker:
    """The propagator that turns a part's rocker, with the rocker's bar M direction in the part's frame."""

    component: str
    propagator: Propagator
    direction: np.ndarray  # (S+1,) complex, unit, in the component's frame
    margin_deg: float
    alpha_deg: float = DESIGN_DEFAULTS.alpha
    anchor: complex = 0j  # bar N's pivot on the parent (parent frame)
    levers: tuple[float, float] = (0.0, 0.0)  # how far M's pivot and N's pivot lie beyond their parts' outlines


@dataclass(frozen=True, eq=False)
class Structure:
    """Every decision of a design: the motor samples, a placement per connection, a rocker per inner part."""

    motor: np.ndarray  # (S+1,) motor samples, radians; sample S/2 is pose b
    pose_b_index: int
    placements: dict[str, Placement] = field(default_factory=dict)  # by child id
    rockers: dict[str, Rocker] = field(default_factory=dict)  # by component id
    gear_train: GearTrain | None = None

    def copy(self) -> Structure:
        return Structure(self.motor, self.pose_b_index, dict(self.placements), dict(self.rockers), self.gear_train)

    @property
    def motor_b(self) -> float:
        return float(self.motor[self.pose_b_index])


def no_connector_reason(character: Character, connection: Connection, regions, pole) -> tuple[str, str]:
    """Why no connector reaches pose b, and what to change."""
    parent, child = connection.parent, connection.child
    if regions.default:  # parts drawn apart: the likely cause, in the drawing's terms
        gap = shapely.distance(shapely.Polygon(character.outline_in_pose(parent, "a")),
                               shapely.Polygon(character.outline_in_pose(child, "a")))
        if gap > DEFAULT_REACH:
            return (f"no connector reaches pose b: {child} does not touch {parent} in pose a (they are {gap:.0f} mm "
                    f"apart)", f"draw {child} overlapping {parent} where they join, or mark where they may join")
    frame_a, frame_b = relative_frames(character, connection)
    hull = regions.child.convex_hull
    centre = complex(hull.centroid.x, hull.centroid.y) if not hull.is_empty else 0j
    moved = abs(apply(frame_b, centre) - apply(frame_a, centre))
    if pole is None:
        detail = f"the child slides {moved:.0f} mm without turning, and no two parallel bars fit in the regions"
    else:
        detail = (f"the child turns about ({pole.real:.1f}, {pole.imag:.1f}), outside the regions, and no two "
                  f"bars between the regions carry it there (the parts move {moved:.0f} mm apart)")
    return f"no connector reaches pose b: {detail}", "enlarge the regions or bring pose b closer"


@functools.lru_cache(maxsize=16)
def _unit_steps(count: int) -> np.ndarray:
    """``np.linspace(0.0, 1.0, count)``, made once per count (read only)."""
    steps = np.linspace(0.0, 1.0, count)
    steps.flags.writeable = False
    return steps


def _half_turn_samples(motor_b: np.ndarray, samples: int) -> np.ndarray:
    """Motor samples (N, samples+1): 0 to motor_b, then on to a full turn; sample samples/2 is pose b."""
    half = samples // 2
    forward = _unit_steps(half + 1)[None, :] * motor_b[:, None]
    backward = motor_b[:, None] + _unit_steps(half + 1)[None, 1:] * (2 * math.pi - motor_b[:, None])
    return np.concatenate([forward, backward], axis=1)


_LEVERS = (1.0, 0.6, 1.4, 1.8)  # where L may hold a connector's first bar, as fractions of its length


@dataclass(frozen=True, eq=False)
class AttachPoints:
    """Candidate points for bar L on the rotor, in the parent frame in poses a and b.

    Attributes
    ----------
    attach_a, attach_b : complex arrays (n,)
    rocker_pivots : complex array (n,)
        The child's rocker pivot for each (child frame).
    clearance : array (n,)
        Distance from each point to the rotor's other holes (mm).
    lever : array (n,)
        How far each point lies beyond the child's outline (0 on the part).
    """

    attach_a: np.ndarray
    attach_b: np.ndarray
    rocker_pivots: np.ndarray
    clearance: np.ndarray
    lever: np.ndarray

    def take(self, which) -> AttachPoints:
        return AttachPoints(*(v[which] for v in (self.attach_a, self.attach_b, self.rocker_pivots, self.clearance,
                                                  self.lever)))


def _nearest(points: np.ndarray, holes) -> np.ndarray:
    """Distance from each point (n,) to the nearest of ``holes`` (complex), inf when there are none."""
    holes = np.asarray(list(holes), dtype=complex)
    if not len(holes):
        return np.full(len(points), np.inf)
    return np.abs(points[:, None] - holes[None, :]).min(axis=1)


def _outside(outline: np.ndarray, points: np.ndarray, polygon: shapely.Polygon | None = None) -> np.ndarray:
    """How far each point (complex, (n,)) lies outside the polygon ``outline`` (0 inside).

    ``polygon``, when given, is ``shapely.Polygon(outline)`` made once by the caller.
    """
    polygon = shapely.Polygon(outline) if polygon is None else polygon
    # points from one (n, 2) array: made in half the time of points(x, y), the same points
    return shapely.distance(polygon, shapely.points(np.column_stack([points.real, points.imag])))


def _longest_lever(outline: np.ndarray) -> float:
    """How far a lever may stick out of a part: a tab, not a second part (see ``_LEVER_LONGEST``)."""
    size = float(np.ptp(np.asarray(outline, dtype=float), axis=0).max())
    return max(_LEVER_LONGEST[0], _LEVER_LONGEST[1] * size)


def _lever_points(outline: np.ndarray, tip: complex, reach: float) -> np.ndarray:
    """Points at ``reach`` (and a third further) from the joint, all around it: the ends of levers.

    Which direction works depends on where the driving arm can sit, so every direction is offered;
    the caller keeps those beyond the outline.
    """
    return np.concatenate([tip + _LEVER_UNITS * reach * factor for factor in _LEVER_REACH])


def _attach_points(character: Character, connector: Connector, frame_a: Frame, frame_b: Frame,
                   holes: list[complex], lever_reach: float | None = None,
                   polygon: shapely.Polygon | None = None, samples: np.ndarray | None = None,
                   longest: float | None = None) -> AttachPoints:
    """Candidate points for bar L, each with how far it is from the rotor's other holes.

    Anywhere on the child for a pin (its other holes: the pin and the pins to its own children,
    ``holes``, child frame); with ``lever_reach``, only points beyond its outline at about that
    distance from the pin (a lever). For two bars, along the first bar (at its tip or as a lever).
    ``polygon``, ``samples`` (the outline's :data:`_ATTACH_SAMPLES` regular samples) and ``longest``
    (:func:`_longest_lever` of the outline), when given, are the caller's, made once.
    """
    if connector.kind == "pin":
        outline = character.component(connector.child).outline
        if lever_reach is None:
            points = to_complex(regular_samples(outline, _ATTACH_SAMPLES)) if samples is None else samples
            lever = np.zeros(len(points))
        else:
            points = _lever_points(outline, connector.tip, lever_reach)
            lever = _outside(outline, points, polygon)
            usable = (lever > 0) & (lever <= (_longest_lever(outline) if longest is None else longest))
            points, lever = points[usable], lever[usable]
        clearance = np.minimum(np.abs(points - connector.tip), _nearest(points, holes))
        return AttachPoints(apply(frame_a, points), apply(frame_b, points), points, clearance, lever)
    tip_a = apply(frame_a, connector.tip)
    fractions = np.array(_LEVERS)
    levers = connector.pivot + fractions * (tip_a - connector.pivot)
    clearance = np.abs(levers - connector.pivot)
    clearance = np.where(fractions == 1.0, clearance, np.minimum(clearance, np.abs(levers - tip_a)))
    turned = connector.pivot + np.exp(1j * connector.sweep) * (levers - connector.pivot)
    return AttachPoints(levers, turned, np.full(len(levers), connector.tip), clearance, np.zeros(len(levers)))


_SIMULATED = 400  # crank candidates per connector that are simulated over the whole turn
_SIMULATED_ARMS = 48  # arm candidates per call, ranked first by their arms and transmission at the poses


def _offset_bounds_of(point_sets: list[AttachPoints], o: complex, rocker_a: complex, rocker_b: complex):
    """:func:`offset_bounds` of several sets of attach points, in one call: a list of (low, high, finite)."""
    if len(point_sets) <= 1:
        return [offset_bounds(o, rocker_a, rocker_b, p.attach_a, p.attach_b) for p in point_sets]
    low, high, finite = offset_bounds(o, rocker_a, rocker_b, np.concatenate([p.attach_a for p in point_sets]),
                                      np.concatenate([p.attach_b for p in point_sets]))
    ends = list(itertools.accumulate(len(p.attach_a) for p in point_sets))
    return [(low[first:last], high[first:last], finite[first:last]) for first, last in zip([0] + ends[:-1], ends)]


class _ArmGrid:
    """Arm K's candidates for a connector: a block (k, n) of a stage's arrays, offset j of K from bar M and
    attach point i (rows ``rows`` and columns ``columns`` of each array of ``arrays``, by name).

    ``gamma`` is the offset, ``turn`` K's turn from bar M (half a turn more where K's length comes out
    negative, ``flip``; ``sign`` -1 there), ``size`` K's length, ``direction_b`` K's direction in pose b
    before the flip, ``end_a`` K's end in pose a, ``coupler`` bar L, ``shortest`` the shortest of K, L,
    the point's clearance and K's end from bar M's far hole; ``keep`` where K is finite and between 1 mm and
    twice the character's extent, ``fits`` where L is longer than 1 mm.

    The block's elements are read where they are, without views of every array (:meth:`view` of one array,
    :meth:`at` of the candidates at some flat positions of the block: those of the block's ``ravel()``).
    """

    __slots__ = ("arrays", "rows", "columns", "shape", "width", "first")

    def __init__(self, arrays: dict[str, np.ndarray], rows: slice, columns: slice) -> None:
        self.arrays, self.rows, self.columns = arrays, rows, columns
        height, width = arrays["keep"].shape
        first_row, last_row, _ = rows.indices(height)
        first_column, last_column, _ = columns.indices(width)
        self.shape = (last_row - first_row, last_column - first_column)
        self.width, self.first = width, first_row * width + first_column

    def view(self, name: str) -> np.ndarray:
        """The block of one array (k, n), a view."""
        return self.arrays[name][self.rows, self.columns]

    def locate(self, positions: np.ndarray) -> np.ndarray:
        """Where the block's flat positions (its ``ravel()`` order) are in the whole (contiguous) arrays."""
        columns = self.shape[1]
        return self.first + (positions // columns) * self.width + positions % columns

    def at(self, name: str, located: np.ndarray) -> np.ndarray:
        """The values of one array at positions from :meth:`locate`: ``view(name).ravel()[positions]``."""
        return self.arrays[name].ravel()[located]


def _stages(reach: float | None) -> tuple[int, ...]:
    """The connector stages tried at a lever ``reach``: the pin (0) and two bars (1); with a lever, the pin alone.

    Two bars hold bar L at the same points whatever the reach (see :func:`_attach_points`), and the
    levers are tried only when nothing worked without them: the two bars would find nothing again.
    """
    return (0, 1) if reach is None else (0,)


def _largest(values: np.ndarray, count: int) -> np.ndarray:
    """Mask of the ``count`` largest finite values."""
    mask = np.isfinite(values)
    if mask.sum() > count:
        threshold = np.partition(values[mask], -count)[-count]
        mask &= values >= threshold
    return mask


def _top(ok: np.ndarray, scores: np.ndarray, count: int) -> np.ndarray:
    """Indices of the best ``count`` scores among ``ok``, best first."""
    candidates = np.nonzero(ok)[0]
    return candidates[np.argsort(-scores[candidates], kind="stable")[:count]]


def _spread_top(ok: np.ndarray, scores: np.ndarray, pivots: np.ndarray, count: int, spacing: float = 6.0):
    """Like :func:`_top`, but the pivots kept are at least ``spacing`` mm apart (alternatives worth trying)."""
    chosen = []
    for k in _top(ok, scores, len(scores)):
        if all(abs(pivots[k] - pivots[j]) >= spacing for j in chosen):
            chosen.append(k)
            if len(chosen) == count:
                break
    return np.array(chosen, dtype=int)


def _preselect(keep: np.ndarray, shortest: np.ndarray, rank: np.ndarray, minimum: float,
               count: int = _SIMULATED) -> np.ndarray:
    """The candidates worth simulating: the ``count`` best by ``rank`` among those whose arms are long
    enough; when none is, the ones with the longest arms (to tell the person how short they fall)."""
    long_enough = keep & (shortest >= minimum)
    if long_enough.any():
        return long_enough & _largest(np.where(long_enough, rank, -np.inf), count)
    return keep & _largest(np.where(keep, shortest, -np.inf), count)


def _turn(frame_a: Frame, frame_b: Frame) -> float:
    """The child's turn relative to its parent from pose a to pose b (radians, in (-pi, pi])."""
    return float(np.angle(frame_b[0] / frame_a[0]))


def _either(ways: list[str]) -> str:
    """``"a"``, ``"a or b"``, ``"a, b, or c"``."""
    if len(ways) <= 2:
        return " or ".join(ways)
    return ", ".join(ways[:-1]) + ", or " + ways[-1]


def _sine(first, second) -> np.ndarray:
    """|sin| of the angle between complex vectors."""
    return np.abs((np.conj(first) * second).imag) / np.maximum(np.abs(first) * np.abs(second), 1e-300)


#: how far below the sine of the minimum margin the pose screen rejects (:func:`_pose_screen`): far above the
#: rounding of two formulas for one sine
_POSE_SLACK = 1e-6


def _pose_screen(arm_end: np.ndarray, x_a: np.ndarray, x_b: np.ndarray, pivot: complex, pose_b_index: int,
                 minimum_margin_deg: float) -> np.ndarray:
    """The rows (indices) of a :func:`meet_rotor` call that may keep ``minimum_margin_deg`` at both poses.

    A row starts at ``x_a`` and must arrive at ``x_b``, where bar L runs from the arm's end ``arm_end[:, 0]``
    (``arm_end[:, pose_b_index]``) and the rotor's arm from ``pivot``: its transmission angle there is that of
    those triangles, whose sides are the bars'. A row whose sine at either pose is below the minimum's (less
    :data:`_POSE_SLACK`) keeps a smaller margin, or misses a pose: it is not hopeful.
    """
    at_poses = np.minimum(_sine(x_a - arm_end[:, 0], x_a - pivot),
                          _sine(x_b - arm_end[:, pose_b_index], x_b - pivot))
    return np.flatnonzero(at_poses >= math.sin(math.radians(minimum_margin_deg)) - _POSE_SLACK)


def _monotonic_distance(connector: Connector, o: np.ndarray, x_a: np.ndarray, configurations: int = 20):
    """Whether ``|x - o|`` changes monotonically as the rotor turns from pose a to pose b (the paper's test)."""
    turns = np.exp(1j * connector.sweep * _unit_steps(configurations))
    distance = np.abs(connector.pivot + turns[None, :] * (x_a - connector.pivot)[:, None] - o[:, None])
    steps = np.diff(distance, axis=1)
    return (steps > 0).all(axis=1) | (steps < 0).all(axis=1)


#: the ratios ``r`` of :func:`_geared_pivots`
_GEARED_RATIOS = np.concatenate([np.geomspace(0.3, 0.88, 8), np.geomspace(1.14, 3.3, 8)])


def _geared_pivots(outline: np.ndarray, attach_a: np.ndarray, attach_b: np.ndarray, motor_b: float,
                   motor_pivot: complex, clearance: float, polygon: shapely.Polygon | None = None):
    """Crank pivots on the root from which a crank reaches pose b at motor angle ``motor_b``.

    A crank stretched toward ``x`` in one pose and folded away in the other turns by
    ``pi + arg((x_b - o) / (x_a - o))``; the pivots ``o`` with a given angle lie on a
    circular arc through ``x_a`` and ``x_b``: ``o = (x_b - w x_a) / (1 - w)`` for
    ``w = r exp(i phi)``, ``r > 0``. Both senses of rotation are tried.

    Returns
    -------
    pivots : complex array (n,), attach index (n,), turn (n,)
    """
    ratios = _GEARED_RATIOS
    found = []
    for turn in (1.0, -1.0):
        counter_clockwise = motor_b if turn > 0 else 2 * math.pi - motor_b
        phi = (counter_clockwise - math.pi + math.pi) % (2 * math.pi) - math.pi
        w = ratios * np.exp(1j * phi)
        pivots = (attach_b[:, None] - w[None, :] * attach_a[:, None]) / (1 - w[None, :])
        which = np.repeat(np.arange(len(attach_a)), len(ratios))
        found.append((pivots.reshape(-1), which, np.full(pivots.size, turn)))
    pivots = np.concatenate([f[0] for f in found])
    which = np.concatenate([f[1] for f in found])
    turn = np.concatenate([f[2] for f in found])
    inside = shapely.contains_xy(shapely.Polygon(outline) if polygon is None else polygon, pivots.real, pivots.imag)
    inside &= np.abs(pivots - motor_pivot) >= clearance
    return pivots[inside], which[inside], turn[inside]


class _HalfTurns:
    """:func:`_half_turn_samples` (N, samples+1) row by row: ``shape``, and ``motor[rows]`` for a slice or an
    index, the same numbers as those rows of the whole array."""

    def __init__(self, motor_b: np.ndarray, samples: int) -> None:
        self.motor_b, self.samples = motor_b, samples
        self.shape = (len(motor_b), samples // 2 * 2 + 1)

    def __getitem__(self, rows) -> np.ndarray:
        if isinstance(rows, slice):
            return _half_turn_samples(self.motor_b[rows], self.samples)
        return _half_turn_samples(self.motor_b[[rows]], self.samples)[0]


def _crank_ends(o: np.ndarray, reach: np.ndarray, turn: np.ndarray, motor) -> np.ndarray:
    """The cranks' ends (N, S): ``o[:, None] + reach * np.exp(1j * turn[:, None] * motor)``, the same numbers.

    A large array a few rows at a time (see :func:`chacra.synthesis.dyads.meet_rotor`; numpy does not multiply
    the temporary in place here: ``reach`` (N, 1) is broadcast). ``motor`` (N, S) may be a :class:`_HalfTurns`.
    When every row has the same motor samples (a geared limb's: one row broadcast) and the cranks turn with the
    motor or against it (``turn`` +1 or -1), the turns ``exp(1j * turn * motor)`` are those of two rows: each
    is computed once (element by element the same numbers).
    """
    if (isinstance(motor, np.ndarray) and motor.ndim == 2 and motor.strides[0] == 0 and len(o) > 2
            and np.all((turn == 1.0) | (turn == -1.0))):
        signs = np.array([1.0, -1.0])
        spins = np.exp(1j * signs[:, None] * motor[:2])
        return o[:, None] + reach * spins[(turn < 0).astype(int)]
    if not elided(motor.shape) or len(o) <= CHUNK_ROWS:
        return o[:, None] + reach * np.exp(1j * turn[:, None] * motor[:])
    ends = np.empty(motor.shape, dtype=complex)
    for first in range(0, len(o), CHUNK_ROWS):
        part = slice(first, first + CHUNK_ROWS)
        ends[part] = o[part, None] + reach[part] * np.exp(1j * turn[part, None] * motor[part])
    return ends


def _score(margin_deg, shortest, minimum, coupler, extent, exact, compact: float = 0.0) -> np.ndarray:
    """Longer shortest arms score highest, then larger transmission margins; exact pins a little more.

    Every arm counts up to ``_COMFORTABLE`` times the hardware's minimum (a stronger moment arm,
    less play); beyond that the margins decide. ``compact`` > 0 also prefers short bars L: a geared
    limb whose crank sits near the joint it drives leaves room on the root for the gear train.
    """
    comfortable = _COMFORTABLE * minimum
    size = 4.0 * np.minimum(shortest, comfortable) / comfortable
    length = compact * coupler / extent + np.maximum(coupler / (2.0 * extent) - 1.0, 0.0)
    return size + np.minimum(margin_deg, 50.0) / 50.0 - length + (0.25 if exact else 0.0)


def _lever_penalty(lever: np.ndarray, shortest: np.ndarray, minimum: float) -> np.ndarray:
    """What a lever costs a candidate's :func:`_score`: the shortest lever whose arms are long enough wins.

    A lever (``lever`` mm beyond the part, 0 for none) pays a fixed price, a price per mm, and gives back
    the credit :func:`_score` grants arms longer than ``_SATISFIED`` times the minimum: a tab sticking out
    of the part is worse for a maker than an arm near the minimum.
    """
    comfortable = _COMFORTABLE * minimum
    beyond_need = np.minimum(shortest, comfortable) - np.minimum(shortest, _SATISFIED * minimum)
    return np.where(lever > 0, 2.0 + 4.0 * beyond_need / comfortable + _LEVER_PER_MM * lever, 0.0)


def _with_rocker_pivot(placement: Placement, pivot: complex) -> Placement:
    """``dataclasses.replace(placement, rocker_pivot=pivot)`` (a Placement has no ``__post_init__``), without
    running the frozen class's ``__init__`` over every field."""
    pivoted = copy.copy(placement)
    object.__setattr__(pivoted, "rocker_pivot", pivot)
    return pivoted


def _ranked_pairs(order: np.ndarray, value: np.ndarray, columns: int, chunk: int = 32):
    """The (row, column) pairs of ``value`` (2-d) at the flat positions ``order``, in that order, up to the first
    value that is not finite: what a loop over ``order`` testing ``np.isfinite(value[i, j])`` visits, a chunk
    of positions converted at a time (a search stops after a few)."""
    flat_values = value.ravel()
    for first in range(0, len(order), chunk):
        positions = order[first: first + chunk]
        for position, usable in zip(positions.tolist(), np.isfinite(flat_values[positions]).tolist()):
            if not usable:
                return
            yield divmod(position, columns)


def _meeting_of(first_centre: np.ndarray, first_radius: float, second_centre: complex, second_radius: float,
                branch) -> tuple[np.ndarray, bool, float]:
    """:func:`chacra.synthesis.dyads.circle_meet` of a path of first centres (complex (S,)) and one second centre,
    with what a rocker asks of it: the meeting points (the same numbers), whether the circles meet at every
    sample (``height_squared.min() > 0``) and the smallest sine (``finite(sine, nan=0).min()``; NaN where they
    never meet counts 0), without making the arrays finite first: the same verdicts (a NaN squared height fails
    both tests; the sines are >= 0 or NaN, and infinities clip to 1 either way)."""
    meeting, height_squared, sine = circle_meet_raw(first_centre, first_radius, second_centre, second_radius, branch)
    least = float(sine.min())
    return meeting, bool((height_squared > 0).all()), (0.0 if least != least else least)


def _poles(character: Character) -> dict[str, list[complex]]:
    """Where each part's pins would be (the poles of its connections), in the part's own frame.

    Holes that an attachment point or a crank axle must keep clear of; two-bar connectors put
    their pins elsewhere, and the assembled mechanism is checked hole by hole in the end.
    """
    holes: dict[str, list[complex]] = {c.id: [] for c in character.components}
    for connection in character.connections:
        frame_a, frame_b = relative_frames(character, connection)
        rotation, translation = compose(frame_b, invert(frame_a))
        if abs(1 - rotation) < 1e-9:
            continue
        pole = translation / (1 - rotation)
        holes[connection.parent].append(complex(pole))
        holes[connection.child].append(complex(apply(invert(frame_a), pole)))
    return holes


@dataclass
class _Shortfall:
    """The longest arm any otherwise working candidate of a connection reached, when too short."""

    longest: float = 0.0
    what: str = "arm"


class _Designer:
    def __init__(self, character: Character, options: DesignOptions, relaxed: bool = False,
                 crank_gear: GearSpec | None = None, shared: dict | None = None) -> None:
        self.character = character
        # connectors found by another designer of the same character and options (see connectors_for)
        self.shared = {} if shared is None else shared
        self.crank_gear = crank_gear or options.gears  # the gear each crank of a geared root must fit on
        self.options = options
        self.rng = np.random.default_rng(options.seed)
        self.extent = character.largest_extent()
        self.hardware = options.hardware
        # the hard constraint: two holes of one part at least this far apart (relaxed: allow_unbuildable)
        self.minimum = _RELAXED_ARM if relaxed else options.hardware.min_hole_distance
        # how much further than ``minimum`` a hole keeps from the motor shaft's (its hole is a thin pin's and more)
        self.motor_excess = 0.0 if relaxed else options.hardware.motor_hole_distance - self.minimum
        self.failures: dict[str, DesignError] = {}
        self.short_failures: set[str] = set()  # children whose failure is that every arm came out too short
        # (limbs placed + 1, the failure) of the geared try that got furthest: its limb is blamed for clashing gears
        self.gear_progress: tuple[int, DesignError | None] = (0, None)
        # a root with several children must leave room for the gear train between their cranks
        self.compact = 0.5 if len(character.children(character.root)) > 1 else 0.0
        self.thin_rockers: dict[str, float] = {}  # child id -> best rejected propagator margin (degrees)
        self.short: dict[str, _Shortfall] = {}  # child id -> the longest arm found below the minimum
        # child id -> simulations of too short arms not run yet: they only tell how short the arms fall, which a
        # message needs when the child fails (see shortfall)
        self.short_pending: dict[str, list] = {}
        self.short_propagators: dict[str, float] = {}  # part id -> its longest propagator bar below the minimum
        self.root_outline = shapely.Polygon(character.component(character.root).outline)
        shapely.prepare(self.root_outline)  # asked once per candidate idler
        self.root_bounds = self.root_outline.bounds
        # what follows from the character alone, kept for every designer of one call (by name in ``shared``)
        self.root_inside: dict[complex, bool] = self.shared.setdefault("root inside", {})  # see on_root
        self.connectors: dict[str, list[Connector]] = {}
        self.pins: dict[tuple, tuple] = {}  # (child, regions) -> the pin (or None) and pole find_connectors found
        self.holes = _poles(character)
        self.active: dict[str, Placement] = {}  # the placement being tried for each part on the current path
        self.root_busy: list[complex] = []  # holes of the root taken by the limbs placed so far (and their gears)
        # (attach points and their differences are kept by connector and points, held while kept: a designer
        # that shares a connector shares its points)
        self.attach_cache: dict[tuple, tuple[Connector, AttachPoints]] = self.shared.setdefault("attach", {})
        self.sample_cache: dict[tuple[str, int], np.ndarray] = self.shared.setdefault("samples", {})
        self.polygons: dict[str, shapely.Polygon] = self.shared.setdefault("polygons", {})  # see polygon
        self.lever_limits: dict[str, float] = self.shared.setdefault("lever limits", {})  # see longest_lever
        self.frame_cache: dict[str, tuple[Frame, Frame]] = self.shared.setdefault("frames", {})
        self.pole_cache: dict[str, complex] = self.shared.setdefault("poles", {})  # see pole
        self.toward_cache: dict[tuple, tuple] = self.shared.setdefault("toward", {})  # see toward
        # the character's parts and children by id, looked up once (its own lookups run through every part)
        self.components = {component.id: component for component in character.components}
        self.children_cache: dict[str, list[Connection]] = {}
        for connection in character.connections:
            self.children_cache.setdefault(connection.parent, []).append(connection)

    def children(self, component: str) -> list[Connection]:
        """``character.children(component)``: its connections to its children, in the character's order."""
        return self.children_cache.get(component, [])

    # -- connectors ------------------------------------------------------
    def attach_points(self, connection: Connection, connector: Connector, frame_a: Frame, frame_b: Frame,
                      reach: float | None) -> AttachPoints:
        """:func:`_attach_points` of a connection's connector, computed once per lever reach.

        Every rocker tried on the parent asks for the same points (read only), so they are kept.
        """
        key = (connection.child, id(connector), reach)
        found = self.attach_cache.get(key)
        if found is None or found[0] is not connector:
            found = (connector, _attach_points(self.character, connector, frame_a, frame_b,
                                               self.holes[connection.child], reach,
                                               self.polygon(connection.child),
                                               self.samples(connection.child, _ATTACH_SAMPLES),
                                               self.longest_lever(connection.child)))
            self.attach_cache[key] = found
        return found[1]

    def toward(self, points: AttachPoints, o: complex):
        """The attach points less the rocker's pivot ``o`` in both poses (n,), the difference of their
        squared lengths (n,) and their lengths (n,): what every offset of arm K shares, computed once per points
        and pivot."""
        key = (id(points), o)
        found = self.toward_cache.get(key)
        if found is None or found[0] is not points:
            v_a, v_b = points.attach_a - o, points.attach_b - o
            distance_a, distance_b = np.abs(v_a), np.abs(v_b)
            found = (points, (v_a, v_b, distance_a ** 2 - distance_b ** 2, distance_a, distance_b))
            self.toward_cache[key] = found
        return found[1]

    def towards(self, point_sets: list[AttachPoints], o: complex) -> tuple[np.ndarray, ...]:
        """:meth:`toward` of several sets of attach points, concatenated: (v_a, v_b, numerator, distance_a,
        distance_b), each (n,) for the n points of all sets (element by element each set's values)."""
        found = [self.toward(points, o) for points in point_sets]
        if len(found) == 1:
            return found[0]
        return tuple(np.concatenate([t[i] for t in found]) for i in range(5))

    def relative_frames(self, connection: Connection) -> tuple[Frame, Frame]:
        """:func:`relative_frames` of a connection (the child in the parent's frame in both poses), computed once."""
        found = self.frame_cache.get(connection.child)
        if found is None:
            found = self.frame_cache[connection.child] = relative_frames(self.character, connection)
        return found

    def polygon(self, component: str) -> shapely.Polygon:
        """The component's outline as a shapely polygon, made once per component."""
        if component not in self.polygons:
            self.polygons[component] = shapely.Polygon(self.components[component].outline)
        return self.polygons[component]

    def samples(self, component: str, count: int) -> np.ndarray:
        """Regular samples of a component's outline (complex, (m,)), computed once per component."""
        key = (component, count)
        if key not in self.sample_cache:
            self.sample_cache[key] = to_complex(regular_samples(self.components[component].outline, count))
        return self.sample_cache[key]

    def connectors_for(self, connection: Connection, stage: int) -> list[Connector]:
        """Stage 0: the exact pin (when the pole is in both regions); stage 1: two-bar couplings."""
        key = (connection.child, stage)
        if key not in self.connectors:
            # the connectors follow from the character, the options and the random generator's state: a
            # designer that asks in the same state (the retry with small gears, as a rule) reuses them
            # and leaves the generator where finding them would have
            generator = self.rng.bit_generator
            known = (connection.child, stage, self.minimum, repr(generator.state))
            if known in self.shared:
                regions, found, pole, after = self.shared[known]
                generator.state = after
            else:
                regions = connection_regions(self.character, connection)
                # stage 1 after stage 0: the pin and pole are those stage 0 found (the same regions and frames)
                found, pole = find_connectors(self.character, connection, rng=self.rng, regions=regions,
                                              min_transmission_deg=self.options.min_transmission_deg,
                                              two_bars=stage == 1, min_bar=self.minimum,
                                              limit=_TWO_BAR_CANDIDATES,  # no more are ever tried
                                              frames=self.relative_frames(connection),
                                              known_pin=self.pins.get((connection.child, regions)))
                self.shared[known] = (regions, found, pole, generator.state)
            pin = found[0] if found and found[0].kind == "pin" else None
            self.pins.setdefault((connection.child, regions), (pin, pole))
            self.connectors[key] = ([c for c in found if c.kind == "pin"] if stage == 0
                                    else [c for c in found if c.kind != "pin"][:_TWO_BAR_CANDIDATES])
            if stage == 1 and not self.connectors[(connection.child, 0)] and not self.connectors[key]:
                self.fail(connection, *no_connector_reason(self.character, connection, regions, pole))
        return self.connectors[key]

    def fail(self, connection: Connection, reason: str, hint: str, again: bool = False) -> None:
        """Remember why a connection failed: its first reason, or with ``again`` this one instead."""
        if again or connection.child not in self.failures:
            self.failures[connection.child] = DesignError(connection.parent, connection.child, reason, hint)

    def note_short(self, connection: Connection, shortest: np.ndarray, valid: np.ndarray) -> None:
        """Remember the longest shortest-arm of the working candidates, for the message when all are too short."""
        if np.count_nonzero(valid):
            best = float(shortest[valid].max())
            entry = self.short.setdefault(connection.child, _Shortfall())
            entry.longest = max(entry.longest, best)

    def turn_hint(self, connection: Connection, otherwise: str) -> str:
        """``otherwise``, or for a child that hardly turns (under :data:`_SMALL_TURN` degrees), to turn it more:
        its trimmer's arms would be too short for any motion to measure."""
        turn = abs(math.degrees(_turn(*self.relative_frames(connection))))
        if turn < _SMALL_TURN:
            return f"turn the child more between the poses (it turns only {turn:.0f} degree{'' if round(turn) == 1 else 's'})"
        return otherwise

    def shortfall(self, child: str) -> _Shortfall | None:
        """The longest arm below the minimum found for ``child`` so far, its pending simulations run first.

        ``self.short`` alone may be lower (never higher): enough to leave out arms that cannot change it.
        """
        for simulate in self.short_pending.pop(child, ()):
            simulate()
        return self.short.get(child)

    def short_arm_failure(self, connection: Connection) -> None:
        """Fail a connection whose arms all came out shorter than the hardware allows, with the cheapest fix."""
        shortfall = self.shortfall(connection.child)
        if shortfall is None or shortfall.longest <= 0 or shortfall.longest >= self.minimum:
            return
        frame_a, frame_b = self.relative_frames(connection)
        turn = _turn(frame_a, frame_b)
        hardware = self.hardware
        fix = cheapest_fix(shortfall.longest, turn, hardware)
        ways = []
        if fix.turn_deg is not None:
            ways.append(f"at least {math.ceil(fix.turn_deg):.0f} degrees")
        ways.append(f"a part about {math.ceil(fix.scale * 10.0) / 10.0:.1f} times longer")
        if fix.pin is not None and fix.pin < hardware.pin:
            ways.append(f"{{pin={fix.pin:g}}}")
        if not self.options.levers:
            ways.append("{levers}")
        best = math.floor(shortfall.longest * 10.0) / 10.0  # never "5.2 at best" for 5.19
        reason = (f"it turns {abs(math.degrees(turn)):.0f} degrees, and with {hardware.describe()} no arm reaches "
                  f"the {hardware.min_hole_distance:g} mm two holes need ({best:.1f} mm at best)")
        # the longest arm of every option tried so far: a later option may come closer than the first
        again = connection.child in self.short_failures or connection.child not in self.failures
        self.fail(connection, reason, "it needs " + _either(ways), again=again)
        self.short_failures.add(connection.child)

    # -- trimmers driven by the crank -----------------------------------
    def crank_placements(self, connection: Connection, motor: np.ndarray | None = None,
                         motor_b: float | None = None, motor_pivot: complex | None = None, limit: int | None = None):
        """Crank-driven trimmers for a child of the root, best first, each with its motor samples.

        With ``motor_b`` given (a second limb, geared to the first), only cranks that reach pose b
        at that motor angle are tried, turning either way, away from the motor's gear.
        """
        root = self.components[connection.parent]
        frame_a, frame_b = self.relative_frames(connection)
        results = []
        for reach in self.lever_reaches(connection, math.pi):
            for stage in _stages(reach):
                for connector in self.connectors_for(connection, stage):
                    points = self.attach_points(connection, connector, frame_a, frame_b, reach)
                    if not len(points.attach_a):
                        continue
                    if motor_b is None:
                        pivots = self.samples(root.id, _PIVOT_SAMPLES)
                        picks = (np.repeat(pivots, len(points.attach_a)),
                                 np.tile(np.arange(len(points.attach_a)), len(pivots)),
                                 np.ones(len(pivots) * len(points.attach_a)))
                    else:
                        picks = _geared_pivots(root.outline, points.attach_a, points.attach_b, motor_b, motor_pivot,
                                               2 * GearSpec(1.0, 18).crank_radius + 4.0, self.polygon(root.id))
                    o, which, turn = picks
                    results += self.evaluate_crank(connection, connector, o, points.take(which), frame_a, turn,
                                                   motor, limit or self.options.breadth)
                if results:
                    break
            if results:
                break
        results.sort(key=lambda r: -r[0].score)
        if not results:
            self.short_arm_failure(connection)
            self.fail(connection, "no trimmer makes the motion monotonic between the poses with enough margin",
                      self.turn_hint(connection, "turn the child less between the poses") + ", or move pose b")
        return results[: limit or self.options.breadth]

    def lever_reaches(self, connection: Connection, swing: float) -> list[float | None]:
        """None (points on the part), then, when levers are allowed, the radius a long enough arm needs.

        The lever pass is only run when no point of the part gives a long enough arm.
        """
        reaches: list[float | None] = [None]
        if not self.options.levers:
            return reaches
        frame_a, frame_b = self.relative_frames(connection)
        turn = abs(_turn(frame_a, frame_b))
        if turn < 1e-3:
            return reaches
        # arm_length_bound solved for the radius: rho = K sin(beta/2) / sin(theta/2), with some room
        need = 1.25 * self.minimum * abs(math.sin(swing / 2.0)) / math.sin(turn / 2.0)
        if need <= 1.5 * self.extent:
            reaches.append(need)
        return reaches

    def evaluate_crank(self, connection, connector, o, points: AttachPoints, frame_a, turn, motor=None, limit=3):
        x_a, x_b = points.attach_a, points.attach_b
        crank, coupler = trimmer_lengths(np.abs(x_a - o), np.abs(x_b - o))
        direction_a, direction_b = crank_directions(o, x_a, x_b)
        motor_b = np.mod(turn * np.angle(direction_b * np.conj(direction_a)), 2 * math.pi)  # unit vectors
        root_holes = list(self.holes[connection.parent]) + [connector.pivot] + self.root_busy
        if connector.second_pivot is not None:
            root_holes.append(connector.second_pivot)
        # the motor's crank turns on the D-shaft, whose holes (in the crank, and running in the root) are wider
        # than a thin pin's: its crank pin and the root's other holes keep that much further off (0 for 3 mm pins)
        shaft = self.motor_excess if motor is None else 0.0
        shortest = np.minimum.reduce([crank - shaft, coupler, points.clearance, _nearest(o, root_holes) - shaft])
        keep = (crank >= _RELAXED_ARM) & (motor_b > 1e-3)
        if self.compact:  # the crank is a gear: its pin must keep a wall to the teeth
            spec = self.crank_gear
            keep &= crank <= spec.crank_radius - 1.25 * spec.module - self.hardware.hole / 2 - self.hardware.wall
        keep[keep] = _monotonic_distance(connector, o[keep], x_a[keep])  # the costly test on the rows left
        keep = _preselect(keep, shortest, shortest, self.minimum)
        if not np.count_nonzero(keep & (shortest >= self.minimum)):
            # none is long enough: the longest are simulated only to tell how short they fall (note_short),
            # and those no longer than the longest found before cannot change what it tells
            known = self.shortfall(connection.child)
            keep &= shortest > (known.longest if known is not None else 0.0)
        if not np.count_nonzero(keep):
            return []
        o, x_a, x_b, crank, coupler, direction_a, motor_b, turn, shortest = (
            v[keep] for v in (o, x_a, x_b, crank, coupler, direction_a, motor_b, turn, shortest))
        points = points.take(keep)
        pose_b_index = self.options.samples // 2
        minimum_margin = self.options.min_transmission_deg
        reach = (crank * direction_a)[:, None]
        # the pose screen (_pose_screen) on the cranks' ends at the two poses alone (the numbers of those samples)
        if motor is None:
            at_poses = _unit_steps(pose_b_index + 1)[None, [0, pose_b_index]] * motor_b[:, None]
        else:
            at_poses = np.broadcast_to(motor[[0, pose_b_index]], (len(o), 2))
        screened = _pose_screen(o[:, None] + reach * np.exp(1j * turn[:, None] * at_poses), x_a, x_b,
                                connector.pivot, 1, minimum_margin)
        if not len(screened):  # none is hopeful: nothing to choose, nothing for note_short
            return []
        call_rows = len(o)  # the rows screened out are not met: the others get the numbers of the whole call
        if len(screened) < len(o):
            o, x_a, x_b, crank, coupler, direction_a, motor_b, turn, shortest, reach = (
                v[screened] for v in (o, x_a, x_b, crank, coupler, direction_a, motor_b, turn, shortest, reach))
            points = points.take(screened)
        if motor is None:  # each row's samples made where they are needed (a large array takes fresh pages)
            motor = _HalfTurns(motor_b, self.options.samples)
        else:
            motor = np.broadcast_to(motor, (len(o), len(motor)))
        pivot = np.full(len(o), connector.pivot)
        arm_end = _crank_ends(o, reach, turn, motor)
        meeting = meet_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index, min_margin_deg=minimum_margin,
                             both_ways=False, call_rows=call_rows)  # few rows are swept
        # the rows that close, reach the poses and keep the margin, with arms long enough: their score does
        # not need the sweep, so only the best of them are unwrapped, best first, until enough are found
        # far enough apart (as _spread_top picks among the rows that work)
        candidates = np.flatnonzero(meeting.hopeful & (shortest >= self.minimum))
        scores = (_score(meeting.margin_deg[candidates], shortest[candidates], self.hardware.min_hole_distance,
                         coupler[candidates], self.extent, connector.kind == "pin", compact=self.compact)
                  - _lever_penalty(points.lever[candidates], shortest[candidates], self.hardware.min_hole_distance))
        order = np.argsort(-scores, kind="stable")
        valid = np.zeros(len(o), dtype=bool)  # what is known to work (drive_rotor's valid, where computed)
        if not len(candidates):  # none can be chosen: the sweeps only tell note_short the longest that works
            rows = np.flatnonzero(meeting.hopeful)
            valid[rows] = meeting.sweeps(rows, pose_b_index)[0]
        chosen: list[tuple[int, np.ndarray]] = []  # (position in candidates, sweep)
        position, chunk = 0, max(4 * limit, 16)
        while position < len(order) and len(chosen) < limit:
            batch = order[position: position + chunk]
            position, chunk = position + chunk, 2 * chunk
            moves, sweeps = meeting.sweeps(candidates[batch], pose_b_index)
            valid[candidates[batch]] = moves
            for j, moving, sweep in zip(batch.tolist(), moves.tolist(), sweeps):
                if moving and all(abs(o[candidates[j]] - o[candidates[i]]) >= 6.0 for i, _ in chosen):
                    chosen.append((j, sweep))
                    if len(chosen) == limit:
                        break
        self.note_short(connection, shortest, valid)
        results = []
        for j, sweep in chosen:
            k = candidates[j]
            frames = connector_frames(connector, frame_a, sweep)
            placement = Placement(connection, connector, complex(x_a[k]), complex(x_b[k]),
                                  complex(points.rocker_pivots[k]), complex(o[k]), float(crank[k]),
                                  complex(direction_a[k]), None, float(coupler[k]), frames,
                                  float(meeting.margin_deg[k]), sweep / sweep[pose_b_index], float(scores[j]),
                                  float(turn[k]), float(shortest[k]), float(points.lever[k]),
                                  complex(points.rocker_pivots[k]) if connector.kind == "pin" else None)
            results.append((placement, np.array(motor[k])))
        return results

    # -- rockers and the trimmers they drive -------------------------------
    def rocker(self, placement: Placement, side: float, pose_b_index: int, alpha_deg: float,
               anchor: complex | None = None, levers: tuple[float, float] = (0.0, 0.0),
               path: np.ndarray | None = None) -> Rocker | None:
        """The propagator that turns the child's rocker about ``placement.rocker_pivot`` (None when none fits).

        Bar N turns on the parent about ``anchor`` (default: the driving arm's pivot, one hole for both).
        ``path``, when given, is :meth:`rocker_path` of the placement, made once by the caller for both sides.
        """
        rotation = placement.frames[0]
        p = self.rocker_path(placement) if path is None else path  # the child's rocker pivot, parent frame
        r = placement.driver_pivot if anchor is None else anchor
        found = propagator(r, complex(p[0]), complex(p[pose_b_index]), math.radians(alpha_deg), side)
        if found is None:
            return None
        child = placement.connection.child
        bars = min(found.length_m, found.length_n)
        if bars < self.minimum:
            self.short_propagators[child] = max(bars, self.short_propagators.get(child, 0.0))
            return None
        branch = side_of(p[0], r, found.joint_a)
        q, closes, least = _meeting_of(p, found.length_m, r, found.length_n, branch)
        margin = float(np.degrees(np.arcsin(min(max(least, 0.0), 1.0))))
        if not closes or abs(q[pose_b_index] - found.joint_b) > 1e-6 * (1 + abs(found.joint_b)):
            return None
        # the propagator meets its safety angle exactly at the poses: a user who asks for a
        # smaller alpha than the minimum transmission angle accepts that margin for it
        if margin < min(self.options.min_transmission_deg, alpha_deg) - 1e-6:
            self.thin_rockers[child] = max(margin, self.thin_rockers.get(child, 0.0))
            return None
        direction = (q - p) / (found.length_m * rotation)
        return Rocker(child, found, direction, margin, alpha_deg, complex(r), levers)

    @staticmethod
    def rocker_path(placement: Placement) -> np.ndarray:
        """Where the child's rocker pivot is at every motor sample (parent frame, complex (S+1,))."""
        rotation, translation = placement.frames
        return translation + rotation * placement.rocker_pivot

    def arm_placements(self, connection: Connection, parent: Placement, rocker: Rocker, pose_b_index: int):
        frame_a, frame_b = self.relative_frames(connection)
        o = parent.rocker_pivot  # in the frame of the part that carries the rocker
        swing = float(np.angle(rocker.direction[pose_b_index] / rocker.direction[0]))
        results = []
        above = self.active.get(connection.parent)
        taken = [o] + ([above.attach_child] if above is not None and above.attach_child is not None else [])
        for reach in self.lever_reaches(connection, swing):
            for stage in _stages(reach):
                usable = []  # the connectors tried, with their attach points
                for connector in self.connectors_for(connection, stage):
                    if connector.kind != "pin" and _nearest(np.array([connector.pivot, connector.second_pivot]),
                                                            taken).min() < self.minimum:
                        continue  # its bars would pivot too close to the parent's own holes
                    points = self.attach_points(connection, connector, frame_a, frame_b, reach)
                    if len(points.attach_a):
                        usable.append((connector, points))
                # §5, Fig. 9: K and L never become collinear for offsets between the bounds; the paper takes
                # the middle, and a quarter either side of it gives the search two alternatives. The bounds of
                # every connector in one call (point by point the same values; a few may go unused)
                if not usable:
                    continue
                point_sets = [points for _, points in usable]
                towards = self.towards(point_sets, o)
                # (offset_bounds of the points, from what arm_grids shares)
                low, high, finite = offset_bounds_toward(*towards, rocker.direction[0], rocker.direction[pose_b_index])
                grids = self.arm_grids(point_sets, towards, low, high, o, rocker, pose_b_index)
                ends = list(itertools.accumulate(len(p.attach_a) for p in point_sets))
                finites = [finite[first:last] for first, last in zip([0] + ends[:-1], ends)]
                for (connector, points), finite, (within, around) in zip(usable, finites, grids):
                    # K passes through infinity where the bounds are not finite
                    found = self.evaluate_arms(connection, connector, o, within, points, rocker, frame_a,
                                               pose_b_index, parent.progress, usable=finite)
                    if max((p.shortest_arm for p in found), default=0.0) < self.minimum:
                        # no interval gives a long enough arm K: also try offsets all around
                        found += self.evaluate_arms(connection, connector, o, around, points, rocker,
                                                    frame_a, pose_b_index, parent.progress)
                    results += found
                    if max((p.shortest_arm for p in results), default=0.0) >= _SATISFIED * self.minimum:
                        break  # good enough: the other connectors need not be tried
                if results:
                    break
            if results:
                break
        results.sort(key=lambda p: -p.score)
        if not results:
            self.short_arm_failure(connection)
            self.fail(connection, "no trimmer driven by the parent's rocker keeps the motion monotonic "
                                  "with enough margin",
                      self.turn_hint(connection, "turn the child less between the poses") + ", or lower {alpha}")
        return results[: self.options.breadth]

    def arm_grids(self, point_sets: list[AttachPoints], towards, low: np.ndarray, high: np.ndarray, o: complex,
                  rocker: Rocker, pose_b_index: int):
        """Arm K's candidates on the rocker for a stage's connectors, computed in one go.

        For each set of attach points (n of them), a pair of :class:`_ArmGrid`: at ``_FRACTIONS`` of each point's
        interval of offsets (3, n), and at the offsets all around (``_OFFSETS``, 36, n). ``towards`` is
        :meth:`towards` of the sets, ``low`` and ``high`` the bounds of their points' intervals (concatenated,
        :func:`chacra.synthesis.trimmers.offset_bounds_toward`). Every operation acts element by element on small
        arrays: the values are those each connector's candidates would have alone.
        """
        if not point_sets:
            return []
        v_a, v_b, numerator = towards[:3]
        if len(point_sets) == 1:
            x_a, clearance = point_sets[0].attach_a, point_sets[0].clearance
        else:
            x_a = np.concatenate([p.attach_a for p in point_sets])
            clearance = np.concatenate([p.clearance for p in point_sets])
        fractions = len(_ARM_FRACTIONS)
        gamma = np.empty((fractions + _ARM_ANGLES, len(x_a)))
        gamma[:fractions] = low + _FRACTIONS * (high - low)  # (fractions, points)
        gamma[fractions:] = _OFFSETS
        turn = np.empty(gamma.shape, dtype=complex)
        turn[:fractions] = np.exp(1j * gamma[:fractions])
        turn[fractions:] = _OFFSET_TURNS
        # rocker_arm_length on the grid: what depends on the point alone is computed once per point
        direction_a, direction_b = rocker.direction[0] * turn, rocker.direction[pose_b_index] * turn
        denominator = 2.0 * ((np.conj(direction_a) * v_a).real - (np.conj(direction_b) * v_b).real)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # K where the denominator does not vanish
            ratio = numerator / denominator
            size = np.abs(ratio)
            # (a NaN or infinite K fails the comparisons; the values of the candidates not kept are never used)
            keep = (np.abs(denominator) > 1e-12) & (size >= _RELAXED_ARM) & (size <= 2 * self.extent)
            flip = ratio < 0
            turn = np.where(flip, -turn, turn)
            coupler = np.abs(o + size * rocker.direction[0] * turn - x_a)
            sign = np.where(flip, -1, 1)
            end_a = o + size * direction_a * sign
            joint_a = o + rocker.propagator.length_m * rocker.direction[0]  # bar M's far hole, on the same rocker
            shortest = np.minimum(np.minimum(size, coupler), np.minimum(clearance, np.abs(end_a - joint_a)))
        arrays = {"gamma": gamma, "direction_b": direction_b, "turn": turn, "size": size, "flip": flip, "sign": sign,
                  "end_a": end_a, "coupler": coupler, "shortest": shortest, "keep": keep, "fits": coupler > _RELAXED_ARM}
        ends = [0, *itertools.accumulate(len(p.attach_a) for p in point_sets)]
        within, around = slice(0, fractions), slice(fractions, None)
        return [(_ArmGrid(arrays, within, slice(first, last)), _ArmGrid(arrays, around, slice(first, last)))
                for first, last in zip(ends[:-1], ends[1:])]

    def evaluate_arms(self, connection, connector, o, grid: _ArmGrid, points: AttachPoints, rocker, frame_a,
                      pose_b_index, parent_progress, usable=None):
        """The best arms K on the rocker for a connector, among the candidates ``grid`` (k, n) (see :meth:`arm_grids`).

        Candidate ``(j, i)`` is attach point ``i`` of ``points`` (n of them) at the grid's offset ``j``; where
        ``usable`` (n,) is False, point ``i`` is not tried. Candidates keep the order of the grid's ``ravel()``.
        """
        x_a, x_b = points.attach_a, points.attach_b
        count = len(x_a)
        keep = grid.view("keep") if usable is None else grid.view("keep") & usable
        if not np.count_nonzero(keep):  # nothing to try (and nothing for note_short)
            return []
        keep = keep & grid.view("fits")
        shortest = grid.view("shortest")
        long_enough = keep & (shortest >= self.minimum)
        if np.count_nonzero(long_enough):
            chosen = long_enough.ravel().nonzero()[0]
            if len(chosen) > _SIMULATED_ARMS:  # the best by arms first, then transmission at the poses
                located = grid.locate(chosen)
                at_a, at_b = x_a[chosen % count], x_b[chosen % count]
                end_b = o + grid.at("size", located) * grid.at("direction_b", located) * grid.at("sign", located)
                at_poses = np.minimum(_sine(at_a - grid.at("end_a", located), at_a - connector.pivot),
                                      _sine(at_b - end_b, at_b - connector.pivot))
                comfortable = _COMFORTABLE * self.hardware.min_hole_distance
                rank = np.minimum(grid.at("shortest", located), comfortable) / comfortable + at_poses
                threshold = np.partition(rank, -_SIMULATED_ARMS)[-_SIMULATED_ARMS]
                chosen = chosen[rank >= threshold]
        else:
            # none is long enough: the longest are simulated only to tell how short they fall (note_short),
            # and those no longer than the longest found before cannot change what it tells
            known = self.short.get(connection.child)
            if known is not None and known.longest >= self.minimum:
                return []
            chosen = np.flatnonzero(keep & _largest(np.where(keep, shortest, -np.inf), _SIMULATED_ARMS))
            located = grid.locate(chosen)
            longer = grid.at("shortest", located) > (known.longest if known is not None else 0.0)
            chosen, located = chosen[longer], located[longer]
            if len(chosen):  # their simulation only tells note_short how short they fall: run when a message asks
                # (with their own values alone: the grid is not kept)
                index = chosen % count
                self.short_pending.setdefault(connection.child, []).append(functools.partial(
                    self._simulate_short, connection, connector.pivot, o, rocker.direction, pose_b_index,
                    grid.at("turn", located), x_a[index], x_b[index],
                    *(grid.at(name, located) for name in ("size", "coupler", "shortest"))))
            return []
        if not len(chosen):
            return []
        index = chosen % count
        located = grid.locate(chosen)
        gamma, flip, turn, arm, coupler, shortest = (grid.at(name, located) for name in (
            "gamma", "flip", "turn", "size", "coupler", "shortest"))
        x_a, x_b = x_a[index], x_b[index]
        gamma = np.where(flip, gamma + math.pi, gamma)
        minimum_margin = self.options.min_transmission_deg
        reach = arm * turn
        # a rotor whose transmission angle at pose a or pose b is already below the margin is not hopeful: only
        # the others are met (each row's numbers are its own). The screen looks at the arm's ends at the two
        # poses alone (its slack is far above any rounding of them), the rotors left get them at every sample
        screened = _pose_screen(o + reach[:, None] * rocker.direction[None, [0, pose_b_index]], x_a, x_b,
                                connector.pivot, 1, minimum_margin)
        if not len(screened):  # none can be valid: nothing for note_short either
            return []
        whole = len(screened) == len(x_a)
        rows_met = slice(None) if whole else screened
        arm_end = o + reach[rows_met, None] * rocker.direction[None, :]
        meeting = meet_rotor(np.full(len(screened), connector.pivot), x_a[rows_met], x_b[rows_met], arm_end,
                             coupler[rows_met], pose_b_index, min_margin_deg=minimum_margin)
        # drive_rotor's valid rows with at least the margin, and their sweeps, without the rest
        met = np.flatnonzero(meeting.hopeful)
        rows = screened[met]
        if not len(rows):  # none can be valid: nothing for note_short either
            return []
        moves, sweep = meeting.sweeps(met, pose_b_index)
        valid = np.zeros(len(x_a), dtype=bool)
        valid[rows[moves]] = True
        self.note_short(connection, shortest, valid)
        works = moves & (shortest[rows] >= self.minimum)
        if not np.count_nonzero(works):
            return []
        # only the rows that work are scored (the others are never chosen)
        ok, sweep, margin = rows[works], sweep[works], meeting.margin_deg[met[works]]
        gamma, turn, x_a, x_b, arm, coupler, shortest = (
            v[ok] for v in (gamma, turn, x_a, x_b, arm, coupler, shortest))
        points = points.take(index[ok])
        progress = sweep / sweep[:, pose_b_index: pose_b_index + 1]
        # a child that lags or leads its parent compounds down a chain into a snap: keep them in step
        lag = np.abs(progress - parent_progress[None, :]).max(axis=1)
        scores = (_score(margin, shortest, self.hardware.min_hole_distance, coupler, self.extent,
                         connector.kind == "pin") - _LAG_COST * lag
                  - _lever_penalty(points.lever, shortest, self.hardware.min_hole_distance))
        ok = np.ones(len(scores), dtype=bool)
        results = []
        for k in _top(ok, scores, self.options.breadth):
            frames = connector_frames(connector, frame_a, sweep[k])
            results.append(Placement(connection, connector, complex(x_a[k]), complex(x_b[k]),
                                     complex(points.rocker_pivots[k]), complex(o), float(arm[k]),
                                     complex(rocker.direction[0] * turn[k]), float(gamma[k]), float(coupler[k]),
                                     frames, float(margin[k]), progress[k], float(scores[k]),
                                     shortest_arm=float(shortest[k]), lever_mm=float(points.lever[k]),
                                     attach_child=(complex(points.rocker_pivots[k]) if connector.kind == "pin"
                                                   else None)))
        return results

    def _simulate_short(self, connection, rotor_pivot: complex, o, direction: np.ndarray, pose_b_index: int,
                        turn, x_a, x_b, arm, coupler, shortest) -> None:
        """The part of :meth:`evaluate_arms` for candidates none of whose arms is long enough (their values (n,)):
        their simulation, for :meth:`note_short` (those no longer than the longest known are left out: they
        cannot change it)."""
        known = self.short.get(connection.child)
        if known is not None and known.longest >= self.minimum:
            return
        longer = shortest > (known.longest if known is not None else 0.0)
        if not longer.any():
            return
        if not longer.all():
            turn, x_a, x_b, arm, coupler, shortest = (v[longer] for v in (turn, x_a, x_b, arm, coupler, shortest))
        pivot = np.full(len(x_a), rotor_pivot)
        arm_end = o + (arm * turn)[:, None] * direction[None, :]
        meeting = meet_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index,
                             min_margin_deg=self.options.min_transmission_deg)
        rows = np.flatnonzero(meeting.hopeful)
        if not len(rows):
            return
        moves, _ = meeting.sweeps(rows, pose_b_index)
        valid = np.zeros(len(x_a), dtype=bool)
        valid[rows[moves]] = True
        self.note_short(connection, shortest, valid)

    # -- the search over the tree ---------------------------------------------
    def propagator_pivots(self, component: str, placement: Placement, pose_b_index: int, alpha_deg: float):
        """Pivots for bar M (on the part) and bar N (on its parent) worth trying, most promising first.

        M's length is ``|d_a - d_b| / (2 cos alpha)`` for the distances ``d`` between the two pivots;
        as the part turns by ``theta`` about its pin ``c``, ``d`` changes by about ``theta`` times the
        distance from ``c`` to the line through both pivots, so a narrow straight chain needs one
        pivot off to the side. The arms the rocker carries for the part's children grow with how far
        M's pivot is from the children's pins. Candidates: bar L's pin and samples of the part for M,
        the driving arm's pivot and samples of the parent for N, and, when levers are allowed, points
        around the pin at the distance a long enough M needs, beyond the outlines (levers). Each pair
        is ranked by the shorter of M's length and the children's expected arm, less a little per mm
        of lever.

        Returns
        -------
        list of (pivot, anchor, (pivot lever, anchor lever))
            Pivot in the part's frame, anchor in the parent's.
        """
        held, driver = placement.rocker_pivot, placement.driver_pivot
        if not self.options.rocker_pivots:
            return [(held, None, (0.0, 0.0))]
        character = self.character
        parent = placement.connection.parent
        rotation, translation = placement.frames
        alpha = math.radians(alpha_deg)
        frame_a, frame_b = self.relative_frames(placement.connection)
        theta = max(abs(_turn(frame_a, frame_b)), 1e-3)
        pole = self.pole(placement.connection)
        pin = complex(apply(frame_a, pole))  # the part's pin, parent frame, pose a
        comfortable = _COMFORTABLE * self.hardware.min_hole_distance
        distance = _SATISFIED * self.minimum * 2.0 * math.cos(alpha) / theta  # from the pin to the pivots' line
        around = pin + np.concatenate([distance * f * _AROUND_UNITS for f in (0.75, 1.0)])
        # M's pivot: on the part (child frame)
        child_outline = self.components[component].outline
        child_holes = list(self.holes[component]) + [placement.connector.tip]
        if placement.connector.kind != "pin":
            child_holes.append(placement.connector.second_tip)
        pivots = self.samples(component, _ATTACH_SAMPLES)
        pivot_levers = np.zeros(len(pivots))
        if self.options.levers:
            extra = apply(invert(frame_a), around)
            outside = _outside(child_outline, extra, self.polygon(component))
            fits = outside <= self.longest_lever(component)
            extra, outside = extra[fits], outside[fits]
            pivots = np.concatenate([pivots, extra])
            pivot_levers = np.concatenate([pivot_levers, outside])
        ok = (_nearest(pivots, child_holes) >= self.minimum) & (np.abs(pivots - held) >= self.minimum)
        pivots, pivot_levers = np.concatenate([[held], pivots[ok]]), np.concatenate([[0.0], pivot_levers[ok]])
        # N's pivot: on the parent (parent frame)
        parent_outline = self.components[parent].outline
        parent_holes = list(self.holes[parent]) + [driver, placement.connector.pivot]
        if parent == character.root:
            parent_holes += self.root_busy
        above = self.active.get(parent)
        if above is not None:  # the parent's own holes: where bar L holds it, where its rocker turns
            parent_holes += [h for h in (above.attach_child, above.rocker_pivot) if h is not None]
            if above.connector.kind != "pin":  # the tips of the two bars that carry the parent
                parent_holes += [h for h in (above.connector.tip, above.connector.second_tip) if h is not None]
        if placement.connector.second_pivot is not None:
            parent_holes.append(placement.connector.second_pivot)
        anchors = self.samples(parent, _ATTACH_SAMPLES)
        anchor_levers = np.zeros(len(anchors))
        if self.options.levers:
            outside = _outside(parent_outline, around, self.polygon(parent))
            fits = outside <= self.longest_lever(parent)
            anchors = np.concatenate([anchors, around[fits]])
            anchor_levers = np.concatenate([anchor_levers, outside[fits]])
        ok = _nearest(anchors, parent_holes) >= self.minimum
        anchors, anchor_levers = np.concatenate([[driver], anchors[ok]]), np.concatenate([[0.0], anchor_levers[ok]])
        p_a = translation[0] + rotation[0] * pivots
        p_b = translation[pose_b_index] + rotation[pose_b_index] * pivots
        d_a = np.abs(anchors[None, :] - p_a[:, None])
        d_b = np.abs(anchors[None, :] - p_b[:, None])
        bar_m = np.abs(d_a - d_b) / (2.0 * math.cos(alpha))
        bar_n = np.minimum(d_a, d_b) - bar_m  # N is about as long as the pivots are apart, less M
        children = [self.pole(c) for c in self.children(component)]
        swing = math.sin(math.pi / 2 - alpha)
        turns = [abs(_turn(*self.relative_frames(c))) for c in self.children(component)]
        reach = np.min([np.abs(pivots - c) * math.sin(max(t, 1e-3) / 2) / swing
                        for c, t in zip(children, turns)], axis=0) if children else np.full(len(pivots), np.inf)
        value = np.minimum(np.minimum(bar_m, bar_n), reach[:, None])
        value = np.minimum(value, comfortable) - _LEVER_COST * (pivot_levers[:, None] + anchor_levers[None, :])
        value = np.where((bar_m >= self.minimum) & (bar_n >= self.minimum), value, -np.inf)
        value[0, 0] = max(value[0, 0], -1e9)  # the old way, one hole for both, is always tried
        order = np.argsort(-value, axis=None, kind="stable")
        chosen, seen = [], set()
        pivot_list = pivots.tolist()  # Python numbers: rounded as numpy's, faster
        for i, j in _ranked_pairs(order, value, len(anchors)):
            if len(chosen) >= _ROCKER_PIVOTS + 1:
                break
            key = (round(pivot_list[i].real), round(pivot_list[i].imag))
            if key in seen:
                continue
            seen.add(key)
            chosen.append((complex(pivots[i]), None if j == 0 else complex(anchors[j]),
                           (float(pivot_levers[i]), float(anchor_levers[j]))))
        return chosen or [(held, None, (0.0, 0.0))]

    def longest_lever(self, component: str) -> float:
        """:func:`_longest_lever` of a component's outline, computed once per component."""
        found = self.lever_limits.get(component)
        if found is None:
            found = self.lever_limits[component] = _longest_lever(self.components[component].outline)
        return found

    def pole(self, connection: Connection) -> complex:
        """The pole of a connection's displacement, in the child's frame (its pin, for a pin connector)."""
        if connection.child in self.pole_cache:
            return self.pole_cache[connection.child]
        frame_a, frame_b = self.relative_frames(connection)
        rotation, translation = compose(frame_b, invert(frame_a))
        if abs(1 - rotation) < 1e-9:
            pole = complex(np.mean(to_complex(self.components[connection.child].outline)))
        else:
            pole = complex(apply(invert(frame_a), translation / (1 - rotation)))
        self.pole_cache[connection.child] = pole
        return pole

    def rocker_options(self, component: str, placement: Placement, pose_b_index: int):
        """The rockers worth trying on ``component`` with their children's candidates, best first.

        For each safety angle (``alpha_deg`` first), pair of propagator pivots and side
        (:meth:`rockers_of`), the children's best candidates; ranked by the shortest arm of the worst
        child (up to a comfortable length), then by the moment arm. Options are ranked in batches of
        :data:`_OPTIONS_BATCH` (:func:`chacra.synthesis.batches.ranked_batches`: those whose children
        find no candidate do not count, and a batch ends early with an option good enough); the next
        batch is looked at only when the caller asks for more (when the children's own subtrees fail).
        Finding the children's candidates is most of the search's time, and a rocker's own bars bound
        what its option can be worth, so an option is evaluated only when the ranking needs it.

        Yields
        ------
        (Placement, Rocker, list of candidate lists)
            The placement carries the rocker's pivot.
        """
        children = self.children(component)
        comfortable = _COMFORTABLE * self.hardware.min_hole_distance

        def worth(rocker: Rocker, worst: float) -> float:
            return min(worst, comfortable) - _LEVER_COST * sum(rocker.levers)

        def bound(option) -> tuple[float, float]:  # the children's arms are no longer than the bars, at best
            propagator = option[1].propagator
            return worth(option[1], min(propagator.length_m, propagator.length_n)), propagator.moment_arm

        def evaluate(option):
            pivoted, rocker = option
            candidates = [self.arm_placements(c, pivoted, rocker, pose_b_index) for c in children]
            if not all(candidates):
                return None
            propagator = rocker.propagator
            worst = min(min(c[0].shortest_arm for c in candidates), propagator.length_m, propagator.length_n)
            return worth(rocker, worst), candidates

        for (pivoted, rocker), candidates in ranked_batches(
                self.rockers_of(component, placement, pose_b_index), evaluate, bound, _OPTIONS_BATCH,
                _SATISFIED * self.hardware.min_hole_distance):
            yield pivoted, rocker, candidates

    def rockers_of(self, component: str, placement: Placement, pose_b_index: int):
        """The part's rockers in the order they are tried: for each safety angle (``alpha_deg`` first), pair
        of propagator pivots (most promising first) and side. Yields (placement with the rocker's pivot, Rocker)."""
        for alpha in self.options.alphas():
            for pivot, anchor, levers in self.propagator_pivots(component, placement, pose_b_index, alpha):
                pivoted = _with_rocker_pivot(placement, pivot)
                path = self.rocker_path(pivoted)  # the same for both sides
                for side in (1.0, -1.0):
                    rocker = self.rocker(pivoted, side, pose_b_index, alpha, anchor, levers, path)
                    if rocker is not None:
                        yield pivoted, rocker

    def subtree(self, component: str, placement: Placement, structure: Structure) -> Placement | None:
        """Place every connection below ``component`` (reached through ``placement``).

        Returns the placement, with the pivot chosen for the part's rocker, or None when no way is found.
        """
        children = self.children(component)
        if not children:
            return placement
        self.active[component] = placement
        for pivoted, rocker, candidates in self.rocker_options(component, placement, structure.pose_b_index):
            self.active[component] = pivoted
            chosen: dict[str, Placement] = {}
            ends: list[complex] = []  # the ends of the arms already on this rocker (pose a, parent frame)
            for connection, found in zip(children, candidates):
                for candidate in found:
                    end = candidate.driver_pivot + candidate.arm_length * candidate.arm_direction_a
                    if any(abs(end - other) < self.minimum for other in ends):
                        continue  # two arms of one rocker would put their holes too close
                    trial = structure.copy()
                    placed = self.subtree(connection.child, candidate, trial)
                    if placed is not None:
                        chosen[connection.child] = placed
                        ends.append(end)
                        structure.placements.update(trial.placements)
                        structure.rockers.update(trial.rockers)
                        break
                else:
                    break
            if len(chosen) == len(children):
                structure.placements.update(chosen)
                structure.rockers[component] = rocker
                return pivoted
        # a part further down that failed says why better than this part's propagator would: its options ran out
        # because of it (a hand drawn far from its forearm fails the forearm's rockers, not the shoulder's)
        if not any(part in self.failures for part in self.character.descendants(component)[1:]):
            connection = self.character.parent_connection(component) or children[0]
            thin = self.thin_rockers.get(component)
            short = self.short_propagators.get(component)
            if short is not None and thin is None:
                hardware = self.hardware
                self.fail(connection, f"the propagator to its children would have bars of "
                                      f"{math.floor(short * 10.0) / 10.0:.1f} mm at best, less than the "
                                      f"{hardware.min_hole_distance:g} mm two holes need with {hardware.describe()}",
                          "turn the part more between the poses, draw it larger, or use thinner pins ({pin})")
            elif thin is not None:
                self.fail(connection, f"the best propagator to its children keeps a transmission angle of only "
                                      f"{thin:.0f} degrees, below the minimum of "
                                      f"{self.options.min_transmission_deg:g}",
                          f"raise {{alpha}} (now {self.options.alpha_deg:g}) or lower {{min_transmission}}")
            else:
                self.fail(connection, "no propagator carries the motion on to its children with the safety angle",
                          "turn the parts less between the poses, or lower {alpha}")
        return None

    def run(self) -> Structure:
        root = self.character.root
        children = self.children(root)
        if not children:
            raise DesignError(root, "nothing", "the root has no connected parts to move",
                              "connect a part to the root")
        first, others = children[0], children[1:]
        for placement, motor in self.crank_placements(first):
            self.root_busy = []
            structure = Structure(motor, self.options.samples // 2)
            placement = self.subtree(first.child, placement, structure)
            if placement is None:
                continue
            structure.placements[first.child] = placement
            if not others:
                return structure
            geared = self.geared_limbs(others, placement, structure)
            if geared is not None:
                return geared
        raise self.first_failure()

    def geared_limbs(self, others: list[Connection], motor_placement: Placement, structure: Structure):
        """Place the root's other children on geared cranks; None when they or their gears do not fit.

        Each limb's candidates are tried best first, and one is kept only when a gear train from
        the motor still reaches every crank so far without two gears clashing.
        """
        motor_b, limbs, train = structure.motor_b, [], None
        for connection in others:
            self.root_busy = self.root_holes(structure) + ([g.centre for g in train.gears] if train else [])
            for candidate, _ in self.crank_placements(connection, structure.motor, motor_b,
                                                      motor_placement.driver_pivot, limit=24):
                limb = (connection.child, candidate.driver_pivot, candidate.arm_turn)
                cranks = [motor_placement.arm_length] + [structure.placements[c].arm_length for c, _, _ in limbs]
                train = self.gear_train(motor_placement, limbs + [limb], cranks + [candidate.arm_length],
                                        self.root_holes(structure) + [candidate.connector.pivot])
                if train is None:
                    continue
                trial = structure.copy()
                self.root_busy = self.root_holes(structure) + [g.centre for g in train.gears] + [
                    candidate.driver_pivot]
                placed = self.subtree(connection.child, candidate, trial)
                if placed is not None:
                    trial.placements[connection.child] = placed
                    structure, limbs = trial, limbs + [limb]
                    break
            else:
                # thicker pins than the defaults need larger bosses and gears: thinner ones may fit
                thinner = (f", or use thinner pins ({{pin}}, now {self.hardware.pin:g} mm)"
                           if self.hardware.pin > DEFAULT_HARDWARE.pin else "")
                in_phase = (f", or run {connection.child} in phase with the others (leave it out of {{out_of_phase}})"
                            if connection.child in self.options.out_of_phase else "")
                reason = "no crank for this limb can be geared to the motor without two gears clashing"
                hint = "move the limbs' joints apart on the root" + thinner + in_phase
                self.fail(connection, reason, hint)
                if len(limbs) >= self.gear_progress[0]:  # the limb that stopped the furthest try is to blame
                    self.gear_progress = (len(limbs) + 1, DesignError(connection.parent, connection.child, reason,
                                                                      hint))
                return None
        return Structure(structure.motor, structure.pose_b_index, structure.placements, structure.rockers, train)

    def on_root(self, centre: complex, holes=(), tip: float = 0.0) -> bool:
        """True where the root can carry a gear's axle: inside its outline (root frame), clear of its other holes.

        An idler of tip radius ``tip`` keeps its teeth a hole's radius and a wall from the root's other pins:
        a pin fixed on the root goes round inside a turning gear, which no layer order or slot can clear.
        """
        inside = self.root_inside.get(centre)
        if inside is None:  # the same centres come back for every gear train tried
            low_x, low_y, high_x, high_y = self.root_bounds
            # a point outside the outline's bounding box (or on it) is not inside the outline
            inside = self.root_inside[centre] = (low_x < centre.real < high_x and low_y < centre.imag < high_y
                                                 and bool(shapely.contains_xy(self.root_outline, centre.real,
                                                                              centre.imag)))
        if not inside:
            return False
        clear = max(self.minimum, tip + self.hardware.hole / 2 + self.hardware.wall) if tip else self.minimum
        gaps = [abs(centre - hole) for hole in holes]
        return all(gap < 1e-6 or gap >= clear for gap in gaps)

    def root_holes(self, structure: Structure) -> list[complex]:
        """The holes of the root so far: its pins, the cranks' axles, the propagators' pivots on it."""
        root = self.character.root
        holes = list(self.holes[root])
        for placement in structure.placements.values():
            if placement.connection.parent == root:
                holes += [placement.driver_pivot, placement.connector.pivot]
                if placement.connector.second_pivot is not None:
                    holes.append(placement.connector.second_pivot)
                rocker = structure.rockers.get(placement.connection.child)
                if rocker is not None:
                    holes.append(rocker.anchor)
        return holes

    def gear_train(self, motor_placement: Placement, limbs, cranks=(), holes=()) -> GearTrain | None:
        """The gear train from the motor to every limb's crank: gears whose crank pins keep a wall to the teeth.

        ``cranks`` are the cranks' lengths (the motor's first): each crank pin sits on its gear,
        inside the root circle less half the hole and the wall.
        """
        hardware = self.hardware
        for spec in (self.options.gears, _SMALL_GEARS, GearSpec(1.0, 18), GearSpec(2.0, 24)):
            root_radius = spec.crank_radius - 1.25 * spec.module
            if cranks and max(cranks) > root_radius - hardware.hole / 2 - hardware.wall:
                continue
            train = plan_gear_train(motor_placement.driver_pivot, motor_placement.connection.child, limbs, spec,
                                    on_root=lambda centre, tip: self.on_root(centre, holes, tip))
            if train is not None:
                return train
        return None

    def first_failure(self) -> DesignError:
        order = [c.child for c in self.character.connections]
        for child in order:
            if child in self.failures:
                found = self.failures[child]
                blamed = self.gear_progress[1]
                if blamed is not None and found.reason == blamed.reason:
                    # gears that clash: not the first limb that failed, but the one that stopped the try that
                    # placed the most limbs
                    return blamed
                return found
        connection = self.character.connections[0]
        return DesignError(connection.parent, connection.child, "no mechanism found", "move pose b")


def synthesize(character: Character, options: DesignOptions | None = None) -> Structure:
    """Decide every building block of the character's mechanism.

    Every arm, bar and part it adds keeps its holes at least ``options.hardware.min_hole_distance``
    apart. With ``options.allow_unbuildable``, when no such design exists, the best design with
    shorter arms is returned instead (down to 1 mm).

    Raises
    ------
    DesignError
        Naming the first connection that cannot be built, why, and what to change.
    """
    options = options or DesignOptions()
    shared: dict = {}  # what the designers of this call find alike (see _Designer.connectors_for)
    try:
        return _designed(character, options, shared=shared)
    except DesignError:
        if not options.allow_unbuildable:
            raise
        return _designed(character, options, relaxed=True, shared=shared)


def _designed(character: Character, options: DesignOptions, relaxed: bool = False,
              shared: dict | None = None) -> Structure:
    """Design; a root whose gears clash is tried again with shorter cranks, which fit on smaller gears."""
    shared = {} if shared is None else shared
    first = _Designer(character, options, relaxed, shared=shared)
    try:
        return first.run()
    except DesignError as error:
        if len(character.children(character.root)) < 2 or "gears clashing" not in error.reason:
            raise
        second = _Designer(character, options, relaxed, crank_gear=_SMALL_GEARS, shared=shared)
        try:
            return second.run()
        except DesignError as small:
            # the small gears' error only when they placed more limbs: then its limb is the one to blame
            raise (small if second.gear_progress[0] > first.gear_progress[0] else error) from None

"""Connectors (§4.1): the two-bar couplings that leave one degree of freedom between two parts.

A pin sits at the pole of the child's displacement relative to the parent
(the one point that does not move between pose a and pose b), when that
pole lies in both regions. Otherwise two bars join the parts: for a point
``A`` of the child, a parent pivot ``G`` on the perpendicular bisector of
A's two positions is the same distance from both, so the bar ``GA`` carries
``A`` exactly from pose a to pose b. Two such bars make a four-bar linkage
whose coupler is the child: a *parallel* coupling when the bars do not
cross, a *cross* coupling when they do. Each candidate is simulated from
pose a to pose b and kept only when it gets there on its assembly branch,
without passing a toggle position and without folding over from parallel
to cross (or back) on the way.

Exact connectors meet pose b to rounding error. When there is none (the pole
outside the regions and no two bisector pivots inside the parent's region
that make a working four-bar), the paper's sampling gives approximate ones:
regularly spaced samples in both regions, a fixed number of random pairs
(one point of each region: an *edge*) ranked by how little their distance
varies between the poses (``|ln(d_a / d_b)|``), and the best edges combined
two by two into couplings whose bar lengths are those of pose a. Such a
coupling turns its first bar to where the child comes closest to pose b, and
misses pose b by ``error_mm``; it is kept only when it brings the child, and
every part the child carries, within the pose B tolerance of verify
(:func:`chacra.analysis.verify.pose_b_tolerance`). Its ``sweep`` is that
turn of the first bar, so a trimmer built for it drives the child exactly
where the coupling can take it.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import shapely

from chacra.analysis.verify import pose_b_tolerance
from chacra.geometry import regular_samples
from chacra.hardware import DEFAULT_HARDWARE
from chacra.model import Character, Connection
from chacra.synthesis.dyads import finite
from chacra.synthesis.frames import Frame, apply, compose, frame_of, invert, to_complex
from chacra.synthesis.regions import ConnectionRegions, connection_regions

__all__ = ["Connector", "relative_frames", "find_connectors", "connector_frames", "bar_tip_path",
           "coupling_frames", "pose_b_error", "carried_points"]

_TRANSLATION_SWEEP = math.radians(0.05)  # below this relative rotation the motion is a translation
_REGION_SAMPLES = 36  # sample points per region for two-bar couplings
_PATH_SAMPLES = 24  # configurations checked between the poses
_MIN_BAR = DEFAULT_HARDWARE.min_hole_distance  # mm: shorter bars cannot carry two pin holes (by default)
_EDGES = 12  # best-ranked edges combined two by two into approximate couplings (66 pairs, both orders)
_SWEEP_GRID = 9  # first-bar turns tried around the best one in each refinement ...
_SWEEP_ROUNDS = 5  # ... each a quarter as wide: 4^-5 of a quarter of the turn, a few micro-radians
_PATH_FRACTIONS = np.linspace(0.0, 1.0, _PATH_SAMPLES + 1)  # of bar 1's turn, at the configurations checked
_SWEEP_STEPS = np.linspace(-1.0, 1.0, _SWEEP_GRID)  # of a refinement's width


@dataclass(frozen=True)
class Connector:
    """A coupling between ``parent`` and ``child``.

    Points ``pivot`` and ``second_pivot`` are in the parent's sketch frame,
    ``tip`` and ``second_tip`` in the child's. For a pin, ``pivot`` and ``tip``
    are the pin centre in both frames. For two bars, bar 1 joins ``pivot`` to
    ``tip`` and bar 2 joins ``second_pivot`` to ``second_tip``.

    Attributes
    ----------
    kind : str
        ``"pin"``, ``"parallel"`` or ``"cross"``.
    sweep : float
        Rotation (radians) of the rotor from pose a to pose b: the child
        itself about the pin, or bar 1 about its pivot. For an approximate
        connector, the rotation that brings the child nearest pose b.
    branch : float
        Assembly branch of the four-bar (+1 or -1); 0 for a pin.
    margin_deg : float
        Smallest transmission angle at bar 2 between the poses (90 for a pin).
    error_mm : float
        How far from pose b the connector brings the child and the parts it
        carries, at the worst outline vertex (0 when exact).
    """

    kind: str
    parent: str
    child: str
    pivot: complex
    tip: complex
    sweep: float
    second_pivot: complex | None = None
    second_tip: complex | None = None
    branch: float = 0.0
    margin_deg: float = 90.0
    error_mm: float = 0.0

    @property
    def exact(self) -> bool:
        """Whether the connector meets pose b exactly (to rounding error)."""
        return self.error_mm == 0.0


def relative_frames(character: Character, connection: Connection) -> tuple[Frame, Frame]:
    """The child's sketch frame in the parent's sketch frame, in pose a and in pose b."""
    frames = []
    for pose in ("a", "b"):
        parent = frame_of(character.transform(connection.parent, pose))
        child = frame_of(character.transform(connection.child, pose))
        frames.append(compose(invert(parent), child))
    return frames[0], frames[1]


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _covers(region, points: np.ndarray, tolerance: float = 1e-6) -> np.ndarray:
    points = np.atleast_1d(points)
    inside = shapely.contains_xy(region, points.real, points.imag)
    if not inside.all():
        near = shapely.distance(region, shapely.points(np.column_stack([points.real, points.imag]))) <= tolerance
        inside = inside | near
    return inside


def _pin(connection: Connection, regions: ConnectionRegions, frame_a: Frame, frame_b: Frame):
    """The pin at the pole, or None with the pole (or None for a translation)."""
    sweep = _wrap(cmath.phase(frame_b[0] / frame_a[0]))
    if abs(sweep) < _TRANSLATION_SWEEP:
        return None, None
    # the displacement x -> Db(Da^-1(x)) in the parent frame is z x + t; its fixed point is t / (1 - z)
    rotation, translation = compose(frame_b, invert(frame_a))
    pole = translation / (1 - rotation)
    tip = apply(invert(frame_a), pole)
    if _covers(regions.parent, np.array([pole]))[0] and _covers(regions.child, np.array([tip]))[0]:
        return Connector("pin", connection.parent, connection.child, complex(pole), complex(tip), sweep), pole
    return None, pole


@lru_cache(maxsize=256)
def _region_samples(child_wkb: bytes, parent_wkb: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Regular samples of both regions (complex), cached: while a person drags, the regions stay put."""
    child, parent = shapely.from_wkb(child_wkb), shapely.from_wkb(parent_wkb)
    return to_complex(_samples(child, _REGION_SAMPLES)), to_complex(_samples(parent, 4 * _REGION_SAMPLES))


def _bars(regions: ConnectionRegions, frame_a: Frame, frame_b: Frame, min_bar: float = _MIN_BAR):
    """Exact bars: child points with a parent pivot on their bisector, inside the parent region.

    Returns arrays (n,) of pivots (parent frame), tips (child frame), tip positions in poses a and b
    (parent frame).
    """
    child_points, parent_points = _region_samples(shapely.to_wkb(regions.child), shapely.to_wkb(regions.parent))
    at_a, at_b = apply(frame_a, child_points), apply(frame_b, child_points)
    middle = 0.5 * (at_a + at_b)
    chord = at_b - at_a
    length = np.abs(chord)
    moving = length > 1e-9
    child_points, at_a, at_b, middle, chord, length = (v[moving] for v in (child_points, at_a, at_b, middle, chord, length))
    along = 1j * chord / length  # bisector direction
    spacing = math.sqrt(max(regions.parent.area, 1e-9) / max(len(parent_points), 1))
    offset = parent_points[None, :] - middle[:, None]
    across = (offset * np.conj(chord / length)[:, None]).real  # distance from the bisector
    near = np.abs(across) <= 0.5 * spacing
    rows, columns = np.nonzero(near)
    pivots = middle[rows] + along[rows] * (offset[rows, columns] * np.conj(along[rows])).real
    keep = _covers(regions.parent, pivots) if len(pivots) else np.zeros(0, dtype=bool)
    rows, pivots = rows[keep], pivots[keep]
    reach = np.abs(pivots - at_a[rows])
    keep = reach >= min_bar
    rows, pivots = rows[keep], pivots[keep]
    return pivots, child_points[rows], at_a[rows], at_b[rows]


def _samples(region, count: int) -> np.ndarray:
    geometry = region if region.geom_type == "Polygon" else max(getattr(region, "geoms", [region]),
                                                                 key=lambda g: g.area)
    if geometry.is_empty or geometry.area <= 0:
        return np.zeros((0, 2))
    return regular_samples(np.asarray(geometry.exterior.coords)[:-1], count)


def bar_tip_path(pivot, tip_a, second_pivot, second_tip_a, sweeps: np.ndarray, branch):
    """Four-bar positions for bar 1 turned by ``sweeps`` from pose a.

    All points in the parent frame; arrays broadcast, ``sweeps`` shape (..., K).

    Returns
    -------
    tip, second_tip : complex arrays (..., K)
    height_squared : ndarray (..., K)
        Negative where the linkage cannot close.
    sine : ndarray (..., K)
        Sine of the transmission angle at the second tip.
    """
    coupler = np.abs(second_tip_a - tip_a)
    rocker = np.abs(second_tip_a - second_pivot)
    tip = pivot + np.exp(1j * sweeps) * (tip_a - pivot)
    span = second_pivot - tip
    span_squared = np.abs(span) ** 2
    # bar 1's tip on the second pivot (span 0) or a bar of length 0: no meeting point, no NaN warning
    with np.errstate(divide="ignore", invalid="ignore"):
        along = 0.5 + 0.5 * (coupler ** 2 - rocker ** 2) / span_squared
        height_squared = coupler ** 2 / span_squared - along ** 2
        height = np.sqrt(np.maximum(height_squared, 0.0))
        second_tip = tip + span * (along + 1j * branch * height)
        sine = span_squared * height / (coupler * rocker)
    return tip, second_tip, finite(height_squared, nan=-1.0), finite(sine, nan=0.0)


def coupling_frames(tip, second_tip, child_tip, child_second_tip) -> Frame:
    """The child's frame (parent frame) from where its two bar tips are, arrays broadcast.

    ``tip`` and ``second_tip`` are the tips' positions in the parent frame;
    ``child_tip`` and ``child_second_tip`` the same points in the child's frame.
    """
    rotation = (second_tip - tip) / (child_second_tip - child_tip)
    return rotation, tip - rotation * child_tip


def pose_b_error(frames: Frame, frame_b: Frame, points: np.ndarray) -> np.ndarray:
    """Largest distance (mm) between where ``frames`` and ``frame_b`` put ``points``.

    Parameters
    ----------
    frames : pair of complex arrays, shape (...)
        Frames reached (the child's frame in the parent's frame).
    frame_b : Frame
        The frame of pose b.
    points : complex array, shape (P,)
        Points of the child's frame (see :func:`carried_points`).

    Returns
    -------
    ndarray, shape (...)
    """
    rotation, translation = (np.asarray(v) for v in frames)
    offset = (translation - frame_b[1])[..., None] + (rotation - frame_b[0])[..., None] * points
    return np.abs(offset).max(axis=-1)


def carried_points(character: Character, child: str) -> np.ndarray:
    """Where pose b puts the outlines of ``child`` and of every part below it, in the child's frame.

    A connector that misses pose b moves all of them, the far ones most when
    it also turns the child a little too far; the largest miss is at a vertex
    of their convex hull, so only the hull's vertices are returned.

    Returns
    -------
    complex array, shape (P,)
    """
    to_child = invert(frame_of(character.transform(child, "b")))
    parts, points = [child], []
    for part in parts:  # breadth first: ``parts`` grows while it is read
        parts += [c.child for c in character.children(part)]
        outline = to_complex(character.component(part).outline)
        points.append(apply(to_child, apply(frame_of(character.transform(part, "b")), outline)))
    points = np.concatenate(points)
    hull = shapely.get_coordinates(shapely.convex_hull(shapely.multipoints(np.column_stack([points.real,
                                                                                          points.imag]))))
    return to_complex(hull) if len(hull) >= 3 else points


def _branch(tip_a, second_pivot, second_tip_a):
    return np.where(((np.conj(second_pivot - tip_a) * (second_tip_a - tip_a)).imag) >= 0, 1.0, -1.0)


def _crossing(p1, q1, p2, q2) -> np.ndarray:
    """Whether segments p1-q1 and p2-q2 cross (arrays of complex)."""
    def side(a, b, c):
        return ((np.conj(b - a) * (c - a)).imag)
    return (side(p1, q1, p2) * side(p1, q1, q2) < 0) & (side(p2, q2, p1) * side(p2, q2, q1) < 0)


def _folds(pivot, tip, second_pivot, second_tip) -> np.ndarray:
    """Whether a coupling turns from parallel into cross (or back) along its path (arrays (N, K)) -> (N,).

    The paper rules such couplings out as degenerate: the bars pass over
    each other's pivots, and the kind chosen at pose a would not hold.
    """
    crossing = _crossing(pivot, tip, second_pivot, second_tip)
    return (crossing != crossing[:, :1]).any(axis=1)


def _coupling_paths(pivot, tip_a, second_pivot, second_tip_a, sweep, branch, min_transmission_deg):
    """Simulate N four-bar couplings as bar 1 turns by ``sweep`` (N,) from pose a (all in the parent frame).

    Returns
    -------
    good : bool array (N,)
        Closes everywhere on its branch (no toggle), keeps the transmission angle at bar 2 at least
        ``min_transmission_deg``, does not fold over, and bar 1 turns by more than a milliradian.
    margin : array (N,)
        Smallest transmission angle at bar 2 along the path (degrees).
    second_tip : complex array (N,)
        Where bar 2's tip arrives.
    """
    fractions = _PATH_FRACTIONS
    tip, second_tip, height, sine = bar_tip_path(pivot[:, None], tip_a[:, None], second_pivot[:, None],
                                                 second_tip_a[:, None], sweep[:, None] * fractions[None, :],
                                                 branch[:, None])
    closes = height.min(axis=1) > 0
    margin = np.degrees(np.arcsin(np.clip(sine.min(axis=1), 0, 1)))
    folds = _folds(pivot[:, None], tip, second_pivot[:, None], second_tip)
    good = closes & (margin >= min_transmission_deg) & ~folds & (np.abs(sweep) > 1e-3)
    return good, margin, second_tip[:, -1]


def _two_bar_connectors(connection: Connection, regions: ConnectionRegions, frame_a: Frame, frame_b: Frame,
                        rng: np.random.Generator, pairs: int, min_transmission_deg: float,
                        min_bar: float = _MIN_BAR, spacing: tuple[float, float] | None = None,
                        limit: int | None = None) -> list[Connector]:
    pivots, tips, at_a, at_b = _bars(regions, frame_a, frame_b, min_bar)
    pivot_spacing, tip_spacing = spacing or (min_bar, min_bar)
    count = len(pivots)
    if count < 2:
        return []
    first = rng.integers(0, count, size=pairs)
    second = rng.integers(0, count, size=pairs)
    # the two tips are holes of the child, the two pivots holes of the parent
    keep = ((np.abs(tips[first] - tips[second]) >= tip_spacing)
            & (np.abs(pivots[first] - pivots[second]) >= pivot_spacing))
    first, second = first[keep], second[keep]
    if not len(first):
        return []
    sweep = np.angle((at_b[first] - pivots[first]) / (at_a[first] - pivots[first]))
    branch = _branch(at_a[first], pivots[second], at_a[second])
    columns = (pivots[first], at_a[first], pivots[second], at_a[second], sweep, branch, at_b[second])
    if limit is None:
        ranked, margin = _ranked_couplings(columns, min_transmission_deg, np.arange(len(sweep)))
    else:
        ranked, margin = _best_couplings(columns, min_transmission_deg, limit)
    crossing = _crossing(pivots[first], at_a[first], pivots[second], at_a[second])
    found = []
    for k in ranked[:limit].tolist():
        kind = "cross" if crossing[k] else "parallel"
        found.append(Connector(kind, connection.parent, connection.child, complex(pivots[first[k]]),
                               complex(tips[first[k]]), float(sweep[k]), complex(pivots[second[k]]),
                               complex(tips[second[k]]), float(branch[k]), float(margin[k])))
    return found


def _best_turns(pivot, tip_a, second_pivot, second_tip_a, branch, child_tip, child_second_tip, start,
                frame_b: Frame, points: np.ndarray, budget: float):
    """For N couplings, the turn of bar 1 (near ``start``, (N,)) that brings the child nearest pose b.

    ``_SWEEP_ROUNDS`` refinements of a grid of ``_SWEEP_GRID`` turns: first
    within a quarter of ``start`` (and at least 0.6 degrees) either side of
    it, then each round within one grid step either side of the best turn.
    After each round, couplings that cannot come within ``budget`` are
    dropped: between grid turns the error is taken to fall at most by its
    largest change from one grid turn to the next (the error is smooth and
    the grid fine), so one whose best minus that change exceeds the budget is out.

    Returns
    -------
    kept : int array (n,)
        Indices of the couplings that may come within the budget.
    sweep, error : arrays (n,)
        Their turn (radians) and how far the child and the parts it carries then are from pose b (mm).
    """
    kept = np.arange(len(start))
    width = np.maximum(0.25 * np.abs(start), 0.01)
    centre = start
    steps = _SWEEP_STEPS
    columns = (pivot, tip_a, second_pivot, second_tip_a, branch, child_tip, child_second_tip)
    for _ in range(_SWEEP_ROUNDS):
        p, t, q, u, side, c, d = (v[kept] for v in columns)
        sweeps = centre[:, None] + width[:, None] * steps[None, :]
        tip, second_tip, height, _ = bar_tip_path(p[:, None], t[:, None], q[:, None], u[:, None], sweeps,
                                                  side[:, None])
        frames = coupling_frames(tip, second_tip, c[:, None], d[:, None])
        error = np.where(height > 0, pose_b_error(frames, frame_b, points), np.inf)
        best = np.argmin(error, axis=1)
        rows = np.arange(len(best))
        lowest = error[rows, best]
        with np.errstate(invalid="ignore"):  # inf - inf where a grid turn does not close: no bound, kept
            change = np.nan_to_num(np.abs(np.diff(error, axis=1)), nan=np.inf).max(axis=1)
            hopeful = np.isfinite(lowest) & (lowest - change <= budget)
        kept, centre, width = kept[hopeful], sweeps[rows, best][hopeful], width[hopeful] * (2.0 / (_SWEEP_GRID - 1))
        lowest = lowest[hopeful]
        if not len(kept):
            break
    return kept, centre, lowest


def _ranked_couplings(columns, min_transmission_deg: float, rows: np.ndarray):
    """The couplings ``rows`` (indices into ``columns``) that work, by rank (:func:`_two_bar_ranks`, ties in the
    order of ``rows``), with the margins of all of them (nan where not simulated).

    ``columns`` are (pivot, tip_a, second_pivot, second_tip_a, sweep, branch, second_tip_b), arrays (N,): a
    coupling works when :func:`_coupling_paths` finds it good and it brings bar 2's tip to ``second_tip_b``.
    """
    pivot, tip_a, second_pivot, second_tip_a, sweep, branch, second_tip_b = (v[rows] for v in columns)
    good, margin, arrival = _coupling_paths(pivot, tip_a, second_pivot, second_tip_a, sweep, branch,
                                            min_transmission_deg)
    good &= np.abs(arrival - second_tip_b) < 1e-6 * (1 + np.abs(second_tip_b))
    chosen = np.nonzero(good)[0]
    margins = np.full(len(columns[4]), np.nan)
    margins[rows] = margin
    return rows[chosen[np.argsort(_two_bar_ranks(margin[chosen], sweep[chosen]), kind="stable")]], margins


def _best_couplings(columns, min_transmission_deg: float, limit: int, chunk: int = 32):
    """The first ``limit`` of :func:`_ranked_couplings` of every coupling, simulating no more than they need.

    A coupling's rank is at least that of a margin of 60 degrees (the best a margin can do): the couplings are
    simulated a chunk at a time in the order of that bound (then of their index), until ``limit`` working ones
    rank before anything left (a rank and an index). Each row's numbers are its own (element by element, the
    arrays small), so the couplings found, their order and their margins are those of simulating them all.
    """
    sweep = columns[4]
    lower = _two_bar_ranks(np.full(len(sweep), 60.0), sweep)
    visit = np.argsort(lower, kind="stable")
    ranked = np.zeros(0, dtype=int)
    margins = np.full(len(sweep), np.nan)
    position = 0
    while position < len(visit):
        rows = np.sort(visit[position: position + chunk])
        position, chunk = position + chunk, 2 * chunk
        found, margin = _ranked_couplings(columns, min_transmission_deg, rows)
        margins[rows] = margin[rows]
        ranked = np.concatenate([ranked, found])
        # every coupling found so far by (rank, index), as the plain ranking orders them
        ranks = _two_bar_ranks(margins[ranked], sweep[ranked])
        ranked = ranked[np.lexsort((ranked, ranks))]
        if len(ranked) >= limit and position < len(visit):
            last = ranked[limit - 1]
            rank = _two_bar_ranks(margins[last: last + 1], sweep[last: last + 1])[0]
            following = visit[position]
            if (rank, last) < (lower[following], following):
                break
    return ranked, margins


def _approximate_two_bars(connection: Connection, regions: ConnectionRegions, frame_a: Frame, frame_b: Frame,
                          rng: np.random.Generator, pairs: int, min_transmission_deg: float, points: np.ndarray,
                          budget: float, min_bar: float = _MIN_BAR,
                          spacing: tuple[float, float] | None = None) -> list[Connector]:
    """The paper's sampling: random edges ranked by distance variation, the best combined two by two."""
    child_points, parent_points = _region_samples(shapely.to_wkb(regions.child), shapely.to_wkb(regions.parent))
    if not len(child_points) or not len(parent_points):
        return []
    child_index = rng.integers(0, len(child_points), size=pairs)
    parent_index = rng.integers(0, len(parent_points), size=pairs)
    tips, pivots = child_points[child_index], parent_points[parent_index]
    at_a, at_b = apply(frame_a, tips), apply(frame_b, tips)
    length_a, length_b = np.abs(at_a - pivots), np.abs(at_b - pivots)
    usable = np.nonzero(np.minimum(length_a, length_b) >= min_bar)[0]
    if len(usable) < 2:
        return []
    variation = np.abs(np.log(length_a[usable] / length_b[usable]))
    ranked = usable[np.argsort(variation, kind="stable")]
    # random pairs repeat: keep each edge once
    _, first_seen = np.unique(child_index[ranked] * len(parent_points) + parent_index[ranked], return_index=True)
    edges = ranked[np.sort(first_seen)][:_EDGES]
    upper, lower = np.triu_indices(len(edges), 1)
    first, second = edges[np.concatenate([upper, lower])], edges[np.concatenate([lower, upper])]
    pivot_spacing, tip_spacing = spacing or (min_bar, min_bar)
    keep = ((np.abs(tips[first] - tips[second]) >= tip_spacing)
            & (np.abs(pivots[first] - pivots[second]) >= pivot_spacing))
    first, second = first[keep], second[keep]
    if not len(first):
        return []
    branch = _branch(at_a[first], pivots[second], at_a[second])
    start = np.angle((at_b[first] - pivots[first]) / (at_a[first] - pivots[first]))
    kept, sweep, error = _best_turns(pivots[first], at_a[first], pivots[second], at_a[second], branch,
                                     tips[first], tips[second], start, frame_b, points, budget)
    if not len(kept):
        return []
    first, second, branch = first[kept], second[kept], branch[kept]
    good, margin, _ = _coupling_paths(pivots[first], at_a[first], pivots[second], at_a[second], sweep, branch,
                                      min_transmission_deg)
    good &= error <= budget
    crossing = _crossing(pivots[first], at_a[first], pivots[second], at_a[second])
    found = [Connector("cross" if crossing[k] else "parallel", connection.parent, connection.child,
                       complex(pivots[first[k]]), complex(tips[first[k]]), float(sweep[k]),
                       complex(pivots[second[k]]), complex(tips[second[k]]), float(branch[k]), float(margin[k]),
                       float(error[k]))
             for k in np.nonzero(good)[0]]
    return found


def _two_bar_ranks(margin_deg: np.ndarray, sweep: np.ndarray) -> np.ndarray:
    """Lower is better: good transmission, and a first bar that turns little (a trimmer can drive it)."""
    return -np.minimum(margin_deg, 60.0) + np.maximum(np.degrees(np.abs(sweep)) - 40.0, 0.0)


def find_connectors(character: Character, connection: Connection, *, rng: np.random.Generator | None = None,
                    pairs: int = 400, min_transmission_deg: float = 20.0, regions: ConnectionRegions | None = None,
                    two_bars: bool = True, min_bar: float = _MIN_BAR, spacing: tuple[float, float] | None = None,
                    limit: int | None = None, frames: tuple[Frame, Frame] | None = None,
                    known_pin: tuple | None = None):
    """Candidate connectors for one connection, best first, with what was found about the motion.

    Parameters
    ----------
    rng : numpy.random.Generator, optional
        Draws the random pairs (default: seeded with 0).
    pairs : int
        How many random pairs are drawn: of bisector bars for exact couplings, of edges for approximate ones.
    min_transmission_deg : float
        Smallest transmission angle at bar 2 of a two-bar coupling between the poses.
    regions : ConnectionRegions, optional
        The connection's regions (default: :func:`connection_regions`).
    two_bars : bool
        Whether to look for exact two-bar couplings when the exact pin exists too.
    min_bar : float
        The shortest bar, and the least distance between the two bars' pivots and between their tips (mm):
        two holes of one part (:attr:`chacra.hardware.Hardware.min_hole_distance`).
    spacing : (float, float), optional
        The least distance between the two bars' pivots and between their tips, when not ``min_bar``.
    limit : int, optional
        At most this many exact two-bar couplings are returned (the best; default: all). The random
        draws, and so the generator's state afterwards, do not depend on it.
    frames : (Frame, Frame), optional
        :func:`relative_frames` of the connection, when the caller has them.
    known_pin : (Connector or None, complex or None), optional
        The pin and the pole an earlier call found for the same connection and regions (the first
        connector it returned when that is a pin, and its pole), when the caller has them.

    Returns
    -------
    connectors : list of Connector
        Exact connectors first: the pin when the pole lies in both regions, then two-bar couplings by
        margin. Only when there is no exact one, approximate connectors (``error_mm > 0``), nearest
        pose b first.
    pole : complex or None
        The pole of the relative displacement (parent frame), None for a pure translation.
    """
    rng = rng if rng is not None else np.random.default_rng(0)
    regions = regions if regions is not None else connection_regions(character, connection)
    frame_a, frame_b = relative_frames(character, connection) if frames is None else frames
    pin, pole = _pin(connection, regions, frame_a, frame_b) if known_pin is None else known_pin
    found = [pin] if pin is not None else []
    if two_bars or pin is None:
        found += _two_bar_connectors(connection, regions, frame_a, frame_b, rng, pairs, min_transmission_deg,
                                     min_bar, spacing, limit)
    if not found:
        budget = pose_b_tolerance(character.largest_extent())
        points = carried_points(character, connection.child)
        approximate = _approximate_two_bars(connection, regions, frame_a, frame_b, rng, pairs,
                                            min_transmission_deg, points, budget, min_bar, spacing)
        found = sorted(approximate, key=lambda c: (c.error_mm, -c.margin_deg))
    return found, pole


def connector_frames(connector: Connector, frame_a: Frame, sweeps: np.ndarray) -> Frame:
    """The child's frame in the parent frame when the rotor has turned by ``sweeps`` (array) from pose a."""
    turn = np.exp(1j * np.asarray(sweeps, dtype=float))
    if connector.kind == "pin":
        rotation = turn * frame_a[0]
        return rotation, connector.pivot + turn * (frame_a[1] - connector.pivot)
    tip_a, second_tip_a = apply(frame_a, connector.tip), apply(frame_a, connector.second_tip)
    tip, second_tip, _, _ = bar_tip_path(connector.pivot, tip_a, connector.second_pivot, second_tip_a,
                                         np.asarray(sweeps, dtype=float), connector.branch)
    return coupling_frames(tip, second_tip, connector.tip, connector.second_tip)

"""Where parts meet during the motion: every body's outline at every motor step, tested at once.

Every body keeps one grown outline in its own frame, with the disc about its
centre that holds it. Two bodies (or a body and a pin) can only meet at a step
where their discs do, which numpy finds for all the steps at once from the
bodies' poses alone; only those entries get an exact shapely predicate, in the
frame of one of the two (a rigid motion keeps distances), against its outline
prepared once. The predicates run vectorized, in rounds: a pair found to meet
at one step is settled and never tested again, so the cost goes to the pairs
that come close without touching. Memory grows with the bodies times the steps
and with the entries tested, never with the steps times the vertices.

The outlines are first grown by half the clearance and by half the largest
distance their points move from one checked step to the next (then simplified
a little outward): a plain ``intersects`` between two grown outlines then
means the parts come closer than the clearance, and two parts that touch
between two checked steps are caught at one of them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon

from chacra.model import Mechanism, Motion

__all__ = ["MotionShapes", "collision_outline", "grown_outline", "grown_outlines", "outline_supports", "point_bounds",
           "pose_rows", "step_motion", "step_motions", "surely_farther", "sweep"]

_SIMPLIFY = 0.25  # mm: outlines tested for collisions may stand out this much more


def sweep(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Body-frame points of shape (n, 2) placed at every pose row of shape (S, 3): shape (S, n, 2)."""
    angle = np.radians(rows[:, 0])[:, None]
    cos, sin = np.cos(angle), np.sin(angle)
    x, y = points[None, :, 0], points[None, :, 1]
    return np.stack([cos * x - sin * y + rows[:, 1:2], sin * x + cos * y + rows[:, 2:3]], axis=-1)


def pose_rows(mechanism: Mechanism, motion: Motion) -> dict[str, np.ndarray]:
    """``[rotation_deg, tx, ty]`` of every body at every step, shape (S, 3); a body not in the motion stays put."""
    rows = {}
    for body in mechanism.bodies:
        if body.id in motion.poses:
            rows[body.id] = np.asarray(motion.poses[body.id], dtype=float).reshape(-1, 3)
        else:
            rows[body.id] = np.tile(np.asarray(body.pose_a.as_row(), dtype=float), (max(motion.steps, 1), 1))
    return rows


def collision_outline(outline: np.ndarray, role: str, segments: int = 16) -> np.ndarray:
    """What a part sweeps for collisions, shape (m, 2): its outline, or for a gear its tip circle.

    A gear turns about its centre, so over a motion it fills its tip circle;
    the circle (circumscribed, so never smaller than the teeth) is also far
    cheaper to test than the teeth.
    """
    outline = np.asarray(outline, dtype=float)
    if role != "gear":
        return outline
    radius = float(np.max(np.hypot(outline[:, 0], outline[:, 1])))
    count = 4 * segments
    radius /= np.cos(np.pi / count)  # circumscribed
    angles = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    return radius * np.column_stack([np.cos(angles), np.sin(angles)])


def grown_outline(outline: np.ndarray, grow: float) -> np.ndarray:
    """The outline grown by ``grow`` and simplified outward by at most ``_SIMPLIFY``, shape (m, 2).

    It contains every point within ``grow`` of the outline.
    """
    polygon = Polygon(np.asarray(outline, dtype=float))
    if not polygon.is_valid:
        polygon = polygon.buffer(0)
    grown = polygon.buffer(grow + _SIMPLIFY, quad_segs=3).simplify(_SIMPLIFY, preserve_topology=True)
    if grown.geom_type == "MultiPolygon":
        grown = max(grown.geoms, key=lambda g: g.area)
    return np.asarray(grown.exterior.coords, dtype=float)[:-1]


_CHUNK = 4096  # points moved at a time by step_motion: memory bounded by steps times this, not by the vertices
_HULL_ABOVE = 256  # vertices: step_motion moves only the convex hull of larger outlines
_STEP_ENTRIES = 1 << 15  # points times steps moved at a time by step_motions


def grown_outlines(outlines: list[np.ndarray], grows: list[float]) -> list[np.ndarray]:
    """:func:`grown_outline` of many outlines at once (the same shapes), shape (m, 2) each."""
    if not outlines:
        return []
    polygons = _polygons(outlines)
    invalid = np.flatnonzero(~shapely.is_valid(polygons))
    if len(invalid):
        polygons[invalid] = shapely.buffer(polygons[invalid], 0)
    grown = shapely.simplify(shapely.buffer(polygons, np.asarray(grows, dtype=float) + _SIMPLIFY, quad_segs=3),
                             _SIMPLIFY, preserve_topology=True)
    result = []
    for shape in grown:
        if shape.geom_type == "MultiPolygon":
            shape = max(shape.geoms, key=lambda g: g.area)
        result.append(np.asarray(shape.exterior.coords, dtype=float)[:-1])
    return result


def _boxes_and_radii(outlines: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every outline's box centre (B, 2), the radius about it that holds the outline (B,) and the box's half
    width and height (B, 2): all outlines at once, the values one at a time gives (the same sums)."""
    if not outlines:
        return np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2))
    sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
    flat = np.concatenate([np.asarray(outline, dtype=float).reshape(-1, 2) for outline in outlines])
    starts = np.r_[0, np.cumsum(sizes)[:-1]]
    x, y = np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1])
    low = np.column_stack([np.minimum.reduceat(x, starts), np.minimum.reduceat(y, starts)])
    high = np.column_stack([np.maximum.reduceat(x, starts), np.maximum.reduceat(y, starts)])
    centres = (low + high) / 2
    owner = np.repeat(np.arange(len(outlines)), sizes)
    radii = np.maximum.reduceat(np.hypot(x - centres[owner, 0], y - centres[owner, 1]), starts)
    return centres, radii, (high - low) / 2


_DIRECTIONS = np.column_stack([np.cos(np.arange(8) * np.pi / 8), np.sin(np.arange(8) * np.pi / 8)])  # (D, 2)
_FARTHER_SLACK = 1e-6  # mm: far more than the rounding of the projections, far less than any clearance


def outline_supports(outlines: list[np.ndarray]) -> np.ndarray:
    """How far every outline reaches along a few directions, both ways: shape (B, D, 2), the least and the
    greatest projection of its vertices on each of :data:`_DIRECTIONS` (a polygon's projection is its
    vertices'). Together they bound the outline by ``2 D`` half-planes (see :func:`surely_farther`)."""
    if not outlines:
        return np.zeros((0, len(_DIRECTIONS), 2))
    sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
    flat = np.concatenate([np.asarray(outline, dtype=float).reshape(-1, 2) for outline in outlines])
    projections = flat @ _DIRECTIONS.T  # (N, D)
    starts = np.r_[0, np.cumsum(sizes)[:-1]]
    return np.stack([np.minimum.reduceat(projections, starts, axis=0),
                     np.maximum.reduceat(projections, starts, axis=0)], axis=-1)


def surely_farther(x: np.ndarray, y: np.ndarray, supports: np.ndarray, distance) -> np.ndarray:
    """Whether each point (``x``, ``y``, shape (k,)) lies farther than ``distance`` (scalar or (k,)) from
    the outline of its ``supports`` (shape (k, D, 2), :func:`outline_supports`): beyond one of its half-planes
    by more than that and a slack. True only where a distance test would surely say so; False says nothing.
    """
    projections = np.asarray(x, dtype=float)[:, None] * _DIRECTIONS[:, 0] + \
        np.asarray(y, dtype=float)[:, None] * _DIRECTIONS[:, 1]  # (k, D)
    margin = (np.asarray(distance, dtype=float) + _FARTHER_SLACK).reshape(-1, 1)
    return np.any((projections - supports[..., 1] > margin) | (supports[..., 0] - projections > margin), axis=1)


def _surely_apart(x: np.ndarray, y: np.ndarray, starts: np.ndarray, supports: np.ndarray) -> np.ndarray:
    """Whether each polygon (its vertices ``x``, ``y``, shape (N,), polygon ``k``'s from ``starts[k]``) lies
    beyond one of the half-planes of an outline's ``supports`` (shape (K, D, 2), :func:`outline_supports`)
    by more than a slack: then the two share no point (their projections on that direction do not meet).
    True only where an intersection test would surely say no; False says nothing.
    """
    apart = np.zeros(len(starts), dtype=bool)
    for direction, (cos, sin) in enumerate(_DIRECTIONS.tolist()):  # one direction at a time: flat arrays, quicker
        projections = x if direction == 0 else x * cos + y * sin
        low, high = np.minimum.reduceat(projections, starts), np.maximum.reduceat(projections, starts)
        apart |= (low - supports[:, direction, 1] > _FARTHER_SLACK) | (supports[:, direction, 0] - high > _FARTHER_SLACK)
    return apart


def _polygons(outlines: list[np.ndarray]) -> np.ndarray:
    """Polygons of outlines of any sizes (shape (n, 2) each, open or closed), made at once: shape (N,)."""
    sizes = np.array([len(outline) for outline in outlines], dtype=np.int64)
    rings = shapely.linearrings(np.concatenate(outlines), indices=np.repeat(np.arange(len(outlines)), sizes))
    return np.asarray(shapely.polygons(rings), dtype=object).reshape(-1)


_BOUND_SLACK = 1e-9  # relative: far more than the rounding of a step's bound
_ROUNDING = 1e-12  # of a move's squared length, relative to its terms' squared size: far more than its rounding


def _move_bounds(centre: np.ndarray, radius, size, d_cos: np.ndarray, d_sin: np.ndarray, d_x: np.ndarray,
                 d_y: np.ndarray) -> np.ndarray:
    """Above the squared move, as :func:`step_motion` works it out, of every point of a set at each step.

    A step moves a point ``p`` by ``D p + d`` with ``D`` a turn times a length ``|D|``, so by at most
    ``|D c + d| + |D| r`` for points within ``r`` of ``c``; the bound is raised by far more than the
    rounding of that and of the move's own sums (whose terms stay below ``size``, the points' largest
    coordinate, times the coefficients).

    Parameters
    ----------
    centre : ndarray, shape (2,) or (K, 2)
        A point near the set (the centre of its box); one per set for sets of shape (K, S) coefficients.
    radius, size : float or ndarray of shape (K,)
        The points' farthest distance from ``centre`` and their largest absolute coordinate.
    d_cos, d_sin, d_x, d_y : ndarray, shape (S,) or (K, S)
        The steps' coefficients (:func:`step_motion`'s).

    Returns
    -------
    ndarray, the coefficients' shape
    """
    centre = np.asarray(centre, dtype=float)
    centre_x, centre_y = centre[..., 0:1], centre[..., 1:2]
    radius, size = np.asarray(radius, dtype=float)[..., None], np.asarray(size, dtype=float)[..., None]
    if d_cos.ndim == 1:
        centre_x, centre_y, radius, size = centre_x[0], centre_y[0], radius.reshape(()), size.reshape(())
    move_x = d_cos * centre_x - d_sin * centre_y + d_x
    move_y = d_sin * centre_x + d_cos * centre_y + d_y
    bound = (np.hypot(move_x, move_y) + np.hypot(d_cos, d_sin) * radius * (1 + _BOUND_SLACK)) ** 2
    terms = (np.abs(d_cos) + np.abs(d_sin)) * size + np.maximum(np.abs(d_x), np.abs(d_y))
    return bound * (1 + _BOUND_SLACK) + _ROUNDING * terms * terms


def _squared_moves(x: np.ndarray, y: np.ndarray, d_cos: np.ndarray, d_sin: np.ndarray, d_x: np.ndarray,
                   d_y: np.ndarray) -> np.ndarray:
    """Squared moves ``(d_cos x - d_sin y + d_x)^2 + (d_sin x + d_cos y + d_y)^2``, element by element (broadcast),
    in :func:`step_motion`'s order of sums: the same floats however the entries are gathered."""
    move_x, move_y, other = d_cos * x, d_sin * x, d_sin * y
    np.subtract(move_x, other, out=move_x)
    np.add(move_x, d_x, out=move_x)
    np.multiply(d_cos, y, out=other)
    np.add(move_y, other, out=move_y)
    np.add(move_y, d_y, out=move_y)
    np.multiply(move_x, move_x, out=move_x)
    np.multiply(move_y, move_y, out=move_y)
    return np.add(move_x, move_y, out=move_x)


def _steps_that_may_lead(points: np.ndarray, d_cos: np.ndarray, d_sin: np.ndarray, d_x: np.ndarray,
                         d_y: np.ndarray) -> np.ndarray:
    """The steps (indices into the coefficients, shape (S,)) where some point may move the farthest of all.

    The step of the highest bound (:func:`_move_bounds`) is worked out for every point; a step whose bound
    is below the largest move found there moves no point as far (every move there is below it), so the
    largest move over the steps kept is the largest over all, the same float.
    """
    centres, radii, _ = _boxes_and_radii([points])
    bounds = _move_bounds(centres[0], radii[0], np.max(np.abs(points)), d_cos, d_sin, d_x, d_y)
    if not np.all(np.isfinite(bounds)):
        return np.arange(len(bounds))  # nothing to bound by: every step
    top = int(np.argmax(bounds))
    found = float(np.max(_squared_moves(points[:, 0], points[:, 1], d_cos[top], d_sin[top], d_x[top], d_y[top])))
    return np.flatnonzero(bounds >= found)


def step_motion(points: np.ndarray, rows: np.ndarray | None = None) -> float:
    """Largest distance a point moves from one step to the next (the last step leads back to the first).

    Parameters
    ----------
    points : ndarray, shape (S, n, 2), or (n, 2) body-frame points with ``rows``
        World points at every step; or body-frame points, placed at ``rows`` a few at a time (and only
        the vertices of their convex hull, where a rigid motion moves a polygon's points the farthest).
    rows : ndarray, shape (S, 3), optional
        Pose rows ``[rotation_deg, tx, ty]``.
    """
    points = np.asarray(points, dtype=float)
    if rows is None:
        if len(points) < 2:
            return 0.0
        moves = np.diff(np.concatenate([points, points[:1]]), axis=0)
        return float(np.max(np.hypot(moves[..., 0], moves[..., 1])))
    if len(rows) < 2 or not len(points):
        return 0.0
    if len(points) > _HULL_ABOVE:  # a rigid motion moves a polygon's points the farthest at its hull's vertices
        hull = shapely.convex_hull(shapely.multipoints(points))
        if hull.geom_type == "Polygon":
            points = np.asarray(hull.exterior.coords, dtype=float)[:-1]
    angle = np.radians(rows[:, 0])
    # a point x moves by (R' - R) x + (t' - t) from one step to the next
    cos, sin = np.cos(angle), np.sin(angle)
    following = np.arange(1, len(rows) + 1)  # the next step of each, the first after the last
    following[-1] = 0
    d_cos, d_sin = cos[following] - cos, sin[following] - sin
    d_x, d_y = rows[following, 1] - rows[:, 1], rows[following, 2] - rows[:, 2]
    # only the steps where some point may move the farthest (the same largest move, far fewer sums)
    kept = _steps_that_may_lead(points, d_cos, d_sin, d_x, d_y)
    d_cos, d_sin, d_x, d_y = (values[kept][:, None] for values in (d_cos, d_sin, d_x, d_y))
    largest = 0.0
    for begin in range(0, len(points), _CHUNK):
        x, y = points[None, begin:begin + _CHUNK, 0], points[None, begin:begin + _CHUNK, 1]
        # d_cos x - d_sin y + d_x and d_sin x + d_cos y + d_y, squared and summed: the same sums in place
        largest = max(largest, float(np.max(_squared_moves(x, y, d_cos, d_sin, d_x, d_y))))
    return float(np.sqrt(largest))


def step_motions(point_sets: list[np.ndarray], row_sets: list[np.ndarray]) -> np.ndarray:
    """:func:`step_motion` of many bodies at once, each its body-frame points (n, 2) at its pose rows (S, 3).

    The same values: every point's move is the same sums, the largest kept per body, over the steps where
    a point of the body may move the farthest (as :func:`step_motion` keeps them; the per-body Python work,
    not the arithmetic, is what many small bodies cost one at a time).

    Returns
    -------
    ndarray, shape (B,)
    """
    result = np.zeros(len(point_sets))
    kept, index = [], []
    for body, (points, rows) in enumerate(zip(point_sets, row_sets)):
        points, rows = np.asarray(points, dtype=float).reshape(-1, 2), np.asarray(rows, dtype=float)
        if len(rows) < 2 or not len(points):
            continue
        if len(points) > _HULL_ABOVE or (index and len(rows) != len(row_sets[index[0]])):
            result[body] = step_motion(points, rows)  # as step_motion does it (its hull, or steps of their own)
            continue
        kept.append(points)
        index.append(body)
    if not index:
        return result
    rows = np.stack([np.asarray(row_sets[body], dtype=float) for body in index])  # (K, S, 3)
    angle = np.radians(rows[..., 0])
    cos, sin = np.cos(angle), np.sin(angle)
    steps = rows.shape[1]
    following = np.arange(1, steps + 1)
    following[-1] = 0
    # (K, S) each: a body's row is step_motion's (S, 1) column
    d_cos, d_sin = cos[:, following] - cos, sin[:, following] - sin
    d_x, d_y = rows[:, following, 1] - rows[..., 1], rows[:, following, 2] - rows[..., 2]
    sizes = np.array([len(points) for points in kept], dtype=np.int64)
    points, owner = np.concatenate(kept), np.repeat(np.arange(len(kept)), sizes)
    starts = np.r_[0, np.cumsum(sizes)[:-1]]
    # only the steps where some point of a body may move the farthest (as step_motion keeps them): each body's
    # step of the highest bound for all its points, then its steps whose bound reaches the largest move there
    point_x, point_y = np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1])
    low_x, low_y = np.minimum.reduceat(point_x, starts), np.minimum.reduceat(point_y, starts)
    high_x, high_y = np.maximum.reduceat(point_x, starts), np.maximum.reduceat(point_y, starts)
    centres = np.column_stack([(low_x + high_x) / 2, (low_y + high_y) / 2])
    radii = np.maximum.reduceat(np.hypot(point_x - centres[owner, 0], point_y - centres[owner, 1]), starts)
    largest_coordinate = np.maximum(np.maximum(np.abs(low_x), np.abs(high_x)), np.maximum(np.abs(low_y), np.abs(high_y)))
    bounds = _move_bounds(centres, radii, largest_coordinate, d_cos, d_sin, d_x, d_y)  # (K, S)
    # the coefficients flat, a body's step at ``body * steps + step`` (one index array: numpy's quick way)
    flat_cos, flat_sin, flat_x, flat_y = (np.ascontiguousarray(values).reshape(-1)
                                          for values in (d_cos, d_sin, d_x, d_y))
    at = (np.argmax(bounds, axis=1) + np.arange(len(index)) * steps)[owner]
    at_top = _squared_moves(point_x, point_y, flat_cos[at], flat_sin[at], flat_x[at], flat_y[at])
    leading = np.maximum.reduceat(at_top, starts)  # (K,)
    keep = (bounds >= leading[:, None]) | ~np.isfinite(bounds).all(axis=1)[:, None]
    pair_body, pair_step = np.nonzero(keep)  # by body, then step
    counts = sizes[pair_body]  # each kept (body, step)'s entries: its body's points
    ends = np.cumsum(counts)
    largest = np.zeros(len(pair_body))  # each kept pair's largest
    begin = 0
    while begin < len(pair_body):
        # pairs whose entries stay below _STEP_ENTRIES at a time (at least one)
        stop = max(begin + 1, int(np.searchsorted(ends, (ends[begin - 1] if begin else 0) + _STEP_ENTRIES,
                                                  side="right")))
        bodies, steps_here, here = pair_body[begin:stop], pair_step[begin:stop], counts[begin:stop]
        entry = np.repeat(np.arange(len(bodies)), here)
        first = np.cumsum(here) - here
        point = starts[bodies][entry] + np.arange(len(entry)) - first[entry]
        at = (bodies * steps + steps_here)[entry]
        moves = _squared_moves(point_x[point], point_y[point], flat_cos[at], flat_sin[at], flat_x[at], flat_y[at])
        largest[begin:stop] = np.maximum.reduceat(moves, first)
        begin = stop
    pair_starts = np.flatnonzero(np.r_[True, pair_body[1:] != pair_body[:-1]])  # every body keeps a step
    largest = np.maximum.reduceat(largest, pair_starts)
    result[index] = np.sqrt(largest)
    return result


def _placed(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Body-frame points (n, 2), each at its own pose row (n, 3): world points, shape (n, 2)."""
    angle = np.radians(rows[:, 0])
    cos, sin = np.cos(angle), np.sin(angle)
    return np.column_stack([cos * points[:, 0] - sin * points[:, 1] + rows[:, 1],
                            sin * points[:, 0] + cos * points[:, 1] + rows[:, 2]])


def _local(points: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """World points (n, 2), each seen in the frame of a body at its own pose row (n, 3): shape (n, 2)."""
    angle = np.radians(rows[:, 0])
    cos, sin = np.cos(angle), np.sin(angle)
    dx, dy = points[:, 0] - rows[:, 1], points[:, 1] - rows[:, 2]
    return np.column_stack([cos * dx + sin * dy, -sin * dx + cos * dy])


def _take(table: np.ndarray, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """``table[first, second]`` of an array of shape (N, S, ...), by flat index (two index arrays into an
    array of three dimensions take numpy's slow way): the same values."""
    count, steps = table.shape[:2]
    return table.reshape(count * steps, *table.shape[2:])[np.asarray(first) * steps + np.asarray(second)]


def _local_turned(points: np.ndarray, rows: np.ndarray, cos: np.ndarray, sin: np.ndarray) -> np.ndarray:
    """:func:`_local` with the cosines and sines of the rows' turns given (shape (n,) each): the same sums."""
    dx, dy = points[:, 0] - rows[:, 1], points[:, 1] - rows[:, 2]
    return np.column_stack([cos * dx + sin * dy, -sin * dx + cos * dy])


def _rounds(pair_keys: np.ndarray, test) -> np.ndarray:
    """Test candidate entries a few per pair at a time, never again once their pair is settled.

    Parameters
    ----------
    pair_keys : ndarray of int, shape (K,)
        The pair of each candidate entry (entries of a pair in step order).
    test : callable
        ``test(indices) -> ndarray of bool``: the exact predicate on some entries.

    Returns
    -------
    ndarray of bool, shape (K,)
        True at the entries found true; every pair with a true entry has at least one.
    """
    count = len(pair_keys)
    found = np.zeros(count, dtype=bool)
    if count == 0:
        return found
    order = np.argsort(pair_keys, kind="stable")
    keys = pair_keys[order]
    starts = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
    within = np.arange(count) - np.repeat(starts, np.diff(np.r_[starts, count]))
    spread = (within * 0.6180339887498949) % 1.0  # well spread over each pair's steps
    by_spread = np.lexsort((spread, keys))
    rank = np.empty(count, dtype=np.int64)
    rank[order[by_spread]] = within  # rank of each entry in its pair's spread order
    settled = np.zeros(int(pair_keys.max()) + 1, dtype=bool)
    tested = np.zeros(count, dtype=bool)
    for limit in (1, 4, 16, 64, count + 1):
        indices = np.flatnonzero(~tested & (rank < limit) & ~settled[pair_keys])
        if not len(indices):
            continue
        tested[indices] = True
        hits = indices[np.asarray(test(indices), dtype=bool)]
        found[hits] = True
        settled[pair_keys[hits]] = True
    return found


_ENTRIES_AT_ONCE = 1 << 16  # pairs times steps compared at a time: a few MB, whatever the mechanism


def point_bounds(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least and the greatest x and y of points of shape (..., n, 2) over their ``n`` axis: shape (..., 2) each.

    The same values as ``points.min(axis=-2)`` and ``points.max(axis=-2)``, x and y apart: numpy reduces
    an axis followed by pairs of values many times slower.
    """
    points = np.asarray(points, dtype=float)
    x, y = points[..., 0], points[..., 1]
    return (np.stack([x.min(axis=-1), y.min(axis=-1)], axis=-1),
            np.stack([x.max(axis=-1), y.max(axis=-1)], axis=-1))


def _swept_boxes(paths: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Boxes ``[x0, y0, x1, y1]`` that hold discs of ``radii`` (shape (N,)) about ``paths`` (N, S, 2) at every step."""
    low, high = point_bounds(paths)
    return np.column_stack([low - radii[:, None], high + radii[:, None]])


_BOX_PAIRS_AT_ONCE = 1 << 20  # box pairs compared directly (a tree is quicker to query beyond)


def _box_pairs(first: np.ndarray, second: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs ``(i, j)`` of boxes (shape (N, 4) and (M, 4)) that meet, ordered by ``i`` then ``j``.

    Boxes meet when they share a point (touching counts), as their envelopes do in a ``STRtree``: a few
    boxes are compared pair by pair, many through a tree (the same pairs).
    """
    if not len(first) or not len(second):
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    if len(first) * len(second) <= _BOX_PAIRS_AT_ONCE:
        meet = ((first[:, None, 0] <= second[None, :, 2]) & (second[None, :, 0] <= first[:, None, 2])
                & (first[:, None, 1] <= second[None, :, 3]) & (second[None, :, 1] <= first[:, None, 3]))
        i, j = np.nonzero(meet)  # in the order of i then j
        return i.astype(np.int64), j.astype(np.int64)
    tree = shapely.STRtree(shapely.box(*second.T))
    i, j = tree.query(shapely.box(*first.T))
    order = np.lexsort((j, i))
    return i[order].astype(np.int64), j[order].astype(np.int64)


def _boxes_apart(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Whether each box ``[x0, y0, x1, y1]`` of ``first`` (shape (K, 4)) misses its box of ``second`` (touching
    meets): the complement of :func:`_box_pairs`' test, pair by pair."""
    return ~((first[:, 0] <= second[:, 2]) & (second[:, 0] <= first[:, 2])
             & (first[:, 1] <= second[:, 3]) & (second[:, 1] <= first[:, 3]))


def _meeting(paths_a: np.ndarray, radii_a: np.ndarray, paths_b: np.ndarray, radii_b: np.ndarray,
             first: np.ndarray, second: np.ndarray, refine, test) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pairs ``(first[k], second[k])`` that meet at some step by ``test``, with a step where they do.

    An entry (a pair at a step) gets the exact ``test`` only where the pair's discs meet. Each pair's
    first such entry is tested at once: most pairs that meet (parts pinned together) are settled there;
    the other entries of the rest, where ``refine`` keeps them, go through :func:`_rounds`.

    Parameters
    ----------
    paths_a, paths_b : ndarray, shape (N, S, 2) and (M, S, 2)
        Centres of the discs at every step.
    radii_a, radii_b : ndarray, shape (N,) and (M,)
    first, second : ndarray of int, shape (K,)
        Pairs to compare.
    refine : callable
        ``refine(i, j, step) -> ndarray of bool``: a finer test of the entries whose discs meet.
    test : callable
        ``test(i, j, step) -> ndarray of bool``: the exact predicate on entries.

    Returns
    -------
    tuple of three ndarray of int
        ``i``, ``j`` and a step of every pair that meets.
    """
    empty = np.zeros(0, dtype=np.int64)
    settled_i, settled_j, settled_s = [empty], [empty], [empty]
    rest_i, rest_j, rest_s = [empty], [empty], [empty]
    at_once = max(1, _ENTRIES_AT_ONCE // max(paths_a.shape[1], 1))  # pairs
    for begin in range(0, len(first), at_once):
        i, j = first[begin:begin + at_once], second[begin:begin + at_once]
        gap = paths_a[i] - paths_b[j]  # (k, S, 2)
        pair, step = np.nonzero(np.hypot(gap[..., 0], gap[..., 1]) <= (radii_a[i] + radii_b[j])[:, None] + 1e-9)
        if not len(pair):
            continue
        i, j = i[pair], j[pair]
        starts = np.r_[True, pair[1:] != pair[:-1]]  # each pair's first entry (entries in step order)
        hits = np.asarray(test(i[starts], j[starts], step[starts]), dtype=bool)
        settled_i.append(i[starts][hits])
        settled_j.append(j[starts][hits])
        settled_s.append(step[starts][hits])
        open_pairs = np.zeros(int(pair.max()) + 1, dtype=bool)
        open_pairs[pair[starts][~hits]] = True
        later = np.flatnonzero(open_pairs[pair] & ~starts)
        later = later[refine(i[later], j[later], step[later])]
        rest_i.append(i[later])
        rest_j.append(j[later])
        rest_s.append(step[later])
    i, j, step = (np.concatenate(v).astype(np.int64) for v in (rest_i, rest_j, rest_s))
    if len(i):
        keys = i * (int(j.max()) + 1) + j
        found = np.flatnonzero(_rounds(keys, lambda k: test(i[k], j[k], step[k])))
        found = found[np.r_[True, keys[found][1:] != keys[found][:-1]][:len(found)]]  # one step per pair
        settled_i.append(i[found])
        settled_j.append(j[found])
        settled_s.append(step[found])
    return tuple(np.concatenate(v).astype(np.int64) for v in (settled_i, settled_j, settled_s))


@dataclass(frozen=True, eq=False)
class MotionShapes:
    """Every body's grown outline in its own frame, and where it is at every checked step.

    Attributes
    ----------
    bodies : tuple of str
    rows : dict of str to ndarray of shape (S, 3)
        Pose rows at the checked steps.
    outlines : tuple of ndarray of shape (m, 2)
        Body ``b``'s outline grown by ``grow[b]``, in its own frame.
    polygons : ndarray of shapely Polygon, shape (B,)
        The same, prepared for repeated predicates.
    centres : ndarray, shape (B, 2)
        Body frame centre of each grown outline's box.
    radii : ndarray, shape (B,)
        Radius of the disc about the centre that holds the grown outline.
    extents : ndarray, shape (B, 2)
        Half width and half height of the grown outline's box (body frame).
    paths : ndarray, shape (B, S, 2)
        World position of each centre at every step.
    poses : ndarray, shape (B, S, 3)
        ``rows`` stacked in the order of ``bodies``.
    grow : dict of str to float
        How much each outline was grown: half the clearance and half its motion between steps.
    reach : float
        The largest distance that will be asked about (sets ``stride``).
    """

    bodies: tuple[str, ...]
    rows: dict[str, np.ndarray]
    outlines: tuple[np.ndarray, ...]
    polygons: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    extents: np.ndarray
    paths: np.ndarray
    poses: np.ndarray
    grow: dict[str, float]
    reach: float = 0.0

    @classmethod
    def build(cls, outlines: dict[str, np.ndarray], rows: dict[str, np.ndarray], clearance: float = 0.0,
              reach: float = 0.0, round_bodies: frozenset[str] = frozenset()) -> MotionShapes:
        """Grow ``outlines`` (body frame, shape (n, 2) each) and follow them over ``rows`` (shape (S, 3) each).

        Parameters
        ----------
        outlines : dict of str to ndarray of shape (n, 2)
        rows : dict of str to ndarray of shape (S, 3)
        clearance : float
            Grown outlines meet when the parts come closer than this.
        reach : float
            The largest distance that will be asked about.
        round_bodies : frozenset of str
            Bodies whose outline is a disc about their origin (gears): they move only as their origin does.
        """
        bodies = tuple(outlines)
        grow = {}
        shapes = [np.asarray(outlines[body], dtype=float) for body in bodies]
        moving = [np.zeros((1, 2)) if body in round_bodies else outline for body, outline in zip(bodies, shapes)]
        motions = step_motions(moving, [np.asarray(rows[body], dtype=float) for body in bodies]).tolist()
        for body, motion in zip(bodies, motions):
            grow[body] = clearance / 2 + motion / 2
        grown = grown_outlines(shapes, [grow[body] for body in bodies])
        centres, radii, extents = _boxes_and_radii(grown)
        poses = np.stack([np.asarray(rows[body], dtype=float) for body in bodies]) if bodies else np.zeros((0, 0, 3))
        angle = np.radians(poses[..., 0])  # the centres at every step, all bodies at once
        cos, sin = np.cos(angle), np.sin(angle)
        paths = np.stack([cos * centres[:, :1] - sin * centres[:, 1:] + poses[..., 1],
                          sin * centres[:, :1] + cos * centres[:, 1:] + poses[..., 2]], axis=-1)
        polygons = _polygons(grown)
        shapely.prepare(polygons)
        return cls(bodies, {body: rows[body] for body in bodies}, tuple(grown), polygons, centres, radii, extents, paths,
                   poses, grow, float(reach))

    @cached_property
    def supports(self) -> np.ndarray:
        """:func:`outline_supports` of the grown outlines, shape (B, D, 2)."""
        return outline_supports(list(self.outlines))

    @cached_property
    def turns(self) -> tuple[np.ndarray, np.ndarray]:
        """Cosine and sine of every body's turn at every step, shape (B, S) each (made once, looked up after)."""
        angle = np.radians(self.poses[..., 0])
        return np.cos(angle), np.sin(angle)

    @cached_property
    def path_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y of :attr:`paths`, shape (B, S) each, contiguous (quick to index by body)."""
        return np.ascontiguousarray(self.paths[..., 0]), np.ascontiguousarray(self.paths[..., 1])

    @property
    def steps(self) -> int:
        return self.poses.shape[1] if len(self.bodies) else 0

    # -- the old single-plane view, built only when asked for ---------------------------------------------------

    @cached_property
    def stride(self) -> float:
        """Shift along x between two steps in :attr:`geometries`, wider than the whole mechanism."""
        low = float(np.min(self.paths[..., 0] - self.radii[:, None]))
        high = float(np.max(self.paths[..., 0] + self.radii[:, None]))
        return (high - low) + 2 * self.reach + 10.0

    @cached_property
    def geometries(self) -> np.ndarray:
        """Body ``b`` at step ``s`` grown, shifted by ``s * stride`` along x: shapely Polygons, shape (B, S).

        Built on first use (its memory is the steps times the vertices): the searches here do without it.
        """
        geometries = np.empty((len(self.bodies), self.steps), dtype=object)
        shift = (self.stride * np.arange(self.steps))[:, None]
        for b, outline in enumerate(self.outlines):
            coordinates = sweep(outline, self.poses[b])
            coordinates[..., 0] += shift
            geometries[b] = shapely.polygons(coordinates)
        return geometries

    @cached_property
    def tree(self) -> shapely.STRtree:
        """A ``STRtree`` over ``geometries.ravel()``."""
        return shapely.STRtree(self.geometries.ravel())

    @cached_property
    def flat_poses(self) -> tuple[np.ndarray, ...]:
        """Turn (degrees), x and y shift, and the turn's cosine and sine of every body at every step, each
        flat, shape (B S,): body ``b`` at step ``s`` at ``b * steps + s`` (quick to take by entry)."""
        cos, sin = self.turns
        return tuple(np.ascontiguousarray(table).reshape(-1) for table in
                     (self.poses[..., 0], self.poses[..., 1], self.poses[..., 2], cos, sin))

    def _boxes_meet(self, a: np.ndarray, b: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Whether the boxes of bodies ``a`` and ``b`` (shape (K,) each) can meet at steps ``s``.

        Each box, turned into the other body's frame, is held by an axis-aligned box there: when that
        misses the other's box (either way round), so do the outlines.
        """
        meet = np.ones(len(a), dtype=bool)
        degrees, shift_x, shift_y, cos_flat, sin_flat = self.flat_poses
        index_a, index_b = a * self.steps + s, b * self.steps + s
        # the turn between the two, one way round: the other way has the same cosine and sine up to their signs
        turn = np.radians(degrees[index_b] - degrees[index_a])
        turn_cos, turn_sin = np.abs(np.cos(turn)), np.abs(np.sin(turn))
        left = np.arange(len(a))  # the entries still open: the second way round is tested on those left
        for seen_all, moving_all, seen_at, moving_at in ((a, b, index_a, index_b), (b, a, index_b, index_a)):
            seen, moving, seen_index, moving_index = seen_all[left], moving_all[left], seen_at[left], moving_at[left]
            cos, sin = turn_cos[left], turn_sin[left]
            # the moving body's centre placed in the world, then seen in the other's frame (as _placed
            # and _local_turned do it, x and y apart)
            centre_x, centre_y = self.centres[moving, 0], self.centres[moving, 1]
            moving_cos, moving_sin = cos_flat[moving_index], sin_flat[moving_index]
            world_x = moving_cos * centre_x - moving_sin * centre_y + shift_x[moving_index]
            world_y = moving_sin * centre_x + moving_cos * centre_y + shift_y[moving_index]
            seen_cos, seen_sin = cos_flat[seen_index], sin_flat[seen_index]
            dx, dy = world_x - shift_x[seen_index], world_y - shift_y[seen_index]
            local_x, local_y = seen_cos * dx + seen_sin * dy, -seen_sin * dx + seen_cos * dy
            extent = self.extents[moving]
            held_x, held_y = cos * extent[:, 0] + sin * extent[:, 1], sin * extent[:, 0] + cos * extent[:, 1]
            seen_centre, seen_extent = self.centres[seen], self.extents[seen]
            kept = ((np.abs(local_x - seen_centre[:, 0]) <= seen_extent[:, 0] + held_x + 1e-9)
                    & (np.abs(local_y - seen_centre[:, 1]) <= seen_extent[:, 1] + held_y + 1e-9))
            meet[left[~kept]] = False
            left = left[kept]
        return meet

    # -- the searches -------------------------------------------------------------------------------------------

    def close_pairs(self) -> dict[tuple[str, str], int]:
        """Pairs of bodies whose grown outlines meet at some step (the parts come closer than the clearance).

        Returns
        -------
        dict of (str, str) to int
            Keyed by the pair (in the order of ``bodies``), a step where it happens.
        """
        boxes = _swept_boxes(self.paths, self.radii)
        first, second = _box_pairs(boxes, boxes)
        keep = first < second

        flat = np.concatenate(self.outlines) if self.outlines else np.zeros((0, 2))
        flat_x, flat_y = np.ascontiguousarray(flat[:, 0]), np.ascontiguousarray(flat[:, 1])
        sizes = np.array([len(outline) for outline in self.outlines], dtype=np.int64)
        offsets = np.r_[0, np.cumsum(sizes)[:-1]]
        supports = self.supports

        def test(a: np.ndarray, b: np.ndarray, s: np.ndarray) -> np.ndarray:
            # the second body in the first's frame (all entries at once, outlines of any size), then the
            # first's prepared outline against it
            result = np.zeros(len(a), dtype=bool)
            # a few thousand entries at a time: their vertices, not all of them, are in memory at once
            at_once = max(1, _ENTRIES_AT_ONCE // max(int(sizes.max()), 1))
            for begin in range(0, len(a), at_once):
                first_body, body, step = a[begin:begin + at_once], b[begin:begin + at_once], s[begin:begin + at_once]
                moving, seen = _take(self.poses, body, step), _take(self.poses, first_body, step)
                cos_table, sin_table = self.turns
                relative = np.column_stack([moving[:, 0] - seen[:, 0],
                                            _local_turned(moving[:, 1:], seen, _take(cos_table, first_body, step),
                                                          _take(sin_table, first_body, step))])
                entry = np.repeat(np.arange(len(body)), sizes[body])
                vertex = (np.arange(len(entry)) - np.repeat(np.cumsum(sizes[body]) - sizes[body], sizes[body])
                          + offsets[body][entry])
                turn = np.radians(relative[:, 0])  # each entry's turn once, for all its vertices
                # the vertices placed as _placed places them (with the turns worked out once), x and y apart
                cos, sin = np.cos(turn)[entry], np.sin(turn)[entry]
                vertex_x, vertex_y = flat_x[vertex], flat_y[vertex]
                placed_x = cos * vertex_x - sin * vertex_y + relative[entry, 1]
                placed_y = sin * vertex_x + cos * vertex_y + relative[entry, 2]
                # outlines that one of the first's half-planes keeps apart (the second's vertices all beyond it,
                # by more than a slack) surely do not meet: only the others are built and tested
                open_ = np.flatnonzero(~_surely_apart(placed_x, placed_y, np.cumsum(sizes[body]) - sizes[body],
                                                      supports[first_body]))
                if not len(open_):
                    continue
                taken = np.zeros(len(body), dtype=bool)
                taken[open_] = True
                kept = taken[entry]
                rings = shapely.linearrings(placed_x[kept], placed_y[kept],
                                            indices=np.repeat(np.arange(len(open_)), sizes[body[open_]]))
                result[begin + open_] = shapely.intersects(self.polygons[first_body[open_]], shapely.polygons(rings))
            return result

        first, second, step = _meeting(self.paths, self.radii, self.paths, self.radii, first[keep], second[keep],
                                       self._boxes_meet, test)
        order = np.lexsort((second, first))
        return {(self.bodies[a], self.bodies[b]): s
                for a, b, s in zip(first[order].tolist(), second[order].tolist(), step[order].tolist())}

    def near_paths(self, paths: dict[str, np.ndarray], distance: float,
                   among: dict[str, set[str]] | None = None) -> dict[str, set[str]]:
        """The bodies whose grown outlines come within ``distance`` of each moving point.

        The distance is grown, for each point, by half of how far it moves from one step to the next.

        Parameters
        ----------
        paths : dict of str to ndarray of shape (S, 2)
            World position of each point (a pin) at every checked step.
        distance : float
        among : dict of str to set of str, optional
            For each point, the only bodies to look at (e.g. those found near it at a larger distance).

        Returns
        -------
        dict of str to set of str
        """
        return self._near(paths, distance, among)[0]

    def near_paths_twice(self, paths: dict[str, np.ndarray], far: float,
                         close: float) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
        """:meth:`near_paths` at ``far``, and at ``close`` (no more than ``far``) among those found at ``far``:
        the same two answers as two calls, from one pass (the second reads the first's distances by step)."""
        return self._near(paths, far, None, close)

    def _near(self, paths: dict[str, np.ndarray], distance: float, among: dict[str, set[str]] | None = None,
              closer: float | None = None) -> tuple[dict[str, set[str]], dict[str, set[str]] | None]:
        """:meth:`near_paths`, and with ``closer`` also ``near_paths(paths, closer, among=<the first answer>)``."""
        names = list(paths)
        if not names or not self.bodies:
            return {name: set() for name in names}, ({name: set() for name in names} if closer is not None else None)
        coordinates = np.stack([np.asarray(paths[name], dtype=float) for name in names])  # (G, S, 2)
        moves = np.roll(coordinates, -1, axis=1) - coordinates  # the last step leads back to the first
        steps = np.hypot(moves[..., 0], moves[..., 1])
        largest_move = steps.max(axis=1) if coordinates.shape[1] > 1 else np.zeros(len(names))
        reach = distance + largest_move / 2
        boxes, body_boxes = _swept_boxes(coordinates, reach), _swept_boxes(self.paths, self.radii)
        if among is None:
            point, body = _box_pairs(boxes, body_boxes)
        else:  # the pairs allowed whose boxes meet, as _box_pairs orders them (by point, then body)
            index = {name: b for b, name in enumerate(self.bodies)}
            allowed = np.zeros((len(names), len(self.bodies)), dtype=bool)
            for g, name in enumerate(names):
                allowed[g, [index[other] for other in among.get(name, ()) if other in index]] = True
            point, body = np.nonzero(allowed)
            point, body = point.astype(np.int64), body.astype(np.int64)
            apart = _boxes_apart(boxes[point], body_boxes[body])
            point, body = point[~apart], body[~apart]
        if closer is not None:
            closer_reach = closer + largest_move / 2
            closer_boxes = _swept_boxes(coordinates, closer_reach)

        _, shift_x, shift_y, cos_flat, sin_flat = self.flat_poses
        point_x, point_y = np.ascontiguousarray(coordinates[..., 0]), np.ascontiguousarray(coordinates[..., 1])
        flat_x, flat_y = point_x.reshape(-1), point_y.reshape(-1)
        steps = coordinates.shape[1]

        def local(g: np.ndarray, b: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            # the points seen in the bodies' frames, x and y apart (the sums of _local_turned)
            at = b * steps + s
            dx, dy = flat_x[g * steps + s] - shift_x[at], flat_y[g * steps + s] - shift_y[at]
            cos, sin = cos_flat[at], sin_flat[at]
            return cos * dx + sin * dy, -sin * dx + cos * dy

        supports = self.supports

        def test(g: np.ndarray, b: np.ndarray, x: np.ndarray, y: np.ndarray, reach: np.ndarray) -> np.ndarray:
            # the points surely beyond the reach of the outline's half-planes need no exact test (they are not near)
            result = np.zeros(len(g), dtype=bool)
            open_ = np.flatnonzero(~surely_farther(x, y, supports[b], reach[g]))
            result[open_] = shapely.dwithin(self.polygons[b[open_]], shapely.points(x[open_], y[open_]), reach[g[open_]])
            return result

        def settle(i: np.ndarray, j: np.ndarray, squared: np.ndarray, reach: np.ndarray) -> np.ndarray:
            # as _meeting would find them (only whether, not where): an entry (a pair at a step) is looked at where
            # the point's disc meets the body's; the pair's first such entry is tested, then, for the pairs it
            # leaves open, the entries where the point is within the body's box grown by the reach: the one
            # nearest the box first, then the others at once
            # (the discs are compared by squared distances, ``squared`` (k, S): an entry that rounding alone keeps
            # or leaves is farther than the reach from the body's disc, so never within it of the outline; only
            # whether matters here)
            limit = reach[i] + self.radii[j] + 1e-9
            pair, step = np.nonzero(squared <= (limit * limit)[:, None])
            settled = np.zeros(len(i), dtype=bool)
            if not len(pair):
                return settled
            starts = np.r_[True, pair[1:] != pair[:-1]]  # each pair's first entry (entries in step order)
            g, b = i[pair[starts]], j[pair[starts]]
            hits = test(g, b, *local(g, b, step[starts]), reach)
            settled[pair[starts][hits]] = True
            later = np.flatnonzero(~settled[pair] & ~starts)
            pair, step = pair[later], step[later]
            g, b = i[pair], j[pair]
            x, y = local(g, b, step)
            offset_x, offset_y = np.abs(x - self.centres[b, 0]), np.abs(y - self.centres[b, 1])
            extent_x, extent_y = self.extents[b, 0], self.extents[b, 1]
            inside = ((offset_x <= extent_x + reach[g] + 1e-9) & (offset_y <= extent_y + reach[g] + 1e-9))
            outside = np.maximum(offset_x[inside] - extent_x[inside], offset_y[inside] - extent_y[inside])
            pair, x, y = pair[inside], x[inside], y[inside]  # how far out of the box, above
            if len(pair):
                order = np.lexsort((outside, pair))  # by pair, the nearest the box first
                pair, x, y = pair[order], x[order], y[order]
                first = np.r_[True, pair[1:] != pair[:-1]]
                found = test(i[pair[first]], j[pair[first]], x[first], y[first], reach)
                settled[pair[first][found]] = True
                rest = np.flatnonzero(~first & ~settled[pair])
                if len(rest):
                    found = test(i[pair[rest]], j[pair[rest]], x[rest], y[rest], reach)
                    settled[pair[rest][found]] = True
            return settled

        met = np.zeros(len(point), dtype=bool)
        closer_met = [np.zeros(0, dtype=np.int64)]  # the pairs (their index) found at ``closer`` too
        at_once = max(1, _ENTRIES_AT_ONCE // max(steps, 1))
        centre_x, centre_y = self.path_coordinates
        for begin in range(0, len(point), at_once):
            i, j = point[begin:begin + at_once], body[begin:begin + at_once]
            gap_x, gap_y = point_x[i] - centre_x[j], point_y[i] - centre_y[j]  # (k, S) each
            squared = gap_x * gap_x + gap_y * gap_y
            settled = settle(i, j, squared, reach)
            met[begin:begin + at_once] = settled
            if closer is not None:
                # the second call's pairs: those found here whose boxes at the closer reach meet (its order:
                # by point, then body, as here); its squared distances are these, element by element
                found = np.flatnonzero(settled)
                found = found[~_boxes_apart(closer_boxes[i[found]], body_boxes[j[found]])]
                if len(found):
                    closer_met.append(begin + found[settle(i[found], j[found], squared[found], closer_reach)])
        near: dict[str, set[str]] = {name: set() for name in names}
        for g, b in zip(point[met].tolist(), body[met].tolist()):
            near[names[g]].add(self.bodies[b])
        if closer is None:
            return near, None
        nearer: dict[str, set[str]] = {name: set() for name in names}
        found = np.concatenate(closer_met)
        for g, b in zip(point[found].tolist(), body[found].tolist()):
            nearer[names[g]].add(self.bodies[b])
        return near, nearer

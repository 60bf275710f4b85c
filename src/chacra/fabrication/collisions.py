"""Where parts meet during the motion: every body's outline at every motor step, tested at once.

All the steps are laid side by side in one plane (step ``k`` shifted by ``k``
times a stride wider than the whole mechanism), so that one ``STRtree`` query
finds every pair of parts whose boxes meet at some step. The exact shapely
predicates then run vectorized, in rounds: a pair found to collide at one
step is settled and never tested again, so the cost goes to the pairs that
come close without touching.

The outlines are first grown by half the clearance and by half the largest
distance their points move from one checked step to the next (then simplified
a little outward): a plain ``intersects`` between two grown outlines then
means the parts come closer than the clearance, and two parts that touch
between two checked steps are caught at one of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon

from chacra.model import Mechanism, Motion

__all__ = ["MotionShapes", "collision_outline", "grown_outline", "pose_rows", "sweep"]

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


def step_motion(points: np.ndarray) -> float:
    """Largest distance a point moves from one step to the next (the last step leads back to the first).

    Parameters
    ----------
    points : ndarray, shape (S, n, 2)
    """
    if len(points) < 2:
        return 0.0
    moves = np.diff(np.concatenate([points, points[:1]]), axis=0)
    return float(np.max(np.hypot(moves[..., 0], moves[..., 1])))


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


@dataclass(frozen=True, eq=False)
class MotionShapes:
    """Every body's grown outline at every checked step, in one plane.

    Attributes
    ----------
    bodies : tuple of str
    rows : dict of str to ndarray of shape (S, 3)
        Pose rows at the checked steps.
    geometries : ndarray of shapely Polygon, shape (B, S)
        Body ``b`` at step ``s`` grown by ``grow[b]``, shifted by ``s * stride`` along x.
    grow : dict of str to float
        How much each outline was grown: half the clearance and half its motion between steps.
    stride : float
    tree : shapely.STRtree
        Over ``geometries.ravel()``.
    """

    bodies: tuple[str, ...]
    rows: dict[str, np.ndarray]
    geometries: np.ndarray
    grow: dict[str, float]
    stride: float
    tree: shapely.STRtree

    @classmethod
    def build(cls, outlines: dict[str, np.ndarray], rows: dict[str, np.ndarray], clearance: float = 0.0,
              reach: float = 0.0, round_bodies: frozenset[str] = frozenset()) -> MotionShapes:
        """Place ``outlines`` (body frame, shape (n, 2) each), grown, at every row of ``rows`` (shape (S, 3) each).

        Parameters
        ----------
        outlines : dict of str to ndarray of shape (n, 2)
        rows : dict of str to ndarray of shape (S, 3)
        clearance : float
            Grown outlines meet when the parts come closer than this.
        reach : float
            The largest distance that will be asked about, so that the steps never see each other.
        round_bodies : frozenset of str
            Bodies whose outline is a disc about their origin (gears): they move only as their origin does.
        """
        bodies = tuple(outlines)
        grow = {}
        placed = {}
        for body in bodies:
            outline = np.asarray(outlines[body], dtype=float)
            moving = np.zeros((1, 2)) if body in round_bodies else outline
            grow[body] = clearance / 2 + step_motion(sweep(moving, rows[body])) / 2
            placed[body] = sweep(grown_outline(outline, grow[body]), rows[body])
        low = min(float(p[..., 0].min()) for p in placed.values())
        high = max(float(p[..., 0].max()) for p in placed.values())
        stride = (high - low) + 2 * reach + 10.0
        steps = len(next(iter(rows.values())))
        shift = (stride * np.arange(steps))[:, None]
        geometries = np.empty((len(bodies), steps), dtype=object)
        for b, body in enumerate(bodies):
            coordinates = placed[body]
            coordinates[..., 0] += shift
            geometries[b] = shapely.polygons(coordinates)
        return cls(bodies, {body: rows[body] for body in bodies}, geometries, grow, stride,
                   shapely.STRtree(geometries.ravel()))

    @property
    def steps(self) -> int:
        return self.geometries.shape[1]

    def close_pairs(self) -> dict[tuple[str, str], int]:
        """Pairs of bodies whose grown outlines meet at some step (the parts come closer than the clearance).

        Returns
        -------
        dict of (str, str) to int
            Keyed by the pair (in the order of ``bodies``), a step where it happens.
        """
        flat = self.geometries.ravel()
        first, second = self.tree.query(flat)  # boxes that meet
        steps = self.steps
        body_a, step = np.divmod(first, steps)
        body_b = second // steps
        keep = body_a < body_b
        first, second, body_a, body_b, step = first[keep], second[keep], body_a[keep], body_b[keep], step[keep]
        pair = body_a * len(self.bodies) + body_b
        found = _rounds(pair, lambda k: shapely.intersects(flat[first[k]], flat[second[k]]))
        result: dict[tuple[str, str], int] = {}
        for a, b, s in zip(body_a[found].tolist(), body_b[found].tolist(), step[found].tolist()):
            result[(self.bodies[a], self.bodies[b])] = s
        return result

    def near_paths(self, paths: dict[str, np.ndarray], distance: float) -> dict[str, set[str]]:
        """The bodies whose grown outlines come within ``distance`` of each moving point.

        The distance is grown, for each point, by half of how far it moves from one step to the next.

        Parameters
        ----------
        paths : dict of str to ndarray of shape (S, 2)
            World position of each point (a pin) at every checked step.
        distance : float

        Returns
        -------
        dict of str to set of str
        """
        names = list(paths)
        if not names:
            return {}
        coordinates = np.stack([paths[name] for name in names]).copy()  # (G, S, 2)
        reach = distance + np.array([step_motion(coordinates[g][:, None, :]) for g in range(len(names))]) / 2
        coordinates[..., 0] += (self.stride * np.arange(self.steps))[None, :]
        flat_points = coordinates.reshape(-1, 2)
        point_reach = np.repeat(reach, self.steps)
        boxes = shapely.box(flat_points[:, 0] - point_reach, flat_points[:, 1] - point_reach,
                            flat_points[:, 0] + point_reach, flat_points[:, 1] + point_reach)
        first, second = self.tree.query(boxes)
        path_index = first // self.steps
        body_index = second // self.steps
        points = shapely.points(flat_points)
        flat = self.geometries.ravel()
        pair = path_index * len(self.bodies) + body_index
        found = _rounds(pair, lambda k: shapely.dwithin(flat[second[k]], points[first[k]], point_reach[first[k]]))
        near: dict[str, set[str]] = {name: set() for name in names}
        for g, b in zip(path_index[found].tolist(), body_index[found].tolist()):
            near[names[g]].add(self.bodies[b])
        return near

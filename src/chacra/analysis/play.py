"""Play: how far the clearance of the pins in their holes lets every part wander from its pose.

A pin of diameter ``pin`` in a hole of ``hole`` lets the two joint points part
by up to the radial clearance ``c = (hole - pin) / 2``. With the motor held,
the offsets ``delta_j`` (|delta_j| <= c) move the bodies by the linearized
``dx = J^-1 [delta; 0]`` (the Jacobian of the very constraints the solver
uses, each pin's two rows set to its offset, the gear and motor rows to 0).
A point p of body i moves by ``du = sum_j M_j(p) delta_j`` with
``M_j(p) = [d(t_i)/d(delta_j)] + perp(R p) d(theta_i)/d(delta_j)`` (2 x 2), and
the worst case over the clearances is bounded by ``c sum_j ||M_j(p)||_2``: the
sum of what each clearance can do on its own, reached when their effects line
up (a chain of pins usually does, at its far end). A rigid displacement grows
with the distance from the centre of rotation, so its largest value over a part
lies on the part's convex hull: the hull's vertices are checked (a hull of many
vertices is replaced by a circumscribed octagon, at most 8 % larger, or for a
slender bar by the four corners of its box, about 1 % larger at its ends).

The character's parts are evaluated at every step while that stays within
:data:`PLAY_BUDGET` (steps x vertices x pins), else at every k-th step (at least
36 over the revolution) and then closer and closer around their worst moments;
the parts chacra adds at a quarter of those steps. The gear pairs are held
exact (no backlash), and so is the motor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["PLAY_BUDGET", "PlayResult", "part_vertices", "play", "worst_play"]

#: steps x vertices x pins evaluated at most; beyond, the play is evaluated every k-th step
PLAY_BUDGET = 150_000
_FEWEST_STEPS = 36  # the play is evaluated at this many steps at least (every 10 degrees of 360)
_SLENDER = 3.0  # a hull this many times longer than wide (by its principal spreads) is boxed: 4 corners
_REFINED = 3  # worst moments the sampled play closes in on (halving the spacing around them)
_CIRCUMSCRIBED = 8  # sides of the polygon standing for a hull with more vertices


@dataclass(frozen=True)
class PlayResult:
    """The play of every body (B,): largest over the steps evaluated (``steps``), and at pose B.

    ``play`` and ``at_pose_b`` in mm, ``angular`` and ``angular_at_pose_b`` in radians,
    ``worst_step`` indexes the motor angles.
    """

    play: np.ndarray
    worst_step: np.ndarray
    angular: np.ndarray
    at_pose_b: np.ndarray
    angular_at_pose_b: np.ndarray
    steps: np.ndarray


def part_vertices(outline: np.ndarray) -> np.ndarray:
    """Points whose worst displacement bounds that of the whole part: its hull's vertices, shape (k <= 8, 2), or
    the corners of an octagon around the hull when it has more."""
    import shapely

    points = np.asarray(outline, dtype=float).reshape(-1, 2)
    if len(points) < 3:
        return points
    hull = shapely.convex_hull(shapely.multipoints(points))
    if hull.geom_type != "Polygon":  # collinear points
        return points
    hull = np.asarray(hull.exterior.coords, dtype=float)[:-1]
    if len(hull) <= _CIRCUMSCRIBED:
        return hull
    centre = hull.mean(axis=0)
    _, spread, axes = np.linalg.svd(hull - centre, full_matrices=False)
    if spread[0] > _SLENDER * spread[1]:  # a bar: the corners of its box along its axis are near enough
        along, across = (hull - centre) @ axes[0], (hull - centre) @ axes[1]
        corners = [(a, b) for a in (along.min(), along.max()) for b in (across.min(), across.max())]
        return centre + np.array([a * axes[0] + b * axes[1] for a, b in corners])
    # the circumscribed octagon, turned to the hull's principal axis
    angles = math.atan2(axes[0, 1], axes[0, 0]) + np.arange(_CIRCUMSCRIBED) * (2 * math.pi / _CIRCUMSCRIBED)
    normals = np.column_stack([np.cos(angles), np.sin(angles)])
    support = ((hull - centre) @ normals.T).max(axis=0)
    following = np.roll(np.arange(_CIRCUMSCRIBED), -1)
    # the corner where the support lines k and k + 1 meet: n_k . x = h_k, n_k+1 . x = h_k+1 (Cramer's rule)
    first, second = normals, normals[following]
    determinant = first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]
    x = (support * second[:, 1] - support[following] * first[:, 1]) / determinant
    y = (first[:, 0] * support[following] - second[:, 0] * support) / determinant
    return centre + np.column_stack([x, y])


def play(jacobian, system, compiled, angles: np.ndarray, vertices: dict[str, np.ndarray], clearance: float,
         pose_b: int | None, detailed: set[int] | None = None, others: bool = True) -> PlayResult:
    """Worst displacement of every body's vertices through the clearance of every pin.

    Parameters
    ----------
    jacobian : BatchedJacobian
        At every step of ``angles``.
    system : ConstraintSystem
    compiled : CompiledMechanism
    angles : ndarray, shape (S, B)
    vertices : dict of str to ndarray (k, 2)
        Points of each body (body frame) to check.
    clearance : float
        Radial clearance of every pin, mm.
    pose_b : int or None
        The step of pose B, always evaluated.
    detailed : set of int, optional
        The bodies (the character's parts) evaluated at every step, or every k-th for a large mechanism; the
        others (the bars and plates chacra adds) at a quarter of those steps. All bodies by default.
    others : bool
        Whether the bodies not ``detailed`` are evaluated at all; when not, their play is left 0 (for a caller
        that looks at the detailed bodies only: the same figures for those, in less time).
    """
    bodies = angles.shape[1]
    free = [int(b) for b in system.free_bodies]
    detailed = set(free) if detailed is None else set(detailed)
    result = np.zeros((4, bodies))
    worst_step = np.zeros(bodies, dtype=int)
    evaluated: set[int] = set()
    groups = [([b for b in free if b in detailed], 1)]
    if others:
        groups.append(([b for b in free if b not in detailed], 4))
    for group, coarser in groups:
        if not group:
            continue
        steps = angles.shape[0]
        work = steps * compiled.joint_count * sum(len(vertices[compiled.body_ids[b]]) for b in group)
        stride = _stride(steps, work, coarser)
        chosen = set(range(0, steps, stride)) | ({pose_b} if pose_b is not None else set())
        _evaluate(jacobian, system, compiled, angles, vertices, clearance, pose_b, group, sorted(chosen), result,
                  worst_step)
        evaluated |= chosen
        if stride > 1 and coarser == 1:  # the character's parts: close in on the worst moments between samples
            spacing = stride
            while spacing > 1:
                spacing = (spacing + 1) // 2
                centres = sorted({int(worst_step[b]) for b in group}, key=lambda k: -max(
                    result[0, b] for b in group if worst_step[b] == k))[:_REFINED]
                around = {(k + side * spacing) % steps for k in centres for side in (-1, 1)} - evaluated
                if around:
                    near = [b for b in group if int(worst_step[b]) in centres]
                    _evaluate(jacobian, system, compiled, angles, vertices, clearance, pose_b, near, sorted(around),
                              result, worst_step)
                    evaluated |= around
    return PlayResult(result[0], worst_step, result[1], result[2], result[3], np.array(sorted(evaluated), dtype=int))


def _stride(steps: int, work: int, coarser: int) -> int:
    """Every how many steps a group of bodies is evaluated (``work``: steps x pins x vertices)."""
    return max(1, min(max(math.ceil(work / PLAY_BUDGET), coarser), steps // max(_FEWEST_STEPS // coarser, 1)))


def _evaluate(jacobian, system, compiled, angles, vertices, clearance, pose_b, group, chosen, result, worst_step):
    """The play of the bodies ``group`` at the steps ``chosen``: the largest found so far into ``result`` and
    ``worst_step`` (and the values at pose B when it is one of them)."""
    steps = angles.shape[0]
    pins = compiled.joint_count
    chosen = np.asarray(chosen, dtype=int)
    sub = jacobian.at_steps(chosen) if len(chosen) < steps else jacobian
    sensitivity = _sensitivity(sub, system, group, pins)
    influence = np.any(sensitivity != 0, axis=1).reshape(pins, 2, len(group), 3).any(axis=(1, 3))  # (P, G)
    where_b = None if pose_b is None or pose_b not in set(chosen.tolist()) else int(np.searchsorted(chosen, pose_b))
    for q, b in enumerate(group):
        body = _body_play(sensitivity[:, :, 3 * q:3 * q + 3], influence[:, q], vertices[compiled.body_ids[b]],
                          angles[chosen, b], clearance, pins, len(chosen))
        if body is None:
            continue
        wander, turn = body
        worst = int(np.argmax(wander))
        if wander[worst] > result[0, b]:
            result[0, b], worst_step[b] = wander[worst], chosen[worst]
        result[1, b] = max(result[1, b], turn.max())
        if where_b is not None:
            result[2, b], result[3, b] = wander[where_b], turn[where_b]


def _sensitivity(jacobian, system, group, pins: int) -> np.ndarray:
    """Rows of J^-1 at the pins' rows: (2P, S', 3G), d(theta, tx, ty of each body of ``group``) / d(delta)."""
    position = {int(b): k for k, b in enumerate(system.free_bodies)}
    columns = np.array([3 * position[b] + axis for b in group for axis in range(3)], dtype=int)
    return jacobian.inverse_rows(columns)[:2 * pins]


def _body_play(sensitivity, influence, local, turned, clearance, pins, count):
    """The play (S',) of a body at each of its steps, and its angular play (S',); None when no pin moves it.

    ``sensitivity`` (2P, S', 3): its rows of J^-1 at the pins' rows; ``influence`` (P,): the pins that move
    it; ``local`` (V, 2) its vertices; ``turned`` (S',) its angles.
    """
    moved = np.flatnonzero(influence)  # the pins that move this body at all
    if not len(moved):
        return None
    block = sensitivity.reshape(pins, 2, count, 3)[moved]  # (P', 2, S', 3)
    rotation, shift_x, shift_y = block.transpose(3, 2, 0, 1)  # (S', P', 2) each
    # ||M_j(p)||_2 from the entries' invariants: half the squared Frobenius norm is quadratic in the point,
    # the determinant linear; a few numbers per pin and step, then a few in-place operations per vertex
    g0, g1 = rotation[..., 0][:, None], rotation[..., 1][:, None]  # (S', 1, P')
    x0, x1 = shift_x[..., 0][:, None], shift_x[..., 1][:, None]
    y0, y1 = shift_y[..., 0][:, None], shift_y[..., 1][:, None]
    constant = 0.5 * (x0 * x0 + x1 * x1 + y0 * y0 + y1 * y1)
    turning = g0 * g0 + g1 * g1
    along_x, along_y = y0 * g0 + y1 * g1, x0 * g0 + x1 * g1
    fixed, across_x, across_y = x0 * y1 - x1 * y0, x0 * g1 - x1 * g0, g0 * y1 - g1 * y0
    if not len(local):
        local = np.zeros((1, 2))
    turned = turned[:, None]
    c, s = np.cos(turned), np.sin(turned)
    rx = (c * local[:, 0] - s * local[:, 1])[:, :, None]  # (S', V, 1)
    ry = (s * local[:, 0] + c * local[:, 1])[:, :, None]
    half = (0.5 * (rx * rx + ry * ry)) * turning  # (S', V, P')
    half += constant
    scratch = rx * along_x
    half += scratch
    np.multiply(ry, along_y, out=scratch)
    half -= scratch
    determinant = rx * across_x
    determinant += fixed
    np.multiply(ry, across_y, out=scratch)
    determinant -= scratch
    np.multiply(determinant, determinant, out=determinant)
    largest = np.multiply(half, half, out=scratch)
    largest -= determinant
    np.maximum(largest, 0.0, out=largest)
    np.sqrt(largest, out=largest)
    largest += half
    np.maximum(largest, 0.0, out=largest)
    np.sqrt(largest, out=largest)
    wander = clearance * largest.sum(axis=2).max(axis=1)  # (S',)
    turn = clearance * np.hypot(rotation[..., 0], rotation[..., 1]).sum(axis=1)  # (S',)
    return wander, turn


def _streamed_norm_sums(jacobian, columns: np.ndarray, pins: int, steps: int):
    """Per step and part (S, G): the sums over the pins of ``||g_j||`` (rotation) and ``||T_j||_F``
    (translation), for the parts' ``columns`` (3G,: theta, tx, ty of each).

    From the rows of ``J^-1`` block by block as they are solved (:meth:`BatchedJacobian.inverse_rows_blocks`),
    none kept: a long chain's rows would take hundreds of MB, whose first touch costs more than the
    arithmetic. Each row is nonzero in a prefix of the columns as sorted, and a pin's two rows may lie in two
    blocks (the first waits for the second). None without blocks, or when a part's theta, tx and ty do not
    come out side by side.
    """
    if jacobian.blocks is None:
        return None
    places, blocks = jacobian.inverse_rows_blocks(columns)
    places = places.reshape(-1, 3)
    if not (np.array_equal(places, places[:, :1] + np.arange(3)) and not np.any(places[:, 0] % 3)):
        return None
    parts = len(places)
    rotation = np.zeros((steps, parts))
    translation = np.zeros((steps, parts))
    halves: dict[int, np.ndarray] = {}  # the squares of a pin's row whose other row is not solved yet

    def add(squares: np.ndarray) -> None:  # (S, pins', count): both rows of some pins summed
        width = 3 * math.ceil(squares.shape[2] / 3)
        if width > squares.shape[2]:  # a part's variables in two blocks: the rest of it is 0 here
            squares = np.pad(squares, ((0, 0), (0, 0), (0, width - squares.shape[2])))
        squares = squares.reshape(steps, squares.shape[1], -1, 3)
        rotation[:, :width // 3] += np.sqrt(squares[..., 0]).sum(axis=1)
        translation[:, :width // 3] += np.sqrt(squares[..., 1] + squares[..., 2]).sum(axis=1)

    for rows, solved in blocks:
        rows = rows.tolist()
        local = {row: i for i, row in enumerate(rows) if row < 2 * pins}
        if not local:
            continue
        squares = np.square(solved)  # (S, d, count)
        first = [i for row, i in local.items() if row % 2 == 0 and row + 1 in local]
        if first:  # pins with both rows in the block
            add(squares[:, first, :] + squares[:, [local[rows[i] + 1] for i in first], :])
        for row, i in local.items():
            if (row ^ 1) in local:
                continue
            other = halves.pop(row ^ 1, None)
            if other is None:
                halves[row] = squares[:, i, :]
                continue
            mine = squares[:, i, :]
            if other.shape[1] > mine.shape[1]:
                mine, other = other, mine
            both = mine.copy()
            both[:, :other.shape[1]] += other
            add(both[:, None, :])
    for squares in halves.values():  # a pin whose other row is never nonzero
        add(squares[:, None, :])
    part = places[:, 0] // 3
    return rotation[:, part], translation[:, part]


def _influence(rows: np.ndarray, pins: int) -> np.ndarray:
    """The pins (P,) that move a part at all, from its rows of J^-1 (2P, S, 3)."""
    return np.any(rows != 0, axis=(1, 2)).reshape(pins, 2).any(axis=1)


def _evaluate_bounded(jacobian, compiled, angles, vertices, clearance, pins, steps, group, columns, bound,
                      values):
    """The play of the parts whose ``bound`` (G,) may reach the largest play, into ``values`` (body -> mm).

    The part of the largest bound first, then every part whose bound (with :data:`_BOUND_MARGIN`) reaches its
    play: the others cannot be the worst. Their rows of J^-1 are solved for their columns alone, each block
    coupled as in the solve of all ``columns`` (the same operations on the same numbers).
    """
    ranked = np.argsort(-bound, kind="stable")
    evaluated: set[int] = set()
    largest = 0.0
    for wave in range(2):
        if wave == 0:
            chosen = [int(ranked[0])]
        else:
            chosen = [int(q) for q in ranked if bound[q] * (1.0 + _BOUND_MARGIN) >= largest and q not in evaluated]
        if not chosen:
            break
        wanted = np.concatenate([columns[3 * q:3 * q + 3] for q in chosen])
        solved, places = jacobian.inverse_rows_unordered(wanted, like=columns)
        for k, q in enumerate(chosen):
            rows = solved[:2 * pins, :, places[3 * k:3 * k + 3]]
            b = group[q]
            body = _body_play(rows, _influence(rows, pins), vertices[compiled.body_ids[b]], angles[:, b],
                              clearance, pins, steps)
            evaluated.add(q)
            if body is not None:
                values[b] = float(body[0].max())
                largest = max(largest, values[b])


#: relative margin on the bound of a body's play below which it cannot be the worst: far above rounding (the
#: evaluated ``sqrt(h + sqrt(h^2 - det^2))`` may err by about sqrt(eps) where ``h^2 ~ det^2``, but there the
#: bound exceeds the norm by sqrt(2))
_BOUND_MARGIN = 1e-6


def worst_play(jacobian, system, compiled, angles: np.ndarray, vertices: dict[str, np.ndarray], clearance: float,
               parts: set[int]) -> tuple[float, int | None]:
    """The largest play of the bodies ``parts`` and the body that has it: ``max(parts, key=play(...).play)``.

    The same figure and body as :func:`play` with ``detailed=parts`` (the same values, computed by the same
    code), in less time for a long chain: the play of each part is first bounded above, cheaply for all at
    once, by ``c sum_j (||T_j||_F + |p| ||g_j||)`` (``M_j(p) = T_j + perp(R p) g_j^T``, the triangle
    inequality), and a part whose bound is below the largest play already found cannot be the largest: it is
    not evaluated. The part of the largest bound is evaluated first, then those whose bounds reach its play.
    With blocks, the bounds come from the rows of ``J^-1`` as they are solved, none kept, and the rows of the
    parts evaluated are solved for their columns alone, each block coupled as for all of them (the same
    operations on the same numbers).

    Returns
    -------
    play : float
        mm; 0 when no pin moves any part.
    body : int or None
        Its index among the compiled bodies (None without parts).
    """
    if not parts:
        return 0.0, None
    steps = angles.shape[0]
    pins = compiled.joint_count
    free = [int(b) for b in system.free_bodies]
    group = [b for b in free if b in parts]
    work = steps * pins * sum(len(vertices[compiled.body_ids[b]]) for b in group)
    order = list(parts)  # the order max() goes through them: its first of equal values is kept
    if not group or _stride(steps, work, 1) > 1:  # sampled and refined: the general evaluation
        result = play(jacobian, system, compiled, angles, vertices, clearance, None, parts, others=False)
        worst = max(order, key=lambda k: result.play[k])
        return float(result.play[worst]), worst
    # all steps, as play evaluates them here; the columns as solved (in block order), read through ``places``
    position = {int(b): k for k, b in enumerate(system.free_bodies)}
    columns = np.array([3 * position[b] + axis for b in group for axis in range(3)], dtype=int)
    reach = np.array([float(np.max(np.hypot(*vertices[compiled.body_ids[b]].T), initial=0.0)) for b in group])
    values = {b: 0.0 for b in order}
    streamed = _streamed_norm_sums(jacobian, columns, pins, steps)
    if streamed is not None:
        # the bounds from the rows as they are solved, none kept; then the rows of the parts that need them
        rotation, translation = streamed
        bound = clearance * (translation + reach * rotation).max(axis=0)  # (G,)
        _evaluate_bounded(jacobian, compiled, angles, vertices, clearance, pins, steps, group, columns, bound,
                          values)
        worst = max(order, key=lambda k: values[k])
        return values[worst], worst
    solved, places = jacobian.inverse_rows_unordered(columns)
    sensitivity = solved[:2 * pins]
    places = places.reshape(-1, 3)  # (G, 3): where each part's theta, tx, ty rows are
    squares = np.square(sensitivity).reshape(pins, 2, steps, -1)
    squares = squares[:, 0] + squares[:, 1]  # (P, S, 3G)
    rotation = np.sqrt(squares[:, :, places[:, 0]]).sum(axis=0)  # (S, G)
    translation = np.sqrt(squares[:, :, places[:, 1]] + squares[:, :, places[:, 2]]).sum(axis=0)
    bound = clearance * (translation + reach * rotation).max(axis=0)  # (G,)
    largest = 0.0
    for q in np.argsort(-bound, kind="stable"):
        if bound[q] * (1.0 + _BOUND_MARGIN) < largest:
            break  # this part and all after it stay below the largest found
        b = group[q]
        rows = sensitivity[:, :, places[q]]  # (2P, S, 3): the same numbers as play's
        body = _body_play(rows, _influence(rows, pins), vertices[compiled.body_ids[b]], angles[:, b], clearance,
                          pins, steps)
        if body is not None:
            values[b] = float(body[0].max())
            largest = max(largest, values[b])
    # a part left out is below the largest found (its 0 here too): never the one chosen
    worst = max(order, key=lambda k: values[k])
    return values[worst], worst

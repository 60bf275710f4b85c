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

import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from chacra.errors import DesignError
from chacra.geometry import regular_samples
from chacra.model import Character, Connection
from chacra.synthesis.connectors import Connector, connector_frames, find_connectors, relative_frames
from chacra.synthesis.dyads import circle_meet, drive_rotor, side_of
from chacra.synthesis.frames import Frame, apply, to_complex
from chacra.synthesis.gears import GearSpec, GearTrain, plan_gear_train
from chacra.synthesis.propagators import Propagator, propagator
from chacra.synthesis.regions import connection_regions
from chacra.synthesis.trimmers import arm_offsets, crank_directions, rocker_arm_length, trimmer_lengths

__all__ = ["DesignOptions", "Placement", "Rocker", "Structure", "synthesize"]

_MIN_ARM = 1.0  # mm: a crank or arm shorter than this cannot be built
BUILDABLE_ARM_MM = 6.0  # mm: shorter, the two pin holes of a bar (3.2 mm) leave little wall between them
_GOOD_ARM = 8.0  # mm: arms at least this long are easy to cut and pin
_ATTACH_SAMPLES = 40
_PIVOT_SAMPLES = 60
_ARM_ANGLES = 36  # offsets tried all around when no interval of offsets works whole
_ARM_FRACTIONS = (0.5, 0.25, 0.75)  # where in the interval of offsets (low to high) arm K is tried
_TWO_BAR_CANDIDATES = 3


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
    """

    alpha_deg: float = 35.0
    seed: int = 0
    min_transmission_deg: float = 25.0
    samples: int = 120
    breadth: int = 3
    out_of_phase: tuple[str, ...] = ()
    gears: GearSpec = field(default_factory=GearSpec)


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


@dataclass(frozen=True, eq=False)
class Rocker:
    """The propagator that turns a part's rocker, with the rocker's bar M direction in the part's frame."""

    component: str
    propagator: Propagator
    direction: np.ndarray  # (S+1,) complex, unit, in the component's frame
    margin_deg: float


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


def _half_turn_samples(motor_b: np.ndarray, samples: int) -> np.ndarray:
    """Motor samples (N, samples+1): 0 to motor_b, then on to a full turn; sample samples/2 is pose b."""
    half = samples // 2
    forward = np.linspace(0.0, 1.0, half + 1)[None, :] * motor_b[:, None]
    backward = motor_b[:, None] + np.linspace(0.0, 1.0, half + 1)[None, 1:] * (2 * math.pi - motor_b[:, None])
    return np.concatenate([forward, backward], axis=1)


_LEVERS = (1.0, 0.6, 1.4, 1.8)  # where L may hold a connector's first bar, as fractions of its length


def _attach_points(character: Character, connector: Connector, frame_a: Frame, frame_b: Frame):
    """Candidate points for bar L, in the parent frame in poses a and b, and the child's rocker pivot.

    Anywhere on the child for a pin; for two bars, along the first bar (at its tip or as a lever).

    Returns
    -------
    attach_a, attach_b : complex arrays (n,)
    rocker_pivots : complex array (n,), child frame
    """
    if connector.kind == "pin":
        outline = character.component(connector.child).outline
        points = to_complex(regular_samples(outline, _ATTACH_SAMPLES))
        points = points[np.abs(points - connector.tip) > _MIN_ARM]
        return apply(frame_a, points), apply(frame_b, points), points
    tip_a = apply(frame_a, connector.tip)
    levers = connector.pivot + np.array(_LEVERS) * (tip_a - connector.pivot)
    levers = levers[np.abs(levers - connector.pivot) > _MIN_ARM]
    turned = connector.pivot + np.exp(1j * connector.sweep) * (levers - connector.pivot)
    return levers, turned, np.full(len(levers), connector.tip)


_SIMULATED = 400  # candidates per connector that are simulated over the whole turn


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


def _sine(first, second) -> np.ndarray:
    """|sin| of the angle between complex vectors."""
    return np.abs((np.conj(first) * second).imag) / np.maximum(np.abs(first) * np.abs(second), 1e-300)


def _monotonic_distance(connector: Connector, o: np.ndarray, x_a: np.ndarray, configurations: int = 20):
    """Whether ``|x - o|`` changes monotonically as the rotor turns from pose a to pose b (the paper's test)."""
    turns = np.exp(1j * connector.sweep * np.linspace(0.0, 1.0, configurations))
    distance = np.abs(connector.pivot + turns[None, :] * (x_a - connector.pivot)[:, None] - o[:, None])
    steps = np.diff(distance, axis=1)
    return (steps > 0).all(axis=1) | (steps < 0).all(axis=1)


def _geared_pivots(outline: np.ndarray, attach_a: np.ndarray, attach_b: np.ndarray, motor_b: float,
                   motor_pivot: complex, clearance: float):
    """Crank pivots on the root from which a crank reaches pose b at motor angle ``motor_b``.

    A crank stretched toward ``x`` in one pose and folded away in the other turns by
    ``pi + arg((x_b - o) / (x_a - o))``; the pivots ``o`` with a given angle lie on a
    circular arc through ``x_a`` and ``x_b``: ``o = (x_b - w x_a) / (1 - w)`` for
    ``w = r exp(i phi)``, ``r > 0``. Both senses of rotation are tried.

    Returns
    -------
    pivots : complex array (n,), attach index (n,), turn (n,)
    """
    ratios = np.concatenate([np.geomspace(0.3, 0.88, 8), np.geomspace(1.14, 3.3, 8)])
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
    inside = shapely.contains_xy(shapely.Polygon(outline), pivots.real, pivots.imag)
    inside &= np.abs(pivots - motor_pivot) >= clearance
    return pivots[inside], which[inside], turn[inside]


def _score(margin_deg, arm, coupler, extent, exact, compact: float = 0.0) -> np.ndarray:
    """Larger transmission margins and longer arms (stronger moment arms) score higher; so do exact pins.

    ``compact`` > 0 also prefers short bars L: a geared limb whose crank sits near the joint it
    drives leaves room on the root for the gear train.
    """
    size = np.minimum(arm / _GOOD_ARM, 1.0) - 1.5 * (arm < BUILDABLE_ARM_MM)
    length = compact * coupler / extent + np.maximum(coupler / (2.0 * extent) - 1.0, 0.0)
    return np.minimum(margin_deg, 50.0) / 50.0 + size - length + (0.25 if exact else 0.0)


class _Designer:
    def __init__(self, character: Character, options: DesignOptions) -> None:
        self.character = character
        self.options = options
        self.rng = np.random.default_rng(options.seed)
        self.extent = character.largest_extent()
        self.alpha = math.radians(options.alpha_deg)
        self.failures: dict[str, DesignError] = {}
        # a root with several children must leave room for the gear train between their cranks
        self.compact = 0.5 if len(character.children(character.root)) > 1 else 0.0
        self.thin_rockers: dict[str, float] = {}  # child id -> best rejected propagator margin (degrees)
        self.root_outline = shapely.Polygon(character.component(character.root).outline)
        shapely.prepare(self.root_outline)  # asked once per candidate idler
        self.connectors: dict[str, list[Connector]] = {}

    # -- connectors ------------------------------------------------------
    def connectors_for(self, connection: Connection, stage: int) -> list[Connector]:
        """Stage 0: the exact pin (when the pole is in both regions); stage 1: two-bar couplings."""
        key = (connection.child, stage)
        if key not in self.connectors:
            regions = connection_regions(self.character, connection)
            found, pole = find_connectors(self.character, connection, rng=self.rng, regions=regions,
                                          min_transmission_deg=self.options.min_transmission_deg,
                                          two_bars=stage == 1)
            self.connectors[key] = ([c for c in found if c.kind == "pin"] if stage == 0
                                    else [c for c in found if c.kind != "pin"][:_TWO_BAR_CANDIDATES])
            if stage == 1 and not self.connectors[(connection.child, 0)] and not self.connectors[key]:
                self.fail(connection, *no_connector_reason(self.character, connection, regions, pole))
        return self.connectors[key]

    def fail(self, connection: Connection, reason: str, hint: str) -> None:
        self.failures.setdefault(connection.child, DesignError(connection.parent, connection.child, reason, hint))

    # -- trimmers driven by the crank -----------------------------------
    def crank_placements(self, connection: Connection, motor: np.ndarray | None = None,
                         motor_b: float | None = None, motor_pivot: complex | None = None, limit: int | None = None):
        """Crank-driven trimmers for a child of the root, best first, each with its motor samples.

        With ``motor_b`` given (a second limb, geared to the first), only cranks that reach pose b
        at that motor angle are tried, turning either way, away from the motor's gear.
        """
        root = self.character.component(connection.parent)
        frame_a, frame_b = relative_frames(self.character, connection)
        results = []
        for stage in (0, 1):
            for connector in self.connectors_for(connection, stage):
                attach_a, attach_b, rocker_pivots = _attach_points(self.character, connector, frame_a, frame_b)
                if motor_b is None:
                    pivots = to_complex(regular_samples(root.outline, _PIVOT_SAMPLES))
                    picks = (np.repeat(pivots, len(attach_a)), np.tile(np.arange(len(attach_a)), len(pivots)),
                             np.ones(len(pivots) * len(attach_a)))
                else:
                    picks = _geared_pivots(root.outline, attach_a, attach_b, motor_b, motor_pivot,
                                           2 * GearSpec(1.0, 18).crank_radius + 4.0)
                o, which, turn = picks
                results += self.evaluate_crank(connection, connector, o, attach_a[which], attach_b[which],
                                               rocker_pivots[which], frame_a, turn, motor,
                                               limit or self.options.breadth)
            if results:
                break
        results.sort(key=lambda r: -r[0].score)
        if not results:
            self.fail(connection, "no trimmer makes the motion monotonic between the poses with enough margin",
                      "turn the child less between the poses, or move pose b")
        return results[: limit or self.options.breadth]

    def evaluate_crank(self, connection, connector, o, x_a, x_b, points, frame_a, turn, motor=None, limit=3):
        crank, coupler = trimmer_lengths(np.abs(x_a - o), np.abs(x_b - o))
        direction_a, direction_b = crank_directions(o, x_a, x_b)
        motor_b = np.mod(turn * np.angle(direction_b * np.conj(direction_a)), 2 * math.pi)  # unit vectors
        keep = (crank >= _MIN_ARM) & (motor_b > 1e-3) & _monotonic_distance(connector, o, x_a)
        keep &= _largest(np.where(keep, crank, -np.inf), _SIMULATED)
        if not keep.any():
            return []
        o, points, x_a, x_b, crank, coupler, direction_a, motor_b, turn = (
            v[keep] for v in (o, points, x_a, x_b, crank, coupler, direction_a, motor_b, turn))
        if motor is None:
            motor = _half_turn_samples(motor_b, self.options.samples)
        else:
            motor = np.broadcast_to(motor, (len(o), len(motor)))
        arm_end = o[:, None] + (crank * direction_a)[:, None] * np.exp(1j * turn[:, None] * motor)
        pivot = np.full(len(o), connector.pivot)
        motion = drive_rotor(pivot, x_a, x_b, arm_end, coupler, self.options.samples // 2)
        ok = motion.valid & (motion.margin_deg >= self.options.min_transmission_deg)
        scores = _score(motion.margin_deg, crank, coupler, self.extent, connector.kind == "pin",
                        compact=self.compact)
        progress = motion.sweep / motion.sweep[:, self.options.samples // 2: self.options.samples // 2 + 1]
        results = []
        for k in _spread_top(ok, scores, o, limit):
            frames = connector_frames(connector, frame_a, motion.sweep[k])
            placement = Placement(connection, connector, complex(x_a[k]), complex(x_b[k]), complex(points[k]),
                                  complex(o[k]), float(crank[k]),
                                  complex(direction_a[k]), None, float(coupler[k]), frames,
                                  float(motion.margin_deg[k]), progress[k], float(scores[k]), float(turn[k]))
            results.append((placement, np.array(motor[k])))
        return results

    # -- rockers and the trimmers they drive -------------------------------
    def rocker(self, placement: Placement, side: float, pose_b_index: int) -> Rocker | None:
        rotation, translation = placement.frames
        p = translation + rotation * placement.rocker_pivot  # the child's rocker pivot, parent frame
        r = placement.driver_pivot
        found = propagator(r, complex(p[0]), complex(p[pose_b_index]), self.alpha, side)
        if found is None:
            return None
        branch = side_of(p[0], r, found.joint_a)
        q, height_squared, sine = circle_meet(p, found.length_m, r, found.length_n, branch)
        margin = float(np.degrees(np.arcsin(np.clip(sine.min(), 0.0, 1.0))))
        if height_squared.min() <= 0 or abs(q[pose_b_index] - found.joint_b) > 1e-6 * (1 + abs(found.joint_b)):
            return None
        # the propagator meets its safety angle exactly at the poses: a user who asks for a
        # smaller alpha than the minimum transmission angle accepts that margin for it
        if margin < min(self.options.min_transmission_deg, self.options.alpha_deg) - 1e-6:
            child = placement.connection.child
            self.thin_rockers[child] = max(margin, self.thin_rockers.get(child, 0.0))
            return None
        direction = (q - p) / (found.length_m * rotation)
        return Rocker(placement.connection.child, found, direction, margin)

    def arm_placements(self, connection: Connection, parent: Placement, rocker: Rocker, pose_b_index: int):
        frame_a, frame_b = relative_frames(self.character, connection)
        offsets = np.arange(_ARM_ANGLES) * (2 * math.pi / _ARM_ANGLES)
        o = parent.rocker_pivot  # in the frame of the part that carries the rocker
        results = []
        for stage in (0, 1):
            for connector in self.connectors_for(connection, stage):
                attach_a, attach_b, rocker_pivots = _attach_points(self.character, connector, frame_a, frame_b)
                # §5, Fig. 9: K and L never become collinear for offsets between the bounds; the paper takes
                # the middle, and a quarter either side of it gives the search two alternatives
                bounds = arm_offsets(o, rocker.direction[0], rocker.direction[pose_b_index], attach_a, attach_b)
                gamma = (bounds.low + np.array(_ARM_FRACTIONS)[:, None] * (bounds.high - bounds.low)).ravel()
                usable = np.tile(bounds.finite, len(_ARM_FRACTIONS))  # else K passes through infinity
                tile = tuple(np.tile(v, len(_ARM_FRACTIONS))[usable] for v in (attach_a, attach_b, rocker_pivots))
                found = self.evaluate_arms(connection, connector, o, gamma[usable], *tile, rocker, frame_a,
                                           pose_b_index, parent.progress)
                if max((p.arm_length for p in found), default=0.0) < BUILDABLE_ARM_MM:
                    # no interval gives a buildable arm K: also try offsets all around
                    tile = (np.tile(attach_a, len(offsets)), np.tile(attach_b, len(offsets)),
                            np.tile(rocker_pivots, len(offsets)))
                    found += self.evaluate_arms(connection, connector, o, np.repeat(offsets, len(attach_a)), *tile,
                                                rocker, frame_a, pose_b_index, parent.progress)
                results += found
            if results:
                break
        results.sort(key=lambda p: -p.score)
        if not results:
            self.fail(connection, "no trimmer driven by the parent's rocker keeps the motion monotonic "
                                  "with enough margin", "turn the child less between the poses, or lower {alpha}")
        return results[: self.options.breadth]

    def evaluate_arms(self, connection, connector, o, gamma, x_a, x_b, points, rocker, frame_a, pose_b_index,
                      parent_progress):
        turn = np.exp(1j * gamma)
        direction_a, direction_b = rocker.direction[0] * turn, rocker.direction[pose_b_index] * turn
        arm = rocker_arm_length(o, direction_a, direction_b, x_a, x_b)
        flip = arm < 0
        gamma = np.where(flip, gamma + math.pi, gamma)
        turn = np.where(flip, -turn, turn)
        arm = np.abs(arm)
        coupler = np.abs(o + arm * rocker.direction[0] * turn - x_a)
        keep = np.isfinite(arm) & (arm >= _MIN_ARM) & (arm <= 2 * self.extent) & (coupler > _MIN_ARM)
        end_a, end_b = o + arm * direction_a * np.where(flip, -1, 1), o + arm * direction_b * np.where(flip, -1, 1)
        at_poses = np.minimum(_sine(x_a - end_a, x_a - connector.pivot), _sine(x_b - end_b, x_b - connector.pivot))
        keep &= _largest(np.where(keep, at_poses, -np.inf), _SIMULATED)
        if not keep.any():
            return []
        gamma, turn, points, x_a, x_b, arm, coupler = (v[keep] for v in (gamma, turn, points, x_a, x_b, arm, coupler))
        arm_end = o + (arm * turn)[:, None] * rocker.direction[None, :]
        pivot = np.full(len(points), connector.pivot)
        motion = drive_rotor(pivot, x_a, x_b, arm_end, coupler, pose_b_index)
        ok = motion.valid & (motion.margin_deg >= self.options.min_transmission_deg)
        progress = motion.sweep / motion.sweep[:, pose_b_index: pose_b_index + 1]
        # a child that lags or leads its parent compounds down a chain into a snap: keep them in step
        lag = np.abs(progress - parent_progress[None, :]).max(axis=1)
        scores = _score(motion.margin_deg, arm, coupler, self.extent, connector.kind == "pin") - 4.0 * lag
        results = []
        for k in _top(ok, scores, self.options.breadth):
            frames = connector_frames(connector, frame_a, motion.sweep[k])
            results.append(Placement(connection, connector, complex(x_a[k]), complex(x_b[k]), complex(points[k]),
                                     complex(o), float(arm[k]),
                                     complex(rocker.direction[0] * turn[k]), float(gamma[k]), float(coupler[k]),
                                     frames, float(motion.margin_deg[k]), progress[k], float(scores[k])))
        return results

    # -- the search over the tree ---------------------------------------------
    def subtree(self, component: str, placement: Placement, structure: Structure) -> bool:
        """Place every connection below ``component`` (reached through ``placement``); True on success."""
        children = self.character.children(component)
        if not children:
            return True
        for side in (1.0, -1.0):
            rocker = self.rocker(placement, side, structure.pose_b_index)
            if rocker is None:
                continue
            chosen: dict[str, Placement] = {}
            for connection in children:
                for candidate in self.arm_placements(connection, placement, rocker, structure.pose_b_index):
                    trial = structure.copy()
                    if self.subtree(connection.child, candidate, trial):
                        chosen[connection.child] = candidate
                        structure.placements.update(trial.placements)
                        structure.rockers.update(trial.rockers)
                        break
                else:
                    break
            if len(chosen) == len(children):
                structure.placements.update(chosen)
                structure.rockers[component] = rocker
                return True
        if not any(c.child in self.failures for c in children):
            connection = self.character.parent_connection(component) or children[0]
            thin = self.thin_rockers.get(component)
            if thin is not None:
                self.fail(connection, f"the best propagator to its children keeps a transmission angle of only "
                                      f"{thin:.0f} degrees, below the minimum of "
                                      f"{self.options.min_transmission_deg:g}",
                          f"raise {{alpha}} (now {self.options.alpha_deg:g}) or lower {{min_transmission}}")
            else:
                self.fail(connection, "no propagator carries the motion on to its children with the safety angle",
                          "turn the parts less between the poses, or lower {alpha}")
        return False

    def run(self) -> Structure:
        root = self.character.root
        children = self.character.children(root)
        if not children:
            raise DesignError(root, "nothing", "the root has no connected parts to move",
                              "connect a part to the root")
        first, others = children[0], children[1:]
        for placement, motor in self.crank_placements(first):
            structure = Structure(motor, self.options.samples // 2)
            if not self.subtree(first.child, placement, structure):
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
            for candidate, _ in self.crank_placements(connection, structure.motor, motor_b,
                                                      motor_placement.driver_pivot, limit=24):
                limb = (connection.child, candidate.driver_pivot, candidate.arm_turn)
                train = self.gear_train(motor_placement, limbs + [limb])
                if train is None:
                    continue
                trial = structure.copy()
                if self.subtree(connection.child, candidate, trial):
                    trial.placements[connection.child] = candidate
                    structure, limbs = trial, limbs + [limb]
                    break
            else:
                self.fail(connection, "no crank for this limb can be geared to the motor without two gears "
                                      "clashing", "move the limbs' joints apart on the root")
                return None
        return Structure(structure.motor, structure.pose_b_index, structure.placements, structure.rockers, train)

    def on_root(self, centre: complex) -> bool:
        """True where the root can carry a gear's axle (inside its outline, root frame)."""
        return bool(shapely.contains_xy(self.root_outline, centre.real, centre.imag))

    def gear_train(self, motor_placement: Placement, limbs) -> GearTrain | None:
        for spec in (self.options.gears, GearSpec(1.25, 20), GearSpec(1.0, 18)):
            train = plan_gear_train(motor_placement.driver_pivot, motor_placement.connection.child, limbs, spec,
                                    on_root=self.on_root)
            if train is not None:
                return train
        return None

    def first_failure(self) -> DesignError:
        order = [c.child for c in self.character.connections]
        for child in order:
            if child in self.failures:
                return self.failures[child]
        connection = self.character.connections[0]
        return DesignError(connection.parent, connection.child, "no mechanism found", "move pose b")


def synthesize(character: Character, options: DesignOptions | None = None) -> Structure:
    """Decide every building block of the character's mechanism.

    Raises
    ------
    DesignError
        Naming the first connection that cannot be built, why, and what to change.
    """
    return _Designer(character, options or DesignOptions()).run()

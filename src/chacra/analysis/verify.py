"""Check "What a valid mechanism does" (spec) and measure the margins.

A valid mechanism, with its ground fixed and the motor turned one full
revolution from pose A, has one degree of freedom, never locks, never passes
a singular configuration or jumps branch, puts every component in pose B
(within tolerance) at one motor angle, and is back in pose A after the turn.
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
import shapely
from scipy.optimize import minimize_scalar

from chacra.analysis.triangular import BatchedJacobian
from chacra.errors import OpenJointsError
from chacra.kinematics import Kinematics, motor_angles, open_joints_in_pose_a, prepared
from chacra.kinematics.newton import least_singular_value, smallest_singular_values, solve_configuration
from chacra.kinematics.trace import DyadMargin, Trace
from chacra.model import Character, Finding, Mechanism
from chacra.tolerances import POSE_B_ABSOLUTE, POSE_B_RELATIVE, SINGULAR_VALUE

__all__ = ["Verification", "VerifyReport", "forget_reports", "verification", "verify", "pose_b_tolerance"]

_SINGULAR_SAMPLES = 36  # motor angles at which the Jacobian's smallest singular value is measured
_FRAME_TOLERANCE = 1e-6  # mm / degrees: a component's pose A must match the character's this closely


@dataclass(frozen=True)
class VerifyReport:
    """What ``chacra verify`` found.

    Attributes
    ----------
    ok : bool
        The mechanism is valid.
    problems : tuple of str
        One sentence per reason it is not.
    degrees_of_freedom : int
    pose_b_motor_deg : float or None
        Motor angle (from pose A) where the components come closest to pose B.
    pose_b_error_mm : float or None
        Largest outline-vertex distance from pose B there.
    tolerance_mm : float
    return_error_mm : float or None
        Largest outline-vertex distance from pose A after the full turn.
    findings : tuple of Finding
        Lock, singular configurations and branch jumps.
    smallest_singular_value : float or None
        Smallest singular value of the constraint Jacobian (motor included) along the motion.
    smallest_singular_value_motor_deg : float or None
    margins : tuple of DyadMargin
        Smallest transmission angle of every dyad over the cycle.
    solver : str
    """

    ok: bool
    problems: tuple[str, ...]
    degrees_of_freedom: int
    pose_b_motor_deg: float | None
    pose_b_error_mm: float | None
    tolerance_mm: float
    return_error_mm: float | None
    findings: tuple[Finding, ...] = ()
    smallest_singular_value: float | None = None
    smallest_singular_value_motor_deg: float | None = None
    margins: tuple[DyadMargin, ...] = field(default=())
    solver: str = ""

    @property
    def pose_b_reached(self) -> bool:
        return self.pose_b_error_mm is not None and self.pose_b_error_mm <= self.tolerance_mm

    @property
    def smallest_transmission(self) -> DyadMargin | None:
        return min(self.margins, key=lambda m: m.smallest_angle_deg, default=None)

    def describe(self, name: str = "mechanism") -> str:
        """The report as a few lines of text."""
        lines = [f"{name}: {'valid' if self.ok else 'not valid'}"]
        lines += [f"  problem: {problem}" for problem in self.problems]
        lines.append(f"  degrees of freedom: {self.degrees_of_freedom}")
        if self.pose_b_error_mm is not None:
            verdict = "reached, " if self.pose_b_reached else ""  # else a problem above says so, with the parts
            lines.append(f"  pose B: {verdict}closest at motor angle {self.pose_b_motor_deg:.2f} degrees, "
                         f"error {self.pose_b_error_mm:.4f} mm (tolerance {self.tolerance_mm:.2f} mm)")
        if self.return_error_mm is not None:
            back = "yes" if self.return_error_mm <= self.tolerance_mm else "no"
            lines.append(f"  back in pose A after a full turn: {back} (error {self.return_error_mm:.4f} mm)")
        kinds = {kind: [f for f in self.findings if f.kind == kind] for kind in ("lock", "singular", "branch")}
        for kind, label in (("lock", "lock"), ("singular", "singular configurations"), ("branch", "branch jumps")):
            found = "; ".join(f"{f.motor_deg:.2f} degrees" + (f" ({', '.join(f.bodies)})" if f.bodies else "")
                              for f in kinds[kind]) or "none"
            lines.append(f"  {label}: {found}")
        if self.smallest_singular_value is not None:
            lines.append(f"  smallest singular value of the constraint Jacobian: {self.smallest_singular_value:.3g} "
                         f"at motor angle {self.smallest_singular_value_motor_deg:.2f} degrees")
        weakest = self.smallest_transmission
        if weakest is not None:
            lines.append(f"  smallest transmission angle: {weakest.smallest_angle_deg:.1f} degrees "
                         f"({' + '.join(weakest.bodies)} at {weakest.joint}, motor angle {weakest.motor_deg:.1f} degrees)")
        return "\n".join(lines)


def pose_b_tolerance(extent_mm: float) -> float:
    """The spec's pose B tolerance for a character whose largest extent is ``extent_mm``."""
    return max(POSE_B_ABSOLUTE, POSE_B_RELATIVE * extent_mm)


#: Most (step, vertex) pairs whose distances are held in memory at once (complex numbers: 16 MB).
_ERROR_BLOCK = 1 << 20


def _hull(points: np.ndarray) -> np.ndarray:
    """The vertices of the convex hull of ``points`` (n, 2), shape (h, 2), h <= n.

    The distance between a point moved by one rigid transform and the same
    point moved by another is a convex function of the point, so its largest
    value over an outline is reached at a vertex of the outline's convex hull:
    the hull gives the same pose errors as the whole outline, with far fewer
    vertices for a finely drawn one.
    """
    hull = shapely.MultiPoint(np.asarray(points, dtype=float)).convex_hull
    coordinates = shapely.get_coordinates(hull)
    if len(coordinates) > 1 and np.array_equal(coordinates[0], coordinates[-1]):
        coordinates = coordinates[:-1]
    return coordinates if len(coordinates) else np.asarray(points, dtype=float)[:1]


def _hulls(outlines: list[np.ndarray]) -> list[np.ndarray]:
    """:func:`_hull` of every outline (n_i, 2), the hulls made in one call (GEOS's hull of each, as one by one)."""
    points = [np.asarray(outline, dtype=float).reshape(-1, 2) for outline in outlines]
    if not points or any(not len(p) for p in points):
        return [_hull(p) for p in points]
    owner = np.repeat(np.arange(len(points)), [len(p) for p in points])
    hulls = shapely.convex_hull(shapely.multipoints(np.vstack(points), indices=owner))
    coordinates, which = shapely.get_coordinates(hulls, return_index=True)
    found = []
    for k, (start, stop) in enumerate(zip(np.searchsorted(which, np.arange(len(points))),
                                          np.searchsorted(which, np.arange(len(points)), side="right"))):
        mine = coordinates[start:stop]
        if len(mine) > 1 and np.array_equal(mine[0], mine[-1]):
            mine = mine[:-1]
        found.append(mine if len(mine) else points[k][:1])
    return found


class _Targets:
    """Outline vertices of the components (their convex hulls), in their body frames and at their target poses."""

    def __init__(self, mechanism: Mechanism, kinematics: Kinematics, character: Character | None) -> None:
        index = {body_id: i for i, body_id in enumerate(kinematics.compiled.body_ids)}
        self.bodies, self.local, self.pose_a, self.pose_b = [], [], [], []
        kept = []
        for body in mechanism.components:
            if body.outline is None:
                continue
            target_b = character.transform(body.id, "b") if character is not None else body.pose_b
            if target_b is not None:
                kept.append((body, target_b))
        for (body, target_b), hull in zip(kept, _hulls([body.outline for body, _ in kept])):
            self.bodies.append(index[body.id])
            self.local.append(hull)
            self.pose_a.append(body.pose_a.apply(hull))
            self.pose_b.append(target_b.apply(hull))
        extent_points = np.vstack(self.pose_a) if self.pose_a else np.zeros((1, 2))
        self.extent = float(np.max(extent_points.max(axis=0) - extent_points.min(axis=0)))
        # every body's vertices in one array, with the body of each: one pass over all of them per step
        self._owner = np.concatenate([np.full(len(local), body) for body, local in zip(self.bodies, self.local)]
                                     ) if self.bodies else np.zeros(0, dtype=int)
        self._slot = np.repeat(np.arange(len(self.bodies)), [len(local) for local in self.local])  # its place in bodies
        local = np.vstack(self.local) if self.bodies else np.zeros((0, 2))
        self._points = local[:, 0] + 1j * local[:, 1]
        self._goals = {id(goal): self._complex(goal) for goal in (self.pose_a, self.pose_b)}

    def _complex(self, goal: list[np.ndarray]) -> np.ndarray:
        points = np.vstack(goal) if goal else np.zeros((0, 2))
        return points[:, 0] + 1j * points[:, 1]

    def error(self, angles: np.ndarray, positions: np.ndarray, goal: list[np.ndarray]) -> np.ndarray:
        """Largest vertex distance to ``goal`` for poses (S, B) and (S, B, 2); shape (S,).

        The largest over all the bodies' vertices at once (the very numbers of one body at a time: each
        vertex's distance is computed alike, and a maximum does not depend on the order).
        """
        worst = np.zeros(angles.shape[0])
        if not len(self._points):
            return worst
        goal_points = self._goals[id(goal)] if id(goal) in self._goals else self._complex(goal)
        owner, points = self._owner, self._points
        block = max(1, _ERROR_BLOCK // len(points))  # steps at a time: memory bounded, not steps x vertices
        for start in range(0, angles.shape[0], block):
            steps = slice(start, start + block)
            rotation = np.exp(1j * angles[steps][:, owner])
            placed = (positions[steps][:, owner, 0] + 1j * positions[steps][:, owner, 1]) + rotation * points
            worst[steps] = np.maximum(worst[steps], np.abs(placed - goal_points).max(axis=1))
        return worst

    def errors_by_body(self, angles: np.ndarray, positions: np.ndarray, goal: list[np.ndarray]) -> np.ndarray:
        """Each body's largest vertex distance to ``goal`` in one pose (B,) and (B, 2); shape (len(bodies),)."""
        worst = np.zeros(len(self.bodies))
        if not len(self._points):
            return worst
        goal_points = self._goals[id(goal)] if id(goal) in self._goals else self._complex(goal)
        owner = self._owner
        placed = (positions[owner, 0] + 1j * positions[owner, 1]) + np.exp(1j * angles[owner]) * self._points
        np.maximum.at(worst, self._slot, np.abs(placed - goal_points))
        return worst


def _character_problems(mechanism: Mechanism, character: Character) -> list[str]:
    problems = []
    bodies = {body.id: body for body in mechanism.bodies}
    for component in character.components:
        body = bodies.get(component.id)
        if body is None:
            problems.append(f"component {component.id!r} of the character is not in the mechanism")
            continue
        if body.role != "component":
            problems.append(f"body {component.id!r} should have role 'component', not {body.role!r}")
        if not body.pose_a.is_close(character.transform(component.id, "a"), _FRAME_TOLERANCE):
            problems.append(f"component {component.id!r} is not at the character's pose a in pose A")
        if body.outline is None or body.outline.shape != component.outline.shape or not np.allclose(
                body.outline, component.outline, atol=_FRAME_TOLERANCE):
            problems.append(f"component {component.id!r} does not keep the character's outline")
    if mechanism.ground != character.root:
        problems.append(f"the ground is {mechanism.ground!r} but the character's root is {character.root!r}")
    return problems


def _refine_pose_b(kinematics: Kinematics, trace: Trace, targets: _Targets, errors: np.ndarray):
    """Minimise the pose B error over the motor angle around the best step.

    Returns the best step, the error, the motor angle (radians) and the poses there: angles (B,) and
    positions (B, 2), or None where the solver found none.
    """
    best = int(np.argmin(errors))
    at_best = trace.angles[best], trace.positions[best]
    step = float(trace.motor_rad[1] - trace.motor_rad[0]) if len(trace.motor_rad) > 1 else 0.0
    if step == 0.0:
        return best, float(errors[best]), float(trace.motor_rad[best]), at_best
    low, high = trace.motor_rad[best] - step, trace.motor_rad[best] + step

    if kinematics.plan.complete:
        solver = kinematics.closed_form

        def pose_at(motor: float):
            evaluation = solver.evaluate(np.array([motor]))
            angles = solver.angles(evaluation.rotation, np.array([motor]))
            positions = np.stack([evaluation.translation.real.T, evaluation.translation.imag.T], axis=-1)
            return angles[0], positions[0]
    else:
        system = kinematics.system
        start = system.state_from_poses(trace.angles[best], trace.positions[best])

        def pose_at(motor: float):
            state, converged = solve_configuration(system, start, motor)
            return system.poses_from_state(state) if converged else None

    def error_at(motor: float) -> float:
        pose = pose_at(motor)
        if pose is None:
            return math.inf
        return float(targets.error(pose[0][None], pose[1][None], targets.pose_b)[0])

    result = minimize_scalar(error_at, bounds=(low, high), method="bounded", options={"xatol": 1e-9})
    if result.fun < errors[best]:
        return best, float(result.fun), float(result.x), pose_at(float(result.x))
    return best, float(errors[best]), float(trace.motor_rad[best]), at_best


def _parts_off(kinematics: Kinematics, targets: _Targets, pose, tolerance: float, most: int = 3) -> str:
    """The parts furthest from pose B in ``pose`` (angles (B,), positions (B, 2)), beyond the tolerance, with
    their distances: "head stays 33.32 mm from its pose B, neck4 12.10 mm"; "" when there is no pose."""
    if pose is None:
        return ""
    errors = targets.errors_by_body(pose[0], pose[1], targets.pose_b)
    names = kinematics.compiled.body_ids
    off = [(float(errors[k]), names[body]) for k, body in enumerate(targets.bodies) if errors[k] > tolerance]
    off.sort(key=lambda item: -item[0])
    words = [f"{name} stays {error:.2f} mm from its pose B" if i == 0 else f"{name} {error:.2f} mm"
             for i, (error, name) in enumerate(off[:most])]
    if len(off) > most:
        words.append(f"{len(off) - most} more part{'s' if len(off) - most > 1 else ''} further than "
                     f"{tolerance:.2f} mm")
    return ", ".join(words)


def _singular_values(kinematics: Kinematics, trace: Trace) -> tuple[float, float]:
    """Smallest singular value of the full constraint Jacobian along the motion, and where.

    It is measured at evenly spread steps, at the step where the weakest
    dyad is weakest and, with the closed-form solver, at the very motor
    angles of the singular findings, which may lie between two steps.
    """
    count = len(trace.motor_rad)
    samples = set(np.linspace(0, count - 1, min(count, _SINGULAR_SAMPLES)).round().astype(int).tolist())
    weakest = min(trace.margins, key=lambda margin: margin.smallest_angle_deg, default=None)
    between = {math.radians(f.motor_deg) for f in trace.findings if f.kind == "singular"}
    if weakest is not None:
        between.add(math.radians(weakest.motor_deg))
    for motor in between:  # the nearest steps too
        samples.add(int(np.argmin(np.abs(trace.motor_rad - motor))))
    system = kinematics.system
    states = [(system.state_from_poses(trace.angles[step], trace.positions[step]), float(trace.motor_rad[step]))
              for step in sorted(samples)]
    if kinematics.plan.complete and between:
        solver = kinematics.closed_form
        motors = np.array(sorted(between))
        evaluation = solver.evaluate(motors)
        angles = solver.body_angles(evaluation.rotation, motors)
        positions = np.stack([evaluation.translation.real, evaluation.translation.imag], axis=-1)
        states += [(system.state_from_poses(angles[:, k], positions[:, k]), float(motors[k])) for k in range(len(motors))]
    finite = [(state, motor) for state, motor in states if np.all(np.isfinite(state))]
    if not finite:
        return math.inf, 0.0
    # all the Jacobians at once, the exact SVD only where the smallest may be (the same value and the first
    # state that has it, as a loop over the states keeping the strictly smaller would find)
    value, best = smallest_of(system, np.array([state for state, _ in finite]))
    return value, math.degrees(finite[best][1])


def smallest_of(system, states: np.ndarray) -> tuple[float, int]:
    """The smallest singular value of the Jacobians at the states (S, n) and the first state that has it: the
    value and state of :func:`~chacra.kinematics.newton.least_singular_value`, with the states that may have
    it picked by block triangular brackets (:func:`_bracketed`) where those pay."""
    candidates = _bracketed(system, states)
    if candidates is None:
        return least_singular_value(system, states)
    # the very SVDs of the states that may have the smallest value, the first of equal values kept
    values = smallest_singular_values(system, states[candidates])
    return float(values.min()), int(candidates[int(np.argmin(values))])


#: columns from which the block triangular brackets are used: below, the SVDs cost about as much as the
#: brackets; above the dense SVD's limit, least_singular_value's inverse iteration answers
_BRACKETED_FROM, _BRACKETED_UP_TO = 40, 120
_RITZ_VECTORS, _RITZ_ITERATIONS = 8, 2
#: relative margin on both ends of the brackets (far above the rounding of a well-conditioned inverse)
_BRACKET_MARGIN = 1e-6
#: a condition number (||J||_F ||J^-1||_F) beyond which the inverse is not trusted: every state gets its SVD
_BRACKET_CONDITION = 1e8


def _bracketed(system, states: np.ndarray) -> np.ndarray | None:
    """The states (indices, in order) that may have the smallest singular value, from the block triangular
    inverse; None when every state gets its SVD (from :func:`least_singular_value`).

    Each state's ``sigma = 1 / ||J^-1||_2`` is bracketed as :func:`least_singular_value` does from a dense
    inverse, ``L <= sigma <= U``, with the inverse ``X`` solved through the Jacobian's blocks (a few small
    solves per block, not a dense inversion): a few steps of subspace iteration on ``X^T X`` give Ritz values
    ``theta_1 >= theta_2 >= ...``, each at most the eigenvalue of its rank, so ``||X||_2^2 <= ||X||_F^2 -
    theta_2 - ... - theta_k`` (``L``), and the top Ritz vector ``v`` gives ``U = 1 / |X v|`` (``x = X v`` has
    ``J x = v``). Only states with ``L`` at most the smallest ``U`` can have the smallest value.
    """
    rows, columns = system.n_equations, system.n_variables
    if rows != columns or not _BRACKETED_FROM <= columns <= _BRACKETED_UP_TO or len(states) < 3:
        return None
    entries = system.batched_entries(states)
    try:
        jacobian = BatchedJacobian(*entries, (rows, columns)).factorize()
    except np.linalg.LinAlgError:
        return None
    if jacobian.blocks is None:
        return None
    solved, _ = jacobian.inverse_rows_unordered(np.arange(columns))  # (m, S, n): X with its rows permuted
    inverse = solved.transpose(1, 2, 0)  # (S, n, m): the rows' order changes neither X^T X nor |X v|
    squares = np.einsum("snm,snm->s", inverse, inverse)  # ||X||_F^2
    size = np.sqrt(np.square(entries[2]).sum(axis=1))  # about ||J||_F (a gear row's repeated body apart)
    if not np.all(np.isfinite(squares)) or np.any(size * np.sqrt(squares) > _BRACKET_CONDITION):
        return None
    count, k = len(states), min(_RITZ_VECTORS, rows)
    basis = np.broadcast_to(np.random.default_rng(0).standard_normal((rows, k)), (count, rows, k))
    for _ in range(_RITZ_ITERATIONS):
        basis, _ = np.linalg.qr(np.swapaxes(inverse, 1, 2) @ (inverse @ basis))
    images = inverse @ basis  # X V
    ritz, vectors = np.linalg.eigh(np.swapaxes(images, 1, 2) @ images)  # ascending
    lower = 1.0 / np.sqrt(np.maximum(squares - ritz[:, :-1].sum(axis=1), 1e-300))
    upper = 1.0 / np.linalg.norm(images @ vectors[:, :, -1:], axis=(1, 2))
    if not np.all(np.isfinite(lower)) or not np.all(np.isfinite(upper)):
        return None
    return np.flatnonzero(lower * (1.0 - _BRACKET_MARGIN) <= upper.min() * (1.0 + _BRACKET_MARGIN))


#: reports remembered (the last few): the design verifies what it builds, and the same mechanism laid out for
#: fabrication (new layers and outlines of the added parts, the same motion) is then verified again
_REMEMBERED = 4
_remembered: OrderedDict = OrderedDict()
_remembering = threading.Lock()


def forget_reports() -> None:
    """Drop the reports :func:`verify` remembers: the next check of any mechanism is worked out anew (for
    benchmarks that time the work, and tests that check it)."""
    with _remembering:
        _remembered.clear()


def _arrays(*arrays) -> tuple:
    return tuple(None if a is None else (np.shape(a), np.asarray(a, dtype=float).tobytes()) for a in arrays)


def _what_verify_reads(mechanism: Mechanism, character: Character, steps: int) -> tuple:
    """Everything :func:`verify` reads of its arguments, as a key: equal keys give equal reports.

    The bodies' ids, roles and poses, the components' outlines, the joints, gears, motor and ground (not the
    layers nor the outlines of the added parts, which verify does not look at); the character's components,
    root and poses, and the character itself (its identity: a report is reused for the very object only).
    """
    bodies = tuple((b.id, b.role, b.pose_a, b.pose_b) + (_arrays(b.outline) if b.role == "component" else ())
                   for b in mechanism.bodies)
    joints = tuple((j.id, j.body_a, j.body_b) + _arrays(j.point_a, j.point_b) for j in mechanism.joints)
    components = tuple((c.id,) + _arrays(c.outline) for c in character.components)
    poses = (tuple(sorted(character.pose_a.items())), tuple(sorted(character.pose_b.items())))
    return (id(character), steps, mechanism.character, mechanism.ground, mechanism.motor, mechanism.gears, bodies,
            joints, character.root, components, poses)


def _key(mechanism: Mechanism, character: Character | None, steps: int) -> tuple | None:
    """The key a report is remembered by; None when it is not remembered (no character, or poses that cannot be
    hashed)."""
    if character is None:
        return None
    key = _what_verify_reads(mechanism, character, steps)
    try:
        hash(key)
    except TypeError:  # a pose that is not a Transform of floats
        return None
    return key


def _recalled(key: tuple | None, character: Character | None) -> VerifyReport | None:
    if key is None:
        return None
    with _remembering:
        found = _remembered.get(key)
        if found is not None and found[0] is character:
            _remembered.move_to_end(key)
            return found[1]
    return None


def _remember(key: tuple | None, character: Character | None, report: VerifyReport) -> None:
    if key is None:
        return
    with _remembering:
        _remembered[key] = (character, report)  # the character held: its id is not reused while remembered
        while len(_remembered) > _REMEMBERED:
            _remembered.popitem(last=False)


def verify(mechanism: Mechanism, character: Character | None = None, steps: int = 360) -> VerifyReport:
    """Check a mechanism against the spec's validity rules.

    A check against a character is remembered: the same mechanism (or one that differs only in what verify
    does not read: layers, the added parts' outlines) verified again against the same character object
    gets the same report at once.

    Parameters
    ----------
    mechanism : Mechanism
    character : Character, optional
        When given, pose B is the character's pose b and the components must
        keep its outlines and pose a; otherwise pose B is the mechanism's own ``pose_b``.
    steps : int
        Motor steps per revolution.
    """
    return verification(mechanism, character, steps).report()


def verification(mechanism: Mechanism, character: Character | None = None, steps: int = 360) -> Verification:
    """:func:`verify` as far as it decides whether the mechanism is valid; the report when asked for.

    For a caller that may drop the mechanism once it knows it is valid (the design, which may refuse a valid
    but floppy one): the refined pose B and the singular values, which a valid mechanism's validity does not
    depend on (with the closed-form solver), are worked out only by :meth:`Verification.report`.
    """
    key = _key(mechanism, character, steps)
    return Verification(mechanism, character, steps, key, _recalled(key, character))


class Verification:
    """What :func:`verification` found: ``ok`` and ``tolerance_mm`` at once, :meth:`report` when asked for.

    ``ok`` is the report's ``ok``: it is known without the report's remaining work when every check that
    needs none passes, the best step's pose B error (which the refinement can only lower) is within the
    tolerance and the closed form solved the motion (the singular values only decide for Newton's method);
    otherwise the report is worked out at once.
    """

    def __init__(self, mechanism: Mechanism, character: Character | None, steps: int, key: tuple | None,
                 report: VerifyReport | None = None) -> None:
        self._key, self._character, self._report = key, character, report
        if report is not None:
            self.tolerance_mm, self.ok = report.tolerance_mm, report.ok
            return
        self._started = _Started(mechanism, character, steps)
        self.tolerance_mm = self._started.tolerance
        if self._started.surely_valid:
            self.ok = True
        else:
            self.ok = self.report().ok

    def report(self) -> VerifyReport:
        """The :class:`VerifyReport` (worked out once)."""
        if self._report is None:
            self._report = self._started.finish()
            self._started = None
            _remember(self._key, self._character, self._report)
        return self._report


class _Started:
    """The checks of :func:`verify` up to the refinement of pose B and the singular values."""

    def __init__(self, mechanism: Mechanism, character: Character | None, steps: int) -> None:
        problems: list[str] = []
        if character is not None:
            problems += _character_problems(mechanism, character)
        open_joints = open_joints_in_pose_a(mechanism)
        if open_joints:
            problems.append(str(OpenJointsError(open_joints)))
        self.problems = problems
        self.kinematics = kinematics = prepared(mechanism)  # the design's robustness check uses it again
        self.targets = targets = _Targets(mechanism, kinematics, character)
        self.tolerance = pose_b_tolerance(character.largest_extent() if character is not None else targets.extent)
        self.dof = kinematics.degrees_of_freedom()
        self.trace = self.errors = None
        self.return_error = None
        if self.dof != 1:
            self.surely_valid = False
            return
        self.trace = trace = kinematics.trace(np.radians(motor_angles(steps, full_turn=True)))
        if len(trace.motor_rad) and targets.bodies:
            self.errors = targets.error(trace.angles, trace.positions, targets.pose_b)
        if trace.locked is None and targets.bodies:
            back = targets.error(trace.angles[-1:], trace.positions[-1:], targets.pose_a)
            self.return_error = float(back[0])
        self.surely_valid = (not problems and not trace.findings and trace.solver == "closed-form"
                             and (self.errors is None or float(self.errors.min()) <= self.tolerance)
                             and (self.return_error is None or self.return_error <= self.tolerance))

    def finish(self) -> VerifyReport:
        """The report: the problems in the order :func:`verify` gives them, and the figures."""
        problems, tolerance, dof = list(self.problems), self.tolerance, self.dof
        if dof != 1:
            problems.append(f"the mechanism has {dof} degrees of freedom, not 1")
            return VerifyReport(False, tuple(problems), dof, None, None, tolerance, None)
        kinematics, targets, trace = self.kinematics, self.targets, self.trace
        findings = trace.findings
        for finding in findings:
            problems.append(f"the mechanism {finding.describe()}")
        pose_b_motor = pose_b_error = None
        if self.errors is not None:
            _, pose_b_error, motor, pose = _refine_pose_b(kinematics, trace, targets, self.errors)
            pose_b_motor = math.degrees(motor)
            if pose_b_error > tolerance:
                off = _parts_off(kinematics, targets, pose, tolerance)
                problems.append(f"pose B is not reached: at best (motor angle {pose_b_motor:.1f} degrees) "
                                f"{off or f'the components stay {pose_b_error:.2f} mm from it'} "
                                f"(tolerance {tolerance:.2f} mm)")
        return_error = self.return_error
        if return_error is not None and return_error > tolerance:
            problems.append(f"the character is not back in pose A after a full turn ({return_error:.2f} mm off)")
        sigma = where = None
        if len(trace.motor_rad):
            sigma, where = _singular_values(kinematics, trace)
            # With the closed form every dyad's transmission is checked, at the steps and between them, so a
            # singular configuration is a finding already; a small singular value alone is then the conditioning
            # of a long chain (it shrinks geometrically with the number of links: 1e-4 at 30, 1e-7 at 300
            # components), not a mechanism that can move two ways. Only Newton's method needs the singular value
            # to tell.
            if (sigma < SINGULAR_VALUE and trace.solver != "closed-form"
                    and not any(f.kind == "singular" for f in findings)):
                problems.append(f"the constraint Jacobian is singular at motor angle {where:.1f} degrees")
        return VerifyReport(not problems, tuple(problems), dof, pose_b_motor, pose_b_error, tolerance, return_error,
                            findings, sigma, where, trace.margins, trace.solver)

"""Choose the solver, count degrees of freedom, and simulate a revolution."""

from __future__ import annotations

import math
import threading
from collections import OrderedDict

import numpy as np

from chacra.errors import DegreesOfFreedomError, KinematicsError, LockError, OpenJointsError
from chacra.kinematics.closed_form import ClosedFormSolver
from chacra.kinematics.compiled import CompiledMechanism, compile_mechanism
from chacra.kinematics.constraints import ConstraintSystem
from chacra.kinematics.newton import trace_newton
from chacra.kinematics.plan import Plan, make_plan
from chacra.kinematics.trace import Trace
from chacra.kinematics.workspace import take
from chacra.limits import check_steps
from chacra.model import Mechanism, Motion
from chacra.tolerances import JOINT_GAP, RANK_RELATIVE

__all__ = [
    "Kinematics",
    "degrees_of_freedom",
    "joint_gaps",
    "open_joints_in_pose_a",
    "lock_error",
    "prepared",
    "motor_angles",
    "simulate",
    "trace",
]


class Kinematics:
    """A mechanism prepared for solving: compiled arrays, closed-form plan, constraint system."""

    def __init__(self, mechanism: Mechanism) -> None:
        self.mechanism = mechanism
        self.compiled: CompiledMechanism = compile_mechanism(mechanism)
        self.plan: Plan = make_plan(self.compiled)
        self._system: ConstraintSystem | None = None
        self._closed_form: ClosedFormSolver | None = None

    @property
    def system(self) -> ConstraintSystem:
        """The constraint system, motor included (built when first asked for: the closed form does without)."""
        if self._system is None:
            self._system = ConstraintSystem(self.compiled)
        return self._system

    @property
    def closed_form(self) -> ClosedFormSolver:
        """The vectorized closed-form solver (the plan must be complete)."""
        if self._closed_form is None:
            self._closed_form = ClosedFormSolver(self.compiled, self.plan)
        return self._closed_form

    def trace(self, motor_rad: np.ndarray, solver: str = "auto") -> Trace:
        """Poses along the motor angles (S,) in radians from pose A.

        ``solver`` is ``"auto"`` (closed form when the plan covers the
        mechanism, else Newton), ``"closed-form"`` or ``"newton"``.
        """
        motor_rad = np.asarray(motor_rad, dtype=float)
        if solver == "closed-form" or (solver == "auto" and self.plan.complete):
            return self.closed_form.trace(motor_rad)
        start = self.system.state_from_poses(self.compiled.angle_a, self.compiled.position_a)
        return trace_newton(self.system, start, motor_rad)

    def degrees_of_freedom(self) -> int:
        """Degrees of freedom with the ground fixed and the motor free (1 for a valid mechanism)."""
        if self.plan.complete:
            return 1
        system = ConstraintSystem(self.compiled, include_motor=False)
        if system.n_variables == 0:
            return 0
        start = system.state_from_poses(self.compiled.angle_a, self.compiled.position_a)
        jacobian = system.jacobian(start).toarray()
        if jacobian.shape[0] == 0:
            return system.n_variables
        values = np.linalg.svd(jacobian, compute_uv=False)
        rank = int(np.sum(values > RANK_RELATIVE * max(values[0], 1.0)))
        return system.n_variables - rank

    def free_bodies(self) -> tuple[str, ...]:
        """Bodies that move with the motor held still (where the extra freedom is)."""
        start = self.system.state_from_poses(self.compiled.angle_a, self.compiled.position_a)
        jacobian = self.system.jacobian(start).toarray()
        _, values, right = np.linalg.svd(jacobian)
        rank = int(np.sum(values > RANK_RELATIVE * max(values[0] if len(values) else 1.0, 1.0)))
        null = right[rank:]
        if not len(null):
            return ()
        motion = np.abs(null).reshape(len(null), -1, 3).max(axis=(0, 2))
        ids = [self.compiled.body_ids[b] for b in self.system.free_bodies]
        return tuple(i for i, m in zip(ids, motion) if m > 1e-6)

    def require_one_degree_of_freedom(self) -> None:
        dof = self.degrees_of_freedom()
        if dof != 1:
            raise DegreesOfFreedomError(dof, self.free_bodies() if dof > 1 else ())


#: mechanisms whose Kinematics is kept (the last few): the design verifies a mechanism and then measures its
#: robustness, and both compile and plan it
_PREPARED = 4
_prepared: OrderedDict = OrderedDict()
_preparing = threading.Lock()


def prepared(mechanism: Mechanism) -> Kinematics:
    """The :class:`Kinematics` of ``mechanism``, made once for the same mechanism object (the last few kept).

    A mechanism is not changed once made (its bodies and joints are frozen), so its compiled arrays, plan and
    solvers can serve every caller; each trace is the caller's own.
    """
    with _preparing:
        found = _prepared.get(id(mechanism))
        if found is not None and found[0] is mechanism:
            _prepared.move_to_end(id(mechanism))
            return found[1]
    kinematics = Kinematics(mechanism)
    with _preparing:
        _prepared[id(mechanism)] = (mechanism, kinematics)  # the mechanism held: its id is not reused meanwhile
        while len(_prepared) > _PREPARED:
            _prepared.popitem(last=False)
    return kinematics


def motor_angles(steps: int, full_turn: bool = False) -> np.ndarray:
    """Motor angles in degrees: ``steps`` equal steps of one revolution from 0 (and 360 too when ``full_turn``).

    Raises
    ------
    FormatError
        When ``steps`` is not a whole number from 1 to ``chacra.limits.MAX_STEPS`` (memory and time are
        proportional to the steps: 10**12 of them would need terabytes).
    """
    steps = check_steps(steps, "steps")
    count = steps + 1 if full_turn else steps
    return np.arange(count) * (360.0 / steps)


def joint_gaps(mechanism: Mechanism, pose: str = "a") -> dict[str, float]:
    """How far apart each joint's two points are in a stored pose (mm)."""
    gaps = {}
    bodies = {}  # the first body of each id, as Mechanism.body finds it (one look-up per joint, not a search)
    for body in mechanism.bodies:
        bodies.setdefault(body.id, body)
    for joint in mechanism.joints:
        body_a, body_b = bodies[joint.body_a], bodies[joint.body_b]
        transform_a = body_a.pose_a if pose == "a" else body_a.pose_b
        transform_b = body_b.pose_a if pose == "a" else body_b.pose_b
        if transform_a is None or transform_b is None:
            continue
        gap = transform_a.apply(joint.point_a) - transform_b.apply(joint.point_b)
        gaps[joint.id] = float(math.hypot(gap[0], gap[1]))
    return gaps


def trace(mechanism: Mechanism, motor_deg, solver: str = "auto") -> Trace:
    """Trace ``mechanism`` through the motor angles in degrees (S,)."""
    return Kinematics(mechanism).trace(np.radians(np.asarray(motor_deg, dtype=float)), solver)


def degrees_of_freedom(mechanism: Mechanism) -> int:
    return Kinematics(mechanism).degrees_of_freedom()


def motion_from_trace(kinematics: Kinematics, trace_result: Trace) -> Motion:
    """The :class:`~chacra.model.Motion` of a trace: ``[rotation_deg, tx, ty]`` rows of every body.

    The rows of all bodies are filled into one (B, S, 3) array, and each body's
    (S, 3) pose array is a view on it: a few array operations whatever the
    number of bodies.
    """
    compiled = kinematics.compiled
    body_angles = trace_result.body_angles
    bodies, steps = body_angles.shape
    rows = take((bodies, steps, 3))
    np.degrees(body_angles, out=rows[:, :, 0])
    # (tx, ty) copied as one complex number per row: a strided copy of pairs is three times slower
    target = np.ndarray((bodies, steps), dtype=complex, buffer=rows, offset=rows.itemsize,
                        strides=(rows.strides[0], rows.strides[1]))
    source = trace_result.positions.transpose(1, 0, 2)
    if source.strides[2] == source.itemsize:
        np.copyto(target, source.view(complex)[:, :, 0])
    else:
        rows[:, :, 1:] = source
    poses = dict(zip(compiled.body_ids, rows))
    return Motion(compiled.name, np.degrees(trace_result.motor_rad), poses, trace_result.findings)


def open_joints_in_pose_a(mechanism: Mechanism) -> dict[str, float]:
    """The joints whose two points are further apart than :data:`chacra.tolerances.JOINT_GAP` in pose A (mm)."""
    return {joint: gap for joint, gap in joint_gaps(mechanism, "a").items() if gap > JOINT_GAP}


def lock_error(mechanism: Mechanism, lock) -> KinematicsError:
    """Why a trace stopped at ``lock`` (a :class:`~chacra.model.Finding`): its joints open in pose A, or the lock."""
    open_joints = open_joints_in_pose_a(mechanism)
    if open_joints:  # the cause, not its symptom: it was never assembled
        return OpenJointsError(open_joints)
    return LockError(lock.motor_deg, lock.bodies)


def simulate(mechanism: Mechanism, steps: int = 360, solver: str = "auto") -> Motion:
    """One full motor revolution from pose A in ``steps`` equal steps.

    Returns
    -------
    Motion
        Poses of every body; singular configurations and branch jumps met
        are listed in ``findings``.

    Raises
    ------
    DegreesOfFreedomError
        When the motor does not determine the mechanism.
    LockError
        When the mechanism cannot complete the revolution.
    OpenJointsError
        When it cannot because its joints do not meet in pose A.
    """
    if steps < 1:
        raise ValueError("steps must be at least 1")
    kinematics = Kinematics(mechanism)
    kinematics.require_one_degree_of_freedom()
    result = kinematics.trace(np.radians(motor_angles(steps)), solver)
    if result.locked is not None:
        raise lock_error(mechanism, result.locked)
    motion = motion_from_trace(kinematics, result)  # copies the poses out of the trace's arrays
    result.release()  # which the next simulation may reuse
    return motion

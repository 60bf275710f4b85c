"""General sparse Newton solver with continuation: the fallback and the reference.

Any mechanism that the closed-form plan cannot order (an Assur group larger
than a dyad, redundant constraints) is traced here, one motor step after the
other, each step predicted from the two before and corrected by Newton's
method on the sparse Jacobian.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse.linalg as sparse_linalg

from chacra.kinematics.constraints import ConstraintSystem
from chacra.kinematics.trace import Trace
from chacra.model import Finding
from chacra.tolerances import (
    BRANCH_JUMP_FACTOR,
    LOCK_ANGLE_DEG,
    NEWTON_MAX_HALVINGS,
    NEWTON_MAX_ITERATIONS,
    NEWTON_RESIDUAL,
    SINGULAR_VALUE,
)

__all__ = ["solve_configuration", "trace_newton", "smallest_singular_value"]


def _linear_step(jacobian, residual: np.ndarray) -> np.ndarray:
    rows, columns = jacobian.shape
    if rows == columns:
        try:
            return sparse_linalg.splu(jacobian).solve(residual)
        except RuntimeError:  # exactly singular: least squares below
            pass
    dense = jacobian.toarray()
    return np.linalg.lstsq(dense, residual, rcond=None)[0]


def solve_configuration(system: ConstraintSystem, guess: np.ndarray, motor_rad: float,
                        max_iterations: int = NEWTON_MAX_ITERATIONS) -> tuple[np.ndarray, bool]:
    """Newton's method from ``guess``; returns the state (n,) and whether it converged."""
    state = guess.copy()
    for _ in range(max_iterations):
        residual = system.residual(state, motor_rad)
        if np.max(np.abs(residual), initial=0.0) < NEWTON_RESIDUAL:
            return state, True
        step = _linear_step(system.jacobian(state), residual)
        if not np.all(np.isfinite(step)):
            return state, False
        state = state - step
    residual = system.residual(state, motor_rad)
    return state, bool(np.max(np.abs(residual), initial=0.0) < NEWTON_RESIDUAL)


def smallest_singular_value(jacobian) -> float:
    """Smallest singular value of a sparse Jacobian (dense SVD up to 1500 columns, else inverse iteration)."""
    rows, columns = jacobian.shape
    if columns <= 1500:
        values = np.linalg.svd(jacobian.toarray(), compute_uv=False)
        return float(values[-1]) if rows >= columns else 0.0
    try:
        factor = sparse_linalg.splu(jacobian.tocsc())
    except RuntimeError:
        return 0.0
    vector = np.random.default_rng(0).standard_normal(columns)
    estimate = 0.0
    for _ in range(8):  # power iteration on (J^T J)^-1
        vector = factor.solve(factor.solve(vector, trans="T"))
        norm = np.linalg.norm(vector)
        if norm == 0 or not np.isfinite(norm):
            return 0.0
        estimate, vector = norm, vector / norm
    return float(1.0 / math.sqrt(estimate))


class _Tracer:
    """Continuation along the motor angle with step halving."""

    def __init__(self, system: ConstraintSystem) -> None:
        self.system = system
        self.findings: list[Finding] = []

    def advance(self, state, previous, motor_from, motor_to, depth=0):
        """Solve at ``motor_to`` starting from the solution at ``motor_from``; None when it locks."""
        velocity = None if previous is None else state - previous[0]
        span = motor_to - motor_from
        if velocity is not None and previous[1] != 0:
            guess = state + velocity * (span / previous[1])
        else:
            guess = state
        solution, converged = solve_configuration(self.system, guess, motor_to)
        if converged:
            jump = np.max(np.abs(solution - guess))
            expected = 0.0 if velocity is None else np.max(np.abs(velocity)) * abs(span / (previous[1] or 1))
            suspicious = velocity is not None and jump > BRANCH_JUMP_FACTOR * max(expected, 1e-6)
            if not suspicious:
                return solution
        if depth >= NEWTON_MAX_HALVINGS:
            if converged:
                self.findings.append(Finding("branch", math.degrees(motor_to)))
                return solution
            return None
        middle = 0.5 * (motor_from + motor_to)
        half = self.advance(state, previous, motor_from, middle, depth + 1)
        if half is None:
            return None
        return self.advance(half, (state, middle - motor_from), middle, motor_to, depth + 1)


def _lock_angle(tracer: _Tracer, state: np.ndarray, motor_from: float, motor_to: float) -> float:
    """Bisect for the largest motor angle that still has a solution next to ``state``."""
    low, high = motor_from, motor_to
    while math.degrees(abs(high - low)) > LOCK_ANGLE_DEG:
        middle = 0.5 * (low + high)
        solution, converged = solve_configuration(tracer.system, state, middle)
        if converged and np.max(np.abs(solution - state)) < 1.0 + 100 * abs(middle - low):
            state, low = solution, middle
        else:
            high = middle
    return low


def trace_newton(system: ConstraintSystem, start: np.ndarray, motor_rad: np.ndarray) -> Trace:
    """Trace the mechanism through ``motor_rad`` (S,) starting from ``start`` at ``motor_rad[0]``.

    Returns
    -------
    Trace
        Poses of every step solved; a lock ends the trace and is a finding.
    """
    tracer = _Tracer(system)
    state, converged = solve_configuration(system, start, float(motor_rad[0]))
    states = []
    previous = None
    if converged:
        states.append(state)
        last_sign = _jacobian_sign(system, state)
        for k in range(1, len(motor_rad)):
            solution = tracer.advance(state, previous, float(motor_rad[k - 1]), float(motor_rad[k]))
            if solution is None:
                angle = _lock_angle(tracer, state, float(motor_rad[k - 1]), float(motor_rad[k]))
                tracer.findings.append(Finding("lock", math.degrees(angle)))
                break
            sign = _jacobian_sign(system, solution)
            if sign * last_sign < 0:
                tracer.findings.append(Finding("singular", math.degrees(motor_rad[k]), value=0.0))
            last_sign = sign or last_sign
            previous = (state, float(motor_rad[k] - motor_rad[k - 1]))
            state = solution
            states.append(state)
    else:
        tracer.findings.append(Finding("lock", math.degrees(motor_rad[0])))
    poses = [system.poses_from_state(s) for s in states]
    body_count = system.compiled.body_count
    angles = np.array([p[0] for p in poses]).reshape(-1, body_count)
    positions = np.array([p[1] for p in poses]).reshape(-1, body_count, 2)
    return Trace(np.asarray(motor_rad[: len(states)], dtype=float), tuple(tracer.findings), "newton",
                 angles=angles, positions=positions)


def _jacobian_sign(system: ConstraintSystem, state: np.ndarray) -> float:
    """Sign of det(J) for small square systems (0 when not square or too large)."""
    if system.n_equations != system.n_variables or system.n_variables > 600:
        return 0.0
    sign, _ = np.linalg.slogdet(system.jacobian(state).toarray())
    return float(sign)


def is_singular(system: ConstraintSystem, state: np.ndarray) -> bool:
    return smallest_singular_value(system.jacobian(state)) < SINGULAR_VALUE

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
    NEWTON_MAX_ANGLE_CORRECTION,
    NEWTON_MAX_CORRECTION,
    NEWTON_MAX_HALVINGS,
    NEWTON_MAX_ITERATIONS,
    NEWTON_RESIDUAL,
    SINGULAR_VALUE,
)

__all__ = ["solve_configuration", "trace_newton", "smallest_singular_value", "smallest_singular_values",
           "least_singular_value"]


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


#: Columns up to which the smallest singular value comes from a dense SVD; beyond, from sparse inverse
#: iteration, which agrees to 1e-11 on chacra's Jacobians in about 1 ms (a dense SVD of a 1200-column
#: Jacobian takes half a second).
_DENSE_SVD_COLUMNS = 120
_POWER_ITERATIONS = 200  # at most; a smallest singular value apart from the next settles in a few
_POWER_SETTLED = 1e-12  # relative change of the estimate at which the iteration stops


def smallest_singular_value(jacobian) -> float:
    """Smallest singular value of a sparse Jacobian (m, n).

    A dense SVD up to 120 columns, else inverse iteration: power iteration on
    ``(J^T J)^-1`` with a sparse LU of ``J`` (square) or of ``J^T J`` (more
    rows than columns). A matrix with fewer rows than columns has 0.
    """
    rows, columns = jacobian.shape
    if columns <= _DENSE_SVD_COLUMNS:
        values = np.linalg.svd(jacobian.toarray(), compute_uv=False)
        return float(values[-1]) if rows >= columns and len(values) else 0.0
    if rows < columns:
        return 0.0
    square = rows == columns
    try:
        factor = sparse_linalg.splu((jacobian if square else (jacobian.T @ jacobian)).tocsc())
    except (RuntimeError, ValueError):  # exactly singular
        return 0.0
    vector = np.random.default_rng(0).standard_normal(columns)
    estimate = 0.0
    for _ in range(_POWER_ITERATIONS):  # power iteration on (J^T J)^-1, until its largest eigenvalue settles
        vector = factor.solve(factor.solve(vector, trans="T")) if square else factor.solve(vector)
        norm = np.linalg.norm(vector)
        if norm == 0 or not np.isfinite(norm):
            return 0.0
        settled = abs(norm - estimate) <= _POWER_SETTLED * norm
        estimate, vector = norm, vector / norm
        if settled:
            break
    return float(1.0 / math.sqrt(estimate))


def smallest_singular_values(system: ConstraintSystem, states: np.ndarray) -> np.ndarray:
    """:func:`smallest_singular_value` of the system's Jacobian at every state (S, n), shape (S,).

    The same values as one call per state: up to 120 columns one batched dense
    SVD of the stacked Jacobians (LAPACK runs on each matrix as before, the
    matrices are entry for entry those of :meth:`ConstraintSystem.jacobian`),
    beyond that inverse iteration on each, with the sparse matrices built in one pass.
    """
    states = np.asarray(states, dtype=float).reshape(-1, system.n_variables)
    rows, columns = system.n_equations, system.n_variables
    if not len(states):
        return np.zeros(0)
    if columns <= _DENSE_SVD_COLUMNS:
        if rows < columns or columns == 0:
            return np.zeros(len(states))
        return np.linalg.svd(system.dense_jacobians(states), compute_uv=False)[:, -1].astype(float)
    return np.array([smallest_singular_value(matrix) for matrix in system.sparse_jacobians(states)])


#: Ritz vectors of the subspace iteration that brackets each state's smallest singular value
_RITZ_VECTORS = 8
_RITZ_ITERATIONS = 2
#: relative margin on both ends of the brackets (far above the rounding of a well-conditioned inverse)
_BRACKET_MARGIN = 1e-6
#: a condition number (||J||_F ||J^-1||_F) beyond which the inverse is not trusted: every state gets its SVD
_BRACKET_CONDITION = 1e8
#: columns from which bracketing pays: the batched inverse and the iteration cost about half the SVDs they
#: save at 105 columns (the Ballerina: 21 -> 14 ms for 38 states), as much as they save at 69 (the Dragon neck)
_BRACKETED_COLUMNS = 80


def least_singular_value(system: ConstraintSystem, states: np.ndarray) -> tuple[float, int]:
    """The smallest of :func:`smallest_singular_values` over the states (S, n) and the first state that has it.

    The same value and state as ``values.min()`` and ``values.argmin()``, with fewer SVDs for small square
    systems: each state's smallest singular value is first bracketed, ``L <= sigma <= U``, from the inverse
    Jacobian ``X`` (``sigma = 1 / sqrt(lambda_max(X^T X))``): a few steps of subspace iteration on ``X^T X``
    give Ritz values ``theta_1 >= theta_2 >= ...``, each at most the eigenvalue of its rank (Cauchy's
    interlacing), so ``lambda_max <= trace(X^T X) - theta_2 - ... - theta_k`` (``L``), while the top Ritz
    vector ``x`` gives ``U = |J x| / |x|``. Only the states with ``L`` at most the smallest ``U`` can have the
    smallest value: they alone get the exact SVD (the very LAPACK call of one state). Ill-conditioned or
    singular Jacobians, fewer than 80 columns (where the SVDs cost no more than the brackets), fewer than 3
    states and any other shape get the SVD (or the inverse iteration) of every state.

    Returns
    -------
    value : float
    index : int
        Into ``states``; (inf, -1) without states.
    """
    states = np.asarray(states, dtype=float).reshape(-1, system.n_variables)
    if not len(states):
        return math.inf, -1
    rows, columns = system.n_equations, system.n_variables
    if rows != columns or not _BRACKETED_COLUMNS <= columns <= _DENSE_SVD_COLUMNS or len(states) < 3:
        values = smallest_singular_values(system, states)
        best = int(np.argmin(values))
        return float(values[best]), best
    matrices = system.dense_jacobians(states)
    candidates = _bracketed_candidates(matrices)
    values = np.linalg.svd(matrices[candidates], compute_uv=False)[:, -1]
    best = int(np.argmin(values))  # candidates in order: the first of equal values
    return float(values[best]), int(candidates[best])


def _bracketed_candidates(matrices: np.ndarray) -> np.ndarray:
    """The states (indices, in order) of square matrices (S, n, n) that may have the smallest singular value."""
    everyone = np.arange(matrices.shape[0])
    try:
        inverse = np.linalg.inv(matrices)
    except np.linalg.LinAlgError:  # exactly singular somewhere
        return everyone
    squares = np.einsum("sij,sij->s", inverse, inverse)  # trace(X^T X) = |X|_F^2
    size = np.sqrt(np.einsum("sij,sij->s", matrices, matrices))
    if not np.all(np.isfinite(squares)) or np.any(size * np.sqrt(squares) > _BRACKET_CONDITION):
        return everyone
    count, n = matrices.shape[0], matrices.shape[1]
    k = min(_RITZ_VECTORS, n)
    basis = np.broadcast_to(np.random.default_rng(0).standard_normal((n, k)), (count, n, k))
    for _ in range(_RITZ_ITERATIONS):
        basis, _ = np.linalg.qr(np.swapaxes(inverse, 1, 2) @ (inverse @ basis))
    images = inverse @ basis  # X V
    ritz, vectors = np.linalg.eigh(np.swapaxes(images, 1, 2) @ images)  # ascending
    largest = squares - ritz[:, :-1].sum(axis=1)  # >= lambda_max(X^T X)
    lower = 1.0 / np.sqrt(np.maximum(largest, 1e-300))
    direction = images @ vectors[:, :, -1:]  # ~ X v_1
    upper = (np.linalg.norm(matrices @ direction, axis=(1, 2)) / np.linalg.norm(direction, axis=(1, 2)))
    if not np.all(np.isfinite(lower)) or not np.all(np.isfinite(upper)):
        return everyone
    return np.flatnonzero(lower * (1.0 - _BRACKET_MARGIN) <= upper.min() * (1.0 + _BRACKET_MARGIN))


class _Tracer:
    """Continuation along the motor angle with step halving.

    A step is halved when its prediction was poor, for a poor prediction is
    how Newton's method lands on another assembly branch: when the correction
    moves a joint by more than NEWTON_MAX_CORRECTION of the mechanism's size
    or turns a body by more than NEWTON_MAX_ANGLE_CORRECTION, when it is far
    larger than the motion predicted, or when the sign of det(J) changes (the
    configuration would have crossed a singular one). At the smallest step a
    sign change that persists is a true singular configuration (the caller
    reports it) and a correction still too large is a branch jump.
    """

    def __init__(self, system: ConstraintSystem) -> None:
        self.system = system
        self.findings: list[Finding] = []
        self.size = system.size()

    def correction_too_large(self, guess: np.ndarray, solution: np.ndarray) -> bool:
        """Whether Newton's method moved a joint or turned a body too far from the predicted state (n,)."""
        moved = np.max(np.abs(self.system.joint_points(solution) - self.system.joint_points(guess)), initial=0.0)
        turned = np.max(np.abs(solution[0::3] - guess[0::3]), initial=0.0)
        return bool(moved > NEWTON_MAX_CORRECTION * self.size or turned > NEWTON_MAX_ANGLE_CORRECTION)

    def advance(self, state, sign, previous, motor_from, motor_to, depth=0):
        """Solve at ``motor_to`` from the solution ``state`` (det(J) sign ``sign``) at ``motor_from``.

        Returns
        -------
        tuple (ndarray, float) or None
            The state at ``motor_to`` and the sign of its det(J); None when the mechanism locks.
        """
        velocity = None if previous is None else state - previous[0]
        span = motor_to - motor_from
        if velocity is not None and previous[1] != 0:
            guess = state + velocity * (span / previous[1])
        else:
            guess = state
        solution, converged = solve_configuration(self.system, guess, motor_to)
        poor = flipped = False
        new_sign = sign
        if converged:
            jump = np.max(np.abs(solution - guess), initial=0.0)
            expected = 0.0 if velocity is None else np.max(np.abs(velocity)) * abs(span / (previous[1] or 1))
            poor = self.correction_too_large(guess, solution) or (
                velocity is not None and jump > BRANCH_JUMP_FACTOR * max(expected, 1e-6))
            new_sign = _jacobian_sign(self.system, solution)
            flipped = sign * new_sign < 0
            if not poor and not flipped:
                return solution, new_sign or sign
        if depth >= NEWTON_MAX_HALVINGS:
            if not converged:
                return None
            if poor:
                self.findings.append(Finding("branch", math.degrees(motor_to)))
            return solution, new_sign or sign
        middle = 0.5 * (motor_from + motor_to)
        half = self.advance(state, sign, previous, motor_from, middle, depth + 1)
        if half is None:
            return None
        return self.advance(half[0], half[1], (state, middle - motor_from), middle, motor_to, depth + 1)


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
            advanced = tracer.advance(state, last_sign, previous, float(motor_rad[k - 1]), float(motor_rad[k]))
            if advanced is None:
                angle = _lock_angle(tracer, state, float(motor_rad[k - 1]), float(motor_rad[k]))
                tracer.findings.append(Finding("lock", math.degrees(angle)))
                break
            solution, sign = advanced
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

"""The constraint system of §3.1: residuals and their analytic sparse Jacobian.

Unknowns are ``(theta, tx, ty)`` of every body but the ground (radians, mm).
Equations, in order: two per pin (the two world points coincide), one per gear
pair (relative rotations in ratio, measured from pose A) and, when included,
one for the motor (the motor joint's relative rotation equals the motor angle).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sparse

from chacra.kinematics.compiled import CompiledMechanism

__all__ = ["ConstraintSystem"]


class ConstraintSystem:
    """Residuals ``F(x, motor)`` and Jacobian ``dF/dx`` of a compiled mechanism.

    Parameters
    ----------
    compiled : CompiledMechanism
    include_motor : bool
        Whether the motor equation is part of the system (it is left out to
        count the degrees of freedom).
    """

    def __init__(self, compiled: CompiledMechanism, include_motor: bool = True) -> None:
        self.compiled = compiled
        self.include_motor = include_motor
        bodies = compiled.body_count
        column = np.full(bodies, -1, dtype=int)
        free = np.array([i for i in range(bodies) if i != compiled.ground], dtype=int)
        column[free] = 3 * np.arange(len(free))
        self.free_bodies = free
        self.column = column
        self.n_variables = 3 * len(free)
        self.pin_count = compiled.joint_count
        self.gear_count = len(compiled.gear_ratio)
        self.n_equations = 2 * self.pin_count + self.gear_count + (1 if include_motor else 0)
        self._angle_rows, self._angle_columns, self._angle_values = self._angle_entries()
        self._pin_rows, self._pin_translation_columns, self._pin_translation_values = self._pin_entries()

    # -- state <-> poses -------------------------------------------------
    def state_from_poses(self, angles: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """Stack body angles (B,) and positions (B, 2) into the state vector (n,)."""
        free = self.free_bodies
        return np.column_stack([angles[free], positions[free]]).reshape(-1)

    def poses_from_state(self, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Body angles (B,) and positions (B, 2), with the ground at its pose A."""
        compiled = self.compiled
        angles = compiled.angle_a.copy()
        positions = compiled.position_a.copy()
        block = state.reshape(-1, 3)
        angles[self.free_bodies] = block[:, 0]
        positions[self.free_bodies] = block[:, 1:]
        return angles, positions

    def joint_points(self, state: np.ndarray) -> np.ndarray:
        """World positions (J, 2) of every joint's point on its ``body_a`` side, mm."""
        compiled = self.compiled
        angles, positions = self.poses_from_state(state)
        return _world(angles, positions, compiled.joint_body_a, compiled.joint_point_a)

    def size(self) -> float:
        """Extent of the joints in pose A (mm, at least 1): the length scale of the mechanism."""
        compiled = self.compiled
        points = _world(compiled.angle_a, compiled.position_a, compiled.joint_body_a, compiled.joint_point_a)
        if not len(points):
            return 1.0
        return max(float(np.max(points.max(axis=0) - points.min(axis=0))), 1.0)

    # -- residual --------------------------------------------------------
    def residual(self, state: np.ndarray, motor_rad: float = 0.0) -> np.ndarray:
        """Constraint residuals, shape (m,)."""
        compiled = self.compiled
        angles, positions = self.poses_from_state(state)
        world_a = _world(angles, positions, compiled.joint_body_a, compiled.joint_point_a)
        world_b = _world(angles, positions, compiled.joint_body_b, compiled.joint_point_b)
        parts = [(world_a - world_b).reshape(-1)]
        if self.gear_count:
            parts.append(self._gear_residual(angles))
        if self.include_motor:
            joint = compiled.motor
            relative = angles[compiled.joint_body_b[joint]] - angles[compiled.joint_body_a[joint]]
            parts.append(np.array([relative - compiled.joint_relative_a[joint] - motor_rad]))
        return np.concatenate(parts)

    def _relative_turn(self, angles: np.ndarray, joints: np.ndarray) -> np.ndarray:
        compiled = self.compiled
        relative = angles[compiled.joint_body_b[joints]] - angles[compiled.joint_body_a[joints]]
        return relative - compiled.joint_relative_a[joints]

    def _gear_residual(self, angles: np.ndarray) -> np.ndarray:
        compiled = self.compiled
        turn_a = self._relative_turn(angles, compiled.gear_joint_a)
        turn_b = self._relative_turn(angles, compiled.gear_joint_b)
        return turn_b - compiled.gear_ratio * turn_a

    # -- Jacobian --------------------------------------------------------
    def angle_entries(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The constant entries of the Jacobian on angle columns (gears and motor): rows, columns, values."""
        return self._angle_rows, self._angle_columns, self._angle_values

    def _angle_entries(self):
        """Constant entries on angle columns from gears and motor, as COO triplets."""
        compiled = self.compiled
        rows, bodies, values = [], [], []
        base = 2 * self.pin_count
        for g in range(self.gear_count):
            ja, jb, ratio = compiled.gear_joint_a[g], compiled.gear_joint_b[g], compiled.gear_ratio[g]
            for body, value in ((compiled.joint_body_b[jb], 1.0), (compiled.joint_body_a[jb], -1.0),
                                (compiled.joint_body_b[ja], -ratio), (compiled.joint_body_a[ja], ratio)):
                rows.append(base + g)
                bodies.append(body)
                values.append(value)
        if self.include_motor:
            joint = compiled.motor
            for body, value in ((compiled.joint_body_b[joint], 1.0), (compiled.joint_body_a[joint], -1.0)):
                rows.append(base + self.gear_count)
                bodies.append(body)
                values.append(value)
        rows, bodies, values = np.array(rows, dtype=int), np.array(bodies, dtype=int), np.array(values)
        keep = self.column[bodies] >= 0 if len(bodies) else np.zeros(0, dtype=bool)
        return rows[keep], self.column[bodies[keep]], values[keep]

    def _pin_entries(self):
        """Constant translation entries of the pin rows (+1 for body a, -1 for body b)."""
        compiled = self.compiled
        rows, columns, values = [], [], []
        for side, sign in ((compiled.joint_body_a, 1.0), (compiled.joint_body_b, -1.0)):
            base = self.column[side]
            keep = base >= 0
            joints = np.nonzero(keep)[0]
            for axis in (0, 1):
                rows.append(2 * joints + axis)
                columns.append(base[keep] + 1 + axis)
                values.append(np.full(len(joints), sign))
        return np.concatenate(rows), np.concatenate(columns), np.concatenate(values)

    def jacobian(self, state: np.ndarray) -> sparse.csc_matrix:
        """Sparse Jacobian ``dF/dx``, shape (m, n)."""
        compiled = self.compiled
        angles, _ = self.poses_from_state(state)
        rows = [self._pin_rows, self._angle_rows]
        columns = [self._pin_translation_columns, self._angle_columns]
        values = [self._pin_translation_values, self._angle_values]
        for bodies, points, sign in ((compiled.joint_body_a, compiled.joint_point_a, 1.0),
                                     (compiled.joint_body_b, compiled.joint_point_b, -1.0)):
            base = self.column[bodies]
            keep = base >= 0
            rotated = _rotate(angles[bodies[keep]], points[keep])
            joints = np.nonzero(keep)[0]
            # d(R p)/d(theta) = (-(R p)_y, (R p)_x)
            rows += [2 * joints, 2 * joints + 1]
            columns += [base[keep], base[keep]]
            values += [-sign * rotated[:, 1], sign * rotated[:, 0]]
        matrix = sparse.coo_matrix(
            (np.concatenate(values), (np.concatenate(rows), np.concatenate(columns))),
            shape=(self.n_equations, self.n_variables),
        )
        return matrix.tocsc()

    # -- the Jacobian at many states at once ------------------------------
    def batched_entries(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The COO entries of :meth:`jacobian` at every state (S, n): rows, columns (nnz,), values (S, nnz)."""
        return self._batched_entries(states)

    def _batched_entries(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The entries of :meth:`jacobian` at every state (S, n): rows, columns (nnz,) and values (S, nnz).

        The same entries in the same order as :meth:`jacobian`, computed for all states in one pass.
        """
        compiled = self.compiled
        states = np.asarray(states, dtype=float).reshape(-1, self.n_variables)
        count = states.shape[0]
        angles = np.broadcast_to(compiled.angle_a, (count, compiled.body_count)).copy()
        angles[:, self.free_bodies] = states[:, 0::3]
        rows = [self._pin_rows, self._angle_rows]
        columns = [self._pin_translation_columns, self._angle_columns]
        values = [np.broadcast_to(self._pin_translation_values, (count, len(self._pin_translation_values))),
                  np.broadcast_to(self._angle_values, (count, len(self._angle_values)))]
        for bodies, points, sign in ((compiled.joint_body_a, compiled.joint_point_a, 1.0),
                                     (compiled.joint_body_b, compiled.joint_point_b, -1.0)):
            base = self.column[bodies]
            keep = base >= 0
            turned = angles[:, bodies[keep]]  # (S, k)
            c, s = np.cos(turned), np.sin(turned)
            px, py = points[keep, 0], points[keep, 1]
            joints = np.nonzero(keep)[0]
            # d(R p)/d(theta) = (-(R p)_y, (R p)_x), as in jacobian
            rows += [2 * joints, 2 * joints + 1]
            columns += [base[keep], base[keep]]
            values += [-sign * (s * px + c * py), sign * (c * px - s * py)]
        return np.concatenate(rows), np.concatenate(columns), np.concatenate(values, axis=1)

    def _batched_compressed(self, states: np.ndarray) -> tuple[sparse.csc_matrix, np.ndarray]:
        """The compressed (CSC) structure of :meth:`jacobian` and its data at every state, shape (S, nnz).

        Bit for bit the data of :meth:`jacobian`: duplicate entries (a gear row naming a body twice) are
        summed in the order they come, first plus second, as the sparse conversion sums them.
        """
        rows, columns, values = self._batched_entries(states)
        pattern, by_slot, starts = self._compressed_structure(rows, columns)
        if len(starts) == len(by_slot):
            data = values[:, by_slot]
        else:
            data = np.add.reduceat(values[:, by_slot], starts, axis=1)
        return pattern, data

    def _compressed_structure(self, rows: np.ndarray, columns: np.ndarray):
        """The CSC pattern of the entries (rows, columns), the entries ordered by their place in it, and where
        each place's entries start; computed once (the structure does not change with the state)."""
        cached = getattr(self, "_compressed", None)
        if cached is not None:
            return cached
        shape = (self.n_equations, self.n_variables)
        pattern = sparse.coo_matrix((np.ones(len(rows)), (rows, columns)), shape=shape).tocsc()
        slot_keys = pattern.indices * shape[1] + np.repeat(np.arange(shape[1]), np.diff(pattern.indptr))
        order = np.argsort(slot_keys, kind="stable")
        slot = order[np.searchsorted(slot_keys[order], rows * shape[1] + columns)]  # each entry's place
        by_slot = np.argsort(slot, kind="stable")
        starts = np.flatnonzero(np.r_[True, np.diff(slot[by_slot]) != 0])
        self._compressed = (pattern, by_slot, starts)
        return self._compressed

    def dense_jacobians(self, states: np.ndarray) -> np.ndarray:
        """The Jacobian ``dF/dx`` at every state (S, n) as dense matrices, shape (S, m, n).

        Bit for bit the matrices of ``jacobian(state).toarray()`` (which adds the entries to zeros: a
        -0.0 entry comes out +0.0, and LAPACK's results can tell them apart), built for all states at once.
        """
        pattern, data = self._batched_compressed(states)
        rows, columns = self.n_equations, self.n_variables
        flat = pattern.indices * columns + np.repeat(np.arange(columns), np.diff(pattern.indptr))
        matrices = np.zeros((data.shape[0], rows * columns))
        matrices[:, flat] = data + 0.0
        return matrices.reshape(data.shape[0], rows, columns)

    def sparse_jacobians(self, states: np.ndarray) -> list[sparse.csc_matrix]:
        """:meth:`jacobian` at every state (S, n): S sparse matrices sharing one structure, bit for bit."""
        pattern, data = self._batched_compressed(states)
        shape = (self.n_equations, self.n_variables)
        return [sparse.csc_matrix((data[k].copy(), pattern.indices.copy(), pattern.indptr.copy()), shape=shape)
                for k in range(data.shape[0])]


def _rotate(angles: np.ndarray, points: np.ndarray) -> np.ndarray:
    c, s = np.cos(angles), np.sin(angles)
    return np.column_stack([c * points[:, 0] - s * points[:, 1], s * points[:, 0] + c * points[:, 1]])


def _world(angles: np.ndarray, positions: np.ndarray, bodies: np.ndarray, points: np.ndarray) -> np.ndarray:
    return _rotate(angles[bodies], points) + positions[bodies]

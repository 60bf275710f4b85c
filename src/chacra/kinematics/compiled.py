"""A mechanism compiled into flat arrays for the solvers."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from chacra.model import Mechanism

__all__ = ["CompiledMechanism", "compile_mechanism"]


@dataclass(frozen=True, eq=False)
class CompiledMechanism:
    """Index arrays and pose-A values of a mechanism.

    Attributes
    ----------
    body_ids : tuple of str
        Body ``i`` of every array below.
    ground : int
        Index of the fixed body.
    angle_a : ndarray, shape (B,)
        Body rotations in pose A, radians.
    position_a : ndarray, shape (B, 2)
        Body translations in pose A, mm.
    joint_ids : tuple of str
    joint_body_a, joint_body_b : ndarray of int, shape (J,)
    joint_point_a, joint_point_b : ndarray, shape (J, 2)
        Joint points in the frames of their bodies.
    joint_relative_a : ndarray, shape (J,)
        Rotation of ``body_b`` relative to ``body_a`` in pose A, radians.
    gear_joint_a, gear_joint_b : ndarray of int, shape (G,)
    gear_ratio : ndarray, shape (G,)
    motor : int
        Index of the motor joint.
    """

    name: str
    body_ids: tuple[str, ...]
    ground: int
    angle_a: np.ndarray
    position_a: np.ndarray
    joint_ids: tuple[str, ...]
    joint_body_a: np.ndarray
    joint_body_b: np.ndarray
    joint_point_a: np.ndarray
    joint_point_b: np.ndarray
    joint_relative_a: np.ndarray
    gear_joint_a: np.ndarray
    gear_joint_b: np.ndarray
    gear_ratio: np.ndarray
    motor: int

    @property
    def body_count(self) -> int:
        return len(self.body_ids)

    @property
    def joint_count(self) -> int:
        return len(self.joint_ids)

    def joint_world(self, joint: int, side: str, angles: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """World position of a joint point on one side, for poses of shape (B,) and (B, 2)."""
        body = self.joint_body_a[joint] if side == "a" else self.joint_body_b[joint]
        point = self.joint_point_a[joint] if side == "a" else self.joint_point_b[joint]
        c, s = math.cos(angles[body]), math.sin(angles[body])
        return np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]]) + positions[body]


def compile_mechanism(mechanism: Mechanism) -> CompiledMechanism:
    """Flatten a :class:`~chacra.model.Mechanism` into index arrays."""
    body_ids = tuple(body.id for body in mechanism.bodies)
    index = {body_id: i for i, body_id in enumerate(body_ids)}
    angle_a = np.radians([body.pose_a.rotation_deg for body in mechanism.bodies])
    position_a = np.array([body.pose_a.translation for body in mechanism.bodies], dtype=float).reshape(-1, 2)
    joints = mechanism.joints
    joint_index = {joint.id: j for j, joint in enumerate(joints)}
    body_a = np.array([index[j.body_a] for j in joints], dtype=int)
    body_b = np.array([index[j.body_b] for j in joints], dtype=int)
    return CompiledMechanism(
        name=mechanism.character,
        body_ids=body_ids,
        ground=index[mechanism.ground],
        angle_a=angle_a,
        position_a=position_a,
        joint_ids=tuple(j.id for j in joints),
        joint_body_a=body_a,
        joint_body_b=body_b,
        joint_point_a=np.array([j.point_a for j in joints], dtype=float).reshape(-1, 2),
        joint_point_b=np.array([j.point_b for j in joints], dtype=float).reshape(-1, 2),
        joint_relative_a=angle_a[body_b] - angle_a[body_a],
        gear_joint_a=np.array([joint_index[g.joint_a] for g in mechanism.gears], dtype=int),
        gear_joint_b=np.array([joint_index[g.joint_b] for g in mechanism.gears], dtype=int),
        gear_ratio=np.array([g.ratio for g in mechanism.gears], dtype=float),
        motor=joint_index[mechanism.motor],
    )

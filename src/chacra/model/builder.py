"""Build a mechanism from world positions in pose A (and pose B)."""

from __future__ import annotations

import math

import numpy as np

from chacra.geometry import Transform
from chacra.model.mechanism import Body, GearPair, Joint, Mechanism

__all__ = ["MechanismBuilder", "frame_from_points"]


def frame_from_points(start, end) -> Transform:
    """The frame with its origin at ``start`` and its x axis toward ``end`` (both shape (2,))."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    direction = end - start
    return Transform(math.degrees(math.atan2(direction[1], direction[0])), (float(start[0]), float(start[1])))


class MechanismBuilder:
    """Collects bodies, pins, gear pairs and the motor, placing pins by their world position in pose A.

    Examples
    --------
    >>> builder = MechanismBuilder("four-bar", ground="frame")
    >>> builder.add_body("frame", "component", Transform(), outline=[[0, 0], [10, 0], [0, 10]])
    >>> builder.add_bar("crank", "crank", [0, 0], [5, 0])
    >>> motor = builder.pin("frame", "crank", [0, 0])
    """

    def __init__(self, character: str, ground: str) -> None:
        self.character = character
        self.ground = ground
        self.bodies: dict[str, Body] = {}
        self.joints: list[Joint] = []
        self.gears: list[GearPair] = []
        self.motor_joint: str | None = None

    def add_body(self, body_id: str, role: str, pose_a: Transform, pose_b: Transform | None = None,
                 outline=None, **extra) -> str:
        if body_id in self.bodies:
            raise ValueError(f"body {body_id!r} is already in the mechanism")
        outline = None if outline is None else np.asarray(outline, dtype=float)
        self.bodies[body_id] = Body(body_id, role, pose_a, pose_b, outline, **extra)
        return body_id

    def add_bar(self, body_id: str, role: str, start_a, end_a, start_b=None, end_b=None,
                outline_world=None) -> str:
        """A body framed on two points: origin at ``start``, x axis toward ``end``, in poses A (and B).

        ``outline_world``, shape (n, 2), is the part's outline where it lies in pose A.
        """
        pose_a = frame_from_points(start_a, end_a)
        pose_b = None if start_b is None else frame_from_points(start_b, end_b)
        outline = None if outline_world is None else pose_a.inverse().apply(outline_world)
        return self.add_body(body_id, role, pose_a, pose_b, outline)

    def local(self, body_id: str, world_point) -> np.ndarray:
        """A world point of pose A in the frame of a body, shape (2,)."""
        return self.bodies[body_id].pose_a.inverse().apply(np.asarray(world_point, dtype=float))

    def pin(self, body_a: str, body_b: str, world_point, joint_id: str | None = None) -> str:
        """Join two bodies with a pin at a world point of pose A; returns the joint id."""
        joint_id = joint_id or f"j{len(self.joints) + 1}"
        self.joints.append(Joint(joint_id, body_a, self.local(body_a, world_point),
                                 body_b, self.local(body_b, world_point)))
        return joint_id

    def gear(self, joint_a: str, joint_b: str, ratio: float) -> None:
        self.gears.append(GearPair(joint_a, joint_b, float(ratio)))

    def motor(self, joint_id: str) -> None:
        self.motor_joint = joint_id

    def build(self) -> Mechanism:
        if self.motor_joint is None:
            raise ValueError("the mechanism has no motor")
        return Mechanism(self.character, self.ground, tuple(self.bodies.values()), tuple(self.joints),
                         tuple(self.gears), self.motor_joint)

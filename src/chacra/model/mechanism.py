"""The mechanism: every rigid body, pin, gear pair and the motor."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from chacra.geometry import Transform
from chacra.hardware import Hardware

__all__ = ["Body", "Joint", "GearPair", "Mechanism"]


@dataclass(frozen=True, eq=False)
class Body:
    """A rigid part: a character component or an added bar, crank, rocker or gear.

    Attributes
    ----------
    id : str
    role : str
        ``"component"`` for the character's parts, else the building block.
    pose_a : Transform
        Body frame to world in pose A.
    pose_b : Transform or None
        Body frame to world in pose B, when known.
    outline : ndarray of shape (n, 2) or None
        The physical part's outline in the body frame.
    layer : int or None
        The plane, counted from the back, that the part sits in.
    """

    id: str
    role: str
    pose_a: Transform
    pose_b: Transform | None = None
    outline: np.ndarray | None = None
    layer: int | None = None
    name: str | None = None
    color: str | None = None


@dataclass(frozen=True, eq=False)
class Joint:
    """A revolute pin: ``point_a`` on ``body_a`` and ``point_b`` on ``body_b`` coincide."""

    id: str
    body_a: str
    point_a: np.ndarray
    body_b: str
    point_b: np.ndarray


@dataclass(frozen=True)
class GearPair:
    """Meshing gears: relative rotation at ``joint_b`` = ``ratio`` x that at ``joint_a``, from pose A."""

    joint_a: str
    joint_b: str
    ratio: float


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A mechanism file's content.

    Attributes
    ----------
    character : str
        Name of the character it was built for.
    ground : str
        The fixed body (the character's root).
    bodies : tuple of Body
    joints : tuple of Joint
    gears : tuple of GearPair
    motor : str
        Id of the joint that the motor turns.
    hardware : Hardware or None
        The pins, holes and plates it was designed and laid out for (None when the file does not say):
        export, verify and analyze take them unless told otherwise.
    out_of_phase : tuple of str
        The limbs (parts joined to the ground) designed to run half a turn out of phase: they start in their
        character's pose b. Verify checks them so unless told otherwise.
    """

    character: str
    ground: str
    bodies: tuple[Body, ...]
    joints: tuple[Joint, ...]
    gears: tuple[GearPair, ...]
    motor: str
    hardware: Hardware | None = None
    out_of_phase: tuple[str, ...] = ()

    def body(self, body_id: str) -> Body:
        for body in self.bodies:
            if body.id == body_id:
                return body
        raise KeyError(body_id)

    def joint(self, joint_id: str) -> Joint:
        for joint in self.joints:
            if joint.id == joint_id:
                return joint
        raise KeyError(joint_id)

    @property
    def components(self) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if b.role == "component")

    def to_json(self) -> bytes:
        """The mechanism file's bytes (:func:`chacra.formats.to_json`)."""
        from chacra.formats.writing import to_json  # the formats layer writes; imported on first use

        return to_json(self)

    def save(self, path: str | Path) -> None:
        """Write the mechanism file atomically (:func:`chacra.formats.save`)."""
        from chacra.formats.files import save

        save(self, path)

"""A simulated motion: the pose of every body at every motor step."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Finding", "Motion"]


@dataclass(frozen=True)
class Finding:
    """Something the simulation met along the way.

    Attributes
    ----------
    kind : str
        ``"lock"``, ``"singular"`` or ``"branch"``.
    motor_deg : float
        Motor angle from pose A where it happens.
    bodies : tuple of str
        The bodies involved.
    value : float
        For ``"singular"``, the smallest transmission sine or singular value met.
    """

    kind: str
    motor_deg: float
    bodies: tuple[str, ...] = ()
    value: float = 0.0

    def describe(self) -> str:
        who = f" ({', '.join(self.bodies)})" if self.bodies else ""
        if self.kind == "lock":
            return f"locks at motor angle {self.motor_deg:.2f} degrees{who}"
        if self.kind == "singular":
            return f"passes a singular configuration at motor angle {self.motor_deg:.2f} degrees{who}"
        return f"jumps to another assembly branch at motor angle {self.motor_deg:.2f} degrees{who}"


@dataclass(frozen=True, eq=False)
class Motion:
    """One revolution of the motor, from pose A.

    Attributes
    ----------
    mechanism : str
        Name of the character the mechanism was built for.
    motor_deg : ndarray, shape (steps,)
        Motor rotation from pose A at each step; step 0 is pose A.
    poses : dict of str to ndarray of shape (steps, 3)
        ``[rotation_deg, tx, ty]`` of every body at every step.
    findings : tuple of Finding
        Locks, singular configurations and branch jumps met.
    """

    mechanism: str
    motor_deg: np.ndarray
    poses: dict[str, np.ndarray]
    findings: tuple[Finding, ...] = field(default=())

    @property
    def steps(self) -> int:
        return len(self.motor_deg)

    def to_json(self) -> bytes:
        """The motion file's bytes (:func:`chacra.formats.to_json`)."""
        from chacra.formats.writing import to_json  # the formats layer writes; imported on first use

        return to_json(self)

    def save(self, path: str | Path) -> None:
        """Write the motion file atomically (:func:`chacra.formats.save`)."""
        from chacra.formats.files import save

        save(self, path)

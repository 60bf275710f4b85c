"""Rigid transforms of the plane, as the file formats define them.

``world = R(rotation_deg) @ p + translation``: a counter-clockwise rotation
about the frame's origin, then a translation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Transform", "rotation_matrix"]


def rotation_matrix(rotation_deg: float) -> np.ndarray:
    """Return the 2x2 counter-clockwise rotation matrix for an angle in degrees."""
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    return np.array([[c, -s], [s, c]])


@dataclass(frozen=True)
class Transform:
    """A rigid transform from a part's own frame to the world.

    Attributes
    ----------
    rotation_deg : float
        Counter-clockwise rotation in degrees.
    translation : tuple of float
        ``(tx, ty)`` in millimetres.
    """

    rotation_deg: float = 0.0
    translation: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def identity(cls) -> Transform:
        return cls()

    @classmethod
    def from_row(cls, row) -> Transform:
        """Build from a motion-file row ``[rotation_deg, tx, ty]``."""
        return cls(float(row[0]), (float(row[1]), float(row[2])))

    def as_row(self) -> tuple[float, float, float]:
        return (self.rotation_deg, self.translation[0], self.translation[1])

    def apply(self, points) -> np.ndarray:
        """Map points of shape (n, 2) (or one point of shape (2,)) to the world."""
        points = np.asarray(points, dtype=float)
        return points @ rotation_matrix(self.rotation_deg).T + np.asarray(self.translation)

    def apply_vector(self, vectors) -> np.ndarray:
        """Rotate direction vectors of shape (n, 2) or (2,) (no translation)."""
        return np.asarray(vectors, dtype=float) @ rotation_matrix(self.rotation_deg).T

    def compose(self, inner: Transform) -> Transform:
        """Return ``self ∘ inner``: first ``inner``, then ``self``."""
        translation = self.apply(np.asarray(inner.translation))
        return Transform(self.rotation_deg + inner.rotation_deg, (float(translation[0]), float(translation[1])))

    def inverse(self) -> Transform:
        back = -(np.asarray(self.translation) @ rotation_matrix(-self.rotation_deg).T)
        return Transform(-self.rotation_deg, (float(back[0]), float(back[1])))

    def relative_to(self, frame: Transform) -> Transform:
        """This transform expressed in the frame of ``frame``: ``frame⁻¹ ∘ self``."""
        return frame.inverse().compose(self)

    def is_close(self, other: Transform, tolerance: float) -> bool:
        """Whether both transforms agree within ``tolerance`` (mm, and degrees modulo 360)."""
        turn = (self.rotation_deg - other.rotation_deg + 180.0) % 360.0 - 180.0
        shift = math.dist(self.translation, other.translation)
        return abs(turn) <= tolerance and shift <= tolerance

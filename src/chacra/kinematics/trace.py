"""The result of tracing a mechanism through a sequence of motor angles."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np

from chacra.model import Finding

__all__ = ["DyadMargin", "Trace"]


@dataclass(frozen=True)
class DyadMargin:
    """How far a passively driven dyad stays from its singular (collinear) configuration.

    Attributes
    ----------
    bodies : tuple of str
        The two bodies of the dyad.
    joint : str
        The pin between them, where the transmission angle is measured.
    smallest_angle_deg : float
        Smallest transmission angle over the motion, folded into [0, 90].
    motor_deg : float
        Motor angle where it is smallest.
    """

    bodies: tuple[str, str]
    joint: str
    smallest_angle_deg: float
    motor_deg: float


class Trace:
    """Body poses along a sequence of motor angles.

    The closed-form solver hands over its complex poses and the conversions
    (to angles, to (x, y) arrays, to dyad margins) run only when asked for.

    Attributes
    ----------
    motor_rad : ndarray, shape (S,)
        The motor angles solved (fewer than asked when the mechanism locks).
    angles : ndarray, shape (S, B)
        Body rotations, radians, continuous along the motion.
    positions : ndarray, shape (S, B, 2)
        Body translations, mm.
    findings : tuple of Finding
        Lock, singular configurations, branch jumps, in motor order.
    margins : tuple of DyadMargin
        One per dyad (closed-form solver only).
    solver : str
        ``"closed-form"`` or ``"newton"``.
    """

    def __init__(self, motor_rad: np.ndarray, findings: tuple[Finding, ...], solver: str, *,
                 angles: np.ndarray | Callable[[], np.ndarray],
                 positions: np.ndarray | Callable[[], np.ndarray],
                 margins: tuple[DyadMargin, ...] | Callable[[], tuple[DyadMargin, ...]] = ()) -> None:
        self.motor_rad = motor_rad
        self.findings = findings
        self.solver = solver
        self._sources = {"angles": angles, "positions": positions, "margins": margins}

    def _get(self, name: str):
        source = self._sources[name]
        return source() if callable(source) else source

    @cached_property
    def angles(self) -> np.ndarray:
        return self._get("angles")

    @cached_property
    def positions(self) -> np.ndarray:
        return self._get("positions")

    @cached_property
    def margins(self) -> tuple[DyadMargin, ...]:
        return self._get("margins")

    @property
    def locked(self) -> Finding | None:
        for finding in self.findings:
            if finding.kind == "lock":
                return finding
        return None

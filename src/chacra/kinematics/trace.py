"""The result of tracing a mechanism through a sequence of motor angles."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from chacra.model import Finding

__all__ = ["DyadMargin", "Trace"]


def _released():
    raise RuntimeError("this trace was released: its arrays belong to the workspace pool again")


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
        Body rotations, radians, continuous along the motion (may be a
        transposed view of ``body_angles``).
    body_angles : ndarray, shape (B, S)
        The same angles, body by body.
    positions : ndarray, shape (S, B, 2)
        Body translations, mm (may be a strided view on the solver's arrays).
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
                 margins: tuple[DyadMargin, ...] | Callable[[], tuple[DyadMargin, ...]] = (),
                 body_angles: np.ndarray | Callable[[], np.ndarray] | None = None,
                 release: Callable[[], None] | None = None) -> None:
        self.motor_rad = motor_rad
        self.findings = findings
        self.solver = solver
        self._sources = {"angles": angles, "positions": positions, "margins": margins, "body_angles": body_angles}
        self._release = release

    def release(self) -> None:
        """Give the solver's arrays back to its pool (:mod:`chacra.kinematics.workspace`), for the next trace.

        For the owner of a trace that nothing else uses: the trace, and every
        array read from it (``angles``, ``positions``... may be views), must
        not be used afterwards. Copy what is to be kept first. A trace that is
        not released is simply left to the garbage collector.
        """
        release, self._release = self._release, None
        self._sources = dict.fromkeys(self._sources, _released)
        if release is not None:
            release()

    def _get(self, name: str):
        """A result, computed from its source the first time it is asked for.

        (Plain properties over this cache: ``functools.cached_property`` takes a
        lock on every first access in Python 3.11, which costs more than
        converting a four-bar's poses.)
        """
        source = self._sources[name]
        if callable(source):
            source = self._sources[name] = source()
        return source

    @property
    def angles(self) -> np.ndarray:
        return self._get("angles")

    @property
    def positions(self) -> np.ndarray:
        return self._get("positions")

    @property
    def body_angles(self) -> np.ndarray:
        """The angles body by body, shape (B, S) (``angles`` transposed, without a copy when the solver has them so)."""
        if self._sources["body_angles"] is None:
            return self.angles.T
        return self._get("body_angles")

    @property
    def margins(self) -> tuple[DyadMargin, ...]:
        return self._get("margins")

    @property
    def locked(self) -> Finding | None:
        for finding in self.findings:
            if finding.kind == "lock":
                return finding
        return None

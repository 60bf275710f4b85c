"""Feedback while dragging: can one connection reach pose b, and with which connector?

This is what the designer asks on every mouse move, so it only looks for a
connector (the exact pin first, exact two-bar couplings otherwise, and the
best approximate connector when there is no exact one) and leaves trimmers
and propagators to the full design.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chacra.model import Character
from chacra.synthesis.connectors import find_connectors
from chacra.synthesis.regions import connection_regions

__all__ = ["Feasibility", "feasibility"]


@dataclass(frozen=True)
class Feasibility:
    """The answer for one connection.

    Attributes
    ----------
    parent, child : str
    feasible : bool
    connector : str or None
        ``"pin"``, ``"parallel"`` or ``"cross"`` when feasible.
    reason : str or None
        Why not, when not.
    hint : str or None
        What the person could change.
    error_mm : float or None
        How far from pose b the connector brings the child and the parts it
        carries (0 when exact; at most the pose B tolerance when approximate).
    margin_deg : float or None
        The connector's smallest transmission angle between the poses.
    """

    parent: str
    child: str
    feasible: bool
    connector: str | None = None
    reason: str | None = None
    hint: str | None = None
    error_mm: float | None = None
    margin_deg: float | None = None

    @property
    def exact(self) -> bool:
        """Whether pose b is met exactly (False when not feasible)."""
        return self.feasible and self.error_mm == 0.0

    def describe(self) -> str:
        """One line for the person, e.g. ``body -> neck: pin`` or ``... parallel, 0.31 mm from pose b``."""
        if self.feasible and not self.exact:
            return f"{self.parent} -> {self.child}: {self.connector}, {self.error_mm:.2f} mm from pose b"
        if self.feasible:
            return f"{self.parent} -> {self.child}: {self.connector}"
        return f"{self.parent} -> {self.child}: {self.reason}; {self.hint}"


def feasibility(character: Character, parent: str, child: str, *, seed: int = 0,
                min_transmission_deg: float = 20.0) -> Feasibility:
    """Whether the connection ``parent -> child`` can reach the character's pose b, and how.

    Parameters
    ----------
    character : Character
    parent, child : str
        The connection's two parts.
    seed : int
        Seed of the random pairs: the same character and seed give the same answer.
    min_transmission_deg : float
        Smallest transmission angle a two-bar coupling may have between the poses.

    Returns
    -------
    Feasibility

    Raises
    ------
    KeyError
        When the character has no such connection.
    """
    connection = character.connection(parent, child)
    regions = connection_regions(character, connection)
    found, pole = find_connectors(character, connection, rng=np.random.default_rng(seed), pairs=160,
                                  min_transmission_deg=min_transmission_deg, regions=regions, two_bars=False)
    if found:
        best = found[0]
        return Feasibility(parent, child, True, best.kind, error_mm=best.error_mm, margin_deg=best.margin_deg)
    from chacra.synthesis.design import no_connector_reason

    reason, hint = no_connector_reason(character, connection, regions, pole)
    return Feasibility(parent, child, False, reason=reason, hint=hint)

"""The mechanism as pictures show it: every character part with the outline it will be cut to.

A mechanism file keeps each character part's sketched outline (the character's shape). Where a pin
lies beyond the sketch (a lever) or too near its edge, the fabrication widens the part (a tab, a boss:
:func:`chacra.fabrication.parts.physical_parts`). An animation drawn from the sketch would show such a
pin hanging in the air beside its part; drawn from the parts as cut, it shows the tab that carries it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from chacra.errors import ChacraError
from chacra.fabrication.parts import physical_parts
from chacra.fabrication.pins import pin_groups
from chacra.fabrication.settings import FabricationSettings
from chacra.model import Mechanism

__all__ = ["drawn_as_cut"]


def drawn_as_cut(mechanism: Mechanism, settings: FabricationSettings | None = None) -> Mechanism:
    """``mechanism`` with every widened character part given its outline as cut, for drawing only.

    Parameters
    ----------
    mechanism : Mechanism
    settings : FabricationSettings, optional
        The hardware the parts are cut for (default: the default pins and plates).

    Returns
    -------
    Mechanism
        The same mechanism, or a copy whose widened components carry their cut outline (shape (n, 2),
        body frame). A mechanism the fabrication cannot lay out is returned as it is: a picture never
        fails for want of a cut file.
    """
    try:
        parts, _ = physical_parts(mechanism, pin_groups(mechanism), settings or FabricationSettings())
    except (ChacraError, ValueError):
        return mechanism
    widened = {part.body: part.outline for part in parts if part.widened}
    if not widened:
        return mechanism
    bodies = tuple(dataclasses.replace(body, outline=np.asarray(widened[body.id], dtype=float))
                   if body.role == "component" and body.id in widened else body
                   for body in mechanism.bodies)
    return dataclasses.replace(mechanism, bodies=bodies)

"""Design a character ready to cut: the mechanism, with every body's layer and physical outline."""

from __future__ import annotations

import inspect
from dataclasses import fields

from chacra.fabrication import FabricationSettings
from chacra.fabrication.check import FabricationCheck, check_plan
from chacra.fabrication.errors import UnbuildableError
from chacra.fabrication.plan import plan_fabrication
from chacra.model import Character, Mechanism
from chacra.synthesis import DesignOptions
from chacra.synthesis import design as synthesize_design

__all__ = ["design", "fabricate_checked"]


def fabricate_checked(mechanism: Mechanism, settings: FabricationSettings | None = None, *,
                      allow_unbuildable: bool = False) -> tuple[Mechanism, FabricationCheck]:
    """The mechanism laid out ready to cut (layers, physical outlines), and its fabrication check.

    Raises
    ------
    UnbuildableError
        When the check finds problems (parts that cannot be cut, assembled or moved) and
        ``allow_unbuildable`` is False.
    """
    plan = plan_fabrication(mechanism, settings)
    check = check_plan(plan)
    if check.problems and not allow_unbuildable:
        raise UnbuildableError(check.problems)
    return plan.mechanism, check


def _synthesis_takes(name: str) -> bool:
    """Whether the synthesis accepts option ``name`` (as a keyword of its design or a DesignOptions field)."""
    return name in {f.name for f in fields(DesignOptions)} or name in inspect.signature(synthesize_design).parameters


def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           fabricate: bool = True, fabrication: FabricationSettings | None = None, allow_unbuildable: bool = False,
           **options) -> Mechanism:
    """The mechanism that moves ``character`` between its poses on one motor, ready to cut.

    Parameters
    ----------
    character : Character
    alpha : float
        Safety angle of the propagators, degrees.
    seed : int
        Sampling seed: the same input and seed give the same mechanism.
    min_transmission : float
        Smallest transmission angle (degrees) any driven dyad may have over the cycle.
    fabricate : bool
        Give every body a ``layer`` and every added body the outline of its
        physical part (rounded slots, plates, gear teeth), so that no two
        parts of a layer ever collide (see :mod:`chacra.fabrication`), and
        run the fabrication check (:mod:`chacra.fabrication.check`).
    fabrication : FabricationSettings, optional
        Material and pins the layers are worked out for.
    allow_unbuildable : bool
        Return the mechanism even when the fabrication check finds problems.
    **options
        Further :class:`chacra.synthesis.DesignOptions`.

    Raises
    ------
    DesignError
        When a connection cannot be built.
    UnbuildableError
        When the fabrication check finds problems and ``allow_unbuildable`` is False.
    """
    if allow_unbuildable and _synthesis_takes("allow_unbuildable"):
        options["allow_unbuildable"] = True
    mechanism = synthesize_design(character, alpha=alpha, seed=seed, min_transmission=min_transmission, **options)
    if not fabricate:
        return mechanism
    return fabricate_checked(mechanism, fabrication, allow_unbuildable=allow_unbuildable)[0]

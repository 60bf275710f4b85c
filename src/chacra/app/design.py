"""Design a character ready to cut: the mechanism, with every body's layer and physical outline."""

from __future__ import annotations

from chacra.errors import DesignError
from chacra.fabrication import FabricationSettings
from chacra.fabrication import fabricate as fabricate_mechanism
from chacra.model import Character, Mechanism
from chacra.synthesis import DesignReport
from chacra.synthesis import design_with_report as synthesize_with_report
from chacra.synthesis.design import DesignOptions
from chacra.synthesis.precheck import blame, require_posed

__all__ = ["design", "design_with_report"]


def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           fabricate: bool = True, fabrication: FabricationSettings | None = None, **options) -> Mechanism:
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
        parts of a layer ever collide (see :mod:`chacra.fabrication`).
    fabrication : FabricationSettings, optional
        Material and pins the layers are worked out for.
    **options
        Further :class:`chacra.synthesis.DesignOptions`.

    Raises
    ------
    DesignError
        When a connection cannot be built: the first joint not posed yet, or the
        first joint the shared check (:mod:`chacra.synthesis.precheck`) refuses.
    """
    return design_with_report(character, alpha=alpha, seed=seed, min_transmission=min_transmission,
                              fabricate=fabricate, fabrication=fabrication, **options)[0]


def design_with_report(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
                       fabricate: bool = True, fabrication: FabricationSettings | None = None,
                       **options) -> tuple[Mechanism, DesignReport]:
    """:func:`design`, with the design report (connectors, arms, warnings, verification)."""
    require_posed(character)
    if "out_of_phase" in options:
        options["out_of_phase"] = tuple(options["out_of_phase"])
    settings = DesignOptions(alpha_deg=alpha, seed=seed, min_transmission_deg=min_transmission, **options)
    try:
        mechanism, report = synthesize_with_report(character, settings)
    except DesignError as error:
        raise blame(character, error, seed=seed, min_transmission_deg=min_transmission) from None
    if fabricate:
        mechanism = fabricate_mechanism(mechanism, fabrication)
    return mechanism, report

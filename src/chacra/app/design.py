"""Design a character ready to cut: the mechanism, with every body's layer and physical outline, checked."""

from __future__ import annotations

from dataclasses import fields

from chacra.errors import DesignError
from chacra.fabrication import FabricationSettings
from chacra.fabrication.check import FabricationCheck, check_plan
from chacra.fabrication.errors import UnbuildableError
from chacra.fabrication.plan import plan_fabrication
from chacra.limits import check_seed
from chacra.model import Character, Mechanism
from chacra.synthesis import DesignReport
from chacra.synthesis import design_with_report as synthesize_with_report
from chacra.synthesis.design import DesignOptions
from chacra.synthesis.precheck import blame, require_posed

__all__ = ["design", "design_with_report", "fabricate_checked"]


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
    """Whether the synthesis accepts option ``name`` (a :class:`DesignOptions` field)."""
    return name in {f.name for f in fields(DesignOptions)}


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
        Return the mechanism even when it cannot be built (problems listed in the report).
    **options
        Further :class:`chacra.synthesis.DesignOptions`.

    Raises
    ------
    DesignError
        When a connection cannot be built: the first joint not posed yet, or the
        first joint the shared check (:mod:`chacra.synthesis.precheck`) refuses.
    UnbuildableError
        When the fabrication check finds problems and ``allow_unbuildable`` is False.
    FormatError
        When ``seed`` is not a whole number from 0 to ``chacra.limits.MAX_SEED``.
    """
    return design_with_report(character, alpha=alpha, seed=seed, min_transmission=min_transmission,
                              fabricate=fabricate, fabrication=fabrication, allow_unbuildable=allow_unbuildable,
                              **options)[0]


def design_with_report(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
                       fabricate: bool = True, fabrication: FabricationSettings | None = None,
                       allow_unbuildable: bool = False, **options) -> tuple[Mechanism, DesignReport]:
    """:func:`design`, with the design report (connectors, arms, warnings, verification)."""
    mechanism, report, _ = design_checked(character, alpha=alpha, seed=seed, min_transmission=min_transmission,
                                          fabricate=fabricate, fabrication=fabrication,
                                          allow_unbuildable=allow_unbuildable, **options)
    return mechanism, report


def design_checked(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
                   fabricate: bool = True, fabrication: FabricationSettings | None = None,
                   allow_unbuildable: bool = False,
                   **options) -> tuple[Mechanism, DesignReport, FabricationCheck | None]:
    """:func:`design_with_report`, with the fabrication check (None without ``fabricate``)."""
    seed = check_seed(seed, "seed")  # numpy takes no negative seed: a one-line refusal, not its traceback
    require_posed(character)
    if "out_of_phase" in options:
        options["out_of_phase"] = tuple(options["out_of_phase"])
    if allow_unbuildable and _synthesis_takes("allow_unbuildable"):
        options["allow_unbuildable"] = True
    settings = DesignOptions(alpha_deg=alpha, seed=seed, min_transmission_deg=min_transmission, **options)
    try:
        mechanism, report = synthesize_with_report(character, settings)
    except DesignError as error:
        raise blame(character, error, seed=seed, min_transmission_deg=min_transmission) from None
    check = None
    if fabricate:
        mechanism, check = fabricate_checked(mechanism, fabrication, allow_unbuildable=allow_unbuildable)
    return mechanism, report, check

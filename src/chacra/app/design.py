"""Design a character ready to cut: the mechanism, with every body's layer and physical outline."""

from __future__ import annotations

from pathlib import Path

from chacra.fabrication import FabricationSettings
from chacra.fabrication import fabricate as fabricate_mechanism
from chacra.formats import load_character
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.model import Character, Mechanism
from chacra.synthesis import DesignReport, design_with_report
from chacra.synthesis.report import design_options

__all__ = ["design", "design_file"]


def _settings(hardware: Hardware, fabrication: FabricationSettings | None) -> FabricationSettings:
    """The fabrication settings for ``hardware``: the ones given (they must agree), or the defaults with it."""
    if fabrication is None:
        return FabricationSettings.from_hardware(hardware)
    return fabrication


def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           fabricate: bool = True, fabrication: FabricationSettings | None = None, hardware: Hardware | None = None,
           allow_unbuildable: bool = False, **options) -> Mechanism:
    """The mechanism that moves ``character`` between its poses on one motor, ready to cut.

    Parameters
    ----------
    character : Character
    alpha : float
        Safety angle of the propagators, degrees (the first tried; see ``alpha_min``, ``alpha_max``).
    seed : int
        Sampling seed: the same input and seed give the same mechanism.
    min_transmission : float
        Smallest transmission angle (degrees) any driven dyad may have over the cycle.
    fabricate : bool
        Give every body a ``layer`` and every added body the outline of its
        physical part (rounded slots, plates, gear teeth), so that no two
        parts of a layer ever collide (see :mod:`chacra.fabrication`).
    fabrication : FabricationSettings, optional
        Material and pins the layers are worked out for (default: those of ``hardware``).
    hardware : Hardware, optional
        Pins, holes and plate thickness (default :data:`chacra.hardware.DEFAULT_HARDWARE`, or the
        hardware of ``fabrication`` when that is given): every part keeps its holes
        ``hardware.min_hole_distance`` apart.
    allow_unbuildable : bool
        Return the best design even where holes come closer than the hardware allows, instead of
        raising :class:`DesignError` (the report of :func:`chacra.synthesis.design_with_report` lists them).
    **options
        Further keywords of :func:`chacra.synthesis.design` (``alpha_min``, ``alpha_max``, ``levers``,
        ``out_of_phase``) or :class:`chacra.synthesis.DesignOptions` fields.

    Raises
    ------
    DesignError
        When a connection cannot be built.
    """
    if hardware is None:
        hardware = fabrication.hardware if fabrication is not None else DEFAULT_HARDWARE
    settings = design_options(alpha=alpha, seed=seed, min_transmission=min_transmission, hardware=hardware,
                              allow_unbuildable=allow_unbuildable, **options)
    mechanism = design_with_report(character, settings)[0]
    if not fabricate:
        return mechanism
    return fabricate_mechanism(mechanism, _settings(hardware, fabrication))


def design_file(character_path: str | Path, mechanism_path: str | Path, *, fabricate: bool = True,
                hardware: Hardware | None = None, **options) -> DesignReport:
    """Design the character file's mechanism and write it; nothing is written when the design fails.

    With ``fabricate`` (the default) the file is ready to cut with ``hardware``: every body has its
    ``layer`` and every added body the outline of its physical part, worked out with
    :meth:`FabricationSettings.from_hardware`, so that ``chacra export`` with the same pins, holes and
    thickness cuts what was designed. ``options`` are the keywords of :func:`chacra.synthesis.design`.
    """
    hardware = hardware or DEFAULT_HARDWARE
    character = load_character(character_path)
    mechanism, report = design_with_report(character, design_options(hardware=hardware, **options))
    if fabricate:
        mechanism = fabricate_mechanism(mechanism, FabricationSettings.from_hardware(hardware))
    mechanism.save(mechanism_path)
    return report

"""Design a character ready to cut: the mechanism, with every body's layer and physical outline, checked.

The command line (``chacra design``), the designer's Build and the Python API
(``chacra.design``) all come through :func:`design_checked`: the same joint
pre-check, the same synthesis with the same hardware, the same fabrication
check and the same messages.
"""

from __future__ import annotations

import contextlib
import dataclasses
from pathlib import Path

from chacra.errors import DesignError
from chacra.fabrication import FabricationSettings
from chacra.fabrication.check import FabricationCheck, check_plan
from chacra.fabrication.errors import UnbuildableError
from chacra.fabrication.plan import plan_fabrication
from chacra.formats import check_designable, load_character
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.limits import MAX_SEED, check_seed
from chacra.model import Character, Mechanism
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis import DesignReport
from chacra.synthesis import design_with_report as synthesize_with_report
from chacra.synthesis.precheck import blame, require_posed
from chacra.synthesis.report import design_options

__all__ = ["LAYOUT_SEEDS", "aimed_hardware", "design", "design_with_report", "design_checked", "design_file",
           "fabricate_checked"]

#: seeds designed after the one asked for when its parts cannot be laid out for cutting: another sample of
#: pivots usually can be (the Ballerina with 2 mm pins: seed 2). Each costs one more design, on that path only
LAYOUT_SEEDS = 3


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


def _hardware(hardware: Hardware | None, fabrication: FabricationSettings | None, pin: float | None,
              hole: float | None, thickness: float | None) -> Hardware:
    """The hardware asked for: ``hardware``, else that of ``fabrication``, else the defaults; with any of
    ``pin``, ``hole``, ``thickness`` given on top (the designer's Build options)."""
    if hardware is None:
        hardware = fabrication.hardware if fabrication is not None else DEFAULT_HARDWARE
    changes = {name: value for name, value in (("pin", pin), ("hole", hole), ("thickness", thickness))
               if value is not None}
    return hardware.with_options(**changes) if changes else hardware


def design(character: Character, *, alpha: float = DESIGN_DEFAULTS.alpha, seed: int = 0, min_transmission: float = DESIGN_DEFAULTS.min_transmission,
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
        parts of a layer ever collide (see :mod:`chacra.fabrication`), and
        run the fabrication check (:mod:`chacra.fabrication.check`).
    fabrication : FabricationSettings, optional
        Material and pins the layers are worked out for (default: those of ``hardware``).
    hardware : Hardware, optional
        Pins, holes and plate thickness (default :data:`chacra.hardware.DEFAULT_HARDWARE`, or the
        hardware of ``fabrication``); ``pin``, ``hole`` and ``thickness`` keywords change it.
    allow_unbuildable : bool
        Return the best design even when it cannot be built (holes too close, fabrication problems),
        instead of raising; the report lists the problems.
    **options
        ``alpha_min``, ``alpha_max``, ``levers``, ``out_of_phase``, ``pin``, ``hole``, ``thickness``, or
        :class:`chacra.synthesis.DesignOptions` fields.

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
    return design_checked(character, alpha=alpha, seed=seed, min_transmission=min_transmission,
                          fabricate=fabricate, fabrication=fabrication, hardware=hardware,
                          allow_unbuildable=allow_unbuildable, **options)[0]


def design_with_report(character: Character, **keywords) -> tuple[Mechanism, DesignReport]:
    """:func:`design`, with the design report (connectors, arms, warnings, verification)."""
    mechanism, report, _ = design_checked(character, **keywords)
    return mechanism, report


def design_checked(character: Character, *, alpha: float = DESIGN_DEFAULTS.alpha, seed: int = 0, min_transmission: float = DESIGN_DEFAULTS.min_transmission,
                   fabricate: bool = True, fabrication: FabricationSettings | None = None,
                   hardware: Hardware | None = None, allow_unbuildable: bool = False, pin: float | None = None,
                   hole: float | None = None, thickness: float | None = None,
                   **options) -> tuple[Mechanism, DesignReport, FabricationCheck | None]:
    """:func:`design`, with the design report and the fabrication check (None without ``fabricate``).

    Pins thinner than the defaults fit any design made for the defaults (smaller holes leave more wall): the
    search first sizes the arms for the defaults (:func:`aimed_hardware`) and falls back to the thinner pins'
    shorter arms only where that design cannot be built. When the parts of the design asked for cannot be laid
    out for cutting (a part that must cross a pin, rings that clash), the next :data:`LAYOUT_SEEDS` seeds are
    designed too and the first that can be is kept, with a note in the report (not with ``allow_unbuildable``:
    the files are then wanted as they are).
    """
    seed = check_seed(seed, "seed")  # numpy takes no negative seed: a one-line refusal, not its traceback
    require_posed(character)
    hardware = _hardware(hardware, fabrication, pin, hole, thickness)
    if fabricate and (fabrication is None or fabrication.hardware != hardware):
        base = fabrication or FabricationSettings()
        fabrication = base.with_options(pin=hardware.pin, hole=hardware.hole, min_wall=hardware.wall,
                                        rim=hardware.rim, thickness=hardware.thickness)

    def attempt(aim: Hardware, attempt_seed: int, unbuildable: bool):
        settings = design_options(alpha=alpha, seed=attempt_seed, min_transmission=min_transmission, hardware=aim,
                                  allow_unbuildable=unbuildable, **options)
        mechanism, report = synthesize_with_report(character, settings)
        report = dataclasses.replace(report, hardware=hardware)  # the arms fit the pins asked for
        check = None
        if fabricate:
            mechanism, check = fabricate_checked(mechanism, fabrication, allow_unbuildable=unbuildable)
        # the file says what it was made for: export, verify and analyze take the same pins (and verify the same
        # limbs out of phase) unless told otherwise
        limbs = tuple(options.get("out_of_phase", ()))
        return dataclasses.replace(mechanism, hardware=hardware, out_of_phase=limbs), report, check

    aim = aimed_hardware(hardware)
    if aim is not None:
        with contextlib.suppress(DesignError, UnbuildableError):
            return attempt(aim, seed, unbuildable=False)
    try:
        return attempt(hardware, seed, allow_unbuildable)
    except DesignError as error:
        blamed = blame(character, error, seed=seed, min_transmission_deg=min_transmission)
        raise _relaxed_hint(character, blamed, options, alpha, seed, min_transmission, hardware) from None
    except UnbuildableError as error:
        first = error
    others = tuple(range(seed + 1, min(seed + LAYOUT_SEEDS, MAX_SEED) + 1))
    for other in others:
        with contextlib.suppress(DesignError, UnbuildableError):
            mechanism, report, check = attempt(hardware, other, False)
            problem = first.problems[0]
            note = (f"the design of seed {seed} cannot be laid out for cutting (first problem: {problem.subject}), "
                    f"so chacra used seed {other} (give that seed to get this design again)")
            return mechanism, dataclasses.replace(report, notes=report.notes + (note,)), check
    raise first.with_seeds_tried(others)


def _relaxed_hint(character: Character, error: DesignError, options: dict, alpha: float, seed: int,
                  min_transmission: float, hardware: Hardware) -> DesignError:
    """``error``, told too when a restriction asked for is what stops the design: the limbs asked out of phase,
    or ``levers=False``. The search alone is tried again without that restriction (only when the design failed);
    when it then finds a mechanism, the error says so, naming the option to change."""
    relaxations = []
    limbs = tuple(options.get("out_of_phase", ()))
    if limbs and "{out_of_phase}" not in error.hint:  # unless its advice names the option already (the gears')
        named = " and ".join(limbs)
        relaxations.append(({"out_of_phase": ()}, f"with {named} in phase with the others a mechanism is found "
                                                   f"(leave {'it' if len(limbs) == 1 else 'them'} out of "
                                                   "{out_of_phase})"))
    if options.get("levers") is False and "{levers}" not in error.hint:
        relaxations.append(({"levers": True}, "a mechanism with {levers} is found"))
    advice = []
    for relaxed, sentence in relaxations:
        settings = design_options(alpha=alpha, seed=seed, min_transmission=min_transmission, hardware=hardware,
                                  **{**options, **relaxed})
        try:
            synthesize_with_report(character, settings)
        except DesignError:
            continue
        advice.append(sentence)
    if not advice:
        return error
    hint = "; ".join(([error.hint] if error.hint else []) + advice)
    return DesignError(error.parent, error.child, error.reason, hint)


def aimed_hardware(hardware: Hardware) -> Hardware | None:
    """The hardware the search first sizes the arms for when ``hardware`` needs shorter ones than the defaults:
    each of pin, hole, wall and rim at least the defaults' (None when ``hardware`` needs as long arms already).

    >>> aimed_hardware(DEFAULT_HARDWARE.with_options(pin=2.0, hole=2.2)) == DEFAULT_HARDWARE
    True
    """
    if hardware.min_hole_distance >= DEFAULT_HARDWARE.min_hole_distance:
        return None
    return dataclasses.replace(hardware, **{name: max(getattr(hardware, name), getattr(DEFAULT_HARDWARE, name))
                                            for name in ("pin", "hole", "wall", "rim")})


def design_file(character_path: str | Path, mechanism_path: str | Path,
                **keywords) -> tuple[DesignReport, FabricationCheck | None]:
    """Design the character file's mechanism and write it; nothing is written when the design fails.

    With ``fabricate`` (the default) the file is ready to cut with its ``hardware``: every body has its
    ``layer`` and every added body the outline of its physical part, worked out with the same pins,
    holes and thickness, so that ``chacra export`` with those settings cuts what was designed.
    ``keywords`` are those of :func:`design`.
    """
    character = load_character(character_path)
    check_designable(character, str(character_path))
    mechanism, report, check = design_checked(character, **keywords)
    Path(mechanism_path).parent.mkdir(parents=True, exist_ok=True)  # only once there is a design to write
    mechanism.save(mechanism_path)
    return report, check

"""Design steered by the motor: ``chacra design --max-torque NMM``.

The paper optimized its moment arms until its prototypes moved; here the real
quantity decides. Several candidates are designed through the one design path
(:func:`chacra.app.design.design_checked`: the joint pre-check, the hardware's
pins, holes and plate, the fabrication check), the safety angle ``alpha``
setting the propagators' moment arms and the seed the sampling; each is
analysed as cut (:mod:`chacra.analysis.statics`), and among the buildable ones within the torque
budget the one with the lowest peak torque and the smallest play, each
relative to the best candidate's, is kept. When none is within the budget the
design is refused, naming the connection that costs most: the motor's torque
is the sum of what every body costs (the rate of its potential energy and the
friction of its pins, :attr:`Analysis.body_torque_nmm`), and a connection's
bodies are its child, the bars chacra added for it and the child's rocker.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from chacra.analysis.statics import Analysis, FrictionLockError
from chacra.app.analysis import analyze
from chacra.app.design import design_checked
from chacra.errors import ChacraError, DesignError, KinematicsError
from chacra.fabrication.check import FabricationCheck
from chacra.fabrication.errors import UnbuildableError
from chacra.formats import check_designable
from chacra.formats.files import load_character
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.model import Character, Mechanism
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis import DesignReport
from chacra.synthesis.assembly import body_ids
from chacra.wording import phrase

__all__ = ["Candidate", "SteeredDesign", "analysed", "connection_costs", "design_steered", "design_steered_to_file"]

_ALPHA_STEPS = (0.0, 10.0, 20.0, -10.0)  # degrees added to the asked safety angle (larger: longer moment arms)
_SEEDS = 1  # seeds tried per safety angle (the sampling is seeded; today's search is deterministic)
_ALPHA_RANGE = (DESIGN_DEFAULTS.alpha_min, DESIGN_DEFAULTS.alpha_max)  # the design's range unless given


@dataclass(frozen=True, eq=False)
class Candidate:
    """One design tried: its safety angle, seed, peak torque (inf when friction locks it) and worst play."""

    alpha: float
    seed: int
    peak_torque_nmm: float
    worst_play_mm: float
    mechanism: Mechanism
    report: DesignReport
    analysis: Analysis | None
    check: FabricationCheck | None = None

    @property
    def buildable(self) -> bool:
        """Whether the fabrication check found no problem (True when it did not run: ``fabricate`` off)."""
        return self.check is None or not self.check.problems


@dataclass(frozen=True, eq=False)
class SteeredDesign:
    """The mechanism kept, its design report, its analysis (None when it cannot be analysed) and the candidates."""

    mechanism: Mechanism
    report: DesignReport
    analysis: Analysis | None
    candidates: tuple[Candidate, ...]
    note: str = ""
    check: FabricationCheck | None = None

    def describe_motor(self) -> str:
        """One line for the design report: the peak torque and the worst play."""
        analysis = self.analysis
        if analysis is None:
            return f"motor: {self.note}"
        worst = analysis.worst_play
        play = "" if worst is None else f", worst play {worst.play_mm:.2f} mm ({worst.body})"
        tried = f" (best of {len(self.candidates)} candidates)" if len(self.candidates) > 1 else ""
        warning = analysis.play_warning()  # the play that shows: said in the words of the command line
        loose = "" if warning is None else f"\n  warning: {phrase(warning, 'cli')}"
        return (f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS {analysis.rms_torque_nmm:.1f} N*mm)"
                f"{play}{tried}{loose}")


def connection_costs(character: Character, analysis: Analysis, step: int) -> dict[tuple[str, str], float]:
    """What each connection's bodies cost the motor at ``step``, N*mm: ``{(parent, child): torque}``."""
    share = dict(zip(analysis.body_ids, analysis.body_torque_nmm[step]))
    costs = {}
    for connection in character.connections:
        bodies = {connection.child, *body_ids(connection.parent, connection.child).values()}
        costs[(connection.parent, connection.child)] = float(sum(share.get(b, 0.0) for b in bodies))
    return costs


def analysed(mechanism: Mechanism, hardware: Hardware | None = None) -> tuple[Analysis | None, str]:
    """The analysis with the default material and ``hardware``'s pins, holes and plate thickness, or None and why
    it cannot be made (friction locks it, ...)."""
    hardware = hardware or DEFAULT_HARDWARE
    try:
        return analyze(mechanism, pin=hardware.pin, hole=hardware.hole, thickness=hardware.thickness), ""
    except FrictionLockError as error:
        return None, str(error)
    except KinematicsError as error:  # verified designs turn; a safety net
        return None, str(error)


def _candidate_settings(alpha: float, seed: int, max_torque: float | None, alpha_range=_ALPHA_RANGE) -> list[tuple[float, int]]:
    if max_torque is None:
        return [(alpha, seed)]
    low, high = min(alpha_range[0], alpha), max(alpha_range[1], alpha)
    alphas = []
    for step in _ALPHA_STEPS:
        value = alpha if step == 0 else min(max(alpha + step, low), high)
        if value not in alphas:
            alphas.append(value)
    return [(a, seed + k) for a in alphas for k in range(_SEEDS)]


def design_steered(character: Character, *, max_torque: float | None = None, alpha: float = DESIGN_DEFAULTS.alpha,
                   seed: int = 0,
                   min_transmission: float = DESIGN_DEFAULTS.min_transmission, out_of_phase=(), fabricate: bool = True,
                   hardware: Hardware | None = None, allow_unbuildable: bool = False, **options) -> SteeredDesign:
    """Design ``character``; with ``max_torque`` (N*mm), the best of several candidates within that peak torque.

    Every candidate comes through the one design path (:func:`chacra.app.design.design_checked`): the
    joint pre-check, the synthesis and the fabrication check with ``hardware``; it is analysed as cut (its
    pins, holes and plate thickness). Among the candidates that can be built (and, with
    ``allow_unbuildable``, the others only when none can), those within the budget are ranked by peak
    torque and worst play, each relative to the best.

    Parameters
    ----------
    character : Character
    max_torque : float, optional
        The motor's torque, N*mm; None designs once, as asked.
    hardware : Hardware, optional
        Pins, holes and plate thickness (default :data:`chacra.hardware.DEFAULT_HARDWARE`).
    **options
        Further keywords of :func:`chacra.app.design.design_checked` (``alpha_min``, ``alpha_max``, ``levers``).

    Raises
    ------
    DesignError
        When no candidate can be built (the pre-check's or the first candidate's error), or none needs at most
        ``max_torque`` (naming the connection that costs the motor most).
    UnbuildableError
        When every candidate fails the fabrication check and ``allow_unbuildable`` is False.
    """
    hardware = hardware or DEFAULT_HARDWARE
    keywords = dict(min_transmission=min_transmission, out_of_phase=tuple(out_of_phase), fabricate=fabricate,
                    hardware=hardware, allow_unbuildable=allow_unbuildable, **options)
    tried: list[Candidate] = []
    first_error: ChacraError | None = None
    alpha_range = (options.get("alpha_min", _ALPHA_RANGE[0]), options.get("alpha_max", _ALPHA_RANGE[1]))
    for candidate_alpha, candidate_seed in _candidate_settings(alpha, seed, max_torque, alpha_range):
        try:
            mechanism, report, check = design_checked(character, alpha=candidate_alpha, seed=candidate_seed,
                                                      **keywords)
        except (DesignError, UnbuildableError) as error:
            first_error = first_error or error
            if max_torque is None:
                raise
            continue
        analysis, note = analysed(mechanism, hardware)
        if max_torque is None:  # no steering: the design as asked, analysed for its report
            return SteeredDesign(mechanism, report, analysis, (), note, check)
        peak = math.inf if analysis is None else analysis.peak_torque_nmm
        play = math.inf if analysis is None or analysis.worst_play is None else analysis.worst_play.play_mm
        tried.append(Candidate(candidate_alpha, candidate_seed, peak, play, mechanism, report, analysis, check))
    if not tried:
        raise first_error
    buildable = [c for c in tried if c.buildable]
    within = [c for c in (buildable or tried) if c.peak_torque_nmm <= max_torque]
    if not within:
        raise _over_budget(character, buildable or tried, max_torque, len(tried))
    best_peak = max(min(c.peak_torque_nmm for c in within), 1e-12)
    best_play = max(min(c.worst_play_mm for c in within), 1e-12)
    chosen = min(within, key=lambda c: c.peak_torque_nmm / best_peak + c.worst_play_mm / best_play)
    return SteeredDesign(chosen.mechanism, chosen.report, chosen.analysis, tuple(tried), "", chosen.check)


def _over_budget(character: Character, tried: list[Candidate], max_torque: float, count: int) -> DesignError:
    analysed = [c for c in tried if c.analysis is not None]
    if not analysed:
        connection = character.connections[0]
        return DesignError(connection.parent, connection.child,
                           "friction at the pins locks every candidate mechanism: no motor turns it",
                           "lengthen the parts that carry the load, or raise {alpha} (now "
                           f"{tried[0].alpha:g})")
    best = min(analysed, key=lambda c: c.peak_torque_nmm)
    analysis = best.analysis
    step = int(np.argmax(analysis.torque_nmm))
    costs = connection_costs(character, analysis, step)
    (parent, child), cost = max(costs.items(), key=lambda item: item[1])
    return DesignError(parent, child,
                       f"the motor needs {analysis.peak_torque_nmm:.1f} N*mm at its peak (motor angle "
                       f"{analysis.motor_deg[step]:.0f} degrees) even in the best of {count} candidates, more "
                       f"than the {max_torque:g} N*mm allowed; this connection costs most there ({cost:.1f} N*mm)",
                       f"lighten or shorten {child}, pose it to hang nearer below its joint, or raise {{max_torque}} "
                       f"(now {max_torque:g})")


def design_steered_to_file(character_path: str | Path, mechanism_path: str | Path, **options) -> SteeredDesign:
    """:func:`design_steered` of a character file, written to ``mechanism_path`` (nothing written on failure)."""
    character = load_character(character_path)
    check_designable(character, str(character_path))
    result = design_steered(character, **options)
    result.mechanism.save(mechanism_path)
    return result

"""Design a character end to end: synthesize, assemble, verify, and report what was built."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from chacra.analysis import VerifyReport
from chacra.analysis.verify import verification
from chacra.errors import DesignError, FormatError
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.model import Character, Mechanism
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis.assembly import assemble, body_ids
from chacra.synthesis.buildable import HoleGap, hole_gaps, short_gaps
from chacra.synthesis.design import DesignOptions, Structure, synthesize
from chacra.synthesis.robustness import REFERENCE_CLEARANCE, WANDER_LIMIT, wander_beyond, wander_ratio
from chacra.threads import single_threaded

__all__ = ["ConnectionReport", "DesignReport", "design", "design_options", "design_with_report", "gap_sentence"]


@dataclass(frozen=True)
class ConnectionReport:
    """What chacra built between two parts.

    Attributes
    ----------
    parent, child : str
    connector : str
        ``"pin"``, ``"parallel"`` or ``"cross"``.
    trimmer_mm : tuple of float
        Lengths of the driving arm (K, or the crank) and of bar L.
    moment_arm_mm : float or None
        The propagator's moment arm ``s sin(alpha)`` on the child, when it has children.
    smallest_transmission_deg : float
        Smallest transmission angle over the cycle of the dyads built for this connection.
    warnings : tuple of str
        What cannot be built as designed, as sentences (empty when nothing; only a design made with
        ``allow_unbuildable`` has any).
    shortest_arm_mm : float
        The shortest distance between two holes that this connection's parts put on one body (mm).
    alpha_deg : float or None
        The safety angle of the child's rocker, when it has one.
    lever_mm : float
        How far beyond the child's outline bar L holds it (a lever: a tab of the child's physical
        part); 0 when bar L holds the child on its outline.
    propagator_levers_mm : tuple of float
        How far beyond their parts' outlines the child's rocker turns (on the child) and its bar N
        (on the parent): levers for the propagator; zeros when on the parts.
    """

    parent: str
    child: str
    connector: str
    trimmer_mm: tuple[float, float]
    moment_arm_mm: float | None
    smallest_transmission_deg: float
    warnings: tuple[str, ...] = ()
    shortest_arm_mm: float = math.inf
    alpha_deg: float | None = None
    lever_mm: float = 0.0
    propagator_levers_mm: tuple[float, float] = (0.0, 0.0)

    @property
    def levers(self) -> tuple[str, ...]:
        """Sentences saying where this connection put levers (tabs beyond a part's outline)."""
        found = []
        if self.lever_mm > 0:
            found.append(f"bar L holds {self.child} {self.lever_mm:.1f} mm beyond its outline")
        pivot, anchor = self.propagator_levers_mm
        if pivot > 0:
            found.append(f"the rocker of {self.child} turns {pivot:.1f} mm beyond its outline")
        if anchor > 0:
            found.append(f"bar N of {self.child}'s propagator turns {anchor:.1f} mm beyond the outline of "
                         f"{self.parent}")
        return tuple(found)


@dataclass(frozen=True)
class DesignReport:
    """The connections built and the verification of the whole mechanism."""

    connections: tuple[ConnectionReport, ...]
    verification: VerifyReport
    motor_deg_at_pose_b: float
    hardware: Hardware = DEFAULT_HARDWARE
    shortest_gap: HoleGap | None = None
    problems: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()  # what the design did that the person did not ask for (another seed, say)

    @property
    def shortest_arm_mm(self) -> float:
        """The two closest holes of any one part of the mechanism (mm)."""
        return self.shortest_gap.distance if self.shortest_gap is not None else math.inf

    @property
    def levers(self) -> tuple[str, ...]:
        """Where levers were added (a tab of a part's physical outline carrying a pin beyond the drawing)."""
        return tuple(sentence for c in self.connections for sentence in c.levers)

    @property
    def buildable(self) -> bool:
        """Whether every part keeps its holes as far apart as the hardware needs."""
        return not self.problems

    def describe(self, problems: bool = True) -> str:
        """The report as lines of text; each problem once (beside its connection, else at the end), and with
        ``problems`` False none of them (when the fabrication check that follows lists them on the parts as cut)."""
        lines = [f"pose B at motor angle {self.motor_deg_at_pose_b:.1f} degrees"]
        for c in self.connections:
            arm = f", moment arm {c.moment_arm_mm:.1f} mm" if c.moment_arm_mm is not None else ""
            alpha = f", safety angle {c.alpha_deg:g} degrees" if c.alpha_deg is not None else ""
            lines.append(f"  {c.parent} -> {c.child}: {c.connector}, trimmer {c.trimmer_mm[0]:.1f} + "
                         f"{c.trimmer_mm[1]:.1f} mm{arm}{alpha}, smallest transmission angle "
                         f"{c.smallest_transmission_deg:.1f} degrees")
            lines += [f"    lever: {sentence}, on a tab of the part" for sentence in c.levers]
            lines += [f"    warning: {warning}" for warning in c.warnings if problems]
        gap = self.shortest_gap
        if gap is not None:
            lines.append(f"  shortest arm: {gap.distance:.1f} mm between two holes of {gap.body} "
                         f"({self.hardware.describe()} need {self.hardware.min_hole_distance:g} mm)")
        lines.append(f"  levers: {len(self.levers) if self.levers else 'none'}")
        sigma = self.verification.smallest_singular_value
        if sigma is not None:
            lines.append(f"  smallest singular value of the constraint Jacobian: {sigma:.3g}")
        lines += [f"  note: {note}" for note in self.notes]
        shown = {warning for c in self.connections for warning in c.warnings}
        lines += [f"  problem: {problem}" for problem in self.problems if problems and problem not in shown]
        return "\n".join(lines)


def _owner(character: Character, body: str) -> str:
    """The child whose connection added (or is) ``body``: ``P/C:crank`` -> C, ``C:rocker`` -> C, a part -> itself."""
    if ":" in body:
        stem = body.rsplit(":", 1)[0]
        return stem.split("/")[-1]
    if character.parent_connection(body) is not None:
        return body
    return character.children(character.root)[0].child if body == character.root else body


def gap_sentence(gap: HoleGap, hardware: Hardware) -> str:
    """``"part neck3:rocker: two of its holes are 1.6 mm apart, less than the 5.2 mm that ... need"``."""
    return (f"part {gap.body}: two of its holes are {gap.distance:.1f} mm apart, less than the "
            f"{hardware.min_hole_distance:g} mm that {hardware.describe()} need")


def _connection_reports(character: Character, structure: Structure, report: VerifyReport,
                        gaps: list[HoleGap], hardware: Hardware) -> tuple[ConnectionReport, ...]:
    reports = []
    by_child: dict[str, list[HoleGap]] = {}
    for gap in gaps:
        by_child.setdefault(_owner(character, gap.body), []).append(gap)
    for connection in character.connections:
        child = connection.child
        placement = structure.placements[child]
        parent = placement.connection.parent
        ids = set(body_ids(parent, child).values()) | {child}
        margins = [m.smallest_angle_deg for m in report.margins if set(m.bodies) & ids]
        rocker = structure.rockers.get(child)
        mine = [g for g in by_child.get(child, []) if g.distance < hardware.min_hole_distance - 1e-6]
        shortest = min([placement.shortest_arm] + [g.distance for g in by_child.get(child, [])])
        reports.append(ConnectionReport(parent, child, placement.connector.kind,
                                        (placement.arm_length, placement.coupler_length),
                                        rocker.propagator.moment_arm if rocker else None,
                                        min(margins, default=placement.margin_deg),
                                        tuple(gap_sentence(g, hardware) for g in mine), shortest,
                                        rocker.alpha_deg if rocker else None, placement.lever_mm,
                                        rocker.levers if rocker else (0.0, 0.0)))
    return tuple(reports)


def out_of_phase_character(character: Character, limbs) -> Character:
    """The character whose listed limbs (children of the root, with all their parts) start in pose b.

    A limb half a turn out of phase is in its pose b when the others are in pose a,
    and back in pose a when they reach pose b: it is the same design problem with
    that limb's two poses exchanged.

    Raises
    ------
    FormatError
        When a name is not a part joined to the root.
    """
    if not limbs:
        return character
    roots_children = [c.child for c in character.children(character.root)]
    swapped = []
    for limb in limbs:
        if limb not in roots_children:
            raise FormatError("out-of-phase", limb, "not a part joined to the root; choose one of "
                              + ", ".join(roots_children))
        swapped += character.descendants(limb)
    return character.with_poses_swapped(swapped)


def _attempt(character: Character, options: DesignOptions):
    """One synthesis, assembled and verified: (structure, mechanism, verification, gaps, short gaps).

    The verification (:func:`chacra.analysis.verify.verification`) is known to pass; its report is worked out
    when asked for."""
    hardware = options.hardware
    structure = synthesize(character, options)
    mechanism = assemble(character, structure)
    gaps = hole_gaps(mechanism)
    short = short_gaps(mechanism, hardware)
    if short and not options.allow_unbuildable:
        gap = short[0]
        connection = character.parent_connection(_owner(character, gap.body)) or character.connections[0]
        raise DesignError(connection.parent, connection.child,
                          f"two holes of {gap.body} would be {gap.distance:.1f} mm apart, less than the "
                          f"{hardware.min_hole_distance:g} mm that {hardware.describe()} need",
                          "move the joints of the part apart, draw it larger, or use thinner pins ({pin}); "
                          "{allow_unbuildable} writes it anyway")
    # its validity now, the rest of the report (refined pose B, singular values) only for the design kept: a
    # floppy one may be dropped or refused
    checked = verification(mechanism, character)
    if not checked.ok:
        connection = character.connections[0]
        raise DesignError(connection.parent, connection.child,
                          f"the mechanism built does not verify: {checked.report().problems[0]}",
                          "try another {seed} or move pose b")
    return structure, mechanism, checked, gaps, short


def _stiffer_alphas(options: DesignOptions) -> list[float]:
    """Safety angles tried when the first design is floppy: half way up to ``alpha_max_deg``, then it, then
    half way down to ``alpha_min_deg``.

    A larger alpha lowers the propagators' gain at the poses (see :mod:`chacra.synthesis.robustness`),
    so those come first; a smaller one moves the pivots, which now and then helps too.
    """
    high, low, alpha = options.alpha_max_deg, options.alpha_min_deg, options.alpha_deg
    tried = [0.5 * (alpha + high), high, 0.5 * (alpha + low)] if high > alpha + 1e-6 else [0.5 * (alpha + low)]
    return [round(a, 6) for a in tried if low - 1e-6 <= a <= high + 1e-6 and abs(a - alpha) > 1e-6]


def _driven(character: Character, mechanism: Mechanism):
    """The MuJoCo run of the mechanism (:func:`chacra.analysis.verify_dynamics`), None without MuJoCo."""
    from chacra.analysis.dynamics import verify_dynamics
    from chacra.errors import ChacraError

    try:
        return verify_dynamics(mechanism, character, bars_as_cut=True)
    except ChacraError:
        return None


#: a candidate whose parts wander more than this many pose tolerances is refused without driving it in MuJoCo:
#: a bound on the work, not a measured limit (of the 239 designs measured, 11 of the 20 beyond 40 did not
#: drive, and a long chain's run takes minutes)
HOPELESS_WANDER = 4 * WANDER_LIMIT
#: the most bodies driven in MuJoCo, over all the candidates of one design (a few seconds of simulation)
DRIVEN_BODIES = 240


def _stiffest(character: Character, options: DesignOptions):
    """The first design, or when its parts wander too far through the pins' clearance, a stiffer one.

    Larger (and then a smaller) safety angles are tried while none is within :data:`WANDER_LIMIT`.
    When none is, every candidate is driven in MuJoCo and the one that leaves its kinematic motion least
    is kept (the parts as cut weigh more than the bare bars: the most room); when none drives, the design is refused
    (naming the connection of the part that wanders furthest) unless ``allow_unbuildable``.
    """
    first = _attempt(character, options)
    if options.allow_unbuildable and wander_beyond(first[1], first[2].tolerance_mm, first[0].motor_b,
                                                   HOPELESS_WANDER):
        return first  # hopeless, and kept anyway (as below): how far its worst part wanders is not asked
    ratio, part = wander_ratio(first[1], first[2].tolerance_mm, first[0].motor_b)
    if ratio <= WANDER_LIMIT:
        return first
    tried = [(ratio, part, first)]
    # other safety angles stiffen a design a little (from 25 or 40 under 20), not a hopeless one: not tried
    for alpha in _stiffer_alphas(options) if ratio <= HOPELESS_WANDER else ():
        try:
            trial = _attempt(character, dataclasses.replace(options, alpha_deg=alpha))
        except DesignError:
            continue
        ratio, part = wander_ratio(trial[1], trial[2].tolerance_mm, trial[0].motor_b)
        if ratio <= WANDER_LIMIT:
            return trial
        tried.append((ratio, part, trial))
    tried.sort(key=lambda entry: entry[0])
    driving, driven, work = [], False, 0
    for ratio, part, trial in tried:
        # bounded work: a hopeless candidate is not driven, nor one past the budget of bodies driven
        work += len(trial[1].bodies)
        if ratio > HOPELESS_WANDER or work > DRIVEN_BODIES:
            break
        run = _driven(character, trial[1])
        if run is None:  # no MuJoCo: the least floppy
            return tried[0][2]
        driven = True
        if run.ok:
            driving.append((run.largest_deviation_mm / run.tolerance_mm, trial))
    if driving:  # the parts as cut weigh more than the bare bars: the one with the most room
        return min(driving, key=lambda entry: entry[0])[1]
    ratio, part, trial = tried[0]
    if options.allow_unbuildable:
        return trial
    connection = (character.parent_connection(part) if part is not None else None) or character.connections[0]
    tolerance = trial[2].tolerance_mm
    why = (f"and driven it leaves its motion by more than the {tolerance:.1f} mm tolerance" if driven else
           f"{ratio:.0f} times the {tolerance:.1f} mm tolerance")
    raise DesignError(connection.parent, connection.child,
                      f"every mechanism found is too floppy to drive: {REFERENCE_CLEARANCE:g} mm of play in "
                      f"the pins lets {part} wander {ratio * tolerance:.0f} mm, {why}",
                      "turn the parts more between the poses, use fewer parts in the chain, or raise {alpha}")


@single_threaded
def design_with_report(character: Character, options: DesignOptions | None = None) -> tuple[Mechanism, DesignReport]:
    """Build and verify the character's mechanism.

    When the design's parts would wander far through the pins' clearance (a floppy chain, which also
    leaves its kinematic motion when driven), larger safety angles are tried and the stiffest design kept
    (:mod:`chacra.synthesis.robustness`).

    Raises
    ------
    DesignError
        When a connection cannot be built, or the built mechanism does not verify.
    """
    options = options or DesignOptions()
    hardware = options.hardware
    character = out_of_phase_character(character, options.out_of_phase)
    structure, mechanism, checked, gaps, short = _stiffest(character, options)
    report = checked.report()
    shortest = min(gaps, key=lambda g: g.distance) if gaps else None
    return mechanism, DesignReport(_connection_reports(character, structure, report, gaps, hardware), report,
                                   math.degrees(structure.motor_b), hardware, shortest,
                                   tuple(gap_sentence(g, hardware) for g in short))


def design_options(*, alpha: float = DESIGN_DEFAULTS.alpha, seed: int = 0, min_transmission: float = DESIGN_DEFAULTS.min_transmission,
                   out_of_phase: tuple[str, ...] | list[str] = (), hardware: Hardware | None = None,
                   alpha_min: float = DESIGN_DEFAULTS.alpha_min, alpha_max: float = DESIGN_DEFAULTS.alpha_max, levers: bool = True,
                   allow_unbuildable: bool = False, **options) -> DesignOptions:
    """The :class:`DesignOptions` for the keywords of :func:`design` (further ones passed on as they are)."""
    return DesignOptions(alpha_deg=alpha, seed=seed, min_transmission_deg=min_transmission,
                         out_of_phase=tuple(out_of_phase), hardware=hardware or DEFAULT_HARDWARE,
                         alpha_min_deg=alpha_min, alpha_max_deg=alpha_max, levers=levers,
                         allow_unbuildable=allow_unbuildable, **options)


def design(character: Character, *, alpha: float = DESIGN_DEFAULTS.alpha, seed: int = 0, min_transmission: float = DESIGN_DEFAULTS.min_transmission,
           out_of_phase: tuple[str, ...] | list[str] = (), hardware: Hardware | None = None,
           alpha_min: float = DESIGN_DEFAULTS.alpha_min, alpha_max: float = DESIGN_DEFAULTS.alpha_max, levers: bool = True, allow_unbuildable: bool = False,
           **options) -> Mechanism:
    """The mechanism that moves ``character`` between its poses on one motor.

    Parameters
    ----------
    character : Character
    alpha : float
        Safety angle of the propagators, degrees.
    seed : int
        Sampling seed: the same input and seed give the same mechanism.
    min_transmission : float
        Smallest transmission angle (degrees) any driven dyad may have over the cycle.
    out_of_phase : sequence of str
        Children of the root whose limbs run half a turn out of phase: they start in
        pose b and are in pose a when the others reach pose b.
    hardware : Hardware, optional
        The pins and holes (default :data:`chacra.hardware.DEFAULT_HARDWARE`): every part keeps its
        holes ``hardware.min_hole_distance`` apart.
    alpha_min, alpha_max : float
        The range within which each rocker's safety angle is chosen (``alpha`` first).
    levers : bool
        Whether a part too short for a long enough arm may get a lever.
    allow_unbuildable : bool
        Return the best design even when some holes come closer than the hardware allows (the
        report lists them) instead of raising :class:`DesignError`.
    """
    settings = design_options(alpha=alpha, seed=seed, min_transmission=min_transmission, out_of_phase=out_of_phase,
                              hardware=hardware, alpha_min=alpha_min, alpha_max=alpha_max, levers=levers,
                              allow_unbuildable=allow_unbuildable, **options)
    return design_with_report(character, settings)[0]

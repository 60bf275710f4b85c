"""Design a character end to end: synthesize, assemble, verify, and report what was built."""

from __future__ import annotations

import math
from dataclasses import dataclass

from chacra.analysis import VerifyReport, verify
from chacra.errors import DesignError, FormatError
from chacra.model import Character, Mechanism
from chacra.synthesis.assembly import assemble, body_ids
from chacra.threads import single_threaded
from chacra.synthesis.design import BUILDABLE_ARM_MM, DesignOptions, Structure, synthesize

__all__ = ["ConnectionReport", "DesignReport", "design", "design_with_report"]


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
        What will be hard to build, as sentences (empty when nothing is).
    """

    parent: str
    child: str
    connector: str
    trimmer_mm: tuple[float, float]
    moment_arm_mm: float | None
    smallest_transmission_deg: float
    warnings: tuple[str, ...] = ()


@dataclass(frozen=True)
class DesignReport:
    """The connections built and the verification of the whole mechanism."""

    connections: tuple[ConnectionReport, ...]
    verification: VerifyReport
    motor_deg_at_pose_b: float

    def describe(self) -> str:
        lines = [f"pose B at motor angle {self.motor_deg_at_pose_b:.1f} degrees"]
        for c in self.connections:
            arm = f", moment arm {c.moment_arm_mm:.1f} mm" if c.moment_arm_mm is not None else ""
            lines.append(f"  {c.parent} -> {c.child}: {c.connector}, trimmer {c.trimmer_mm[0]:.1f} + "
                         f"{c.trimmer_mm[1]:.1f} mm{arm}, smallest transmission angle "
                         f"{c.smallest_transmission_deg:.1f} degrees")
            lines += [f"    warning: {warning}" for warning in c.warnings]
        sigma = self.verification.smallest_singular_value
        if sigma is not None:
            lines.append(f"  smallest singular value of the constraint Jacobian: {sigma:.3g}")
        return "\n".join(lines)


def _warnings(placement) -> tuple[str, ...]:
    """Sentences on what will be hard to cut and pin: arms too short for two pin holes."""
    found = []
    for name, length in (("the driving arm K", placement.arm_length), ("bar L", placement.coupler_length)):
        if length < BUILDABLE_ARM_MM:
            found.append(f"{name} is {length:.1f} mm long, less than the {BUILDABLE_ARM_MM:g} mm two 3 mm pins "
                         "need; turn the part more between the poses, or draw the character larger")
    return tuple(found)


def _connection_reports(character: Character, structure: Structure,
                        report: VerifyReport) -> tuple[ConnectionReport, ...]:
    reports = []
    for connection in character.connections:
        child = connection.child
        placement = structure.placements[child]
        parent = placement.connection.parent
        ids = set(body_ids(parent, child).values()) | {child}
        margins = [m.smallest_angle_deg for m in report.margins if set(m.bodies) & ids]
        rocker = structure.rockers.get(child)
        reports.append(ConnectionReport(parent, child, placement.connector.kind,
                                        (placement.arm_length, placement.coupler_length),
                                        rocker.propagator.moment_arm if rocker else None,
                                        min(margins, default=placement.margin_deg), _warnings(placement)))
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


@single_threaded
def design_with_report(character: Character, options: DesignOptions | None = None) -> tuple[Mechanism, DesignReport]:
    """Build and verify the character's mechanism.

    Raises
    ------
    DesignError
        When a connection cannot be built, or the built mechanism does not verify.
    """
    options = options or DesignOptions()
    character = out_of_phase_character(character, options.out_of_phase)
    structure = synthesize(character, options)
    mechanism = assemble(character, structure)
    report = verify(mechanism, character)
    if not report.ok:
        connection = character.connections[0]
        raise DesignError(connection.parent, connection.child,
                          f"the mechanism built does not verify: {report.problems[0]}",
                          "try another {seed} or move pose b")
    return mechanism, DesignReport(_connection_reports(character, structure, report), report,
                                   math.degrees(structure.motor_b))


def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           out_of_phase: tuple[str, ...] | list[str] = (), **options) -> Mechanism:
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
    """
    settings = DesignOptions(alpha_deg=alpha, seed=seed, min_transmission_deg=min_transmission,
                             out_of_phase=tuple(out_of_phase), **options)
    return design_with_report(character, settings)[0]

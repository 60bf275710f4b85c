"""How far the clearance of the pins lets a design's parts wander: the synthesis's measure of robustness.

A design can meet both poses exactly and keep every transmission angle above
the minimum, and still be floppy: down a chain, each propagator turns its
rocker several times faster than the part turns on its parent (by about
``2 cos(alpha) / (theta sin(alpha))`` at the poses), and each trimmer hands
that on to the next part, so the error a pin's clearance lets in compounds
from part to part. Driven in MuJoCo such a design leaves its kinematic
motion by millimetres (the joints' constraint forces stretch it by a few
hundredths of a millimetre, and the chain amplifies that as it amplifies
play). The linearized play of :func:`chacra.analysis.play.play` measures the
amplification directly: the largest distance any vertex of the character's
parts can wander through the clearance of every pin, with the motor held.

:func:`wander_ratio` compares it with the verification's pose tolerance; the
design keeps its first candidate when the ratio is at most
:data:`WANDER_LIMIT` and otherwise tries larger safety angles (which lower the
propagators' gain at the poses) and keeps the stiffest.
"""

from __future__ import annotations

import math

import numpy as np

from chacra.analysis.play import part_vertices, worst_play
from chacra.analysis.statics import jacobians
from chacra.kinematics import prepared
from chacra.model import Mechanism

__all__ = ["REFERENCE_CLEARANCE", "WANDER_LIMIT", "character_parts", "furthest_part", "worst_wander", "wander_beyond",
           "wander_ratio"]

#: mm of radial clearance per pin the ratio is measured with (3 mm pins in 3.2 mm holes), whatever the
#: hardware: the same character gets the same mechanism with any pins
REFERENCE_CLEARANCE = 0.1
#: a design whose parts wander more than this many pose tolerances through that clearance is replaced by a
#: stiffer one when there is one. Measured over 239 designs of 60 random chains of 40 to 120 mm links turning
#: 15 to 40 degrees: every one below 20 drove in MuJoCo within its tolerance but one (at 15.5), 1 in 22
#: from 20 to 25 did not, 2 in 18 from 25 to 30, 4 in 15 from 30 to 40 and 11 in 20 beyond. (The built-in
#: examples are at 3 to 15: they are never redesigned.)
WANDER_LIMIT = 20.0
_STEPS = 48  # motor samples of the turn (the worst play is at or near the poses, which are added)


def character_parts(mechanism: Mechanism, compiled) -> tuple[set[int], dict[str, np.ndarray]]:
    """The character's moving parts and the points whose wander bounds theirs.

    Parameters
    ----------
    mechanism : Mechanism
    compiled : CompiledMechanism
        ``Kinematics(mechanism).compiled``: its ``body_ids`` and ``ground``.

    Returns
    -------
    parts : set of int
        Indices (into ``compiled.body_ids``) of the components other than the ground.
    vertices : dict
        Body id -> points of shape (k, 2) in its frame (:func:`chacra.analysis.play.part_vertices`); none, shape
        (0, 2), for the bars chacra adds and the ground: only the character's parts are looked at.
    """
    bodies = {body.id: body for body in mechanism.bodies}
    parts = {k for k, body_id in enumerate(compiled.body_ids)
             if bodies[body_id].role == "component" and k != compiled.ground}
    vertices = {body_id: (part_vertices(bodies[body_id].outline) if k in parts and bodies[body_id].outline is not None
                          else np.zeros((0, 2))) for k, body_id in enumerate(compiled.body_ids)}
    return parts, vertices


def furthest_part(mechanism: Mechanism, compiled, parts: set[int]) -> int:
    """The part (index into ``compiled.body_ids``, one of ``parts``) most pins away from the ground.

    The play of a chain compounds along it: its far end wanders most, as a rule.
    """
    neighbours: dict[str, list[str]] = {}
    for joint in mechanism.joints:
        neighbours.setdefault(joint.body_a, []).append(joint.body_b)
        neighbours.setdefault(joint.body_b, []).append(joint.body_a)
    depth, frontier = {mechanism.ground: 0}, [mechanism.ground]
    for body in frontier:  # breadth first: ``frontier`` grows while it is read
        for other in neighbours.get(body, ()):
            if other not in depth:
                depth[other] = depth[body] + 1
                frontier.append(other)
    return max(sorted(parts), key=lambda k: depth.get(compiled.body_ids[k], -1))


def worst_wander(mechanism: Mechanism, clearance: float = REFERENCE_CLEARANCE, motor_b_rad: float | None = None,
                 steps: int = _STEPS, at_least: float | None = None) -> tuple[float, str | None]:
    """The largest distance (mm) a vertex of the character's parts can wander through the pins' clearance.

    Parameters
    ----------
    mechanism : Mechanism
        A mechanism that turns a whole revolution.
    clearance : float
        Radial clearance of every pin (mm).
    motor_b_rad : float, optional
        The motor angle of pose b, evaluated besides the ``steps`` even samples.
    steps : int
    at_least : float, optional
        When the part furthest from the ground (:func:`furthest_part`) alone wanders further than this
        (mm), its distance and name are returned: a lower bound of the worst, enough for a caller that
        only asks whether the worst is beyond ``at_least``. The other parts are then not looked at.

    Returns
    -------
    distance : float
        ``inf`` when the motion locks.
    part : str or None
        The part that wanders furthest (None when the motion locks or nothing moves).
    """
    kinematics = prepared(mechanism)  # as the design's verification made it
    motor = np.linspace(0.0, 2.0 * math.pi, steps, endpoint=False)
    if motor_b_rad is not None:
        motor = np.sort(np.append(motor, motor_b_rad % (2.0 * math.pi)))
    trace = kinematics.trace(motor)
    if trace.locked is not None:
        return math.inf, None
    compiled = kinematics.compiled
    parts, vertices = character_parts(mechanism, compiled)
    if not parts:
        return 0.0, None
    jacobian = jacobians(kinematics, trace.angles).factorize()
    if at_least is not None and len(parts) > 1:
        furthest = furthest_part(mechanism, compiled, parts)
        distance, _ = worst_play(jacobian, kinematics.system, compiled, trace.angles, vertices, clearance,
                                 {furthest})
        if distance > at_least:
            return float(distance), compiled.body_ids[furthest]
    # the worst of the parts only (the figure and part of play(..., detailed=parts), without the bars' play or
    # the parts that provably wander less)
    distance, worst = worst_play(jacobian, kinematics.system, compiled, trace.angles, vertices, clearance, parts)
    return float(distance), compiled.body_ids[worst]


#: the fewest parts whose design :func:`wander_beyond` looks at (fewer parts never wander that far, as a rule: the
#: whole figure answers for them)
_BEYOND_PARTS = 16


def wander_beyond(mechanism: Mechanism, tolerance_mm: float, motor_b_rad: float | None, ratio: float) -> bool:
    """Whether :func:`wander_ratio` is certainly beyond ``ratio``, from the part furthest from the ground alone.

    False when that part alone does not show it (or the mechanism has fewer than :data:`_BEYOND_PARTS`
    parts): ask :func:`wander_ratio` then.
    """
    if sum(body.role == "component" for body in mechanism.bodies) < _BEYOND_PARTS:
        return False
    return wander_ratio(mechanism, tolerance_mm, motor_b_rad, beyond=ratio)[0] > ratio


def wander_ratio(mechanism: Mechanism, tolerance_mm: float, motor_b_rad: float | None = None,
                 beyond: float | None = None) -> tuple[float, str | None]:
    """:func:`worst_wander` at :data:`REFERENCE_CLEARANCE`, in pose tolerances (compare with :data:`WANDER_LIMIT`),
    with the part that wanders furthest.

    With ``beyond`` (a ratio), a design whose part furthest from the ground alone wanders more than that
    is answered with that part's ratio, a lower bound of the worst (for a caller that only asks whether
    the ratio is beyond it: a long floppy chain's worst part costs most of the work to find).
    """
    scale = max(tolerance_mm, 1e-9)
    # a relative margin far above rounding: the furthest part's figure, made from its own rows of J^-1, may
    # differ in its last bits from the same part's among all of them
    at_least = None if beyond is None else beyond * scale * (1.0 + 1e-6)
    distance, part = worst_wander(mechanism, REFERENCE_CLEARANCE, motor_b_rad, at_least=at_least)
    return distance / scale, part

"""Can it be built with real pins? Arm-length bounds, hole distances, and the cheapest fix.

Every arm chacra adds (a crank, a rocker's arm K, bar L, the propagator's M
and N, a connector bar) carries a hole at each end, and so does every part
between two of its pins: their centres must be at least
:attr:`chacra.hardware.Hardware.min_hole_distance` apart (5.2 mm for 3 mm
pins in 3.2 mm holes with 2 mm of wall).

How long can an arm be? A point of the child at distance ``rho`` from its
joint, turning by ``theta`` relative to the parent, moves along a chord of
``2 rho sin(theta / 2)``. The arm K that drives it through bar L swings with
the parent's rocker by ``beta``; its end moves along a chord of
``2 K sin(beta / 2)``. Where bar L keeps its direction between the poses
(it translates: the two chords are equal and parallel, the trimmer's
transmission is best), ``K = rho sin(theta / 2) / sin(beta / 2)`` exactly:
:func:`arm_length_bound`. The rocker's swing in the paper's construction
(§5, Fig. 7) follows from the safety angle: bar M makes ``alpha`` with the
line to N's pivot in the far pose and ``pi - alpha`` in the near pose, so in
the frame of the part it turns on it swings by
``beta = pi - 2 alpha + (phi_b - phi_a) - theta_part`` (signed, with the
turn of the line from M's pivot to N's pivot ``phi`` and the part's own turn
``theta_part`` relative to N's part): :func:`rocker_swing`. When that line
barely turns (N's pivot far away compared with how far M's pivot moves)
and the part's turn is small, ``beta`` is close to ``pi - 2 alpha``.
"""

from __future__ import annotations

import cmath
import itertools
import math
from dataclasses import dataclass

import numpy as np

from chacra.hardware import Hardware
from chacra.model import Mechanism

__all__ = ["arm_length_bound", "rocker_swing", "nominal_swing", "HoleGap", "hole_gaps", "short_gaps",
           "shortest_gap", "Fix", "cheapest_fix"]

_SAME_HOLE = 1e-3  # mm: two joint points of one body closer than this are one hole (as fabrication counts)


def arm_length_bound(radius, turn_rad, swing_rad):
    """The driving arm K whose end moves as far as the point it drives: ``rho sin(theta/2) / sin(beta/2)``.

    Parameters
    ----------
    radius : float or ndarray
        ``rho``: distance (mm) from the child's joint to where bar L holds it.
    turn_rad : float or ndarray
        ``theta``: the child's turn relative to the part that carries the arm (radians, either sign).
    swing_rad : float or ndarray
        ``beta``: the swing of the arm (the rocker it is fixed to) between the poses (radians, either sign).

    Returns
    -------
    float or ndarray
        Length (mm) of K with bar L translating between the poses.

    Examples
    --------
    >>> round(float(arm_length_bound(80.0, math.radians(20.0), nominal_swing(math.radians(35.0)))), 1)
    17.0
    """
    return np.abs(radius * np.sin(np.asarray(turn_rad) / 2.0)) / np.abs(np.sin(np.asarray(swing_rad) / 2.0))


def nominal_swing(alpha_rad: float) -> float:
    """The rocker's swing ``pi - 2 alpha`` when the line between the propagator's pivots does not turn."""
    return math.pi - 2.0 * alpha_rad


def rocker_swing(alpha_rad: float, anchor: complex, pivot_a: complex, pivot_b: complex, part_turn_rad: float,
                 side: float) -> float:
    """Exact swing (radians, signed) of bar M relative to the part it turns on, between the poses.

    Parameters
    ----------
    alpha_rad : float
        The safety angle.
    anchor : complex
        ``r``: N's pivot, on the parent (parent frame).
    pivot_a, pivot_b : complex
        ``p``: M's pivot on the part, in pose a and pose b (parent frame).
    part_turn_rad : float
        How far the part turns relative to the parent from pose a to pose b.
    side : float
        +1 or -1: on which side of the line from ``p`` to ``r`` bar M lies (as :func:`propagator`).

    Notes
    -----
    M points at ``alpha`` from ``r - p`` in the far pose (where ``|r - p|`` is largest) and at
    ``pi - alpha`` in the near pose, on the same side: from pose a to pose b it turns, in the parent's
    frame, by ``side (pi - 2 alpha)`` (far pose a) or ``-side (pi - 2 alpha)`` (near pose a), plus the turn
    of ``r - p``; less the part's own turn, that is its swing on the part.
    """
    far_is_a = abs(anchor - pivot_a) > abs(anchor - pivot_b)
    toward_a, toward_b = anchor - pivot_a, anchor - pivot_b
    line_turn = cmath.phase(toward_b / toward_a)
    base = (math.pi - 2.0 * alpha_rad) * side * (1.0 if far_is_a else -1.0)
    return base + line_turn - part_turn_rad


@dataclass(frozen=True)
class HoleGap:
    """The two closest holes of one body.

    Attributes
    ----------
    body, role : str
    distance : float
        Between the two hole centres (mm).
    joints : tuple of str
        A joint through each of the two holes.
    """

    body: str
    role: str
    distance: float
    joints: tuple[str, str]


def hole_gaps(mechanism: Mechanism) -> list[HoleGap]:
    """For every body with two holes or more, its two closest holes (joint points closer than 1 micron are one hole)."""
    points: dict[str, list[tuple[np.ndarray, str]]] = {}
    for joint in mechanism.joints:
        for body, point in ((joint.body_a, joint.point_a), (joint.body_b, joint.point_b)):
            holes = points.setdefault(body, [])
            point = np.asarray(point, dtype=float)
            if all(np.hypot(*(point - other)) > _SAME_HOLE for other, _ in holes):
                holes.append((point, joint.id))
    roles = {body.id: body.role for body in mechanism.bodies}
    gaps = []
    for body, holes in points.items():
        if len(holes) < 2:
            continue
        (first, second) = min(itertools.combinations(holes, 2),
                              key=lambda pair: float(np.hypot(*(pair[0][0] - pair[1][0]))))
        gaps.append(HoleGap(body, roles.get(body, ""), float(np.hypot(*(first[0] - second[0]))),
                            (first[1], second[1])))
    return gaps


def short_gaps(mechanism: Mechanism, hardware: Hardware) -> list[HoleGap]:
    """The bodies whose closest holes are nearer than the hardware allows, shortest first."""
    minimum = hardware.min_hole_distance - 1e-6
    return sorted((g for g in hole_gaps(mechanism) if g.distance < minimum), key=lambda g: g.distance)


def shortest_gap(mechanism: Mechanism) -> HoleGap | None:
    """The two closest holes of any one body of the mechanism (None when no body has two holes)."""
    gaps = hole_gaps(mechanism)
    return min(gaps, key=lambda g: g.distance) if gaps else None


@dataclass(frozen=True)
class Fix:
    """What would make an arm long enough: the turn, the part's size, or the pins.

    Attributes
    ----------
    turn_deg : float or None
        The smallest turn of the child (degrees) that gives a long enough arm, None when no turn up to 170 does.
    scale : float
        How many times larger the parts would have to be drawn.
    pin : float or None
        The largest pin (mm, in half millimetres, with the same clearance and wall) whose holes fit the
        arm, or None when even 1 mm pins do not.
    """

    turn_deg: float | None
    scale: float
    pin: float | None


def cheapest_fix(longest_arm: float, turn_rad: float, hardware: Hardware) -> Fix:
    """The changes that would bring the longest arm found up to the hardware's minimum.

    The arm grows with the chord ``sin(theta / 2)`` and with the size of the drawing; the minimum
    shrinks with the pin (keeping the clearance and the wall).

    Parameters
    ----------
    longest_arm : float
        The longest shortest-arm any candidate reached (mm).
    turn_rad : float
        The child's turn relative to its parent.
    hardware : Hardware
    """
    need = hardware.min_hole_distance
    longest_arm = max(longest_arm, 1e-6)
    chord = abs(math.sin(turn_rad / 2.0)) * need / longest_arm
    turn = math.degrees(2.0 * math.asin(chord)) if chord < math.sin(math.radians(85.0)) else None
    pin = longest_arm - hardware.wall - (hardware.hole - hardware.pin)
    pin = math.floor(pin * 2.0) / 2.0  # pins come in half millimetres
    return Fix(turn, need / longest_arm, pin if pin >= 1.0 else None)

"""Trimmers (§4.2): two bars K and L that limit a connection's motion to the range between the poses.

Bar K turns about ``o`` on the parent, bar L joins K's end to the point ``x``
of the rotor (the child, or its connector's first bar). Where ``|x - o|``
runs monotonically from ``d_a`` to ``d_b``, K and L are collinear at both
ends: ``d_a = L ± K`` and ``d_b = L ∓ K``, so ``K = |d_a - d_b| / 2`` and
``L = (d_a + d_b) / 2``. Driven by the motor through full turns (the crank),
K is stretched out along ``x - o`` in the far pose and folded back in the
near pose. Driven by a rocker that only swings between two known
directions ``e_a``, ``e_b``, K's length follows from L being equal in both
poses: ``|o + K e_a - x_a| = |o + K e_b - x_b|``, linear in K.

Such an arm is fixed to the rocker's bar M at an offset angle ``gamma``
(§5, Fig. 9): ``e = m exp(i gamma)`` with ``m`` M's direction. K and L are
collinear exactly when ``|x - o|`` equals ``K + L`` or ``|K - L|``; with the
distance monotonic between the poses that can only happen at a pose, where
K lies along ``x - o``: at ``gamma_a = arg((x_a - o) / m_a)`` or
``gamma_b = arg((x_b - o) / m_b)`` (or half a turn from them). Between
those bounds, on the side where K keeps the same side of ``x - o`` in both
poses, K and L never become collinear; the paper takes the middle
``(gamma_min + gamma_max) / 2``, as far as possible from either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["trimmer_lengths", "crank_directions", "rocker_arm_length", "ArmOffsets", "arm_offsets",
           "offset_bounds", "offset_bounds_toward"]


def trimmer_lengths(distance_a, distance_b):
    """Crank ``K`` and coupler ``L`` for extreme distances ``d_a``, ``d_b`` (arrays broadcast)."""
    distance_a, distance_b = np.asarray(distance_a, dtype=float), np.asarray(distance_b, dtype=float)
    return 0.5 * np.abs(distance_a - distance_b), 0.5 * (distance_a + distance_b)


def crank_directions(o, x_a, x_b):
    """Unit directions of the crank in pose a and pose b (complex arrays broadcast).

    Stretched toward ``x`` in the pose where ``x`` is farther from ``o``,
    folded away from it in the other. Where ``x`` sits on the crank's axle in
    one pose (``L = K`` there), every direction closes the trimmer in that
    pose: the crank is then folded opposite its direction in the other pose,
    half a motor turn away (and along +1 and -1 when ``x`` is on the axle in both).
    """
    toward_a, toward_b = x_a - o, x_b - o
    distance_a, distance_b = np.abs(toward_a), np.abs(toward_b)
    far_is_a = distance_a > distance_b
    with np.errstate(divide="ignore", invalid="ignore"):  # x on the axle: replaced below
        direction_a = np.where(far_is_a, 1.0, -1.0) * toward_a / distance_a
        direction_b = np.where(far_is_a, -1.0, 1.0) * toward_b / distance_b
    on_axle_a, on_axle_b = distance_a == 0, distance_b == 0
    direction_a = np.where(on_axle_a, np.where(on_axle_b, 1.0, -direction_b), direction_a)
    direction_b = np.where(on_axle_b, -direction_a, direction_b)
    return direction_a, direction_b


def rocker_arm_length(o, direction_a, direction_b, x_a, x_b):
    """Length of K (may be negative: then K points the other way) making L equal in both poses.

    ``|o + K e_a - x_a|^2 = |o + K e_b - x_b|^2`` gives
    ``K = (|v_a|^2 - |v_b|^2) / (2 (e_a . v_a - e_b . v_b))`` with ``v = x - o``.
    Returns NaN where the denominator vanishes.
    """
    v_a, v_b = x_a - o, x_b - o
    numerator = np.abs(v_a) ** 2 - np.abs(v_b) ** 2
    denominator = 2.0 * ((np.conj(direction_a) * v_a).real - (np.conj(direction_b) * v_b).real)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.abs(denominator) > 1e-12, numerator / denominator, np.nan)


@dataclass(frozen=True, eq=False)
class ArmOffsets:
    """The offsets of arm K from the rocker's bar M that keep K and L from ever being collinear.

    All arrays have the broadcast shape of the inputs of :func:`arm_offsets`.

    Attributes
    ----------
    low, high : ndarray
        The bounds ``gamma_min < gamma_max`` (radians, ``high - low < pi``): at ``low`` K lies along
        ``x - o`` (or against it) in one pose, at ``high`` in the other.
    gamma : ndarray
        The middle, ``(low + high) / 2``, wrapped to ``[-pi, pi)``.
    arm : ndarray
        Length of K at ``gamma`` (mm; positive).
    coupler : ndarray
        Length of L at ``gamma`` (mm), equal in both poses.
    finite : ndarray of bool
        Whether K keeps a finite length on the whole interval. Where the
        rocker turns the arm almost as ``x - o`` turns, K's length passes
        through infinity inside the interval and only part of it can be built.
    """

    low: np.ndarray
    high: np.ndarray
    gamma: np.ndarray
    arm: np.ndarray
    coupler: np.ndarray
    finite: np.ndarray


def _wrap(angle):
    return np.mod(np.asarray(angle, dtype=float) + math.pi, 2 * math.pi) - math.pi


def arm_offsets(o, rocker_a, rocker_b, x_a, x_b) -> ArmOffsets:
    """The interval of offsets ``gamma`` of K from M for which K and L are never collinear, and its middle.

    Parameters
    ----------
    o : complex array
        Where K turns with the rocker (the rocker's pivot on the part that carries it).
    rocker_a, rocker_b : complex arrays
        Unit directions of the rocker's bar M in pose a and pose b.
    x_a, x_b : complex arrays
        Where L holds the driven rotor in pose a and pose b.

    All points are in the frame of the part that carries the rocker; arrays
    broadcast. The distance ``|x - o|`` is assumed monotonic between the poses
    (the trimmer's premise, checked when the attachment is chosen).

    Returns
    -------
    ArmOffsets
        K in pose a points along ``rocker_a * exp(1j * gamma)``.

    Notes
    -----
    With ``u = gamma - gamma_a`` and ``delta = gamma_b - gamma_a`` (wrapped to
    ``[-pi, pi)``), K is on the same side of ``x - o`` in both poses when
    ``sin(u) sin(u - delta) > 0``: on ``(gamma_a + max(delta, 0), gamma_a + pi + min(delta, 0))``
    and half a turn from it, an interval of ``pi - |delta|``. Half a turn
    flips the sign of the K given by :func:`rocker_arm_length`, so exactly one
    of the two holds a K of positive length at its middle: that one is returned.
    """
    o, rocker_a, rocker_b, x_a, x_b = (np.asarray(v, dtype=complex) for v in (o, rocker_a, rocker_b, x_a, x_b))
    shape = np.broadcast_shapes(o.shape, rocker_a.shape, rocker_b.shape, x_a.shape, x_b.shape)
    low, high, middle, arm, finite = _offsets(o, rocker_a, rocker_b, x_a, x_b)
    coupler = np.abs(o + arm * rocker_a * np.exp(1j * middle) - x_a)
    low, high, middle, arm, coupler, finite = (np.broadcast_to(v, shape) if np.shape(v) != shape else v
                                               for v in (low, high, middle, arm, coupler, finite))
    return ArmOffsets(low, high, _wrap(middle), arm, coupler, finite)


def offset_bounds(o, rocker_a, rocker_b, x_a: np.ndarray, x_b: np.ndarray):
    """The bounds of :func:`arm_offsets` and whether K stays finite between them, for arrays of points.

    The same values as ``arm_offsets(...).low``, ``.high`` and ``.finite``, without the rest: ``o``,
    ``rocker_a`` and ``rocker_b`` are complex scalars, ``x_a`` and ``x_b`` complex arrays (n,).

    Returns
    -------
    low, high : ndarray (n,)
    finite : ndarray of bool (n,)
    """
    low, high, _, _, finite = _offsets(o, rocker_a, rocker_b, x_a, x_b)
    return low, high, finite


def offset_bounds_toward(toward_a: np.ndarray, toward_b: np.ndarray, numerator: np.ndarray, distance_a: np.ndarray,
                         distance_b: np.ndarray, rocker_a, rocker_b):
    """:func:`offset_bounds` from what the caller already has of its points: the same values.

    ``toward_a = x_a - o``, ``toward_b = x_b - o``, ``numerator = distance_a ** 2 - distance_b ** 2``,
    ``distance_a = np.abs(toward_a)`` and ``distance_b = np.abs(toward_b)`` (arrays (n,)).
    """
    low, high, _, _, finite = _offsets_toward(toward_a, toward_b, distance_a, distance_b, numerator, rocker_a,
                                              rocker_b)
    return low, high, finite


def _offsets(o, rocker_a, rocker_b, x_a, x_b):
    """low, high, middle (not wrapped), arm at the middle and finite, as described in :func:`arm_offsets`."""
    toward_a, toward_b = x_a - o, x_b - o
    distance_a, distance_b = np.abs(toward_a), np.abs(toward_b)
    return _offsets_toward(toward_a, toward_b, distance_a, distance_b, distance_a ** 2 - distance_b ** 2, rocker_a,
                           rocker_b)


def _offsets_toward(toward_a, toward_b, distance_a, distance_b, numerator, rocker_a, rocker_b):
    """:func:`_offsets` from the points less ``o``, their lengths and ``distance_a ** 2 - distance_b ** 2``."""
    ratio_a, ratio_b = toward_a / rocker_a, toward_b / rocker_b
    gamma_a, gamma_b = np.arctan2(ratio_a.imag, ratio_a.real), np.arctan2(ratio_b.imag, ratio_b.real)
    delta = np.mod(gamma_b - gamma_a + math.pi, 2 * math.pi) - math.pi  # _wrap
    low = gamma_a + np.maximum(delta, 0.0)
    high = gamma_a + np.pi + np.minimum(delta, 0.0)
    middle = 0.5 * (low + high)
    # rocker_arm_length at offset gamma, what does not depend on gamma computed once (numerator: the caller's)

    def arm_at(gamma):
        turn = np.exp(1j * gamma)
        denominator = 2.0 * ((np.conj(rocker_a * turn) * toward_a).real - (np.conj(rocker_b * turn) * toward_b).real)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(np.abs(denominator) > 1e-12, numerator / denominator, np.nan)

    # K < 0 in the middle: the arm that works there points the other way, on the opposite interval
    first = arm_at(middle)
    flip = first < 0
    if flip.any():
        low, high, middle = (np.where(flip, v + np.pi, v) for v in (low, high, middle))
        arm = np.where(flip, arm_at(middle), first)  # unchanged where not flipped
    else:
        arm = first
    # K's length is (|v_a|^2 - |v_b|^2) / (2 f(gamma)) with f sinusoidal: it stays finite over the
    # interval (shorter than half a turn) exactly when f keeps its sign at both ends (f / 2 here: the same sign)
    at_low = distance_a * np.cos(low - gamma_a) - distance_b * np.cos(low - gamma_b)
    at_high = distance_a * np.cos(high - gamma_a) - distance_b * np.cos(high - gamma_b)
    finite = np.isfinite(arm) & (np.sign(at_low) == np.sign(at_high)) & (np.abs(delta) < np.pi)
    return low, high, middle, arm, finite

"""Connectors (§4.1): the two-bar couplings that leave one degree of freedom between two parts.

A pin sits at the pole of the child's displacement relative to the parent
(the one point that does not move between pose a and pose b), when that
pole lies in both regions. Otherwise two bars join the parts: for a point
``A`` of the child, a parent pivot ``G`` on the perpendicular bisector of
A's two positions is the same distance from both, so the bar ``GA`` carries
``A`` exactly from pose a to pose b. Two such bars make a four-bar linkage
whose coupler is the child: a *parallel* coupling when the bars do not
cross, a *cross* coupling when they do. Each candidate is simulated from
pose a to pose b and kept only when it gets there on its assembly branch,
without passing a toggle position.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import shapely

from chacra.geometry import regular_samples
from chacra.model import Character, Connection
from chacra.synthesis.frames import Frame, apply, compose, frame_of, invert, to_complex
from chacra.synthesis.regions import ConnectionRegions, connection_regions

__all__ = ["Connector", "relative_frames", "find_connectors", "connector_frames", "bar_tip_path"]

_TRANSLATION_SWEEP = math.radians(0.05)  # below this relative rotation the motion is a translation
_REGION_SAMPLES = 36  # sample points per region for two-bar couplings
_PATH_SAMPLES = 24  # configurations checked between the poses
_MIN_BAR = 4.0  # mm: shorter bars cannot carry two pin holes
_MIN_SPACING = 6.0  # mm between the two bars' ends
_EXACT = 1e-6  # mm


@dataclass(frozen=True)
class Connector:
    """A coupling between ``parent`` and ``child``.

    Points ``pivot`` and ``second_pivot`` are in the parent's sketch frame,
    ``tip`` and ``second_tip`` in the child's. For a pin, ``pivot`` and ``tip``
    are the pin centre in both frames. For two bars, bar 1 joins ``pivot`` to
    ``tip`` and bar 2 joins ``second_pivot`` to ``second_tip``.

    Attributes
    ----------
    kind : str
        ``"pin"``, ``"parallel"`` or ``"cross"``.
    sweep : float
        Rotation (radians) of the rotor from pose a to pose b: the child
        itself about the pin, or bar 1 about its pivot.
    branch : float
        Assembly branch of the four-bar (+1 or -1); 0 for a pin.
    margin_deg : float
        Smallest transmission angle at bar 2 between the poses (90 for a pin).
    error_mm : float
        How far from pose b the connector brings the child (0 when exact).
    """

    kind: str
    parent: str
    child: str
    pivot: complex
    tip: complex
    sweep: float
    second_pivot: complex | None = None
    second_tip: complex | None = None
    branch: float = 0.0
    margin_deg: float = 90.0
    error_mm: float = 0.0


def relative_frames(character: Character, connection: Connection) -> tuple[Frame, Frame]:
    """The child's sketch frame in the parent's sketch frame, in pose a and in pose b."""
    frames = []
    for pose in ("a", "b"):
        parent = frame_of(character.transform(connection.parent, pose))
        child = frame_of(character.transform(connection.child, pose))
        frames.append(compose(invert(parent), child))
    return frames[0], frames[1]


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _covers(region, points: np.ndarray, tolerance: float = 1e-6) -> np.ndarray:
    points = np.atleast_1d(points)
    inside = shapely.contains_xy(region, points.real, points.imag)
    if not inside.all():
        near = shapely.distance(region, shapely.points(points.real, points.imag)) <= tolerance
        inside = inside | near
    return inside


def _pin(connection: Connection, regions: ConnectionRegions, frame_a: Frame, frame_b: Frame):
    """The pin at the pole, or None with the pole (or None for a translation)."""
    sweep = _wrap(cmath.phase(frame_b[0] / frame_a[0]))
    if abs(sweep) < _TRANSLATION_SWEEP:
        return None, None
    # the displacement x -> Db(Da^-1(x)) in the parent frame is z x + t; its fixed point is t / (1 - z)
    rotation, translation = compose(frame_b, invert(frame_a))
    pole = translation / (1 - rotation)
    tip = apply(invert(frame_a), pole)
    if _covers(regions.parent, np.array([pole]))[0] and _covers(regions.child, np.array([tip]))[0]:
        return Connector("pin", connection.parent, connection.child, complex(pole), complex(tip), sweep), pole
    return None, pole


@lru_cache(maxsize=256)
def _region_samples(child_wkb: bytes, parent_wkb: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Regular samples of both regions (complex), cached: while a person drags, the regions stay put."""
    child, parent = shapely.from_wkb(child_wkb), shapely.from_wkb(parent_wkb)
    return to_complex(_samples(child, _REGION_SAMPLES)), to_complex(_samples(parent, 4 * _REGION_SAMPLES))


def _bars(regions: ConnectionRegions, frame_a: Frame, frame_b: Frame):
    """Exact bars: child points with a parent pivot on their bisector, inside the parent region.

    Returns arrays (n,) of pivots (parent frame), tips (child frame), tip positions in poses a and b
    (parent frame).
    """
    child_points, parent_points = _region_samples(shapely.to_wkb(regions.child), shapely.to_wkb(regions.parent))
    at_a, at_b = apply(frame_a, child_points), apply(frame_b, child_points)
    middle = 0.5 * (at_a + at_b)
    chord = at_b - at_a
    length = np.abs(chord)
    moving = length > 1e-9
    child_points, at_a, at_b, middle, chord, length = (v[moving] for v in (child_points, at_a, at_b, middle, chord, length))
    along = 1j * chord / length  # bisector direction
    spacing = math.sqrt(max(regions.parent.area, 1e-9) / max(len(parent_points), 1))
    offset = parent_points[None, :] - middle[:, None]
    across = (offset * np.conj(chord / length)[:, None]).real  # distance from the bisector
    near = np.abs(across) <= 0.5 * spacing
    rows, columns = np.nonzero(near)
    pivots = middle[rows] + along[rows] * (offset[rows, columns] * np.conj(along[rows])).real
    keep = _covers(regions.parent, pivots) if len(pivots) else np.zeros(0, dtype=bool)
    rows, pivots = rows[keep], pivots[keep]
    reach = np.abs(pivots - at_a[rows])
    keep = reach >= _MIN_BAR
    rows, pivots = rows[keep], pivots[keep]
    return pivots, child_points[rows], at_a[rows], at_b[rows]


def _samples(region, count: int) -> np.ndarray:
    geometry = region if region.geom_type == "Polygon" else max(getattr(region, "geoms", [region]),
                                                                 key=lambda g: g.area)
    if geometry.is_empty or geometry.area <= 0:
        return np.zeros((0, 2))
    return regular_samples(np.asarray(geometry.exterior.coords)[:-1], count)


def bar_tip_path(pivot, tip_a, second_pivot, second_tip_a, sweeps: np.ndarray, branch):
    """Four-bar positions for bar 1 turned by ``sweeps`` from pose a.

    All points in the parent frame; arrays broadcast, ``sweeps`` shape (..., K).

    Returns
    -------
    tip, second_tip : complex arrays (..., K)
    height_squared : ndarray (..., K)
        Negative where the linkage cannot close.
    sine : ndarray (..., K)
        Sine of the transmission angle at the second tip.
    """
    coupler = np.abs(second_tip_a - tip_a)
    rocker = np.abs(second_tip_a - second_pivot)
    tip = pivot + np.exp(1j * sweeps) * (tip_a - pivot)
    span = second_pivot - tip
    span_squared = np.abs(span) ** 2
    along = 0.5 + 0.5 * (coupler ** 2 - rocker ** 2) / span_squared
    height_squared = coupler ** 2 / span_squared - along ** 2
    height = np.sqrt(np.maximum(height_squared, 0.0))
    second_tip = tip + span * (along + 1j * branch * height)
    sine = span_squared * height / (coupler * rocker)
    return tip, second_tip, height_squared, sine


def _branch(tip_a, second_pivot, second_tip_a):
    return np.where(((np.conj(second_pivot - tip_a) * (second_tip_a - tip_a)).imag) >= 0, 1.0, -1.0)


def _crossing(p1, q1, p2, q2) -> np.ndarray:
    """Whether segments p1-q1 and p2-q2 cross (arrays of complex)."""
    def side(a, b, c):
        return ((np.conj(b - a) * (c - a)).imag)
    return (side(p1, q1, p2) * side(p1, q1, q2) < 0) & (side(p2, q2, p1) * side(p2, q2, q1) < 0)


def _two_bar_connectors(connection: Connection, regions: ConnectionRegions, frame_a: Frame, frame_b: Frame,
                        rng: np.random.Generator, pairs: int, min_transmission_deg: float) -> list[Connector]:
    pivots, tips, at_a, at_b = _bars(regions, frame_a, frame_b)
    count = len(pivots)
    if count < 2:
        return []
    first = rng.integers(0, count, size=pairs)
    second = rng.integers(0, count, size=pairs)
    keep = (np.abs(tips[first] - tips[second]) >= _MIN_SPACING) & (np.abs(pivots[first] - pivots[second]) >= 1e-3)
    first, second = first[keep], second[keep]
    if not len(first):
        return []
    sweep = np.angle((at_b[first] - pivots[first]) / (at_a[first] - pivots[first]))
    branch = _branch(at_a[first], pivots[second], at_a[second])
    fractions = np.linspace(0.0, 1.0, _PATH_SAMPLES + 1)
    _, second_tip, height, sine = bar_tip_path(pivots[first][:, None], at_a[first][:, None],
                                               pivots[second][:, None], at_a[second][:, None],
                                               sweep[:, None] * fractions[None, :], branch[:, None])
    arrives = np.abs(second_tip[:, -1] - at_b[second]) < 1e-6 * (1 + np.abs(at_b[second]))
    closes = height.min(axis=1) > 0
    margin = np.degrees(np.arcsin(np.clip(sine.min(axis=1), 0, 1)))
    good = arrives & closes & (margin >= min_transmission_deg) & (np.abs(sweep) > 1e-3)
    crossing = _crossing(pivots[first], at_a[first], pivots[second], at_a[second])
    found = []
    for k in np.nonzero(good)[0]:
        kind = "cross" if crossing[k] else "parallel"
        found.append(Connector(kind, connection.parent, connection.child, complex(pivots[first[k]]),
                               complex(tips[first[k]]), float(sweep[k]), complex(pivots[second[k]]),
                               complex(tips[second[k]]), float(branch[k]), float(margin[k])))
    found.sort(key=_two_bar_rank)
    return found


def _two_bar_rank(connector: Connector) -> float:
    """Lower is better: good transmission, and a first bar that turns little (a trimmer can drive it)."""
    sweep_deg = math.degrees(abs(connector.sweep))
    return -min(connector.margin_deg, 60.0) + max(sweep_deg - 40.0, 0.0)


def find_connectors(character: Character, connection: Connection, *, rng: np.random.Generator | None = None,
                    pairs: int = 400, min_transmission_deg: float = 20.0, regions: ConnectionRegions | None = None,
                    two_bars: bool = True):
    """Candidate connectors for one connection, best first, with what was found about the motion.

    Returns
    -------
    connectors : list of Connector
        The exact pin first when the pole lies in both regions, then two-bar couplings by margin.
    pole : complex or None
        The pole of the relative displacement (parent frame), None for a pure translation.
    """
    rng = rng if rng is not None else np.random.default_rng(0)
    regions = regions if regions is not None else connection_regions(character, connection)
    frame_a, frame_b = relative_frames(character, connection)
    pin, pole = _pin(connection, regions, frame_a, frame_b)
    found = [pin] if pin is not None else []
    if two_bars or pin is None:
        found += _two_bar_connectors(connection, regions, frame_a, frame_b, rng, pairs, min_transmission_deg)
    return found, pole


def connector_frames(connector: Connector, frame_a: Frame, sweeps: np.ndarray) -> Frame:
    """The child's frame in the parent frame when the rotor has turned by ``sweeps`` (array) from pose a."""
    turn = np.exp(1j * np.asarray(sweeps, dtype=float))
    if connector.kind == "pin":
        rotation = turn * frame_a[0]
        return rotation, connector.pivot + turn * (frame_a[1] - connector.pivot)
    tip_a, second_tip_a = apply(frame_a, connector.tip), apply(frame_a, connector.second_tip)
    tip, second_tip, _, _ = bar_tip_path(connector.pivot, tip_a, connector.second_pivot, second_tip_a,
                                         np.asarray(sweeps, dtype=float), connector.branch)
    rotation = (second_tip - tip) / (connector.second_tip - connector.tip)
    return rotation, tip - rotation * connector.tip

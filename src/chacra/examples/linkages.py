"""Classic linkages as mechanisms, for tests, benchmarks and the first demo."""

from __future__ import annotations

import math

import numpy as np

from chacra.geometry import Transform, circle_intersection
from chacra.model import Mechanism, MechanismBuilder

__all__ = ["four_bar", "jansen_leg", "gear_pair", "geared_coupler", "braced_four_bar", "JANSEN_LENGTHS"]

#: Theo Jansen's "holy numbers" (mm): crank m, fixed offsets a and l, links b..k.
JANSEN_LENGTHS = {"a": 38.0, "b": 41.5, "c": 39.3, "d": 40.1, "e": 55.8, "f": 39.4, "g": 36.7,
                  "h": 65.7, "i": 49.0, "j": 50.0, "k": 61.9, "l": 7.8, "m": 15.0}


def _frame_outline(points) -> np.ndarray:
    """A plate around the ground pivots, shape (4, 2)."""
    points = np.asarray(points, dtype=float)
    low, high = points.min(axis=0) - 10.0, points.max(axis=0) + 10.0
    return np.array([[low[0], low[1]], [high[0], low[1]], [high[0], high[1]], [low[0], high[1]]])


def four_bar(crank: float, coupler: float, rocker: float, frame: float, input_deg: float = 0.0,
             branch: float = 1.0) -> Mechanism:
    """A four-bar linkage: ground pivots at (0, 0) and (frame, 0), the motor turning the crank.

    Parameters
    ----------
    crank, coupler, rocker, frame : float
        Link lengths (mm).
    input_deg : float
        Crank angle in pose A, from the x axis.
    branch : float
        +1 for the assembly with the coupler-rocker pin above the line from
        the crank tip to the rocker pivot, -1 below.
    """
    pivot, rocker_pivot = np.zeros(2), np.array([frame, 0.0])
    tip = crank * np.array([math.cos(math.radians(input_deg)), math.sin(math.radians(input_deg))])
    elbow = circle_intersection(tip, coupler, rocker_pivot, rocker, branch)
    if elbow is None:
        raise ValueError("the four-bar cannot be assembled at that crank angle")
    builder = MechanismBuilder("four-bar", ground="frame")
    builder.add_body("frame", "component", Transform(), Transform(), outline=_frame_outline([pivot, rocker_pivot]))
    builder.add_bar("crank", "crank", pivot, tip)
    builder.add_bar("coupler", "coupler", tip, elbow)
    builder.add_bar("rocker", "rocker", rocker_pivot, elbow)
    builder.motor(builder.pin("frame", "crank", pivot, "motor"))
    builder.pin("crank", "coupler", tip, "crank-coupler")
    builder.pin("coupler", "rocker", elbow, "coupler-rocker")
    builder.pin("frame", "rocker", rocker_pivot, "rocker-frame")
    return builder.build()


def jansen_leg(input_deg: float = 0.0) -> Mechanism:
    """Theo Jansen's leg: a crank, six bars and two rigid triangles (the foot is the lower triangle).

    The crank axle is at (0, 0) and the fixed pivot at (-a, -l); with the
    crank at ``input_deg`` = 90 the foot is at (-7.69, -90.39), as published,
    and over a turn it traces a path about 67.9 mm long and 22.5 mm high.
    """
    n = JANSEN_LENGTHS
    axle, fixed = np.zeros(2), np.array([-n["a"], -n["l"]])
    tip = n["m"] * np.array([math.cos(math.radians(input_deg)), math.sin(math.radians(input_deg))])
    # the assembly of Jansen's leg: the upper joint above and the lower joint below the crank, the knee
    # outside and the foot hanging below the axle (the other branches give a leg folded up over the axle)
    upper = circle_intersection(tip, n["j"], fixed, n["b"], -1.0)
    lower = circle_intersection(tip, n["k"], fixed, n["c"], 1.0)
    back = circle_intersection(upper, n["e"], fixed, n["d"], -1.0)
    knee = circle_intersection(back, n["f"], lower, n["g"], -1.0)
    foot = circle_intersection(knee, n["h"], lower, n["i"], -1.0)
    builder = MechanismBuilder("jansen-leg", ground="frame")
    builder.add_body("frame", "component", Transform(), Transform(), outline=_frame_outline([axle, fixed]))
    builder.add_bar("crank", "crank", axle, tip)
    builder.add_bar("upper-bar", "bar", tip, upper)
    builder.add_bar("lower-bar", "bar", tip, lower)
    builder.add_bar("hip-bar", "bar", fixed, lower)
    builder.add_bar("back-triangle", "rocker", fixed, upper)
    builder.add_bar("knee-bar", "bar", back, knee)
    builder.add_bar("foot", "component", lower, foot, lower, foot, outline_world=np.array([lower, knee, foot]))
    builder.motor(builder.pin("frame", "crank", axle, "motor"))
    builder.pin("crank", "upper-bar", tip)
    builder.pin("crank", "lower-bar", tip)
    builder.pin("upper-bar", "back-triangle", upper)
    builder.pin("back-triangle", "frame", fixed)
    builder.pin("lower-bar", "hip-bar", lower)
    builder.pin("hip-bar", "frame", fixed)
    builder.pin("back-triangle", "knee-bar", back)
    builder.pin("knee-bar", "foot", knee)
    builder.pin("foot", "hip-bar", lower)
    return builder.build()


def gear_pair(ratio: float = -0.5, distance: float = 60.0) -> Mechanism:
    """Two gears on a plate: the motor turns the first, the second turns ``ratio`` times as much
    and drives a crank-rocker through a pin 20 mm off its centre."""
    builder = MechanismBuilder("gear-pair", ground="plate")
    eccentric, elbow, pivot = [distance + 20.0, 0.0], [distance + 20.0, 30.0], [distance + 50.0, 0.0]
    builder.add_body("plate", "component", Transform(), Transform(),
                     outline=_frame_outline([[0.0, 0.0], pivot]))
    builder.add_body("driver", "gear", Transform(0.0, (0.0, 0.0)))
    builder.add_body("driven", "gear", Transform(0.0, (distance, 0.0)))
    builder.add_bar("coupler", "bar", eccentric, elbow)
    builder.add_bar("rocker", "rocker", pivot, elbow)
    motor = builder.pin("plate", "driver", [0.0, 0.0], "motor")
    driven = builder.pin("plate", "driven", [distance, 0.0], "driven-axle")
    builder.motor(motor)
    builder.gear(motor, driven, ratio)
    builder.pin("driven", "coupler", eccentric)
    builder.pin("coupler", "rocker", elbow)
    builder.pin("plate", "rocker", pivot)
    return builder.build()


def geared_coupler() -> Mechanism:
    """A crank-rocker whose coupler carries a gear, turned through a gear pair on the motor joint."""
    builder = MechanismBuilder("geared-coupler", ground="frame")
    tip, pivot = np.array([20.0, 0.0]), np.array([50.0, 0.0])
    elbow = circle_intersection(tip, 50.0, pivot, 40.0, 1.0)
    middle = 0.5 * (tip + elbow)
    builder.add_body("frame", "component", Transform(), Transform(), outline=[[-10, -10], [60, -10], [60, 10], [-10, 10]])
    builder.add_bar("crank", "crank", [0.0, 0.0], tip)
    builder.add_bar("coupler", "coupler", tip, elbow)
    builder.add_bar("rocker", "rocker", pivot, elbow)
    builder.add_body("gear", "gear", Transform(0.0, tuple(middle)))
    motor = builder.pin("frame", "crank", [0.0, 0.0], "motor")
    builder.motor(motor)
    builder.pin("crank", "coupler", tip)
    builder.pin("coupler", "rocker", elbow)
    builder.pin("frame", "rocker", pivot)
    builder.gear(motor, builder.pin("coupler", "gear", middle, "gear-axle"), 2.0)
    return builder.build()


def braced_four_bar() -> Mechanism:
    """A crank-rocker whose coupler is also pinned to the frame through a brace: no motion left."""
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0)
    builder = MechanismBuilder("braced", ground="frame")
    for body in mechanism.bodies:
        builder.add_body(body.id, body.role, body.pose_a, body.pose_b, body.outline)
    builder.joints = list(mechanism.joints)
    middle = 0.5 * (mechanism.body("coupler").pose_a.apply([0.0, 0.0]) + mechanism.body("rocker").pose_a.apply([40.0, 0.0]))
    builder.add_bar("brace", "bar", [25.0, -20.0], middle)
    builder.pin("frame", "brace", [25.0, -20.0])
    builder.pin("brace", "coupler", middle)
    builder.motor(mechanism.motor)
    return builder.build()

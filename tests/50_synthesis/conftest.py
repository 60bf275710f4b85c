"""Characters built by hand for the synthesis tests.

Every helper is exposed as a fixture that returns a function, so the test
modules (imported with ``--import-mode=importlib``) need no shared import.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from chacra.geometry import Transform
from chacra.model import Character, Component, Connection


def rect(x0, y0, x1, y1) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def square(centre, half: float) -> np.ndarray:
    x, y = centre
    return rect(x - half, y - half, x + half, y + half)


def rotation_about(point, degrees: float) -> Transform:
    """The rigid motion turning the plane by ``degrees`` about ``point`` (world)."""
    turn = cmath.exp(1j * math.radians(degrees))
    centre = complex(*point)
    shift = centre - turn * centre
    return Transform(degrees, (shift.real, shift.imag))


def two_parts(pose_b: Transform, *, parent_region=None, child_region=None, half: float = 10.0,
              centre=(100.0, 0.0), child_pose_a: Transform | None = None, explicit: bool = True) -> Character:
    """A base plate (0..100 x -30..30) and an arm (90..180 x -10..10), both drawn in the world.

    ``pose_b`` is the arm's transform in pose b when ``child_pose_a`` is None; otherwise the arm is drawn
    in its own sketch frame (its pose a is ``child_pose_a``) and ``pose_b`` is applied after pose a.
    Regions are squares of half side ``half`` around ``centre`` (world, pose a) unless given.
    """
    base = Component("base", rect(0, -30, 100, 30))
    arm_outline = rect(90, -10, 180, 10)
    pose_a = {}
    if child_pose_a is not None:
        inverse = child_pose_a.inverse()
        arm_outline = inverse.apply(arm_outline)
        pose_a["arm"] = child_pose_a
        pose_b = pose_b.compose(child_pose_a)
    arm = Component("arm", arm_outline)
    if explicit:
        parent_region = square(centre, half) if parent_region is None else parent_region
        if child_region is None:
            child_region = square(centre, half)
            if child_pose_a is not None:
                child_region = child_pose_a.inverse().apply(child_region)
    connection = Connection("base", "arm", parent_region, child_region)
    return Character("two-parts", "base", (base, arm), (connection,), pose_a, {"arm": pose_b})


def _link_outline(start, end, width: float, shape: int) -> np.ndarray:
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = (end - start) / np.linalg.norm(end - start)
    normal = np.array([-axis[1], axis[0]])
    a, b = start - 8 * axis, end + 8 * axis
    if shape == 0:  # a bar
        points = [a - width * normal, b - width * normal, b + width * normal, a + width * normal]
    elif shape == 1:  # tapered
        points = [a - width * normal, b - 0.6 * width * normal, b + 0.6 * width * normal, a + width * normal]
    else:  # a hexagon, widest in the middle
        middle = 0.5 * (a + b)
        points = [a - 0.7 * width * normal, middle - 1.2 * width * normal, b - 0.7 * width * normal,
                  b + 0.7 * width * normal, middle + 1.2 * width * normal, a + 0.7 * width * normal]
    return np.array(points)


def random_chain(seed: int, count: int | None = None, turn_range=(15.0, 40.0), region: float = 14.0,
                 length_range=(45.0, 90.0),
                 sketched: bool = False) -> Character:
    """A random serial character: a pentagonal root and ``count - 1`` links of random shape and length.

    In pose b each link turns by a random angle (magnitude in ``turn_range``, random sign, so within
    -25..25 degrees) about its pin, carrying its children. With ``sketched`` every link is drawn in a
    sketch frame of its own (pose a is not the identity).
    """
    rng = np.random.default_rng(seed)
    count = int(rng.integers(2, 7)) if count is None else count
    root = np.array([[0, 0], [120, 0], [130, 50], [60, 80], [-10, 50]], float)
    components = [Component("root", root)]
    connections, pins, turns, parents, drawn = [], {}, {}, {}, {}
    start, direction, previous = np.array([110.0, 50.0]), rng.uniform(0, math.pi), "root"
    for i in range(1, count):
        length, width = rng.uniform(*length_range), rng.uniform(8, 16)
        end = start + length * np.array([math.cos(direction), math.sin(direction)])
        part = f"part{i}"
        drawn[part] = (_link_outline(start, end, width, int(rng.integers(0, 3))), square(start, region),
                       square(start, region))
        connections.append((previous, part))
        turn = rng.uniform(*turn_range) * rng.choice([-1.0, 1.0])
        pins[part], turns[part], parents[part] = complex(*start), math.radians(turn), previous
        previous, start = part, end
        direction += rng.uniform(-0.6, 0.6)
    frames = {"root": (1 + 0j, 0j)}
    for part in pins:
        parent_rotation, parent_translation = frames[parents[part]]
        pin = parent_translation + parent_rotation * pins[part]
        rotation = parent_rotation * cmath.exp(1j * turns[part])
        frames[part] = (rotation, pin - rotation * pins[part])
    pose_a, pose_b = {}, {}
    sketch = {}
    for part in pins:
        sketch[part] = (Transform(float(rng.uniform(-180, 180)), tuple(rng.uniform(-50, 50, 2)))
                        if sketched else Transform())
        rotation, translation = frames[part]
        world_b = Transform(math.degrees(cmath.phase(rotation)), (translation.real, translation.imag))
        pose_b[part] = world_b.compose(sketch[part])
        if sketched:
            pose_a[part] = sketch[part]
    for part, (outline, _, _) in drawn.items():
        components.append(Component(part, sketch[part].inverse().apply(outline)))
    built = []
    for parent, child in connections:
        _, parent_square, child_square = drawn[child]
        parent_region = parent_square if parent == "root" else sketch[parent].inverse().apply(parent_square)
        built.append(Connection(parent, child, parent_region, sketch[child].inverse().apply(child_square)))
    return Character(f"random-{seed}", "root", tuple(components), tuple(built), pose_a, pose_b)


@pytest.fixture(scope="session")
def make_two_parts():
    return two_parts


@pytest.fixture(scope="session")
def make_random_chain():
    return random_chain


@pytest.fixture(scope="session")
def turn_about():
    return rotation_about


@pytest.fixture(scope="session")
def make_square():
    return square

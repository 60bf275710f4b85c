"""Built-in characters: each designs and verifies in the tests.

Parts are drawn where they sit in pose a (their sketch frame is the world);
pose b turns every part about its pin by the angle given, carrying its
children along.
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from chacra.geometry import Transform
from chacra.model import Character, Component, Connection

__all__ = ["EXAMPLES", "example", "example_names"]


def _square(centre, half: float) -> np.ndarray:
    x, y = centre
    return np.array([[x - half, y - half], [x + half, y - half], [x + half, y + half], [x - half, y + half]])


def _posed(name: str, root: tuple, parts: list[tuple], colors: dict[str, str] | None = None,
           region: float = 14.0) -> Character:
    """A character from ``root = (id, outline)`` and ``parts = [(id, outline, parent, pin, turn_deg)]``."""
    colors = colors or {}
    components = [Component(root[0], np.asarray(root[1], dtype=float), color=colors.get(root[0]))]
    connections, turns, pins, parent_of = [], {}, {}, {}
    for part_id, outline, parent, pin, turn in parts:
        components.append(Component(part_id, np.asarray(outline, dtype=float), color=colors.get(part_id)))
        connections.append(Connection(parent, part_id, _square(pin, region), _square(pin, region)))
        turns[part_id], pins[part_id], parent_of[part_id] = math.radians(turn), complex(*pin), parent
    frames = {root[0]: (1 + 0j, 0j)}
    for part_id, *_ in parts:  # parents come first
        parent_rotation, parent_translation = frames[parent_of[part_id]]
        pin = parent_translation + parent_rotation * pins[part_id]  # where the pin is in pose b
        rotation = parent_rotation * cmath.exp(1j * turns[part_id])
        frames[part_id] = (rotation, pin - rotation * pins[part_id])
    pose_b = {part_id: Transform(math.degrees(cmath.phase(r)), (t.real, t.imag))
              for part_id, (r, t) in frames.items() if part_id != root[0]}
    return Character(name, root[0], tuple(components), tuple(connections), {}, pose_b)


def excavator() -> Character:
    """The paper's Excavator: cab, boom, stick and bucket."""
    cab = [[0, 0], [140, 0], [140, 55], [100, 55], [92, 100], [15, 100], [0, 60]]
    boom = [[105, 35], [125, 30], [205, 95], [275, 118], [272, 134], [195, 116], [110, 60]]
    stick = [[255, 115], [275, 110], [312, 20], [298, 12]]
    bucket = [[292, 8], [318, 22], [335, -18], [300, -40], [280, -22]]
    return _posed("Excavator", ("cab", cab), [
        ("boom", boom, "cab", (118, 45), 18.0),
        ("stick", stick, "boom", (265, 122), -28.0),
        ("bucket", bucket, "stick", (305, 16), 45.0),
    ], {"cab": "#f0c05a", "boom": "#e8a33d", "stick": "#d98b2b", "bucket": "#8a6d4b"})


def dragon_neck() -> Character:
    """The paper's Dragon neck: a body and five neck pieces up to the head (6 rigid parts)."""
    body = [[0, 0], [160, 0], [170, 40], [120, 80], [40, 85], [0, 50]]
    parts, previous, start = [], "body", np.array([140.0, 60.0])
    direction = math.radians(60)
    names = ["neck1", "neck2", "neck3", "neck4", "head"]
    for i, name in enumerate(names):
        length = 70.0 if name != "head" else 90.0
        axis = np.array([math.cos(direction), math.sin(direction)])
        normal = np.array([-axis[1], axis[0]])
        end = start + length * axis
        width = 16.0 - 1.5 * i
        outline = [start - 8 * axis - width * normal, end + 8 * axis - 0.7 * width * normal,
                   end + 8 * axis + 0.7 * width * normal, start - 8 * axis + width * normal]
        if name == "head":
            outline = [start - 8 * axis - width * normal, end - 0.4 * width * normal + 10 * axis,
                       end + 1.6 * width * normal, start - 8 * axis + width * normal]
        parts.append((name, [list(p) for p in outline], previous, tuple(start), 22.0 if i % 2 == 0 else -20.0))
        previous, start = name, end
        direction -= math.radians(22)
    colors = {"body": "#5aa469", "head": "#d35d47"}
    return _posed("Dragon neck", ("body", body), parts, colors)


def fish_tail() -> Character:
    """A fish whose tail swishes: body and three tail pieces, the last a fin."""
    body = [[0, 0], [60, -35], [150, -30], [190, 0], [150, 30], [60, 35]]
    tail1 = [[-5, -22], [-55, -16], [-55, 16], [-5, 22]]
    tail2 = [[-50, -14], [-95, -10], [-95, 10], [-50, 14]]
    fin = [[-90, -8], [-150, -45], [-130, 0], [-150, 45], [-90, 8]]
    return _posed("Fish tail", ("body", body), [
        ("tail1", tail1, "body", (0, 0), 20.0),
        ("tail2", tail2, "tail1", (-52, 0), 24.0),
        ("fin", fin, "tail2", (-92, 0), 20.0),
    ], {"body": "#4f9dd9", "tail1": "#3f86c4", "tail2": "#2f6fae", "fin": "#e07b39"})


def nodding_bird() -> Character:
    """A bird that bends its neck and nods: body, neck and head."""
    body = [[0, 0], [110, -10], [150, 20], [120, 60], [40, 60], [-30, 40]]
    neck = [[105, 40], [125, 40], [150, 120], [132, 125]]
    head = [[128, 112], [160, 108], [195, 118], [165, 140], [135, 142]]
    return _posed("Nodding bird", ("body", body), [
        ("neck", neck, "body", (115, 48), -15.0),
        ("head", head, "neck", (141, 118), -30.0),
    ], {"body": "#7f6fb5", "neck": "#9a8bd0", "head": "#e6b33d"})


EXAMPLES = {"excavator": excavator, "dragon-neck": dragon_neck, "fish-tail": fish_tail,
            "nodding-bird": nodding_bird}


def example_names() -> list[str]:
    return list(EXAMPLES)


def example(name: str) -> Character:
    """A built-in character by name (see :func:`example_names`)."""
    return EXAMPLES[name]()


def ballerina() -> Character:
    """The paper's Ballerina: a torso with two arms and two legs, each limb two parts."""
    torso = [[-30, -60], [30, -60], [40, 0], [28, 70], [-28, 70], [-40, 0]]
    parts = [
        ("upper-arm-left", [[-30, 56], [-95, 72], [-98, 60], [-30, 44]], "torso", (-30, 50), 25.0),
        ("forearm-left", [[-88, 62], [-150, 80], [-152, 70], [-88, 56]], "upper-arm-left", (-92, 64), 35.0),
        ("upper-arm-right", [[30, 44], [98, 60], [95, 72], [30, 56]], "torso", (30, 50), -25.0),
        ("forearm-right", [[88, 56], [152, 70], [150, 80], [88, 62]], "upper-arm-right", (92, 64), -35.0),
        ("thigh-left", [[-22, -50], [-10, -50], [-20, -140], [-34, -138]], "torso", (-16, -56), -20.0),
        ("shin-left", [[-32, -128], [-20, -130], [-28, -215], [-40, -213]], "thigh-left", (-26, -134), 24.0),
        ("thigh-right", [[10, -50], [22, -50], [34, -138], [20, -140]], "torso", (16, -56), 20.0),
        ("shin-right", [[20, -130], [32, -128], [44, -212], [32, -215]], "thigh-right", (26, -134), -24.0),
    ]
    colors = {"torso": "#e58fb1", "upper-arm-left": "#f2b5cb", "upper-arm-right": "#f2b5cb",
              "forearm-left": "#f7cbdb", "forearm-right": "#f7cbdb"}
    return _posed("Ballerina", ("torso", torso), parts, colors, region=10.0)


def flapping_bird() -> Character:
    """A bird with two wings and a nodding head, all driven from its body."""
    body = [[-70, -25], [40, -30], [80, 0], [40, 30], [-70, 25], [-100, 0]]
    parts = [
        ("wing-near", [[-30, 10], [10, 10], [-10, 110], [-60, 95]], "body", (-10, 18), 30.0),
        ("wing-far", [[-40, -10], [0, -10], [-20, -100], [-70, -85]], "body", (-20, -18), -30.0),
        ("head", [[55, -12], [100, -20], [125, 0], [100, 22], [55, 12]], "body", (62, 0), 28.0),
    ]
    colors = {"body": "#5b8fd6", "wing-near": "#8fb6ea", "wing-far": "#7aa3dc", "head": "#f0b53c"}
    return _posed("Flapping bird", ("body", body), parts, colors)


EXAMPLES.update({"ballerina": ballerina, "flapping-bird": flapping_bird})

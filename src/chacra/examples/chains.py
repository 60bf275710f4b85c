"""Serial chains of any length: a plate and links pinned end to end, for benchmarks and tests."""

from __future__ import annotations

import math

import numpy as np

from chacra.geometry import Transform
from chacra.model import Character, Component, Connection

__all__ = ["chain_character"]


def chain_character(count: int, link_length: float = 60.0, link_width: float = 16.0,
                    turn_deg: float = 20.0) -> Character:
    """A root plate and ``count - 1`` links pinned end to end along x.

    In pose b every link turns ``turn_deg`` relative to its parent about the
    pin at its near end, alternating in sign, so the chain waves.
    """
    if count < 2:
        raise ValueError("a chain needs at least 2 components")
    half = link_width / 2
    plate = Component("base", np.array([[-40.0, -30.0], [40.0, -30.0], [40.0, 30.0], [-40.0, 30.0]]))
    link = np.array([[0.0, -half], [link_length, -half], [link_length, half], [0.0, half]])
    components = [plate] + [Component(f"link{i}", link.copy()) for i in range(1, count)]
    connections = [Connection(components[i - 1].id, components[i].id) for i in range(1, count)]
    pose_a, pose_b = {}, {}
    angle_b, position_b = 0.0, np.array([40.0, 0.0])
    for i in range(1, count):
        pose_a[f"link{i}"] = Transform(0.0, (40.0 + link_length * (i - 1), 0.0))
        angle_b += turn_deg if i % 2 else -turn_deg
        pose_b[f"link{i}"] = Transform(angle_b, (float(position_b[0]), float(position_b[1])))
        position_b = position_b + link_length * np.array([math.cos(math.radians(angle_b)),
                                                          math.sin(math.radians(angle_b))])
    return Character(f"chain-{count}", "base", tuple(components), tuple(connections), pose_a, pose_b)

"""The character and mechanism model: small immutable dataclasses."""

from chacra.model.builder import MechanismBuilder, frame_from_points
from chacra.model.character import Character, Component, Connection
from chacra.model.mechanism import Body, GearPair, Joint, Mechanism
from chacra.model.motion import Finding, Motion

__all__ = [
    "MechanismBuilder",
    "frame_from_points",
    "Character",
    "Component",
    "Connection",
    "Mechanism",
    "Body",
    "Joint",
    "GearPair",
    "Motion",
    "Finding",
]

"""chacra: design moving planar characters.

Sketch the rigid parts of a character, mark where neighbours join, pose it
twice, and chacra builds the one-motor mechanism that swings it between the
poses, simulates it and writes the files to cut it.

>>> import chacra
>>> mechanism = chacra.load("two-links.mechanism.json")      # doctest: +SKIP
>>> motion = chacra.simulate(mechanism, steps=360)            # doctest: +SKIP
>>> chacra.verify(mechanism).ok                               # doctest: +SKIP
True
"""

from chacra.analysis import VerifyReport, verify
from chacra.errors import ChacraError, DegreesOfFreedomError, DesignError, FormatError, KinematicsError, LockError
from chacra.formats import load
from chacra.kinematics import simulate
from chacra.model import Character, Mechanism, Motion
from chacra.synthesis import design, feasibility

__version__ = "0.1.0"

__all__ = [
    "load",
    "simulate",
    "verify",
    "design",
    "feasibility",
    "Character",
    "Mechanism",
    "Motion",
    "VerifyReport",
    "ChacraError",
    "FormatError",
    "KinematicsError",
    "LockError",
    "DesignError",
    "DegreesOfFreedomError",
]

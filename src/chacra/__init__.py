"""chacra: design moving planar characters.

Sketch the rigid parts of a character, mark where neighbours join, pose it
twice, and chacra builds the one-motor mechanism that swings it between the
poses, simulates it and writes the files to cut it.

>>> import chacra
>>> mechanism = chacra.load("two-links.mechanism.json")      # doctest: +SKIP
>>> motion = chacra.simulate(mechanism, steps=360)            # doctest: +SKIP
>>> chacra.verify(mechanism).ok                               # doctest: +SKIP
True

The package root is lazy: ``import chacra`` loads only the errors, and each
public name below imports its layer the first time it is used, so that the
command line and the server start quickly and ``import chacra.geometry``
loads the geometry alone.
"""

from __future__ import annotations

import importlib

from chacra.errors import ChacraError, DegreesOfFreedomError, DesignError, FormatError, KinematicsError, LockError

__version__ = "0.1.0"

#: The public names imported on first use: name -> (module, attribute, whether it runs single-threaded).
#: Calls that do linear algebra on small matrices run with one BLAS thread, far faster on a busy machine
#: (see chacra.threads). A new public name is one line here.
_LAZY: dict[str, tuple[str, str, bool]] = {
    "load": ("chacra.formats", "load", False),
    "simulate": ("chacra.kinematics", "simulate", True),
    "verify": ("chacra.analysis", "verify", True),
    "design": ("chacra.app.design", "design", True),
    "analyze": ("chacra.app.analysis", "analyze", True),
    "feasibility": ("chacra.synthesis", "feasibility", False),
    "Character": ("chacra.model", "Character", False),
    "Mechanism": ("chacra.model", "Mechanism", False),
    "Motion": ("chacra.model", "Motion", False),
    "VerifyReport": ("chacra.analysis", "VerifyReport", False),
}

__all__ = [
    *_LAZY,
    "ChacraError",
    "FormatError",
    "KinematicsError",
    "LockError",
    "DesignError",
    "DegreesOfFreedomError",
]


def __getattr__(name: str) -> object:
    """Import a public name of :data:`_LAZY` on first use and keep it in the module."""
    try:
        module_name, attribute, single = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'chacra' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module_name), attribute)
    if single:
        from chacra.threads import single_threaded

        value = single_threaded(value)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))

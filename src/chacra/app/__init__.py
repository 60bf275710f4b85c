"""Application services: the jobs behind the command line and the web designer.

These read and write files; everything below them is pure. The names load on first use: a command
that designs need not import the renderers.
"""

from __future__ import annotations

import importlib

__all__ = ["SimulationOutputs", "design_to_file", "verify_dynamics_files", "simulate_to_files", "verify_files"]


def __getattr__(name: str) -> object:
    if name not in __all__:
        raise AttributeError(f"module 'chacra.app' has no attribute {name!r}")
    value = getattr(importlib.import_module("chacra.app.jobs"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

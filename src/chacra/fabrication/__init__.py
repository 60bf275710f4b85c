"""Fabrication: physical parts, layers, pins, cut sheets, 3D-printable parts and the assembly guide (§6).

The core is pure: it returns data and bytes; :mod:`chacra.app.export` writes the files.

>>> from chacra.fabrication import FabricationSettings, plan_fabrication   # doctest: +SKIP
>>> plan = plan_fabrication(mechanism, FabricationSettings(thickness=3))  # doctest: +SKIP
>>> plan.layering.count, [pin.length for pin in plan.pins]                # doctest: +SKIP
>>> check_plan(plan).problems     # what cannot be cut, assembled or moved  # doctest: +SKIP
"""

from chacra.fabrication.check import FabricationCheck, check_fabrication, check_plan
from chacra.fabrication.errors import FabricationError, UnbuildableError
from chacra.fabrication.layers import Layering
from chacra.fabrication.parts import Hole, Part
from chacra.fabrication.pins import Pin, Spacer
from chacra.fabrication.plan import FabricationPlan, fabricate, plan_fabrication
from chacra.fabrication.problems import PROBLEM_KINDS, Problem
from chacra.fabrication.settings import COLOUR_PRESETS, ColourPreset, FabricationSettings

__all__ = [
    "FabricationError",
    "UnbuildableError",
    "FabricationCheck",
    "check_fabrication",
    "check_plan",
    "PROBLEM_KINDS",
    "FabricationSettings",
    "ColourPreset",
    "COLOUR_PRESETS",
    "FabricationPlan",
    "plan_fabrication",
    "fabricate",
    "Part",
    "Hole",
    "Pin",
    "Spacer",
    "Layering",
    "Problem",
]

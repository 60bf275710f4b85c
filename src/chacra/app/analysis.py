"""``chacra analyze`` and :func:`chacra.analyze`: the mechanism's parts as cut, weighed and loaded.

The core (:mod:`chacra.analysis.statics`) takes every part's material; here it
is the part as fabrication cuts it: the body's outline (a designed, fabricated
mechanism carries the physical outline of every added part, the sketched one of
every component) or, for a body without one, the slot or plate that
fabrication would cut through its pins; less a hole at every pin.
"""

from __future__ import annotations

from pathlib import Path

from chacra.analysis.statics import (
    Analysis,
    AnalysisSettings,
    PartShape,
    analyze_mechanism,
    shapes_of,
)
from chacra.fabrication.parts import generated_outline
from chacra.fabrication.settings import FabricationSettings
from chacra.formats.files import load_mechanism
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.model import Mechanism

__all__ = ["analysis_settings", "analyze", "analyze_file", "part_shapes"]

DEFAULT_DENSITY = 0.68  # g/cm^3: birch plywood
DEFAULT_FRICTION = 0.3  # wood on steel, dry
DEFAULT_MODULUS = 8000.0  # N/mm^2: plywood


def analysis_settings(*, thickness: float = DEFAULT_HARDWARE.thickness, density: float = DEFAULT_DENSITY,
                      friction: float = DEFAULT_FRICTION, pin: float = DEFAULT_HARDWARE.pin,
                      hole: float = DEFAULT_HARDWARE.hole, steps: int = 360,
                      modulus: float = DEFAULT_MODULUS) -> AnalysisSettings:
    """Settings whose bar width is the fabrication's slot for these pins and holes.

    Raises
    ------
    HardwareError
        A pin, hole or thickness out of range (its ``field`` names the setting).
    ValueError
        Another setting out of range (the message starts with the setting's name).
    """
    hardware = Hardware(pin=pin, hole=hole, wall=DEFAULT_HARDWARE.wall, rim=DEFAULT_HARDWARE.rim,
                        thickness=thickness)
    fabrication = FabricationSettings.from_hardware(hardware)
    return AnalysisSettings(thickness=thickness, density=density, friction=friction, pin=pin, hole=hole,
                            modulus=modulus, bar_width=fabrication.slot_width, steps=steps)


def part_shapes(mechanism: Mechanism, settings: AnalysisSettings) -> dict[str, PartShape]:
    """Every body's material as cut: its outline or fabrication's generated one, less its pin holes."""
    fabrication = FabricationSettings.from_hardware(
        Hardware(pin=settings.pin, hole=settings.hole, thickness=settings.thickness))
    return shapes_of(mechanism, settings, lambda holes: generated_outline(holes, fabrication))


def analyze(mechanism: Mechanism, **options) -> Analysis:
    """Motor torque, pin and bar forces and play of ``mechanism`` over one revolution.

    Parameters
    ----------
    mechanism : Mechanism
    **options
        ``thickness`` (mm, default 4), ``density`` (g/cm^3, 0.68), ``friction`` (0.3),
        ``pin`` and ``hole`` (mm, 3 and 3.2), ``steps`` (360), ``modulus`` (N/mm^2, 8000); the pins, holes and
        thickness not given are those the mechanism was designed for (``mechanism.hardware``), when it says.

    Raises
    ------
    ValueError
        A setting out of range.
    DegreesOfFreedomError, LockError, FrictionLockError
        When the motor cannot turn it through a revolution.
    """
    settings = analysis_settings(**_with_recorded(mechanism, options))
    return analyze_mechanism(mechanism, settings, part_shapes(mechanism, settings))


def _with_recorded(mechanism: Mechanism, options: dict) -> dict:
    """``options`` with the pins, holes and plate of the mechanism file where they are not given (a pin given
    alone keeps the hole :func:`analysis_settings` gives it)."""
    recorded = mechanism.hardware
    if recorded is None:
        return options
    filled = dict(options)
    if "pin" not in filled:
        filled["pin"] = recorded.pin
        filled.setdefault("hole", recorded.hole)
    filled.setdefault("thickness", recorded.thickness)
    return filled


def analyze_file(path: str | Path, **options) -> Analysis:
    """:func:`analyze` of a mechanism file."""
    return analyze(load_mechanism(path), **options)

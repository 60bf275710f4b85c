"""The hardware options of the command line: ``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``.

Declared once for ``design``, ``verify`` and ``export``, read once into a :class:`chacra.hardware.Hardware`.
"""

from __future__ import annotations

import argparse
import math

from chacra.errors import FormatError
from chacra.hardware import DEFAULT_HARDWARE, Hardware, HardwareError, default_hole
from chacra.options import flag, option

__all__ = ["add_hardware_options", "hardware_from_arguments"]


def add_hardware_options(parser: argparse.ArgumentParser, what: str) -> None:
    """``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``, as design, verify and export take them."""
    parser.add_argument("--pin", type=float, default=DEFAULT_HARDWARE.pin, metavar="MM",
                        help=f"pin diameter in mm (default {DEFAULT_HARDWARE.pin:g}); {what}")
    holes = parser.add_mutually_exclusive_group()
    holes.add_argument("--hole", type=float, metavar="MM", help="hole diameter in mm (default pin + 0.2)")
    holes.add_argument("--clearance", type=float, metavar="MM",
                       help="hole diameter minus pin diameter in mm (default 0.2)")
    parser.add_argument("--thickness", type=float, default=DEFAULT_HARDWARE.thickness, metavar="MM",
                        help=f"material thickness in mm (default {DEFAULT_HARDWARE.thickness:g})")


def hardware_from_arguments(arguments: argparse.Namespace) -> Hardware:
    """The :class:`~chacra.hardware.Hardware` of ``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``.

    Raises
    ------
    FormatError
        Naming the option at fault.
    """
    for key in ("pin", "hole", "clearance", "thickness"):
        value = getattr(arguments, key)
        if value is not None and not (math.isfinite(value) and value > 0):
            raise FormatError(flag(key), "", f"must be more than 0 mm, got {value:g}")
        if value is not None and key != "clearance":  # the designer's ranges (chacra.options)
            option(key).check(value, flag(key), "")
    try:
        if arguments.clearance is not None:
            return Hardware.with_clearance(arguments.clearance, pin=arguments.pin, thickness=arguments.thickness)
        hole = arguments.hole if arguments.hole is not None else default_hole(arguments.pin)
        return Hardware(pin=arguments.pin, hole=hole, thickness=arguments.thickness)
    except HardwareError as error:
        raise FormatError(f"--{error.field}", "", error.reason) from None

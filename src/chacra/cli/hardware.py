"""The hardware options of the command line: ``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``.

Declared once for ``design``, ``verify`` and ``export``, read once into a :class:`chacra.hardware.Hardware`.
"""

from __future__ import annotations

import argparse
import math

from chacra.cli.values import number
from chacra.errors import FormatError
from chacra.hardware import DEFAULT_HARDWARE, Hardware, HardwareError, default_hole
from chacra.options import flag, option

__all__ = ["add_hardware_options", "fill_hardware", "hardware_from_arguments"]


def add_hardware_options(parser: argparse.ArgumentParser, what: str, recorded: bool = False) -> None:
    """``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``, as design, verify and export take them.

    Left out, each is the default, or with ``recorded`` (a command that reads a mechanism file) the one the
    file was designed for (:func:`fill_hardware`).
    """
    default = "the file's, else " if recorded else ""
    parser.add_argument("--pin", type=number, default=None, metavar="MM",
                        help=f"pin diameter in mm (default {default}{DEFAULT_HARDWARE.pin:g}); {what}")
    holes = parser.add_mutually_exclusive_group()
    holes.add_argument("--hole", type=number, metavar="MM",
                       help=f"hole diameter in mm (default {default}pin + {DEFAULT_HARDWARE.hole - DEFAULT_HARDWARE.pin:.1f})")
    holes.add_argument("--clearance", type=number, metavar="MM",
                       help=f"hole diameter minus pin diameter in mm (default {default}"
                            f"{DEFAULT_HARDWARE.hole - DEFAULT_HARDWARE.pin:.1f})")
    parser.add_argument("--thickness", type=number, default=None, metavar="MM",
                        help=f"material thickness in mm (default {default}{DEFAULT_HARDWARE.thickness:g})")


def fill_hardware(arguments: argparse.Namespace, recorded: Hardware | None = None) -> None:
    """Give ``--pin``, ``--hole`` and ``--thickness`` left out their values: those of ``recorded`` (the
    mechanism file's), else the defaults. A pin given without a hole turns in the pin plus the defaults'
    clearance; a pin and a hole both left out are the file's."""
    base = recorded or DEFAULT_HARDWARE
    if arguments.pin is None:
        arguments.pin = base.pin
        if arguments.hole is None and getattr(arguments, "clearance", None) is None:
            arguments.hole = base.hole
    if arguments.thickness is None:
        arguments.thickness = base.thickness


def hardware_from_arguments(arguments: argparse.Namespace) -> Hardware:
    """The :class:`~chacra.hardware.Hardware` of ``--pin``, ``--hole`` / ``--clearance`` and ``--thickness``
    (those left out: the defaults, unless :func:`fill_hardware` gave them the file's).

    Raises
    ------
    FormatError
        Naming the option at fault.
    """
    fill_hardware(arguments)  # what is still left out: the defaults
    for key in ("pin", "hole", "thickness"):  # the designer's ranges and words (chacra.options)
        if getattr(arguments, key) is not None:
            option(key).check(getattr(arguments, key), flag(key), "")
    clearance = arguments.clearance
    if clearance is not None and not (math.isfinite(clearance) and clearance > 0):
        raise FormatError("--clearance", "", f"must be more than 0 mm, got {clearance:g}")
    try:
        if arguments.clearance is not None:
            return Hardware.with_clearance(arguments.clearance, pin=arguments.pin, thickness=arguments.thickness)
        hole = arguments.hole if arguments.hole is not None else default_hole(arguments.pin)
        return Hardware(pin=arguments.pin, hole=hole, thickness=arguments.thickness)
    except HardwareError as error:
        raise FormatError(f"--{error.field}", "", error.reason) from None

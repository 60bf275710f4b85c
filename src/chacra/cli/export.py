"""``chacra export``: cut sheets, DXF, STL and the assembly guide of a mechanism."""

from __future__ import annotations

import argparse
import math
import re
import sys

from chacra.errors import FormatError
from chacra.cli.hardware import add_hardware_options, fill_hardware, hardware_from_arguments
from chacra.cli.values import number
from chacra.hardware import Hardware

__all__ = ["add_parser", "run", "settings_from_arguments"]

_DEFAULTS = {"sheet": "600x400", "kerf": 0.15}

#: Which option sets each fabrication setting (for error messages).
_OPTIONS = {"sheet_width": "--sheet", "sheet_height": "--sheet", "thickness": "--thickness", "kerf": "--kerf",
            "pin": "--pin", "hole": "--hole", "press_fit_hole": "--press-fit", "colours": "--colours",
            "sheet_margin": "--sheet"}  # the margins are not an option: the sheet too small for them is at fault


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add the ``export`` sub-command to the command line's sub-parsers."""
    export = commands.add_parser(
        "export", help="write the cut sheets (SVG, DXF), the assembly guide (PDF) and the parts (STL)",
        description="Lay the mechanism's parts on laser-cut sheets and write, into OUTDIR: NAME-sheet-K.svg and "
                    "NAME-sheet-K.dxf per sheet, NAME-assembly.pdf, stl/NAME-part-NN-BODY.stl per part, and "
                    "NAME.mechanism.json with the layers and physical outlines.")
    export.add_argument("mechanism", help="a .mechanism.json file")
    export.add_argument("-o", "--output", required=True, metavar="OUTDIR", help="the folder to write into")
    export.add_argument("--sheet", default=_DEFAULTS["sheet"], metavar="WxH",
                        help="sheet size in mm, width x height (default 600x400)")
    export.add_argument("--kerf", type=number, default=None, metavar="MM",
                        help="laser kerf in mm: outlines grow and holes shrink by half of it (default 0.15)")
    export.add_argument("--no-kerf", action="store_true", help="cut at the nominal sizes (no kerf compensation)")
    add_hardware_options(export, "the pins the parts are cut for (as given to design)", recorded=True)
    export.add_argument("--press-fit", action="store_true",
                        help="one part on each pin holds it tight (a 0.1 mm smaller hole); the others turn on it")
    export.add_argument("--colours", "--colors", dest="colours", choices=["default", "boxes"], default="default",
                        help="stroke colours: default (red cut, blue engrave) or boxes (as boxes.py)")
    export.add_argument("--paper", choices=["a4", "letter"], default="a4",
                        help="page size of the assembly guide: a4 (default) or letter")
    export.add_argument("--strict", action="store_true",
                        help="fail, writing nothing, when the fabrication check finds a problem (the default; "
                             "kept for scripts)")
    export.add_argument("--allow-unbuildable", action="store_true",
                        help="write the files even when the fabrication check finds problems (holes too close, "
                             "parts over pins, ...): they are listed here and in the assembly guide")


def _sheet(text: str) -> tuple[float, float]:
    found = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*[xX*]\s*([0-9]*\.?[0-9]+)\s*", text)
    if not found:
        raise FormatError("--sheet", "", f"expected WIDTHxHEIGHT in mm, e.g. 600x400, got {text!r}")
    width, height = float(found.group(1)), float(found.group(2))
    if width <= 0 or height <= 0:
        raise FormatError("--sheet", "", f"both sides must be more than 0 mm, got {text!r}")
    return width, height


def _length(option: str, value: float, *, positive: bool = True) -> float:
    if not math.isfinite(value) or value < 0 or (positive and value == 0):
        bound = "more than 0" if positive else "at least 0"
        raise FormatError(option, "", f"must be {bound} mm, got {value:g}")
    return value


def settings_from_arguments(arguments: argparse.Namespace, recorded: Hardware | None = None):
    """The :class:`~chacra.fabrication.FabricationSettings` the options ask for (with the walls and rims of
    ``recorded``, the hardware the mechanism file was designed for: they are no options).

    Raises
    ------
    FormatError
        Naming the option at fault.
    """
    from chacra.fabrication import FabricationSettings

    width, height = _sheet(arguments.sheet)
    if arguments.no_kerf and arguments.kerf is not None:
        raise FormatError("--no-kerf", "", f"contradicts --kerf {arguments.kerf:g}: give one of them")
    kerf = _length("--kerf", _DEFAULTS["kerf"] if arguments.kerf is None else arguments.kerf, positive=False)
    hardware = hardware_from_arguments(arguments)  # the pins, holes and plates as design and verify read them
    if recorded is not None:
        hardware = hardware.with_options(wall=recorded.wall, rim=recorded.rim)
    try:
        return FabricationSettings.from_hardware(hardware, sheet_width=width, sheet_height=height, kerf=kerf,
                                                 compensate_kerf=not arguments.no_kerf,
                                                 press_fit=arguments.press_fit, colours=arguments.colours)
    except ValueError as error:
        field, _, reason = str(error).partition(": ")
        raise FormatError(_OPTIONS.get(field, f"--{field.replace('_', '-')}"), "", reason) from None


def run(arguments: argparse.Namespace) -> int:
    """Run ``chacra export``; returns the exit code."""
    from chacra.app.export import export_mechanism
    from chacra.formats.files import load_mechanism

    if arguments.strict and arguments.allow_unbuildable:
        raise FormatError("--strict", "", "contradicts --allow-unbuildable: give one of them")
    mechanism = load_mechanism(arguments.mechanism)  # read once: its hardware, then its parts
    fill_hardware(arguments, mechanism.hardware)
    settings = settings_from_arguments(arguments, mechanism.hardware)
    report = export_mechanism(mechanism, arguments.output, settings, allow_unbuildable=arguments.allow_unbuildable,
                              paper=arguments.paper)
    for problem in report.problems:
        if problem.severity == "error":
            print(f"warning: {problem.describe()}", file=sys.stderr)
    for failure in report.failures:
        print(f"error: {failure.describe()}", file=sys.stderr)
    print(report.describe())
    return 1 if report.failures else 0

"""``chacra analyze``: the motor torque, the bar loads and the play of a mechanism, before cutting."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from chacra.cli.hardware import add_hardware_options, fill_hardware, hardware_from_arguments
from chacra.cli.printing import print_design
from chacra.cli.values import number, whole
from chacra.errors import FormatError

__all__ = ["add_parser", "design_within_torque", "motor_line", "run"]


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add the ``analyze`` sub-command."""
    analyze = commands.add_parser(
        "analyze", help="the torque the motor must give, the force in every bar and the play of every part",
        description="Hold the mechanism in equilibrium at every step of one motor revolution from pose A "
                    "(gravity on every part, Coulomb friction at the pins) and report the motor torque, the "
                    "largest tension and compression of every bar with its safety against buckling, and how far "
                    "the clearance of the pins lets every part wander.")
    analyze.add_argument("mechanism", help="a .mechanism.json file")
    analyze.add_argument("--json", action="store_true", help="print the analysis as one JSON object")
    analyze.add_argument("--density", type=number, default=0.68, metavar="G_CM3",
                         help="plate density in g/cm^3 (default 0.68, birch plywood)")
    analyze.add_argument("--friction", type=number, default=0.3, metavar="MU",
                         help="friction coefficient between pins and holes (default 0.3)")
    add_hardware_options(analyze, "the pins the play and the friction are worked out for (as given to design)",
                         recorded=True)
    analyze.add_argument("--steps", type=whole, default=360, help="motor steps per revolution (default 360)")
    analyze.add_argument("--modulus", type=number, default=8000.0, metavar="MPA",
                         help="Young's modulus of the plate in N/mm^2 (default 8000, plywood)")


def _check(arguments: argparse.Namespace, recorded) -> None:
    """Every option in range, or a FormatError naming it; the pins and plate not given are ``recorded`` (the
    file's :class:`chacra.hardware.Hardware`, or None: the defaults); a hole not given follows the pin."""
    fill_hardware(arguments, recorded)
    hardware = hardware_from_arguments(arguments)  # the ranges and words of design, verify and export
    arguments.pin, arguments.hole, arguments.thickness = hardware.pin, hardware.hole, hardware.thickness
    for option in ("density", "modulus"):
        value = getattr(arguments, option)
        if not math.isfinite(value) or value <= 0:
            raise FormatError(f"--{option}", "", f"must be more than 0, got {value:g}")
    if not math.isfinite(arguments.friction) or arguments.friction < 0:
        raise FormatError("--friction", "", f"must be at least 0, got {arguments.friction:g}")
    if arguments.steps < 1:
        raise FormatError("--steps", "", f"must be a whole number of at least 1, got {arguments.steps}")


def run(arguments: argparse.Namespace) -> int:
    """Run ``chacra analyze``; returns the exit code."""
    from chacra.app.analysis import analyze
    from chacra.formats.files import load_mechanism
    from chacra.hardware import HardwareError

    mechanism = load_mechanism(arguments.mechanism)  # read once: its hardware, then its parts
    _check(arguments, mechanism.hardware)
    try:
        analysis = analyze(mechanism, thickness=arguments.thickness, density=arguments.density,
                           friction=arguments.friction, pin=arguments.pin, hole=arguments.hole,
                           steps=arguments.steps, modulus=arguments.modulus)
    except HardwareError as error:
        raise FormatError(f"--{error.field}", "", error.reason) from None
    if arguments.json:
        print(json.dumps(analysis.to_dict(), allow_nan=False))
    else:
        print(analysis.describe(Path(arguments.mechanism).name))
        from chacra.analysis.motor import motor_requirement

        for line in motor_requirement(analysis).splitlines():
            print(f"  {line}")
    return 0


def motor_line(mechanism_path, hardware=None) -> str:
    """The design report's line on the motor: peak torque and worst play of the mechanism file written, with
    ``hardware``'s pins, holes and plate thickness (:class:`chacra.hardware.Hardware`, default the defaults)."""
    from chacra.app.steering import SteeredDesign, analysed
    from chacra.formats.files import load_mechanism

    analysis, note = analysed(load_mechanism(mechanism_path), hardware)
    return SteeredDesign(None, None, analysis, (), note).describe_motor()


def design_within_torque(arguments: argparse.Namespace) -> int:
    """``chacra design --max-torque NMM``: the best candidate within the budget, or exit 1 naming the costliest
    connection.

    Every candidate comes through the one design path (:func:`chacra.app.design.design_checked`): the same
    pre-check, hardware (``--pin``, ``--hole`` / ``--clearance``, ``--thickness``) and fabrication check as
    ``chacra design`` without a budget, and the same report.
    """

    from chacra.app.steering import design_steered_to_file
    from chacra.cli.hardware import hardware_from_arguments

    if not (math.isfinite(arguments.max_torque) and arguments.max_torque > 0):
        raise FormatError("--max-torque", "", f"must be more than 0 N*mm, got {arguments.max_torque:g}")
    hardware = hardware_from_arguments(arguments)
    result = design_steered_to_file(arguments.character, arguments.output, max_torque=arguments.max_torque,
                                    alpha=arguments.alpha, seed=arguments.seed,
                                    min_transmission=arguments.min_transmission,
                                    out_of_phase=arguments.out_of_phase, fabricate=not arguments.no_fabricate,
                                    hardware=hardware, alpha_min=arguments.alpha_min, alpha_max=arguments.alpha_max,
                                    levers=not arguments.no_levers, allow_unbuildable=arguments.allow_unbuildable)
    print_design(result.report, result.check, result.describe_motor(), arguments.output)
    return 0

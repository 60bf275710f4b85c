"""The design options: one table of every option's default and range, read by every layer.

The synthesis and the app take their keyword defaults from :data:`DESIGN_DEFAULTS`;
the command line (``chacra design --alpha ...``) and the designer's Build
options draw their defaults, ranges and help from :data:`OPTIONS` and refuse a
value with the same :meth:`Option.check` and :func:`check_together`, so that
the page and the command line accept the same designs with the same messages.
Hardware defaults come from :mod:`chacra.hardware`, input limits from
:mod:`chacra.limits`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from chacra.errors import FormatError
from chacra.hardware import DEFAULT_HARDWARE, Hardware, HardwareError
from chacra.limits import MAX_SEED

__all__ = ["DESIGN_DEFAULTS", "DesignDefaults", "OPTIONS", "Option", "check_together", "flag", "option"]


@dataclass(frozen=True)
class DesignDefaults:
    """The defaults of the design's options (the paper's safety angles, in degrees).

    Attributes
    ----------
    alpha : float
        The safety angle each rocker is tried with first.
    alpha_min, alpha_max : float
        The range a rocker's safety angle is chosen in (the paper found 20 to 50 degrees good).
    min_transmission : float
        The smallest transmission angle allowed anywhere in the cycle.
    seed : int
    levers : bool
    allow_unbuildable : bool
    max_torque : float
        The page's torque budget, N·m.
    """

    alpha: float = 35.0
    alpha_min: float = 20.0
    alpha_max: float = 50.0
    min_transmission: float = 25.0
    seed: int = 0
    levers: bool = True
    allow_unbuildable: bool = False
    max_torque: float = 1.0


DESIGN_DEFAULTS = DesignDefaults()

@dataclass(frozen=True)
class Option:
    """One design option.

    Attributes
    ----------
    key : str
        The design keyword (``alpha``), as :mod:`chacra.wording` names it.
    label : str
        The field's label in the page.
    kind : str
        ``"number"``, ``"integer"`` or ``"boolean"``.
    default : float, int or bool
    minimum, maximum : float or None
        The range, both ends included.
    unit : str
        ``"°"``, ``"mm"``, ``"N·m"`` or ``""``.
    help : str
        One sentence for the field's tooltip.
    group : str
        The heading the page shows the field under (fields of one group sit together).
    """

    key: str
    label: str
    kind: str
    default: float | int | bool
    minimum: float | None = None
    maximum: float | None = None
    unit: str = ""
    help: str = ""
    group: str = "Design"

    def check(self, value: Any, source: str = "options", field: str | None = None) -> float | int | bool:
        """``value`` if it is of the option's kind and in its range.

        Parameters
        ----------
        value : object
        source, field : str
            Where the value came from: ``("options", None)`` names the key
            (the page), ``("--alpha", "")`` the command line's option.

        Raises
        ------
        FormatError
            ``options: alpha: must be from 20° to 50°, got 60``.
        """
        field = self.key if field is None else field
        if self.kind == "boolean":
            if not isinstance(value, bool):
                raise FormatError(source, field, "expected true or false")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise FormatError(source, field, "expected a number")
        if self.kind == "integer" and value != int(value):
            raise FormatError(source, field, "expected a whole number")
        if not self.minimum <= value <= self.maximum:
            raise FormatError(source, field, f"must be {self.range_text()}, got {value:g}")
        return int(value) if self.kind == "integer" else float(value)

    def range_text(self) -> str:
        unit = self.unit if self.unit in ("", "°") else f" {self.unit}"
        return f"from {self.minimum:g}{unit} to {self.maximum:g}{unit}"


_D = DESIGN_DEFAULTS

#: Every design option (one line each).
OPTIONS: tuple[Option, ...] = (
    Option("alpha", "Safety angle", "number", _D.alpha, 20, 50, "°",
           "Safety angle each rocker is tried with first (the paper found 20 to 50° good)"),
    Option("min_transmission", "Min. transmission angle", "number", _D.min_transmission, 0, 60, "°",
           "Smallest transmission angle allowed anywhere in the cycle"),
    Option("seed", "Seed", "integer", _D.seed, 0, MAX_SEED, "", "Sampling seed: same seed, same mechanism"),
    Option("alpha_min", "Smallest safety angle", "number", _D.alpha_min, 5, 50, "°",
           "The smallest safety angle the design may fall back to", "Safety angle range"),
    Option("alpha_max", "Largest safety angle", "number", _D.alpha_max, 20, 80, "°",
           "The largest safety angle the design may try", "Safety angle range"),
    Option("pin", "Pin size", "number", DEFAULT_HARDWARE.pin, 1, 10, "mm", "Diameter of the metal pins", "Hardware"),
    Option("hole", "Hole size", "number", DEFAULT_HARDWARE.hole, 1, 11, "mm", "Diameter of the holes the pins turn in",
           "Hardware"),
    Option("thickness", "Plate thickness", "number", DEFAULT_HARDWARE.thickness, 1, 20, "mm",
           "Thickness of the plywood: every layer is one plate", "Hardware"),
    Option("levers", "Levers", "boolean", _D.levers, help="Add levers where an arm would be too short for its pins",
           group=""),
    Option("max_torque", "Torque budget", "number", _D.max_torque, 0.01, 100, "N·m", "The most torque the motor gives"),
    Option("allow_unbuildable", "Build anyway", "boolean", _D.allow_unbuildable,
           help="Build even where parts cannot be assembled (the report lists them)", group=""),
)

_BY_KEY = {entry.key: entry for entry in OPTIONS}


def option(key: str) -> Option:
    """The option of ``key`` (``"alpha"``)."""
    return _BY_KEY[key]


def flag(key: str) -> str:
    """The command line's option of ``key``: ``"--alpha-min"`` for ``"alpha_min"``."""
    return f"--{key.replace('_', '-')}"


def _name(key: str, source: str) -> tuple[str, str]:
    """Where a refusal points: the key within the page's options, or the command line's option."""
    return (source, key) if source != "--" else (flag(key), "")


def check_together(chosen: dict[str, Any], source: str = "options") -> None:
    """Refuse options each in range that disagree: a hole no larger than its pin, a range upside down.

    ``source`` ``"--"`` names command-line options (``--alpha``), any other the
    page's keys under it (``options: alpha``). Only a build asks this (a
    document may pass through such a state while its fields are typed in).

    Raises
    ------
    FormatError
        ``options: hole: must be larger than the pin (5 mm) to turn on it, got 3.2``.
    """
    hardware = {key: chosen[key] for key in ("pin", "hole", "thickness") if key in chosen}
    try:
        Hardware(**hardware)
    except HardwareError as error:
        raise FormatError(*_name(error.field, source), error.reason) from None
    low, high = chosen.get("alpha_min", _D.alpha_min), chosen.get("alpha_max", _D.alpha_max)
    if low > high:
        largest = flag("alpha_max") if source == "--" else "the largest safety angle"
        raise FormatError(*_name("alpha_min", source), f"must not be above {largest} ({high:g}°), got {low:g}")
    alpha = chosen.get("alpha")
    if alpha is not None and not low <= alpha <= high:
        # a rocker is tried with alpha first: outside the range it would widen the range asked for
        above = alpha > high
        bound_key = "alpha_max" if above else "alpha_min"
        if source == "--":
            bound = flag(bound_key)
        else:
            bound = "the largest safety angle" if above else "the smallest safety angle"
        raise FormatError(*_name("alpha", source), f"must not be {'above' if above else 'below'} {bound} "
                                                   f"({high if above else low:g}°), got {alpha:g}")

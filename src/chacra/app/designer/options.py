"""The Build options of the designer: one table of every option, its range and its default.

The page draws its Build options fields from :func:`options_table`, refuses a
value out of range in the field, keeps the options in the document (under
``designer.options``, saved, reloaded and undoable like any edit) and sends
them with every build; the server checks them again with :func:`read_options`
and forwards them to :func:`chacra.app.design.design`. A new design option is
one more line in :data:`OPTIONS`: it appears in the page as soon as
:func:`chacra.app.design.design` accepts its keyword.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
from dataclasses import dataclass
from typing import Any

from chacra.errors import FormatError
from chacra.hardware import DEFAULT_HARDWARE, Hardware, HardwareError

__all__ = ["OPTIONS", "Option", "accepted", "check_together", "defaults", "design_keywords", "options_table", "read_options"]


@dataclass(frozen=True)
class Option:
    """One Build option.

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

    def check(self, value: Any, source: str = "options") -> float | int | bool:
        """``value`` if it is of the option's kind and in its range.

        Raises
        ------
        FormatError
            ``options: alpha: must be from 20 to 50 °, got 60``.
        """
        if self.kind == "boolean":
            if not isinstance(value, bool):
                raise FormatError(source, self.key, "expected true or false")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise FormatError(source, self.key, "expected a number")
        if self.kind == "integer" and value != int(value):
            raise FormatError(source, self.key, "expected a whole number")
        if not self.minimum <= value <= self.maximum:
            raise FormatError(source, self.key, f"must be {self.range_text()}, got {value:g}")
        return int(value) if self.kind == "integer" else float(value)

    def range_text(self) -> str:
        unit = self.unit if self.unit in ("", "°") else f" {self.unit}"
        return f"from {self.minimum:g}{unit} to {self.maximum:g}{unit}"


#: Every Build option (one line each). Hardware defaults come from :mod:`chacra.hardware`.
OPTIONS: tuple[Option, ...] = (
    Option("alpha", "Safety angle", "number", 35.0, 20, 50, "°",
           "Safety angle of the propagators (the paper found 20 to 50° good)"),
    Option("min_transmission", "Min. transmission angle", "number", 25.0, 0, 60, "°",
           "Smallest transmission angle allowed anywhere in the cycle"),
    Option("seed", "Seed", "integer", 0, 0, 2**32 - 1, "", "Sampling seed: same seed, same mechanism"),
    Option("alpha_min", "Smallest safety angle", "number", 20.0, 5, 50, "°",
           "The smallest safety angle the design may fall back to", "Safety angle range"),
    Option("alpha_max", "Largest safety angle", "number", 50.0, 20, 80, "°",
           "The largest safety angle the design may try", "Safety angle range"),
    Option("pin", "Pin size", "number", DEFAULT_HARDWARE.pin, 1, 10, "mm", "Diameter of the metal pins", "Hardware"),
    Option("hole", "Hole size", "number", DEFAULT_HARDWARE.hole, 1, 11, "mm", "Diameter of the holes the pins turn in",
           "Hardware"),
    Option("thickness", "Plate thickness", "number", DEFAULT_HARDWARE.thickness, 1, 20, "mm",
           "Thickness of the plywood: every layer is one plate", "Hardware"),
    Option("levers", "Levers", "boolean", True, help="Add levers where an arm would be too short for its pins",
           group=""),
    Option("max_torque", "Torque budget", "number", 1.0, 0.01, 100, "N·m", "The most torque the motor gives"),
    Option("allow_unbuildable", "Build anyway", "boolean", False,
           help="Build even where parts cannot be assembled (the report lists them)", group=""),
)

_BY_KEY = {option.key: option for option in OPTIONS}


@functools.lru_cache(maxsize=1)
def accepted() -> frozenset[str]:
    """The option keys :func:`chacra.app.design.design` accepts now (the others are not shown)."""
    from chacra.app.design import design_checked
    from chacra.synthesis.report import design_options

    names = set()
    for function in (design_checked, design_options):  # the design path's keywords, hardware and synthesis
        names |= {name for name, parameter in inspect.signature(function).parameters.items()
                  if parameter.kind is inspect.Parameter.KEYWORD_ONLY}
    return frozenset(option.key for option in OPTIONS if option.key in names)


def defaults() -> dict[str, Any]:
    """Every accepted option at its default."""
    keys = accepted()
    return {option.key: option.default for option in OPTIONS if option.key in keys}


def options_table() -> list[dict[str, Any]]:
    """The accepted options as the page draws its fields."""
    keys = accepted()
    return [dataclasses.asdict(option) for option in OPTIONS if option.key in keys]


def read_options(value: Any, source: str = "options") -> dict[str, Any]:
    """Check the options the page sends: every key known and accepted, every value in range.

    Missing keys take their default. Returns the full set of accepted options.

    Raises
    ------
    FormatError
        ``options: alpha: must be from 20 to 50 °, got 60``, or an unknown key.
    """
    chosen = defaults()
    if value is None:
        return chosen
    if not isinstance(value, dict):
        raise FormatError(source, "", "expected an object")
    for key, given in value.items():
        if key not in chosen:
            if key in _BY_KEY:
                continue  # an option this version's design does not take (yet): kept out of the build
            known = ", ".join(chosen)
            raise FormatError(source, str(key), f"not a Build option; choose from {known}")
        chosen[key] = _BY_KEY[key].check(given, source)
    return chosen


def check_together(chosen: dict[str, Any], source: str = "options") -> None:
    """Refuse options each in range that disagree: a hole no larger than its pin, a range upside down.

    Only a build asks this (a document may pass through such a state while its fields are typed in).

    Raises
    ------
    FormatError
        ``options: hole: must be larger than the pin (5 mm) to turn on it, got 3.2``.
    """
    hardware = {key: chosen[key] for key in ("pin", "hole", "thickness") if key in chosen}
    try:
        Hardware(**hardware)
    except HardwareError as error:
        raise FormatError(source, error.field, error.reason) from None
    if "alpha_min" in chosen and "alpha_max" in chosen and chosen["alpha_min"] > chosen["alpha_max"]:
        raise FormatError(source, "alpha_min", f"must not be above the largest safety angle "
                                               f"({chosen['alpha_max']:g}°), got {chosen['alpha_min']:g}")


def design_keywords(options: dict[str, Any]) -> dict[str, Any]:
    """Checked options as keywords of :func:`chacra.app.design.design` (the keys are the keywords)."""
    return dict(options)

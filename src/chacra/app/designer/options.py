"""The Build options of the designer: one table of every option, its range and its default.

The page draws its Build options fields from :func:`options_table`, refuses a
value out of range in the field, keeps the options in the document (under
``designer.options``, saved, reloaded and undoable like any edit) and sends
them with every build; the server checks them again with :func:`read_options`
and forwards them to :func:`chacra.app.design.design`. The table itself is
:data:`chacra.options.OPTIONS` (the command line reads it too): a new design
option is one more line there, and it appears in the page as soon as
:func:`chacra.app.design.design` accepts its keyword.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from typing import Any

from chacra.errors import FormatError
from chacra.options import OPTIONS, Option, check_together, option

__all__ = ["OPTIONS", "Option", "accepted", "check_together", "defaults", "design_keywords", "options_table", "read_options"]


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
            if key in {entry.key for entry in OPTIONS}:
                continue  # an option this version's design does not take (yet): kept out of the build
            known = ", ".join(chosen)
            raise FormatError(source, str(key), f"not a Build option; choose from {known}")
        chosen[key] = option(key).check(given, source)
    return chosen


def design_keywords(options: dict[str, Any]) -> dict[str, Any]:
    """Checked options as keywords of :func:`chacra.app.design.design` (the keys are the keywords)."""
    return dict(options)

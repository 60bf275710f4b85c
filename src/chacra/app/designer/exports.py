"""What the designer exports: the mechanism file, its animation (SVG, GIF) and its cut sheets (zip).

Each takes the mechanism document that the page received from the build and
checks it again with the command line's reader, :func:`chacra.formats.parse_mechanism`.
"""

from __future__ import annotations

import json
import re
import threading
from typing import Any

from chacra.errors import ChacraError, FormatError
from chacra.formats import mechanism_to_json, parse_mechanism
from chacra.kinematics import simulate
from chacra.model import Mechanism
from chacra.render import animated_svg, gif_bytes

__all__ = ["ExportUnavailable", "parse_mechanism_document", "mechanism_file", "animation_svg", "animation_gif",
           "cut_sheets", "file_stem"]

#: Motor steps of the exported animations.
EXPORT_STEPS = 360
#: Raster animations are drawn one at a time (they take a few seconds and much memory).
_RASTER = threading.Lock()


class ExportUnavailable(ChacraError):
    """An export whose module is not installed (the cut sheets before the fabrication module lands)."""


def parse_mechanism_document(document: dict[str, Any] | bytes | str, source: str = "<mechanism>") -> Mechanism:
    """The mechanism in ``document``, checked with the command line's reader."""
    if isinstance(document, dict):
        try:
            document = json.dumps(document)
        except (TypeError, ValueError, RecursionError):
            raise FormatError(source, "", "not valid JSON: the document cannot be encoded") from None
    return parse_mechanism(document, source)


def file_stem(mechanism: Mechanism) -> str:
    """A file name for the mechanism's character: lower case, dashes, no path characters."""
    stem = re.sub(r"[^a-z0-9]+", "-", (mechanism.character or "").lower()).strip("-")
    return stem[:60] or "character"


def mechanism_file(mechanism: Mechanism) -> bytes:
    """The ``.mechanism.json`` file, as ``chacra design`` writes it."""
    return mechanism_to_json(mechanism)


def animation_svg(mechanism: Mechanism) -> bytes:
    """One motor turn as an animated SVG (plays in a browser, no script)."""
    return animated_svg(mechanism, simulate(mechanism, steps=EXPORT_STEPS))


def animation_gif(mechanism: Mechanism) -> bytes:
    """One motor turn as an animated GIF."""
    motion = simulate(mechanism, steps=EXPORT_STEPS)
    with _RASTER:
        return gif_bytes(mechanism, motion)


def cut_sheets(mechanism: Mechanism, settings: dict[str, Any] | None = None) -> bytes:
    """The cut sheets of the fabrication export, as a zip.

    Raises
    ------
    ExportUnavailable
        When the fabrication export (``chacra.app.export``) is not installed.
    """
    try:
        from chacra.app.export import export_archive
    except ImportError:
        raise ExportUnavailable("fabrication export is not available") from None
    chosen = None
    if settings:
        try:
            from chacra.fabrication import FabricationSettings

            chosen = FabricationSettings(**settings)
        except ImportError:
            raise ExportUnavailable("fabrication export is not available") from None
        except (TypeError, ValueError) as error:
            raise FormatError("settings", "", f"not valid fabrication settings ({error})") from None
    with _RASTER:
        return export_archive(mechanism, chosen)

"""The look of every picture: colours per role, line widths, pin size, layout.

Colours come from the Okabe–Ito palette, which stays distinguishable for the
common kinds of colour blindness. The character's own parts get soft tints of
it (or their own ``color``), the parts chacra added get the full colours, so a
viewer tells at a glance what was drawn and what was built around it.
"""

from __future__ import annotations

from dataclasses import dataclass

from matplotlib.colors import to_hex, to_rgb

from chacra.model import Body, Mechanism

__all__ = [
    "OKABE_ITO",
    "ROLE_COLORS",
    "ROLE_LABELS",
    "OTHER_ROLE_COLOR",
    "COMPONENT_PALETTE",
    "BACKGROUND",
    "INK",
    "MUTED_INK",
    "PIN_FILL",
    "MOTOR_COLOR",
    "FONT_FAMILY",
    "EDGE_WIDTH_PX",
    "PIN_EDGE_WIDTH_PX",
    "TRAIL_WIDTH_PX",
    "TRAIL_OPACITY",
    "PART_OPACITY",
    "COMPONENT_OPACITY",
    "PIN_RADIUS_MM",
    "MOTOR_PIN_SCALE",
    "PIN_RADIUS_PX_RANGE",
    "TITLE_BAND_PX",
    "LEGEND_BAND_PX",
    "PADDING_PX",
    "TITLE_FONT_PX",
    "LEGEND_FONT_PX",
    "BodyColors",
    "LegendEntry",
    "tint",
    "shade",
    "role_color",
    "role_label",
    "component_color",
    "body_colors",
    "drawing_order",
    "legend_entries",
    "pin_radius_mm",
]

OKABE_ITO = {
    "orange": "#e69f00",
    "sky_blue": "#56b4e9",
    "bluish_green": "#009e73",
    "yellow": "#f0e442",
    "blue": "#0072b2",
    "vermillion": "#d55e00",
    "reddish_purple": "#cc79a7",
    "black": "#000000",
}

ROLE_COLORS = {
    "crank": OKABE_ITO["vermillion"],
    "motor_crank": OKABE_ITO["vermillion"],
    "connector": OKABE_ITO["blue"],
    "propagator": OKABE_ITO["bluish_green"],
    "trimmer": OKABE_ITO["reddish_purple"],
    "rocker": OKABE_ITO["orange"],
    "gear": OKABE_ITO["sky_blue"],
}
"""Fill colour of each added building block."""

OTHER_ROLE_COLOR = "#8c7b6b"
"""Fill colour of a role not listed in :data:`ROLE_COLORS` (a warm grey)."""

ROLE_LABELS = {
    "component": "character part",
    "crank": "crank",
    "motor_crank": "motor crank",
    "connector": "connector",
    "propagator": "propagator",
    "trimmer": "trimmer",
    "rocker": "rocker",
    "gear": "gear",
}

BACKGROUND = "#fbf7f0"
"""Warm paper."""
INK = "#3b3024"
"""Text, pin rims: a dark warm brown."""
MUTED_INK = "#8a7d6e"
PIN_FILL = "#fffdf8"
MOTOR_COLOR = OKABE_ITO["vermillion"]
FONT_FAMILY = "system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', Helvetica, Arial, sans-serif"

EDGE_WIDTH_PX = 1.6
PIN_EDGE_WIDTH_PX = 1.4
TRAIL_WIDTH_PX = 1.1
TRAIL_OPACITY = 0.45
PART_OPACITY = 0.9
COMPONENT_OPACITY = 0.96

PIN_RADIUS_MM = 2.0
"""Drawn radius of a pin (a 4 mm pin), kept between :data:`PIN_RADIUS_PX_RANGE` on screen."""
MOTOR_PIN_SCALE = 1.7
PIN_RADIUS_PX_RANGE = (3.5, 9.0)

TITLE_BAND_PX = 46
LEGEND_BAND_PX = 38
PADDING_PX = 16
TITLE_FONT_PX = 20
LEGEND_FONT_PX = 13

_COMPONENT_BASES = ("orange", "sky_blue", "yellow", "bluish_green", "reddish_purple", "blue", "vermillion")
_PAPER = "#fffaf2"


def tint(color: str, amount: float, toward: str = _PAPER) -> str:
    """Mix ``color`` with ``toward`` (``amount`` 0 keeps it, 1 gives ``toward``); hex string."""
    base, target = to_rgb(color), to_rgb(toward)
    return to_hex(tuple(b + (t - b) * amount for b, t in zip(base, target)))


def shade(color: str, factor: float = 0.6) -> str:
    """A darker version of ``color`` for its edge: every channel times ``factor``."""
    return to_hex(tuple(channel * factor for channel in to_rgb(color)))


COMPONENT_PALETTE = tuple(tint(OKABE_ITO[name], 0.58) for name in _COMPONENT_BASES)
"""Soft tints cycled over the character's parts that have no colour of their own."""


@dataclass(frozen=True)
class BodyColors:
    """Fill, edge (hex strings) and fill opacity of one body."""

    fill: str
    edge: str
    opacity: float


@dataclass(frozen=True)
class LegendEntry:
    """One legend item: a label and its swatch colours; ``marker`` is ``"patch"`` or ``"motor"``."""

    label: str
    fill: str
    edge: str
    marker: str = "patch"


def role_color(role: str) -> str:
    """Fill colour of an added part by its role (hex string)."""
    return ROLE_COLORS.get(role, OTHER_ROLE_COLOR)


def role_label(role: str) -> str:
    """Human label of a role for the legend."""
    return ROLE_LABELS.get(role, role.replace("_", " "))


def _valid_color(color: str | None) -> str | None:
    if not color:
        return None
    try:
        return to_hex(to_rgb(color.strip()))
    except ValueError:
        return None


def component_color(body: Body, index: int) -> str:
    """Fill of the ``index``-th character part: its own ``color`` if it parses, else the palette."""
    own = _valid_color(body.color)
    return own if own else COMPONENT_PALETTE[index % len(COMPONENT_PALETTE)]


def body_colors(mechanism: Mechanism) -> dict[str, BodyColors]:
    """Colours of every body of ``mechanism``, keyed by body id."""
    colors = {}
    component_index = 0
    for body in mechanism.bodies:
        if body.role == "component":
            fill = component_color(body, component_index)
            component_index += 1
            colors[body.id] = BodyColors(fill, shade(fill, 0.55), COMPONENT_OPACITY)
        else:
            fill = role_color(body.role)
            colors[body.id] = BodyColors(fill, shade(fill, 0.6), PART_OPACITY)
    return colors


def _layer_key(item: tuple[int, Body]) -> tuple[int, int, int]:
    index, body = item
    return (0 if body.role == "component" else 1, body.layer if body.layer is not None else 0, index)


def drawing_order(mechanism: Mechanism) -> list[Body]:
    """Bodies from back to front: the character's parts first, then added parts, each by layer."""
    return [body for _, body in sorted(enumerate(mechanism.bodies), key=_layer_key)]


def legend_entries(mechanism: Mechanism) -> list[LegendEntry]:
    """One entry per role present (character parts first, crank and motor roles merged), then the motor."""
    colors = body_colors(mechanism)
    entries: dict[str, LegendEntry] = {}
    for body in sorted(mechanism.bodies, key=lambda body: body.role != "component"):
        label = role_label(body.role) if body.role != "motor_crank" else role_label("crank")
        if label not in entries:
            entries[label] = LegendEntry(label, colors[body.id].fill, colors[body.id].edge)
    result = list(entries.values())
    if mechanism.motor:
        result.append(LegendEntry("motor", MOTOR_COLOR, INK, "motor"))
    return result


def pin_radius_mm(pixels_per_mm: float, scale: float = 1.0) -> float:
    """Pin radius in mm: :data:`PIN_RADIUS_MM` times ``scale``, clamped to a readable size on screen."""
    low, high = PIN_RADIUS_PX_RANGE
    radius_px = min(max(PIN_RADIUS_MM * pixels_per_mm, low), high) * scale
    return radius_px / pixels_per_mm

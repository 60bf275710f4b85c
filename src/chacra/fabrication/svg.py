"""Cut sheets as SVG, in laser-cutter convention.

``width``/``height`` in millimetres with a matching ``viewBox`` (one user unit
is one millimetre), hairline strokes and no fills. The engraving comes first
(so it is done while the part is still held by the sheet), then the cuts; each
is a group (an Inkscape layer, ``ENGRAVE`` and ``CUT`` like the DXF's layers)
holding one group per part. Within a part the holes (inner cuts) come before
the outline (outer cut). A 100 mm reference bar checks the scale.
"""

from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

import numpy as np

from chacra.fabrication.settings import ColourPreset
from chacra.fabrication.sheets import PartDrawing, SheetDrawing

__all__ = ["HAIRLINE_MM", "sheet_svg", "element_ids"]

#: Stroke width of every line (mm): what laser drivers take for a vector cut.
HAIRLINE_MM = 0.01


def _number(value: float) -> str:
    text = f"{value:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _points(points: np.ndarray, height: float) -> str:
    return " ".join(f"{_number(x)},{_number(height - y)}" for x, y in points)


def _path(points: np.ndarray, height: float, closed: bool) -> str:
    words = [f"M{_number(points[0][0])},{_number(height - points[0][1])}"]
    words += [f"L{_number(x)},{_number(height - y)}" for x, y in points[1:]]
    if closed:
        words.append("Z")
    return " ".join(words)


def element_ids(parts: tuple[PartDrawing, ...]) -> list[str]:
    """The SVG ids of the parts' groups: ``part-7`` for part 7, ``spacer-3`` for the sheet's third spacer ring."""
    ids, spacers = [], 0
    for part in parts:
        if part.number is None:
            spacers += 1
            ids.append(f"spacer-{spacers}")
        else:
            ids.append(f"part-{part.number}")
    return ids


def _part_cut(part: PartDrawing, element_id: str, height: float, colours: ColourPreset) -> list[str]:
    attributes = f'id="{element_id}" data-body={quoteattr(part.name)}'
    if part.layer is not None:
        attributes += f' data-layer="{part.layer}"'
    lines = [f"  <g {attributes}>"]
    if part.holes:
        lines.append(f'   <g class="inner-cut" stroke="{colours.inner_cut}">')
        for hole in part.holes:
            if hole.points is None:
                lines.append(f'    <circle cx="{_number(hole.centre[0])}" cy="{_number(height - hole.centre[1])}" '
                             f'r="{_number(hole.radius)}"/>')
            else:
                lines.append(f'    <path d="{_path(hole.points, height, True)}"/>')
        lines.append("   </g>")
    lines.append(f'   <path class="outer-cut" stroke="{colours.outer_cut}" d="{_path(part.outline, height, True)}"/>')
    lines.append("  </g>")
    return lines


def sheet_svg(sheet: SheetDrawing, colours: ColourPreset) -> bytes:
    """One sheet as an SVG document (UTF-8 bytes)."""
    width, height = sheet.width, sheet.height
    style = f'fill="none" stroke-width="{HAIRLINE_MM}" stroke-linecap="round" stroke-linejoin="round"'
    lines = [
        '<?xml version="1.0" encoding="UTF-8" standalone="no"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
        f'version="1.1" width="{_number(width)}mm" height="{_number(height)}mm" '
        f'viewBox="0 0 {_number(width)} {_number(height)}">',
        f" <title>{escape(sheet.title)}</title>",
        f" <desc>Laser cut sheet, 1 unit = 1 mm. Cut: {colours.outer_cut} (outlines), {colours.inner_cut} (holes); "
        f"engrave: {colours.engrave}; reference bar: {colours.annotation}.</desc>",
        f' <g id="engrave" inkscape:groupmode="layer" inkscape:label="ENGRAVE" stroke="{colours.engrave}" {style}>',
    ]
    ids = element_ids(sheet.parts)
    for part, element_id in zip(sheet.parts, ids):
        if not part.engrave:
            continue
        lines.append(f'  <g id="engrave-{element_id}" data-body={quoteattr(part.name)}>')
        for stroke in part.engrave:
            lines.append(f'   <polyline points="{_points(stroke, height)}"/>')
        lines.append("  </g>")
    lines.append(" </g>")
    if sheet.reference:
        lines.append(f' <g id="reference" inkscape:groupmode="layer" inkscape:label="REFERENCE" '
                     f'data-length-mm="100" stroke="{colours.annotation}" {style}>')
        for stroke in sheet.reference:
            lines.append(f'  <polyline points="{_points(stroke, height)}"/>')
        lines.append(" </g>")
    lines.append(f' <g id="cut" inkscape:groupmode="layer" inkscape:label="CUT" stroke="{colours.outer_cut}" {style}>')
    for part, element_id in zip(sheet.parts, ids):
        lines += _part_cut(part, element_id, height, colours)
    lines.append(" </g>")
    lines.append("</svg>")
    return ("\n".join(lines) + "\n").encode("utf-8")

"""Cut sheets as DXF, written with ezdxf: R2010, millimetres, layers ``CUT`` and ``ENGRAVE``.

Outlines are closed LWPOLYLINEs, round holes CIRCLEs, labels open
LWPOLYLINEs; each part's entities form a DXF group named after its number.
"""

from __future__ import annotations

import contextlib
import io

import ezdxf
from ezdxf import colors, units

from chacra.fabrication.settings import ColourPreset
from chacra.fabrication.sheets import SheetDrawing

__all__ = ["CUT_LAYER", "ENGRAVE_LAYER", "sheet_dxf"]

CUT_LAYER = "CUT"
ENGRAVE_LAYER = "ENGRAVE"


def _true_colour(css: str) -> int:
    value = css.lstrip("#")
    return colors.rgb2int((int(value[0:2], 16), int(value[2:4], 16), int(value[4:6], 16)))


def _aci(css: str) -> int:
    """The AutoCAD colour index nearest to a CSS hex colour among the seven basic ones."""
    basic = {"#ff0000": 1, "#ffff00": 2, "#00ff00": 3, "#00ffff": 4, "#0000ff": 5, "#ff00ff": 6, "#000000": 7,
             "#ffffff": 7}
    return basic.get(css.lower(), 7)


@contextlib.contextmanager
def _fixed_metadata():
    """No time stamps or random GUIDs in the file: the same sheet always gives the same bytes."""
    before = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = before


def sheet_dxf(sheet: SheetDrawing, colours: ColourPreset) -> bytes:
    """One sheet as a DXF document (bytes)."""
    with _fixed_metadata():
        return _sheet_dxf(sheet, colours)


def _sheet_dxf(sheet: SheetDrawing, colours: ColourPreset) -> bytes:
    document = ezdxf.new("R2010", setup=False, units=units.MM)
    document.header["$INSUNITS"] = units.MM
    document.header["$MEASUREMENT"] = 1
    document.header["$LUNITS"] = 2
    document.header["$EXTMIN"] = (0.0, 0.0, 0.0)
    document.header["$EXTMAX"] = (sheet.width, sheet.height, 0.0)
    cut = document.layers.add(CUT_LAYER, color=_aci(colours.outer_cut))
    cut.rgb = tuple(int(colours.outer_cut[i:i + 2], 16) for i in (1, 3, 5))
    engrave = document.layers.add(ENGRAVE_LAYER, color=_aci(colours.engrave))
    engrave.rgb = tuple(int(colours.engrave[i:i + 2], 16) for i in (1, 3, 5))
    space = document.modelspace()
    inner = {"layer": CUT_LAYER}
    if colours.inner_cut != colours.outer_cut:
        inner["true_color"] = _true_colour(colours.inner_cut)
    spacer = 0
    for part in sheet.parts:
        entities = []
        for stroke in part.engrave:
            entities.append(space.add_lwpolyline(stroke.tolist(), format="xy", dxfattribs={"layer": ENGRAVE_LAYER}))
        for hole in part.holes:
            if hole.points is None:
                entities.append(space.add_circle(tuple(hole.centre), hole.radius, dxfattribs=dict(inner)))
            else:
                entities.append(space.add_lwpolyline(hole.points.tolist(), format="xy", close=True,
                                                     dxfattribs=dict(inner)))
        entities.append(space.add_lwpolyline(part.outline.tolist(), format="xy", close=True,
                                             dxfattribs={"layer": CUT_LAYER}))
        if part.number is not None:
            name = f"PART-{part.number}"
        else:
            spacer += 1
            name = f"SPACER-{spacer}"
        group = document.groups.new(name, description=part.name)
        group.extend(entities)
    reference = {"layer": ENGRAVE_LAYER}
    if colours.annotation != colours.engrave:
        reference["true_color"] = _true_colour(colours.annotation)
    for stroke in sheet.reference:
        space.add_lwpolyline(stroke.tolist(), format="xy", dxfattribs=dict(reference))
    stream = io.StringIO()
    document.write(stream)
    return stream.getvalue().encode("utf-8")

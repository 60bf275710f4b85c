"""The cut sheets, read back: SVG parsed as XML, DXF read with ezdxf."""

import io
import re
import xml.etree.ElementTree as ElementTree

import ezdxf
import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon, box

from chacra.fabrication import FabricationError, FabricationSettings
from chacra.fabrication.nesting import nest
from chacra.fabrication.outputs import export_files

SVG = "{http://www.w3.org/2000/svg}"


def _svg(data: bytes):
    return ElementTree.fromstring(data)


def _path_points(d: str) -> np.ndarray:
    return np.array([[float(x), float(y)] for x, y in re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", d)])


def _outer_cuts(root):
    cut = root.find(f"{SVG}g[@id='cut']")
    outlines = {}
    for group in cut.findall(f"{SVG}g"):
        path = group.find(f"{SVG}path[@class='outer-cut']")
        outlines[group.get("id")] = Polygon(_path_points(path.get("d")))
    return outlines


def test_every_example_writes_all_four_outputs(exports):
    for name, export in exports.items():
        sheets = len(export.sheets.drawings)
        assert len(export.names(".svg")) == sheets == len(export.names(".dxf")) >= 1, name
        assert len(export.names("-assembly.pdf")) == 1
        explained = {p.parts[0] for p in export.problems if p.kind in ("solid", "rim")}  # problems, not broken files
        stl = [n for n in export.names(".stl") if "-part-" in n]
        for number, part in enumerate(export.plan.parts, start=1):
            assert any(f"-part-{number:02d}-" in n for n in stl) or part.body in explained, (name, part.body)
        assert export.names(".mechanism.json")


def test_svg_units_viewbox_strokes_and_groups(exports, settings):
    for name, export in exports.items():
        for file_name in export.names(".svg"):
            root = _svg(export.files[file_name])
            assert root.get("width") == "600mm" and root.get("height") == "400mm"
            assert root.get("viewBox") == "0 0 600 400"
            engrave, cut = root.find(f"{SVG}g[@id='engrave']"), root.find(f"{SVG}g[@id='cut']")
            assert engrave.get("stroke") == "#0000ff" and cut.get("stroke") == "#ff0000"
            for element in root.iter():
                if element.tag in (f"{SVG}path", f"{SVG}circle", f"{SVG}polyline"):
                    assert element.get("fill") in (None, "none")
            for group in (engrave, cut, root.find(f"{SVG}g[@id='reference']")):
                assert group.get("fill") == "none" and float(group.get("stroke-width")) <= 0.025
            ids = [g.get("id") for g in cut.findall(f"{SVG}g")]
            assert len(ids) == len(set(ids))  # one group per part
            bodies = {g.get("data-body") for g in cut.findall(f"{SVG}g") if g.get("id").startswith("part-")}
            sheet = int(file_name.rsplit("-", 1)[1].split(".")[0])
            assert bodies == {p.body for p in export.plan.parts if export.sheets.sheet_of(p.body) == sheet}


def test_the_reference_bar_is_100_mm(exports):
    root = _svg(next(iter(exports.values())).files["excavator-sheet-1.svg"])
    lines = root.find(f"{SVG}g[@id='reference']").findall(f"{SVG}polyline")
    bar = np.array([[float(v) for v in p.split(",")] for p in lines[0].get("points").split()])
    assert bar[1, 0] - bar[0, 0] == pytest.approx(100.0)


def test_no_two_parts_overlap_or_leave_the_sheet(exports, settings):
    for name, export in exports.items():
        for file_name in export.names(".svg"):
            outlines = _outer_cuts(_svg(export.files[file_name]))
            margin = settings.sheet_margin
            usable = box(margin, margin, 600 - margin, 400 - margin)
            for outline in outlines.values():
                assert outline.is_valid and usable.buffer(1e-6).contains(outline), (name, file_name)
            shapes = list(outlines.values())
            tree = shapely.STRtree(shapes)
            close = tree.query(shapes, predicate="dwithin", distance=settings.part_spacing - 1e-3)
            assert all(i == j for i, j in close.T), (name, file_name)


def test_engraving_lies_inside_its_part(exports):
    export = exports["excavator"]
    root = _svg(export.files["excavator-sheet-1.svg"])
    outlines = _outer_cuts(root)
    for group in root.find(f"{SVG}g[@id='engrave']").findall(f"{SVG}g"):
        part = outlines[group.get("id").removeprefix("engrave-")]
        for line in group.findall(f"{SVG}polyline"):
            points = np.array([[float(v) for v in p.split(",")] for p in line.get("points").split()])
            assert part.contains(shapely.linestrings(points))


def test_holes_are_cut_where_the_joints_are(exports):
    for name, export in exports.items():
        plan = export.plan
        holes = sum(len(part.holes) for part in plan.parts) + sum(len(r.holes) for r in plan.spacers)
        holes += sum(len(part.slots) for part in plan.parts)  # clearance slots are inner cuts too
        expected = set()
        for joint in plan.mechanism.joints:
            expected.add((joint.body_a, tuple(np.round(joint.point_a, 3))))
            expected.add((joint.body_b, tuple(np.round(joint.point_b, 3))))
        assert sum(len(part.holes) for part in plan.parts) == len(expected), name
        cut = 0
        for file_name in export.names(".svg"):
            for group in _svg(export.files[file_name]).find(f"{SVG}g[@id='cut']").findall(f"{SVG}g"):
                inner = group.find(f"{SVG}g[@class='inner-cut']")
                cut += 0 if inner is None else len(list(inner))
        assert cut == holes, name


def test_dxf_units_layers_and_entities(exports):
    for name, export in exports.items():
        plan = export.plan
        polylines = circles = 0
        for file_name in export.names(".dxf"):
            document = ezdxf.read(io.StringIO(export.files[file_name].decode("utf-8")))
            assert document.dxfversion == "AC1024"  # R2010
            assert document.header["$INSUNITS"] == 4  # millimetres
            assert {"CUT", "ENGRAVE"} <= {layer.dxf.name for layer in document.layers}
            space = document.modelspace()
            assert {e.dxf.layer for e in space} <= {"CUT", "ENGRAVE"}
            for entity in space.query("LWPOLYLINE[layer=='CUT']"):
                assert entity.closed
                polylines += 1
            circles += len(space.query("CIRCLE[layer=='CUT']"))
            for entity in space.query("CIRCLE"):
                assert entity.dxf.layer == "CUT"
            for x, y, *_ in (p for e in space.query("LWPOLYLINE") for p in e.get_points()):
                assert 0 <= x <= 600 and 0 <= y <= 400
        outlines = len(plan.parts) + len(plan.spacers)
        d_holes = 1  # the motor's D-shaped hole is a closed polyline
        holes = sum(len(p.holes) for p in plan.parts) + sum(len(r.holes) for r in plan.spacers)
        slots = sum(len(p.slots) for p in plan.parts)  # clearance slots are closed polylines too
        assert polylines == outlines + d_holes + slots, name
        assert circles == holes - d_holes, name


def test_boxes_colours_and_no_kerf(designed):
    settings = FabricationSettings(colours="boxes", compensate_kerf=False)
    export = export_files(designed["nodding-bird"], settings)
    root = _svg(export.files["nodding-bird-sheet-1.svg"])
    assert root.find(f"{SVG}g[@id='engrave']").get("stroke") == "#00ff00"
    assert root.find(f"{SVG}g[@id='reference']").get("stroke") == "#ff0000"
    part = root.find(f"{SVG}g[@id='cut']").find(f"{SVG}g")
    assert part.find(f"{SVG}path[@class='outer-cut']").get("stroke") == "#000000"
    assert part.find(f"{SVG}g[@class='inner-cut']").get("stroke") == "#0000ff"
    radii = {float(c.get("r")) for c in root.iter(f"{SVG}circle")}
    assert radii == {1.6}  # nominal holes: no kerf taken off


def test_kerf_grows_outlines_and_shrinks_holes(exports, settings):
    export = exports["nodding-bird"]
    root = _svg(export.files["nodding-bird-sheet-1.svg"])
    radii = {round(float(c.get("r")), 3) for c in root.iter(f"{SVG}circle")}
    assert radii == {round(settings.hole / 2 - settings.kerf / 2, 3)}
    drawn = sum(Polygon(p.outline).area for d in export.sheets.drawings for p in d.parts if p.number is not None)
    nominal = sum(Polygon(p.outline).area for p in export.plan.parts)
    assert drawn > nominal


def test_a_part_larger_than_the_sheet_is_a_clear_error():
    with pytest.raises(FabricationError) as caught:
        nest([Polygon([(0, 0), (700, 0), (700, 20), (0, 20)])], ["boom"], FabricationSettings())
    assert str(caught.value) == ("part boom: is 700 x 20 mm and does not fit on a 600 x 400 mm sheet with 5 mm "
                                 "margins; use a larger --sheet")


def test_small_sheets_need_more_of_them(designed):
    settings = FabricationSettings(sheet_width=250, sheet_height=160)
    export = export_files(designed["excavator"], settings)
    assert len(export.sheets.drawings) > 1
    for file_name in export.names(".svg"):
        root = _svg(export.files[file_name])
        assert root.get("viewBox") == "0 0 250 160"
        outlines = list(_outer_cuts(root).values())
        assert all(box(5, 5, 245, 155).buffer(1e-6).contains(o) for o in outlines)
        for i, first in enumerate(outlines):
            for second in outlines[i + 1:]:
                assert first.distance(second) >= settings.part_spacing - 1e-3

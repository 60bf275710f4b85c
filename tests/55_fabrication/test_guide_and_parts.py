"""The assembly guide (read back with pypdf) and the printable parts (binary STL)."""

import io
import struct

import numpy as np
import pypdf
import pytest
from shapely.geometry import Polygon


def _text(data: bytes) -> str:
    reader = pypdf.PdfReader(io.BytesIO(data))
    return "\n".join(page.extract_text() for page in reader.pages), len(reader.pages)


def test_the_guide_opens_and_lists_every_pin(exports):
    for name, export in exports.items():
        text, pages = _text(export.files[f"{name}-assembly.pdf"])
        assert pages >= 5, name
        for heading in ("Bill of materials", "Pins", "Spacers and washers", "Motor", "Pin stacks", "pose A", "pose B"):
            assert heading in text, (name, heading)
        for pin in export.plan.pins:  # the stacks are a table (test_guide_prints); the pins' places listed
            assert f"{pin.id} ({'motor shaft' if pin.motor else f'pin {pin.diameter:g} x {pin.length:.1f} mm'}) at (" \
                   in text, (name, pin.id)
        for part in export.plan.parts:
            assert part.body in text


def test_the_guide_is_reproducible(designed, plans):
    from chacra.fabrication.outputs import export_files

    first = export_files(designed["nodding-bird"], plan=plans["nodding-bird"])
    second = export_files(designed["nodding-bird"], plan=plans["nodding-bird"])
    assert first.files == second.files


def _read_stl(data: bytes) -> np.ndarray:
    count = struct.unpack("<I", data[80:84])[0]
    assert len(data) == 84 + 50 * count
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    return np.frombuffer(data[84:], dtype=record)["corners"].astype(float)


def test_stl_parts_are_closed_solids_of_the_material(exports, settings):
    export = exports["excavator"]
    for number, part in enumerate(export.plan.parts, start=1):
        name = next(n for n in export.names(".stl") if f"-part-{number:02d}-" in n)
        triangles = _read_stl(export.files[name])
        # closed: every edge is used by exactly two triangles, once each way
        keys = np.round(triangles, 4)
        edges = {}
        for tri in keys:
            for a, b in ((0, 1), (1, 2), (2, 0)):
                edge = (tuple(tri[a]), tuple(tri[b]))
                edges[edge] = edges.get(edge, 0) + 1
        assert all(edges.get((b, a), 0) == count for (a, b), count in edges.items())
        z = triangles[..., 2]
        assert z.min() == pytest.approx(0) and z.max() == pytest.approx(settings.thickness)
        # volume (divergence theorem) = area less holes x thickness
        volume = np.einsum("ij,ij->i", triangles[:, 0], np.cross(triangles[:, 1], triangles[:, 2])).sum() / 6
        area = Polygon(part.outline).area - sum(np.pi * (h.diameter / 2) ** 2 for h in part.holes)
        assert volume == pytest.approx(area * settings.thickness, rel=0.01)


def test_the_bill_of_materials_keeps_its_columns_for_long_names(plans):
    """The Ballerina's part names run to 39 characters: every row's role, layer and sheet stand under their
    headings all the same (the columns are as wide as their longest entry)."""
    from chacra.fabrication.pdf import guide_lines
    from chacra.fabrication.sheets import sheet_drawings

    plan = plans["ballerina"]
    lines = guide_lines(plan, sheet_drawings(plan))
    start = lines.index("## Parts") + 2
    header, rows = lines[start], lines[start + 1: start + 1 + len(plan.parts)]
    assert max(len(part.body) for part in plan.parts) > 36
    role_at, layer_end = header.index("role"), header.index("layer") + len("layer")
    for row, part in zip(rows, plan.parts):
        assert row[role_at:].startswith(part.role + " "), row
        assert row[:layer_end].endswith(f" {plan.layers[part.body]}"), row

"""The application layer: design writes ready-to-cut mechanisms, exports write folders and zips."""

import io
from dataclasses import replace
import json
import zipfile

import pytest

import chacra
from chacra.app import design_to_file
from chacra.app.export import export_archive, export_to_directory
from chacra.examples import example
from chacra.fabrication import FabricationError
from chacra.geometry import Transform
from chacra.model import MechanismBuilder


def test_design_is_layered_and_physical_unless_asked_not_to():
    character = example("nodding-bird")
    raw = chacra.design(character, fabricate=False)
    assert all(b.layer is None for b in raw.bodies)
    assert any(b.outline is None for b in raw.bodies if b.role != "component")
    ready = chacra.design(character, allow_unbuildable=True)
    assert all(b.layer is not None and b.outline is not None for b in ready.bodies)
    for mine, original in zip(ready.components, character.components):  # components keep their sketch
        assert (mine.outline == original.outline).all()


def test_design_to_file_writes_layers_and_outlines(tmp_path):
    path = tmp_path / "bird.chacra.json"
    example("nodding-bird").save(path)
    design_to_file(path, tmp_path / "bird.mechanism.json", allow_unbuildable=True)
    document = json.loads((tmp_path / "bird.mechanism.json").read_text())
    assert all("layer" in body and "outline" in body for body in document["bodies"])
    design_to_file(path, tmp_path / "raw.mechanism.json", fabricate=False)
    raw = json.loads((tmp_path / "raw.mechanism.json").read_text())
    assert not any("layer" in body for body in raw["bodies"])


def test_export_archive_holds_every_file(designed):
    data = export_archive(designed["nodding-bird"])
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        names = archive.namelist()
        assert archive.testzip() is None
    assert all(name.startswith("nodding-bird-fabrication/") for name in names)
    short = [name.split("/", 1)[1] for name in names]
    assert {"nodding-bird-sheet-1.svg", "nodding-bird-sheet-1.dxf", "nodding-bird-assembly.pdf",
            "nodding-bird.mechanism.json"} <= set(short)
    assert sum(name.endswith(".stl") for name in short) >= len(designed["nodding-bird"].bodies)


def test_export_to_directory_writes_atomically_and_reports(tmp_path, designed):
    source = tmp_path / "bird.mechanism.json"
    designed["nodding-bird"].save(source)
    report = export_to_directory(source, tmp_path / "out", allow_unbuildable=True)
    assert all(path.exists() for path in report.files)
    assert not list((tmp_path / "out").glob("**/*.tmp*"))
    assert report.describe().startswith(f"{report.parts} parts in {report.layers} layers")


def test_strict_export_refuses_parts_that_cannot_be_made(tmp_path):
    builder = MechanismBuilder("short", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[0, 0], [100, 0], [100, 40], [0, 40]])
    builder.add_bar("crank", "crank", [20, 20], [22, 20])
    builder.motor(builder.pin("plate", "crank", [20, 20]))
    builder.add_bar("rod", "trimmer", [22, 20], [80, 30])
    builder.add_bar("lever", "rocker", [80, 10], [80, 30])
    builder.pin("crank", "rod", [22, 20])
    builder.pin("rod", "lever", [80, 30])
    builder.pin("plate", "lever", [80, 10])
    mechanism = builder.build()
    mechanism = replace(mechanism, bodies=tuple(replace(b, pose_b=b.pose_a) for b in mechanism.bodies))
    source = tmp_path / "m.mechanism.json"
    mechanism.save(source)
    with pytest.raises(FabricationError, match="^part crank: the holes of motor shaft and pin 1 are 2.0 mm apart"):
        export_to_directory(source, tmp_path / "out", strict=True)
    assert not (tmp_path / "out").exists()

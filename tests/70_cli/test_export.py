"""``chacra export``: the outputs it writes, and its errors (one line, the right exit code, no traceback)."""

import io
from dataclasses import replace
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import ezdxf
import pytest

import chacra
from chacra.cli.main import main
from chacra.examples import example
from chacra.geometry import Transform
from chacra.model import MechanismBuilder


@pytest.fixture(scope="module")
def bird(tmp_path_factory):
    """The excavator designed (layered) into a mechanism file: it passes the fabrication check."""
    folder = tmp_path_factory.mktemp("excavator")
    path = folder / "excavator.mechanism.json"
    chacra.design(example("excavator")).save(path)
    return path


def _pdf_text(path) -> str:
    import pypdf

    return " ".join(page.extract_text() for page in pypdf.PdfReader(str(path)).pages)


def run(*arguments, cwd=None):
    environment = dict(os.environ, MPLBACKEND="Agg")
    environment.pop("CHACRA_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "chacra", "export", *map(str, arguments)], capture_output=True,
                          text=True, timeout=300, env=environment, cwd=cwd)


def one_error_line(result) -> str:
    assert "Traceback" not in result.stderr + result.stdout
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    return lines[0]


def test_export_writes_sheets_guide_parts_and_the_layered_mechanism(bird, tmp_path):
    result = run(bird, "-o", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    out = tmp_path / "out"
    names = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert "excavator-sheet-1.svg" in names and "excavator-sheet-1.dxf" in names
    assert "excavator-assembly.pdf" in names and "excavator.mechanism.json" in names
    assert sum(n.startswith("stl/") for n in names) >= 8
    assert result.stdout.strip().endswith(f"into {out}")
    assert chacra.load(out / "excavator.mechanism.json").body("cab").layer == 0


def test_export_options_reach_the_files(bird, tmp_path):
    code = main(["export", str(bird), "-o", str(tmp_path), "--sheet", "500x300", "--thickness", "3", "--kerf", "0.2",
                 "--pin", "2", "--clearance", "0.3", "--colours", "boxes", "--press-fit"])
    assert code == 0
    root = ElementTree.fromstring((tmp_path / "excavator-sheet-1.svg").read_bytes())
    assert (root.get("width"), root.get("height"), root.get("viewBox")) == ("500mm", "300mm", "0 0 500 300")
    ns = "{http://www.w3.org/2000/svg}"
    assert root.find(f"{ns}g[@id='engrave']").get("stroke") == "#00ff00"
    radii = {round(float(c.get("r")), 3) for c in root.iter(f"{ns}circle")}
    assert round((2.3 - 0.2) / 2, 3) in radii  # running holes: pin + clearance, less the kerf
    assert round((1.9 - 0.2) / 2, 3) in radii  # the press fit of the part that holds each pin
    document = ezdxf.read(io.StringIO((tmp_path / "excavator-sheet-1.dxf").read_text()))
    assert document.header["$INSUNITS"] == 4


def test_no_kerf(bird, tmp_path):
    assert main(["export", str(bird), "-o", str(tmp_path), "--no-kerf", "--hole", "3.4"]) == 0
    root = ElementTree.fromstring((tmp_path / "excavator-sheet-1.svg").read_bytes())
    radii = {float(c.get("r")) for c in root.iter("{http://www.w3.org/2000/svg}circle")}
    assert 1.7 in radii


@pytest.mark.parametrize("options, message", [
    (["--sheet", "600by400"], "error: --sheet: expected WIDTHxHEIGHT in mm, e.g. 600x400, got '600by400'"),
    (["--sheet", "0x400"], "error: --sheet: both sides must be more than 0 mm, got '0x400'"),
    (["--thickness", "0"], "error: --thickness: must be from 1 mm to 20 mm, got 0"),
    (["--sheet", "10x10"], "error: --sheet: the 5 mm margins leave no room on a 10 x 10 mm sheet"),
    (["--kerf", "-1"], "error: --kerf: must be at least 0 mm, got -1"),
    (["--pin", "3", "--hole", "2.5"], "error: --hole: must be larger than the pin (3 mm) to turn on it, got 2.5"),
    (["--clearance", "0"], "error: --clearance: must be more than 0 mm, got 0"),
    (["--kerf", "4"], "error: --kerf: must be less than the hole (3.2 mm), got 4"),
    (["--kerf", "0.2", "--no-kerf"], "error: --no-kerf: contradicts --kerf 0.2: give one of them"),
    (["--strict", "--allow-unbuildable"], "error: --strict: contradicts --allow-unbuildable: give one of them"),
])
def test_invalid_options_exit_2_naming_the_option(bird, tmp_path, options, message, capsys):
    code = main(["export", str(bird), "-o", str(tmp_path / "out"), *options])
    assert code == 2
    assert capsys.readouterr().err.strip() == message
    assert not (tmp_path / "out").exists()


def test_usage_errors_exit_2(bird, tmp_path, capsys):
    with pytest.raises(SystemExit) as caught:
        main(["export", str(bird), "-o", str(tmp_path), "--colours", "neon"])
    assert caught.value.code == 2 and "invalid choice: 'neon'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as caught:
        main(["export", str(bird), "-o", str(tmp_path), "--hole", "3.3", "--clearance", "0.3"])
    assert caught.value.code == 2 and "not allowed with argument" in capsys.readouterr().err


def test_a_missing_or_wrong_file_exits_2(tmp_path, capsys):
    assert main(["export", str(tmp_path / "none.mechanism.json"), "-o", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip() == f"error: {tmp_path / 'none.mechanism.json'}: no such file"
    character = tmp_path / "bird.chacra.json"
    example("nodding-bird").save(character)
    assert main(["export", str(character), "-o", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip().startswith(f"error: {character}:")


def test_a_part_larger_than_the_sheet_exits_1(bird, tmp_path):
    result = run(bird, "-o", tmp_path / "out", "--sheet", "120x60")
    assert result.returncode == 1
    line = one_error_line(result)
    assert line.startswith("error: part cab: is ")
    assert line.endswith("does not fit on a 120 x 60 mm sheet with 5 mm margins; use a larger --sheet")
    assert not (tmp_path / "out").exists()


def _short_crank():
    """A crank whose two holes are 2.5 mm apart: it cannot be made with 3.2 mm holes."""
    builder = MechanismBuilder("short-crank", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[0, 0], [100, 0], [100, 40], [0, 40]])
    builder.add_bar("crank", "crank", [20, 20], [22.5, 20])
    builder.motor(builder.pin("plate", "crank", [20, 20]))
    builder.add_bar("rod", "trimmer", [22.5, 20], [80, 30])
    builder.add_bar("lever", "rocker", [80, 10], [80, 30])
    builder.pin("crank", "rod", [22.5, 20])
    builder.pin("rod", "lever", [80, 30])
    builder.pin("plate", "lever", [80, 10])
    mechanism = builder.build()
    return replace(mechanism, bodies=tuple(replace(b, pose_b=b.pose_a) for b in mechanism.bodies))


_MERGED = ("part crank: the holes of motor shaft and pin 1 are 2.5 mm apart: they merge into one (3 and 3.2 mm holes "
           "with 2 mm of wall between them need 5.1 mm); the mechanism needs a longer arm there, or thinner pins "
           "(--pin, --hole)")


@pytest.mark.parametrize("flags", [[], ["--strict"]])
def test_problems_refuse_the_export_by_default_and_with_strict(tmp_path, capsys, flags):
    path = tmp_path / "short.mechanism.json"
    _short_crank().save(path)
    assert main(["export", str(path), "-o", str(tmp_path / "refused"), *flags]) == 1
    err = capsys.readouterr().err.strip()
    assert err == f"error: {_MERGED}; --allow-unbuildable writes the files with the problems listed"
    assert not (tmp_path / "refused").exists()


def test_allow_unbuildable_writes_the_files_and_lists_the_problems(tmp_path, capsys):
    path = tmp_path / "short.mechanism.json"
    _short_crank().save(path)
    assert main(["export", str(path), "-o", str(tmp_path / "lenient"), "--allow-unbuildable"]) == 0
    err = capsys.readouterr().err
    assert err.splitlines()[0] == f"warning: {_MERGED}"
    assert (tmp_path / "lenient" / "short-crank-sheet-1.svg").exists()
    text = _pdf_text(tmp_path / "lenient" / "short-crank-assembly.pdf")
    assert "Problems to fix before cutting" in text and "they merge into one" in text


def test_one_failing_output_never_loses_the_others(bird, tmp_path, capsys, monkeypatch):
    import chacra.fabrication.outputs as outputs

    def broken(drawing, colours):
        raise RuntimeError("the SVG writer broke")

    monkeypatch.setattr(outputs, "sheet_svg", broken)
    assert main(["export", str(bird), "-o", str(tmp_path / "out")]) == 1
    captured = capsys.readouterr()
    assert captured.err.strip() == ("error: file excavator-sheet-1.svg: could not be made (RuntimeError: the SVG "
                                    "writer broke)")
    out = tmp_path / "out"
    assert not (out / "excavator-sheet-1.svg").exists()
    for name in ("excavator-sheet-1.dxf", "excavator-assembly.pdf", "excavator.mechanism.json"):
        assert (out / name).exists(), name
    assert len(list((out / "stl").glob("*.stl"))) >= 12
    assert "wrote 0 SVG and 1 DXF sheet(s)" in captured.out


def test_every_example_stl_is_watertight_and_2_manifold(tmp_path):
    import struct

    import numpy as np

    from chacra.examples import example_names
    from chacra.fabrication.stl import closed_manifold

    for name in example_names():
        path = tmp_path / f"{name}.mechanism.json"
        chacra.design(example(name), allow_unbuildable=True).save(path)
        assert main(["export", str(path), "-o", str(tmp_path / name), "--allow-unbuildable"]) == 0
        files = sorted((tmp_path / name / "stl").glob("*.stl"))
        assert files, name
        for file in files:
            data = file.read_bytes()
            count = struct.unpack("<I", data[80:84])[0]
            record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
            corners = np.frombuffer(data[84:], dtype=record)["corners"].reshape(-1, 3)
            assert len(corners) == 3 * count
            _, index = np.unique(np.round(corners, 4), axis=0, return_inverse=True)
            assert closed_manifold(index.reshape(-1, 3)), file.name  # every edge in two triangles, once each way


def test_exporting_again_removes_what_the_earlier_export_left(bird, tmp_path, capsys):
    out = tmp_path / "out"
    (out / "stl").mkdir(parents=True)
    # an earlier export's third sheet and a part since renamed; the person's own files
    for name in ("excavator-sheet-3.svg", "excavator-sheet-3.dxf", "stl/excavator-part-99-old.stl", "notes.txt",
                 "dragon-neck-sheet-3.svg", "stl/other.stl"):
        (out / name).write_text("old")
    assert main(["export", str(bird), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert printed.strip().endswith(
        f"into {out}; removed 3 file(s) an earlier export left there (excavator-sheet-3.dxf, "
        "excavator-sheet-3.svg, excavator-part-99-old.stl)")
    left = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert {"notes.txt", "dragon-neck-sheet-3.svg", "stl/other.stl", "excavator-sheet-1.svg"} <= set(left)
    assert not any("sheet-3" in name and name.startswith("excavator") for name in left)
    assert "stl/excavator-part-99-old.stl" not in left


@pytest.mark.parametrize(("output", "why"), [("made.txt", "it is a file"),
                                              ("made.txt/cut", "made.txt is a file")])
def test_an_output_that_cannot_be_a_folder_is_one_line(bird, tmp_path, output, why):
    (tmp_path / "made.txt").write_text("mine")
    result = run(bird, "-o", output, cwd=tmp_path)
    assert result.returncode == 2
    assert one_error_line(result) == (f"error: {output}: cannot be the folder to write into: {why}; choose "
                                      "another -o")
    assert (tmp_path / "made.txt").read_text() == "mine"

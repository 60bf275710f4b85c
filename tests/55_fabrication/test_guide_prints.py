"""The assembly guide prints: every page keeps its text and drawings inside the printable area, no text over text.

Read with poppler (Debian's poppler-utils): ``pdftotext -bbox`` gives every word's box, ``pdftoppm`` the pixels.
"""

import re
import shutil
import subprocess

import numpy as np
import pytest

from chacra.fabrication.outputs import export_files
from chacra.fabrication.pdf import PAPERS

pytestmark = pytest.mark.skipif(shutil.which("pdftotext") is None or shutil.which("pdftoppm") is None,
                                reason="poppler-utils (pdftotext, pdftoppm) is not installed")

_PT = 72 / 25.4
_PRINTABLE_MM = 6.35  # the widest unprinted border of common printers (a quarter inch)
_WORD = re.compile(r'<word xMin="([\d.]+)" yMin="([\d.]+)" xMax="([\d.]+)" yMax="([\d.]+)">([^<]*)</word>')
_PAGE = re.compile(r'<page width="([\d.]+)" height="([\d.]+)">')


def words_by_page(path):
    html = subprocess.run(["pdftotext", "-bbox", str(path), "-"], capture_output=True, text=True, check=True).stdout
    pages = []
    for chunk in html.split("<page ")[1:]:
        size = _PAGE.search("<page " + chunk)
        words = [(float(a), float(b), float(c), float(d), text) for a, b, c, d, text in _WORD.findall(chunk)]
        pages.append(((float(size.group(1)), float(size.group(2))), words))
    return pages


def _overlaps(words):
    found = []
    boxes = np.array([w[:4] for w in words])
    for i in range(len(words)):
        a = boxes[i]
        others = boxes[i + 1:]
        width = np.minimum(a[2], others[:, 2]) - np.maximum(a[0], others[:, 0])
        height = np.minimum(a[3], others[:, 3]) - np.maximum(a[1], others[:, 1])
        for j in np.flatnonzero((width > 0.6) & (height > 0.6)):
            found.append((words[i][4], words[i + 1 + j][4]))
    return found


def assert_prints(path, paper, tmp_path):
    paper_width, paper_height = PAPERS[paper]
    pages = words_by_page(path)
    assert pages
    for number, ((width, height), words) in enumerate(pages, start=1):
        assert sorted((width, height)) == pytest.approx(sorted((paper_width * _PT, paper_height * _PT)), abs=1.0)
        inside = _PRINTABLE_MM * _PT
        for x0, y0, x1, y1, text in words:
            assert inside <= x0 and x1 <= width - inside and inside <= y0 and y1 <= height - inside, \
                (path.name, number, text, (x0, y0, x1, y1))
        assert not _overlaps(words), (path.name, number, _overlaps(words)[:5])
    # the drawings too: no ink in the unprinted border
    prefix = tmp_path / path.stem
    subprocess.run(["pdftoppm", "-gray", "-r", "30", str(path), str(prefix)], check=True)
    images = sorted(tmp_path.glob(f"{path.stem}*.pgm"))
    assert len(images) == len(pages)
    for image in images:
        pixels = _read_pgm(image)
        border = int(np.ceil(_PRINTABLE_MM / 25.4 * 30))
        ink = pixels < 200
        for edge in (ink[:border], ink[-border:], ink[:, :border], ink[:, -border:]):
            assert not edge.any(), image.name


def _read_pgm(path) -> np.ndarray:
    data = path.read_bytes()
    parts = data.split(maxsplit=4)
    width, height = int(parts[1]), int(parts[2])
    return np.frombuffer(parts[4][-width * height:], dtype=np.uint8).reshape(height, width)


def test_every_example_guide_prints_on_a4(exports, tmp_path):
    for name, export in exports.items():
        path = tmp_path / f"{name}-assembly.pdf"
        path.write_bytes(export.files[f"{name}-assembly.pdf"])
        assert_prints(path, "a4", tmp_path)


@pytest.mark.parametrize("name", ["dragon-neck", "ballerina"])
def test_the_largest_guides_print_on_letter(designed, plans, name, tmp_path):
    export = export_files(designed[name], plan=plans[name], paper="letter")
    path = tmp_path / f"{name}-assembly.pdf"
    path.write_bytes(export.files[f"{name}-assembly.pdf"])
    assert_prints(path, "letter", tmp_path)


def test_pin_stacks_are_a_table(exports):
    export = exports["dragon-neck"]
    import io

    import pypdf

    text = "\n".join(page.extract_text() for page in pypdf.PdfReader(io.BytesIO(
        export.files["dragon-neck-assembly.pdf"])).pages)
    assert "Pin stacks (back to front)" in text
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("pin") and "L0" in line)
    assert lines[start].split()[:3] == ["pin", "size", "L0"]
    assert export.plan.layering.count <= 20  # one table holds every layer
    rows = lines[start + 2:start + 2 + len(export.plan.pins)]
    numbers = {part.body: index + 1 for index, part in enumerate(export.plan.parts)}
    for pin, row in zip(export.plan.pins, rows):
        assert row.startswith(pin.id + " ")
        size = row[len(pin.id):].split()[0]
        assert size == ("shaft" if pin.motor else f"{pin.diameter:g}x{pin.length:.1f}")
        cells = row[len(pin.id):].split()[1:]
        expected = [str(numbers[e.body]) if e.body else ("ring" if e.ring else "free") for e in pin.stack]
        assert [cell.rstrip("*") for cell in cells] == expected, (pin.id, row)


def test_every_part_label_is_at_least_2_mm_high(exports, settings):
    assert settings.min_label_height == 2.0
    for name, export in exports.items():
        unlabelled = {p.parts[0] for p in export.problems if p.kind == "label"}
        for part in export.plan.parts:
            label = export.sheets.labels[part.body]
            if label is None:
                assert part.body in unlabelled, (name, part.body)
                continue
            assert label.height >= 2.0 - 1e-9, (name, part.body, label.height)
        drawn = [d for sheet in export.sheets.drawings for d in sheet.parts if d.name in export.sheets.labels]
        assert all(d.engrave and d.label for d in drawn if export.sheets.labels[d.name] is not None), name


def test_a_part_named_in_a_script_the_font_lacks_prints_without_a_word_to_the_terminal(tmp_path):
    """Its name shows as boxes in the guide (its id is in the files); matplotlib's glyph warnings stay inside."""
    import warnings

    import chacra
    from chacra.examples import example
    from chacra.formats import parse_character
    from chacra.formats.writing import character_to_json

    text = character_to_json(example("nodding-bird")).decode().replace('"head"', '"首"')
    mechanism = chacra.design(parse_character(text.encode(), "bird.chacra.json"), allow_unbuildable=True)
    assert any(body.id == "首" for body in mechanism.bodies)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        export = export_files(mechanism)
    assert not [w for w in caught if "Glyph" in str(w.message)]
    assert any(name.endswith("-assembly.pdf") for name in export.files)

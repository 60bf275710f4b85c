import numpy as np
from shapely.geometry import LineString, Point, Polygon

from chacra.fabrication import FabricationSettings
from chacra.fabrication.font import ADVANCE, CAP_HEIGHT, GLYPHS, glyph_strokes, text_strokes, text_width
from chacra.fabrication.labels import label_texts, place_label
from chacra.fabrication.parts import Hole, Part


def test_font_covers_ids_and_layers():
    for char in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_/:.() ":
        assert char in GLYPHS
    assert glyph_strokes("a") is GLYPHS["A"]  # lower case is engraved as capitals
    assert glyph_strokes("~") is GLYPHS["?"]
    for strokes in GLYPHS.values():
        for stroke in strokes:
            assert stroke.shape[1] == 2 and len(stroke) >= 2
            assert stroke[:, 0].min() >= 0 and stroke[:, 0].max() <= 4
            assert stroke[:, 1].min() >= -1 and stroke[:, 1].max() <= CAP_HEIGHT


def test_text_strokes_are_scaled_and_advance():
    strokes = text_strokes("L1", 3.0)
    points = np.vstack(strokes)
    assert points[:, 1].max() == 3.0 and points[:, 1].min() == 0.0
    assert points[:, 0].max() <= text_width("L1", 3.0) + 1e-9
    assert text_width("L1", 6.0) == ADVANCE + 4.0


def test_label_fits_inside_the_part_away_from_holes():
    outline = np.array([[-5.0, -5.0], [80.0, -5.0], [80.0, 5.0], [-5.0, 5.0]])
    part = Part("arm:trimmer", "trimmer", outline, (Hole(np.zeros(2), 3.2, "pin 1"), Hole(np.array([75.0, 0]), 3.2, "pin 2")))
    label = place_label(part, label_texts(part, 4, 2), FabricationSettings())
    assert label.text == "arm:trimmer L2"
    region = Polygon(outline)
    for stroke in label.strokes:
        line = LineString(stroke)
        assert region.contains(line)
        for hole in part.holes:
            assert line.distance(Point(hole.centre)) > hole.diameter / 2


def test_label_falls_back_to_the_number_on_a_small_part():
    outline = np.array([[-4.0, -4.0], [14.0, -4.0], [14.0, 4.0], [-4.0, 4.0]])
    part = Part("a-very-long-body-name:connector-1", "connector", outline, (Hole(np.zeros(2), 3.2, "pin 1"),))
    label = place_label(part, label_texts(part, 17, 3), FabricationSettings())
    assert label is not None and label.text in ("17 L3", "17")
    assert all(Polygon(outline).contains(LineString(s)) for s in label.strokes)


def test_no_label_where_nothing_fits():
    part = Part("tiny", "bar", np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]]), ())
    assert place_label(part, ["1"], FabricationSettings()) is None

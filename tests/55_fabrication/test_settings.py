import pytest

from chacra.fabrication import COLOUR_PRESETS, FabricationSettings


def test_defaults_follow_the_issue():
    settings = FabricationSettings()
    assert (settings.sheet_width, settings.sheet_height) == (600, 400)
    assert (settings.thickness, settings.kerf, settings.compensate_kerf) == (4, 0.15, True)
    assert (settings.pin, settings.hole, settings.press_fit) == (3.0, 3.2, False)
    assert settings.kerf_offset == pytest.approx(0.075)
    assert settings.held_hole == pytest.approx(2.9)
    assert settings.slot_width >= settings.hole + 2 * settings.min_wall


def test_colour_presets():
    assert (COLOUR_PRESETS["default"].outer_cut, COLOUR_PRESETS["default"].engrave) == ("#ff0000", "#0000ff")
    boxes = COLOUR_PRESETS["boxes"]  # boxes.py: OUTER_CUT black, INNER_CUT blue, ETCHING green, ANNOTATIONS red
    assert (boxes.outer_cut, boxes.inner_cut, boxes.engrave, boxes.annotation) == ("#000000", "#0000ff", "#00ff00",
                                                                                 "#ff0000")


def test_no_kerf_compensation():
    assert FabricationSettings(compensate_kerf=False).kerf_offset == 0


@pytest.mark.parametrize("changes, message", [
    ({"thickness": 0}, "thickness: must be a positive number of mm, got 0"),
    ({"kerf": -0.1}, "kerf: must be a number of mm, at least 0, got -0.1"),
    ({"pin": 3.0, "hole": 3.0}, "hole: must be larger than the pin (3 mm) to turn on it, got 3"),
    ({"colours": "neon"}, "colours: must be one of default, boxes, got 'neon'"),
    ({"check_steps": 5}, "check_steps: must be a whole number of at least 12, got 5"),
    ({"sheet_width": 8, "sheet_height": 8}, "sheet_margin: the 5 mm margins leave no room on a 8 x 8 mm sheet"),
])
def test_invalid_settings_name_the_setting(changes, message):
    with pytest.raises(ValueError) as caught:
        FabricationSettings(**changes)
    assert str(caught.value) == message


def test_with_options_checks_names():
    assert FabricationSettings().with_options(pin=2.0, hole=2.2).pin == 2.0
    with pytest.raises(ValueError, match="thikness: no such fabrication setting"):
        FabricationSettings().with_options(thikness=3)

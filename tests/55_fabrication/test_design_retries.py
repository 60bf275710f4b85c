"""What `chacra design` does when the design asked for cannot be laid out, and with pins thinner than the defaults."""

import pytest

import chacra.app.design as app_design
from chacra.app.design import LAYOUT_SEEDS, aimed_hardware, design_checked
from chacra.examples import example
from chacra.fabrication.errors import UnbuildableError
from chacra.fabrication.problems import Problem
from chacra.hardware import DEFAULT_HARDWARE, Hardware
from chacra.synthesis.buildable import shortest_gap

PASSES = Problem("part neck4", "in layer 4 passes over pin 28 at motor angle 0.0 degrees", "change {seed} and design "
                 "again", kind="pin", parts=("neck4",), pin="pin 28")


def test_aimed_hardware_keeps_the_defaults_where_the_pins_are_thinner():
    assert aimed_hardware(Hardware(pin=2.0, hole=2.2)) == DEFAULT_HARDWARE
    assert aimed_hardware(Hardware(pin=2.5, hole=2.7, thickness=3.0)) == Hardware(thickness=3.0)
    # only what falls short of the defaults is raised: a wider rim stays
    assert aimed_hardware(Hardware(pin=2.0, hole=2.2, rim=2.0)) == Hardware(rim=2.0)
    assert aimed_hardware(Hardware(wall=1.5)) == DEFAULT_HARDWARE
    # as long arms as the defaults, or longer: the search sizes them for the hardware itself
    assert aimed_hardware(DEFAULT_HARDWARE) is None
    assert aimed_hardware(Hardware(pin=2.0, hole=2.2, wall=3.0)) is None
    assert aimed_hardware(Hardware(pin=4.0, hole=4.2)) is None


@pytest.mark.parametrize(("name", "pin"), [("dragon-neck", 2.5), ("ballerina", 2.0), ("ballerina", 2.5)])
def test_thinner_pins_build_what_the_default_pins_build(name, pin):
    # designed for the thin pins' own 4.2 or 4.7 mm these once had a part that had to cross a pin
    thin = DEFAULT_HARDWARE.with_options(pin=pin, hole=pin + 0.2)
    mechanism, report, check = design_checked(example(name), hardware=thin)
    assert check.ok, check.describe()
    assert report.hardware == thin and f"({pin:g} mm pins in {pin + 0.2:g} mm holes need" in report.describe()
    assert shortest_gap(mechanism).distance >= DEFAULT_HARDWARE.min_hole_distance
    assert report.notes == ()


def test_thinner_pins_still_give_shorter_arms_where_the_defaults_cannot_be_built():
    # links of 30 mm turning 20 degrees: 4.6 mm at best, short of the 5.2 mm 3 mm pins need, not of 2 mm pins' 4.2
    from chacra.errors import DesignError
    from chacra.examples import chain_character

    small = chain_character(3, link_length=30.0, link_width=10.0, turn_deg=20.0)
    with pytest.raises(DesignError, match="4.6 mm at best"):
        design_checked(small)
    thin = Hardware(pin=2.0, hole=2.2)
    mechanism, report, check = design_checked(small, hardware=thin)
    assert check.ok and report.hardware == thin
    assert thin.min_hole_distance <= shortest_gap(mechanism).distance < DEFAULT_HARDWARE.min_hole_distance


def test_a_design_that_cannot_be_laid_out_is_designed_with_the_next_seed():
    # the Dragon neck at a safety angle of 30 degrees: seed 0's neck4 must cross pin 28, seed 1's need not
    mechanism, report, check = design_checked(example("dragon-neck"), alpha=30)
    assert check.ok
    assert report.notes == ("the design of seed 0 cannot be laid out for cutting (first problem: part neck4), so "
                            "chacra used seed 1 (give that seed to get this design again)",)
    assert "\n  note: the design of seed 0 cannot be laid out for cutting (first problem: part neck4), " in \
        report.describe()
    again, _, _ = design_checked(example("dragon-neck"), alpha=30, seed=1)
    assert again.to_json() == mechanism.to_json()
    # allowed to be unbuildable, the seed asked for is kept, with its problems
    _, report, check = design_checked(example("dragon-neck"), alpha=30, allow_unbuildable=True)
    assert report.notes == () and not check.ok


def test_when_no_seed_can_be_laid_out_the_first_problem_is_given(monkeypatch):
    calls = []

    def refused(mechanism, settings=None, *, allow_unbuildable=False):
        calls.append(mechanism)
        raise UnbuildableError([PASSES])

    monkeypatch.setattr(app_design, "fabricate_checked", refused)
    with pytest.raises(UnbuildableError) as raised:
        design_checked(example("excavator"))
    assert len(calls) == 1 + LAYOUT_SEEDS == 4
    assert str(raised.value) == (
        "part neck4: in layer 4 passes over pin 28 at motor angle 0.0 degrees; change --seed and design again; "
        "the designs of seeds 1 to 3 cannot be laid out either; --allow-unbuildable writes the files with the "
        "problems listed")
    assert raised.value.seeds_tried == (1, 2, 3)


def test_the_seeds_tried_in_the_message():
    assert UnbuildableError([PASSES], (8,)).in_terms("page").endswith(
        "; the design of seed 8 cannot be laid out either; 'Build anyway' in Build options writes the files with "
        "the problems listed")
    assert "cannot be laid out either" not in str(UnbuildableError([PASSES]))


def test_the_command_line_prints_the_note(tmp_path, capsys):
    from chacra.cli.main import main
    from chacra.formats import save

    save(example("dragon-neck"), tmp_path / "dragon.chacra.json")
    written = tmp_path / "dragon.mechanism.json"
    assert main(["design", str(tmp_path / "dragon.chacra.json"), "-o", str(written), "--alpha", "30"]) == 0
    out = capsys.readouterr().out
    assert ("\n  note: the design of seed 0 cannot be laid out for cutting (first problem: part neck4), so chacra used "
            "seed 1 (give that seed to get this design again)\n") in out
    assert "  fabrication: buildable: " in out and written.exists()

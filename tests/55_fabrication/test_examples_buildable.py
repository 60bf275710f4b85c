"""The built-in examples at their drawn size with the default hardware against the one fabrication check."""

import pytest

from chacra.app.design import design_checked
from chacra.examples import example, example_names
from chacra.fabrication.check import check_plan

# the layers keep every part off the pins that cross its layer, or a clearance slot lets the pin pass
# (the Dragon neck's neck4, the Nodding bird's propagator over the motor shaft, ...); the gear train keeps its
# idlers' teeth off the root's other pins (the Flapping bird's wing pivots), which no slot could clear
@pytest.mark.parametrize("name", example_names())
def test_every_example_passes_the_fabrication_check(name):
    mechanism, _, check = design_checked(example(name), allow_unbuildable=False)
    assert check is not None and check.ok, check.describe()


def test_no_example_has_a_spacer_problem(plans):
    # rings go only where no part of their layer passes and no other ring meets them
    for name, plan in plans.items():
        check = check_plan(plan)
        assert "spacer" not in check.counts(), (name, check.describe())
        assert check.ok, (name, check.describe())


def test_thin_pins_keep_the_crank_pin_off_the_wider_motor_shaft():
    # with 2 mm pins the motor's crank once had its pin 4.4 mm from the 3 mm shaft: 1.8 mm of wall, not 2
    from chacra.hardware import Hardware

    from chacra.app.design import fabricate_checked
    from chacra.fabrication import FabricationSettings
    from chacra.synthesis import DesignOptions, design_with_report

    thin = Hardware(pin=2.0, hole=2.2)
    # the search sized for the thin pins themselves (chacra.design first tries the defaults' longer arms)
    mechanism, _ = design_with_report(example("fish-tail"), DesignOptions(hardware=thin))
    _, check = fabricate_checked(mechanism, FabricationSettings.from_hardware(thin))
    assert check.ok, check.describe()


def test_verify_checks_a_file_for_the_pins_it_was_designed_for(tmp_path, capsys):
    # designed for 2 mm pins, the file is checked for them when verify is told so, as export is
    from chacra.cli.main import main
    from chacra.formats import save

    from chacra.examples import chain_character

    # links of 30 mm turning 20 degrees: arms of 4.7 mm, long enough for 2 mm pins only
    character = tmp_path / "chain.chacra.json"
    save(chain_character(3, link_length=30.0, link_width=10.0, turn_deg=20.0), character)
    mechanism = tmp_path / "chain.mechanism.json"
    assert main(["design", str(character), "-o", str(mechanism), "--pin", "2"]) == 0
    capsys.readouterr()
    assert main(["verify", str(mechanism), "--pin", "2"]) == 0
    assert "  fabrication: buildable: " in capsys.readouterr().out
    # for 3 mm pins its holes sit too close: the check says so, exit 1 (left out, the pins are the file's)
    assert main(["verify", str(mechanism), "--pin", "3"]) == 1
    assert capsys.readouterr().out.splitlines()[-1] == (
        "chain.mechanism.json: moves as designed, but its parts cannot be cut and assembled as laid out "
        "(the problems above)")
    assert main(["verify", str(mechanism), "--pin", "-1"]) == 2
    assert capsys.readouterr().err.splitlines()[-1] == "error: --pin: must be from 1 mm to 10 mm, got -1"

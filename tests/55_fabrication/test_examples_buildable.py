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

    thin = Hardware(pin=2.0, hole=2.2)
    mechanism, _, check = design_checked(example("fish-tail"), hardware=thin)
    assert check is not None and check.ok, check.describe()

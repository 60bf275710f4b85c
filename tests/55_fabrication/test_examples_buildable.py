"""The built-in examples at their drawn size with the default hardware against the one fabrication check."""

import pytest

from chacra.app.design import design_checked
from chacra.examples import example, example_names
from chacra.fabrication.check import check_plan

# the layers keep every part off the pins that cross its layer, or a clearance slot lets the pin pass
# (the Dragon neck's neck4, the Nodding bird's propagator over the motor shaft, ...); in the Flapping bird
# the pivots of both wings (pins 9 and 6) lie inside gear discs of the gear train, and the joint of the far
# wing's trimmer (pin 10) inside another: no order of the layers, and no slot (a pin that goes round inside
# a gear would cut it in two), clears them all; the synthesis must place the gears off those joints
_PIN_INSIDE_A_PART = {"flapping-bird"}


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.xfail(strict=True, reason="wing pivots inside gear discs (synthesis)"))
    if name in _PIN_INSIDE_A_PART else name for name in example_names()])
def test_every_example_passes_the_fabrication_check(name):
    mechanism, _, check = design_checked(example(name), allow_unbuildable=False)
    assert check is not None and check.ok, check.describe()


def test_no_example_has_a_spacer_problem(plans):
    # rings go only where no part of their layer passes and no other ring meets them
    for name, plan in plans.items():
        check = check_plan(plan)
        assert "spacer" not in check.counts(), (name, check.describe())
        assert set(check.counts()) <= {"pin"}, (name, check.describe())

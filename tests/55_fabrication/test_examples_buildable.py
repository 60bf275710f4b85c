"""The built-in examples at their drawn size with the default hardware against the one fabrication check."""

import pytest

from chacra.app.design import design_checked
from chacra.examples import example, example_names
from chacra.fabrication.check import check_plan

# in these a part lies over a pin it must not cross, most of them through the whole cycle (the pin inside
# its outline at every motor angle), and the layer search finds no order that keeps every such part out of
# the pin's span (for the Nodding bird an exhaustive search proves there is none): the synthesis must place
# those parts apart, or a part must get a clearance slot for the pin
_PIN_INSIDE_A_PART = {"flapping-bird"}


@pytest.mark.parametrize("name", [
    pytest.param(name, marks=pytest.mark.xfail(strict=True, reason="a pin inside a part of its layer span"))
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

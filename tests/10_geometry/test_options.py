"""chacra.options: the one table of design options, its defaults read by every layer, its checks and words."""

from __future__ import annotations

import inspect

import pytest

import chacra
from chacra.app.design import design_checked
from chacra.errors import FormatError
from chacra.options import DESIGN_DEFAULTS, OPTIONS, check_together, option
from chacra.synthesis.design import DesignOptions


def test_the_table_defaults_are_the_design_defaults():
    for key in ("alpha", "alpha_min", "alpha_max", "min_transmission", "seed", "levers", "allow_unbuildable"):
        assert option(key).default == getattr(DESIGN_DEFAULTS, key)
    assert (DESIGN_DEFAULTS.alpha, DESIGN_DEFAULTS.alpha_min, DESIGN_DEFAULTS.alpha_max) == (35.0, 20.0, 50.0)
    assert DESIGN_DEFAULTS.min_transmission == 25.0


def test_every_layer_reads_them():
    for function in (chacra.design, design_checked):
        parameters = inspect.signature(function).parameters
        for key in ("alpha", "min_transmission"):
            assert parameters[key].default == getattr(DESIGN_DEFAULTS, key), (function, key)
    options = DesignOptions()
    assert (options.alpha_deg, options.alpha_min_deg, options.alpha_max_deg, options.min_transmission_deg) == (
        35.0, 20.0, 50.0, 25.0)


def test_keys_are_unique():
    assert len({entry.key for entry in OPTIONS}) == len(OPTIONS)


@pytest.mark.parametrize("source, field, message", [
    ("options", None, "options: alpha: must be from 20° to 50°, got 60"),  # the page
    ("--alpha", "", "--alpha: must be from 20° to 50°, got 60"),  # the command line
])
def test_one_check_in_the_words_of_each(source, field, message):
    with pytest.raises(FormatError) as error:
        option("alpha").check(60, source, field)
    assert str(error.value) == message


@pytest.mark.parametrize("source, message", [
    ("options", "options: alpha_min: must not be above the largest safety angle (30°), got 40"),
    ("--", "--alpha-min: must not be above --alpha-max (30°), got 40"),
])
def test_a_range_upside_down(source, message):
    with pytest.raises(FormatError) as error:
        check_together({"alpha_min": 40.0, "alpha_max": 30.0}, source)
    assert str(error.value) == message


@pytest.mark.parametrize("chosen, source, message", [
    ({"alpha": 45.0, "alpha_max": 40.0}, "options", "options: alpha: must not be above the largest safety angle (40°), got 45"),
    ({"alpha": 45.0, "alpha_max": 40.0}, "--", "--alpha: must not be above --alpha-max (40°), got 45"),
    ({"alpha": 22.0, "alpha_min": 25.0}, "options", "options: alpha: must not be below the smallest safety angle (25°), got 22"),
    ({"alpha": 22.0, "alpha_min": 25.0}, "--", "--alpha: must not be below --alpha-min (25°), got 22"),
])
def test_the_first_safety_angle_lies_in_the_range(chosen, source, message):
    """A rocker is tried with alpha first: outside the range asked for it would silently widen it."""
    with pytest.raises(FormatError) as error:
        check_together(chosen, source)
    assert str(error.value) == message
    check_together({**chosen, "alpha": 30.0}, source)  # inside: accepted


def test_a_hole_no_larger_than_its_pin_names_the_option_of_each():
    with pytest.raises(FormatError) as error:
        check_together({"pin": 5.0, "hole": 3.2}, "--")
    assert str(error.value) == "--hole: must be larger than the pin (5 mm) to turn on it, got 3.2"

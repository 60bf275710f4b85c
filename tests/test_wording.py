"""chacra.wording: one piece of advice, in the command line's terms or the page's."""

import doctest

import pytest

import chacra.wording
from chacra.wording import phrase


def test_its_examples_hold():
    assert doctest.testmod(chacra.wording).failed == 0


@pytest.mark.parametrize(("template", "cli", "page"), [
    ("raise {alpha} (now 25)", "raise --alpha (now 25)", "raise the safety angle in Build options (now 25)"),
    ("holes of 3.1 mm ({hole=3.1}) halve the play", "holes of 3.1 mm (--hole 3.1) halve the play",
     "holes of 3.1 mm (the hole size in Build options set to 3.1) halve the play"),
    ("or {pin=2}", "or --pin 2", "or the pin size in Build options set to 2"),
    ("{move_part} arm {in_pose_b}", "give arm a place in poses.b other than its place in poses.a",
     "drag arm (or turn its handle) in pose B"),
    ("{nothing=3} and {unknown}", "{nothing=3} and {unknown}", "{nothing=3} and {unknown}"),  # left as they are
])
def test_an_option_by_key_and_with_a_value(template, cli, page):
    assert phrase(template, "cli") == cli
    assert phrase(template, "page") == page


def test_an_unknown_audience_is_refused():
    with pytest.raises(ValueError, match="audience: must be one of cli, page"):
        phrase("x", "email")

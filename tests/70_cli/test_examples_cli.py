"""``chacra examples``: the listing, and an example written by its id or by the name the listing shows."""

from __future__ import annotations

import pytest

from chacra.examples import example
from chacra.formats import load
from support.cli import cli


@pytest.mark.parametrize("given", ["dragon-neck", "Dragon neck", "DRAGON-NECK", "dragon_neck"])
def test_an_example_by_its_id_or_its_name(given, tmp_path, capsys):
    output = tmp_path / "x.chacra.json"
    code, out, err = cli(["examples", given, "-o", output], capsys)
    assert (code, err) == (0, "")
    assert out == f"wrote {output}\n"
    assert load(output).name == example("dragon-neck").name


def test_an_unknown_example_names_the_choices(capsys):
    code, out, err = cli(["examples", "Dragon"], capsys)
    assert code == 2 and out == ""
    assert err == ("error: Dragon: no such example; choose one of excavator, dragon-neck, fish-tail, nodding-bird, "
                   "ballerina, flapping-bird\n")


def test_the_listing_shows_ids_and_names(capsys):
    code, out, err = cli(["examples"], capsys)
    assert code == 0
    assert out.splitlines()[1].split()[:3] == ["dragon-neck", "Dragon", "neck:"]

"""The text of every error of synthesis: which connection, why, and what the person could change.

Each message is checked in full, so that a change of wording is a decision
and not an accident. Messages that no character found so far reaches (they
guard the search) are checked by making the step that leads to them fail.
"""

import dataclasses
import sys
import types

import numpy as np
import pytest

from chacra.wording import phrase

import chacra
from chacra.errors import DesignError
from chacra.examples import example
from chacra.geometry import Transform
from chacra.model import Character, Component, Connection
from chacra.synthesis import DesignOptions, synthesize
from chacra.hardware import DEFAULT_HARDWARE


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def design_error(character, **options) -> DesignError:
    with pytest.raises(DesignError) as raised:
        chacra.design(character, **options, fabricate=False)
    error = raised.value
    # one line, naming the connection, the reason and the hint
    assert str(error) == f"connection {error.parent} -> {error.child}: {error.reason}; {phrase(error.hint, 'cli')}"
    assert "\n" not in str(error)
    return error


def three_parts(turn_a: float, turn_b: float, turn_about) -> Character:
    """A plate, a link pinned to it at (40, 0) and a second link pinned to the first at (110, 0)."""
    square = lambda x: rect(x - 14, -14, x + 14, 14)  # noqa: E731
    components = (Component("base", rect(-40, -30, 40, 30)), Component("a", rect(30, -8, 110, 8)),
                  Component("b", rect(100, -8, 180, 8)))
    connections = (Connection("base", "a", square(40), square(40)), Connection("a", "b", square(110), square(110)))
    pose_a_b = turn_about((40.0, 0.0), turn_a)
    return Character("three", "base", components, connections, {},
                     {"a": pose_a_b, "b": pose_a_b.compose(turn_about((110.0, 0.0), turn_b))})


# ------------------------------------------------------------------ no connector


def test_no_connector_for_a_slide(make_two_parts):
    error = design_error(make_two_parts(Transform(0.0, (400.0, 0.0)), half=5.0))
    assert (error.parent, error.child) == ("base", "arm")
    assert error.reason == ("no connector reaches pose b: the child slides 400 mm without turning, and no two "
                            "parallel bars fit in the regions")
    assert error.hint == "enlarge the regions or bring pose b closer"


def test_no_connector_for_a_turn_about_a_point_outside_the_regions(make_two_parts):
    error = design_error(make_two_parts(Transform(30.0, (400.0, 50.0)), half=5.0))
    assert str(error) == (
        "connection base -> arm: no connector reaches pose b: the child turns about (106.7, 771.4), outside the "
        "regions, and no two bars between the regions carry it there (the parts move 399 mm apart); enlarge the "
        "regions or bring pose b closer")


def test_parts_drawn_apart_are_told_so(make_two_parts):
    from dataclasses import replace

    from chacra.geometry import Transform as Move

    character = make_two_parts(Transform(20.0, (0.0, 40.0)), explicit=False)
    far = Move(0.0, (500.0, 0.0))
    arm = next(c for c in character.components if c.id == "arm")
    moved = replace(arm, outline=far.apply(arm.outline))
    character = replace(character, components=tuple(moved if c.id == "arm" else c for c in character.components))
    error = design_error(character)
    assert str(error).startswith("connection base -> arm: no connector reaches pose b: arm does not touch base in "
                                 "pose a (they are ")
    assert str(error).endswith(" mm apart); draw arm overlapping base where they join, or mark where they may join")


def test_no_connector_with_the_default_regions(make_two_parts):
    error = design_error(make_two_parts(Transform(0.0, (0.0, 400.0)), explicit=False))
    assert str(error) == (
        "connection base -> arm: no connector reaches pose b: the child slides 400 mm without turning, and no two "
        "parallel bars fit in the regions; enlarge the regions or bring pose b closer")


# ------------------------------------------------------------------ no trimmer


def test_no_crank_trimmer_for_a_half_turn(make_two_parts, turn_about):
    # a pin at the pole, but turning 179 degrees: no crank drives it monotonically with 25 degrees to spare
    error = design_error(make_two_parts(turn_about((100.0, 0.0), 179.0)))
    assert str(error) == (
        "connection base -> arm: no trimmer makes the motion monotonic between the poses with enough margin; "
        "turn the child less between the poses, or move pose b")


@pytest.mark.parametrize("degrees, words", [(2.0, "2 degrees"), (1.0, "1 degree")])
def test_a_child_that_hardly_turns_is_told_to_turn_more(make_two_parts, turn_about, degrees, words):
    # a turn of a degree or two leaves no trimmer any motion to measure: more turn helps, not less
    error = design_error(make_two_parts(turn_about((100.0, 0.0), degrees)))
    assert str(error) == (
        "connection base -> arm: no trimmer makes the motion monotonic between the poses with enough margin; "
        f"turn the child more between the poses (it turns only {words}), or move pose b")


def test_a_demanding_minimum_transmission_leaves_only_short_cranks():
    # the cranks that keep 75 degrees of transmission are all too short for two holes: say so, with numbers
    error = design_error(example("fish-tail"), min_transmission=75.0)
    assert str(error) == (
        "connection body -> tail1: it turns 20 degrees, and with 3 mm pins in 3.2 mm holes no arm reaches the "
        "5.2 mm two holes need (2.0 mm at best); it needs at least 52 degrees or a part about 2.6 times longer")


def test_no_crank_trimmer(monkeypatch):
    design_module = sys.modules["chacra.synthesis.design"]
    monkeypatch.setattr(design_module._Designer, "evaluate_crank", lambda *arguments, **keywords: [])
    error = design_error(example("fish-tail"))
    assert str(error) == (
        "connection body -> tail1: no trimmer makes the motion monotonic between the poses with enough margin; "
        "turn the child less between the poses, or move pose b")


def test_no_trimmer_on_the_parents_rocker(turn_about, monkeypatch):
    # a first link turning 120 degrees and a second 60 more: designed now (the rocker turns on a pin of its
    # own); no arm at all on the rocker gives the message
    assert chacra.design(three_parts(120.0, 60.0, turn_about), fabricate=False)
    design_module = sys.modules["chacra.synthesis.design"]
    monkeypatch.setattr(design_module._Designer, "evaluate_arms", lambda *arguments, **keywords: [])
    error = design_error(three_parts(120.0, 60.0, turn_about))
    assert str(error) == (
        "connection a -> b: no trimmer driven by the parent's rocker keeps the motion monotonic with enough "
        "margin; turn the child less between the poses, or lower --alpha")


# ------------------------------------------------------------------ no propagator


def test_a_thin_propagator_names_its_margin_and_both_options():
    error = design_error(example("fish-tail"), min_transmission=60.0)
    assert str(error) == (
        "connection body -> tail1: the best propagator to its children keeps a transmission angle of only 33 "
        "degrees, below the minimum of 60; raise --alpha (now 35) or lower --min-transmission")


def test_no_propagator_at_all(monkeypatch):
    # propagator() finds no bars when the distance it works from does not change between the poses
    design_module = sys.modules["chacra.synthesis.design"]
    monkeypatch.setattr(design_module, "propagator", lambda *arguments: None)
    error = design_error(example("fish-tail"))
    assert str(error) == (
        "connection body -> tail1: no propagator carries the motion on to its children with the safety angle; "
        "turn the parts less between the poses, or lower --alpha")


# ------------------------------------------------------------------ the tree itself


def test_a_root_without_children():
    character = Character("lonely", "body", (Component("body", rect(0, 0, 50, 50)),), (), {}, {})
    error = design_error(character)
    assert str(error) == "connection body -> nothing: the root has no connected parts to move; connect a part to the root"


def test_the_search_without_a_recorded_failure_still_names_a_connection():
    # the search always records why a connection failed; this is its last resort
    designer = sys.modules["chacra.synthesis.design"]._Designer(example("excavator"), DesignOptions())
    error = designer.first_failure()
    assert str(error) == "connection cab -> boom: no mechanism found; move pose b"


def test_geared_limbs_that_clash(monkeypatch):
    design_module = sys.modules["chacra.synthesis.design"]
    monkeypatch.setattr(design_module, "plan_gear_train", lambda *arguments, **options: None)
    character = example("flapping-bird")
    with pytest.raises(DesignError) as raised:
        synthesize(character)
    error = raised.value
    assert error.parent == character.root
    assert error.reason == "no crank for this limb can be geared to the motor without two gears clashing"
    assert error.hint == "move the limbs' joints apart on the root"
    # with pins thicker than the defaults, thinner ones are named too
    with pytest.raises(DesignError) as raised:
        synthesize(character, DesignOptions(hardware=DEFAULT_HARDWARE.with_options(pin=4.0, hole=4.2)))
    assert str(raised.value).endswith("move the limbs' joints apart on the root, or use thinner pins (--pin, now 4 mm)")


# ------------------------------------------------------------------ the self-check


def test_a_design_that_does_not_verify_is_not_returned(monkeypatch):
    report_module = sys.modules["chacra.synthesis.report"]
    real_verification = report_module.verification

    def failing_verification(*arguments, **options):
        report = real_verification(*arguments, **options).report()
        failed = dataclasses.replace(report, ok=False, problems=("pose B is not reached",) + tuple(report.problems))
        return types.SimpleNamespace(ok=False, tolerance_mm=report.tolerance_mm, report=lambda: failed)

    monkeypatch.setattr(report_module, "verification", failing_verification)
    error = design_error(example("excavator"))
    assert str(error) == ("connection cab -> boom: the mechanism built does not verify: pose B is not reached; "
                          "try another --seed or move pose b")


# ------------------------------------------------------------------ holes too close (issue 10)


def test_a_propagator_too_short_for_two_holes(monkeypatch):
    design_module = sys.modules["chacra.synthesis.design"]
    real = design_module.propagator

    def short(*arguments):
        found = real(*arguments)
        return None if found is None else dataclasses.replace(found, length_m=3.04)

    monkeypatch.setattr(design_module, "propagator", short)
    error = design_error(example("fish-tail"))
    assert str(error) == (
        "connection body -> tail1: the propagator to its children would have bars of 3.0 mm at best, less than "
        "the 5.2 mm two holes need with 3 mm pins in 3.2 mm holes; turn the part more between the poses, draw it "
        "larger, or use thinner pins (--pin)")
    assert error.in_terms("page").endswith("or use thinner pins (the pin size in Build options)")


def test_two_holes_of_a_part_too_close_in_the_assembled_mechanism(monkeypatch):
    from chacra.synthesis.buildable import HoleGap

    report_module = sys.modules["chacra.synthesis.report"]
    monkeypatch.setattr(report_module, "short_gaps",
                        lambda mechanism, hardware: [HoleGap("tail2", "component", 3.14, ("j1", "j2"))])
    error = design_error(example("fish-tail"))
    assert str(error) == (
        "connection tail1 -> tail2: two holes of tail2 would be 3.1 mm apart, less than the 5.2 mm that 3 mm pins "
        "in 3.2 mm holes need; move the joints of the part apart, draw it larger, or use thinner pins (--pin); "
        "--allow-unbuildable writes it anyway")
    assert error.in_terms("page").endswith("'Build anyway' in Build options writes it anyway")
    # allowed, the design is written with the problem in its report
    mechanism, report = chacra.synthesis.design_with_report(example("fish-tail"),
                                                            DesignOptions(allow_unbuildable=True))
    assert report.problems == ("part tail2: two of its holes are 3.1 mm apart, less than the 5.2 mm that 3 mm pins "
                               "in 3.2 mm holes need",)
    assert "  problem: part tail2: two of its holes are 3.1 mm apart" in report.describe()


def test_the_python_api_takes_the_hardware():
    from chacra.hardware import Hardware

    thin = Hardware(pin=2.0, hole=2.2)
    mechanism = chacra.design(example("nodding-bird"), hardware=thin, fabricate=False)
    from chacra.synthesis.buildable import shortest_gap

    assert shortest_gap(mechanism).distance >= thin.min_hole_distance
    _, report = chacra.synthesis.design_with_report(example("nodding-bird"), DesignOptions(hardware=thin))
    assert "(2 mm pins in 2.2 mm holes need 4.2 mm)" in report.describe()


def test_a_part_drawn_far_from_its_parent_is_blamed_not_the_shoulder_above_it():
    """A new user's waving robot, its hand's outline moved 70 mm off the forearm (poses kept): every joint's
    check passes (a two-bar connector reaches across), the search fails at the hand, and the message names the
    forearm -> hand joint, not torso -> upper_arm (whose rockers ran out because the hand's did)."""
    from pathlib import Path

    character = chacra.load(Path(__file__).resolve().parent.parent / "data" / "repro" / "hand-apart.chacra.json")
    with pytest.raises(DesignError) as error:
        chacra.design(character)
    assert (error.value.parent, error.value.child) == ("forearm", "hand")
    assert str(error.value) == ("connection forearm -> hand: no trimmer driven by the parent's rocker keeps the "
                                "motion monotonic with enough margin; turn the child less between the poses, or "
                                "lower --alpha")

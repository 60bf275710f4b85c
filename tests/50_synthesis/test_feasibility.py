"""chacra.feasibility: the fast answer for one connection while a part is dragged into pose b."""

import numpy as np
import pytest

import chacra
from chacra.examples import example, example_names
from chacra.geometry import Transform
from chacra.synthesis import Feasibility


def test_a_pure_rotation_about_a_point_in_both_regions_is_a_pin(make_two_parts, turn_about):
    answer = chacra.feasibility(make_two_parts(turn_about((100.0, 0.0), 20.0)), "base", "arm")
    assert isinstance(answer, Feasibility)
    assert (answer.parent, answer.child, answer.feasible, answer.connector) == ("base", "arm", True, "pin")
    assert answer.exact and answer.error_mm == 0.0
    assert answer.margin_deg == 90.0
    assert answer.reason is None and answer.hint is None
    assert answer.describe() == "base -> arm: pin"


def test_a_pure_translation_is_a_parallel_coupling(make_two_parts):
    answer = chacra.feasibility(make_two_parts(Transform(0.0, (0.0, 15.0)), half=30.0), "base", "arm")
    assert answer.feasible and answer.exact
    assert answer.connector == "parallel"
    assert 20.0 <= answer.margin_deg <= 90.0
    assert answer.describe() == "base -> arm: parallel"


def test_an_approximate_connector_says_how_far_from_pose_b(make_two_parts, turn_about, make_square):
    character = make_two_parts(turn_about((84.0, 39.0), 2.4), parent_region=make_square((83.0, 19.0), 4.5),
                               child_region=make_square((98.7, 2.1), 4.7))
    answer = chacra.feasibility(character, "base", "arm")
    assert answer.feasible and not answer.exact
    assert answer.connector in ("parallel", "cross")
    assert 0 < answer.error_mm <= 0.9  # the pose B tolerance of this 180 mm character
    assert answer.describe() == f"base -> arm: {answer.connector}, {answer.error_mm:.2f} mm from pose b"


def test_an_impossible_pose_says_why_and_what_to_change(make_two_parts):
    answer = chacra.feasibility(make_two_parts(Transform(0.0, (400.0, 0.0)), half=5.0), "base", "arm")
    assert not answer.feasible and not answer.exact
    assert answer.connector is None and answer.error_mm is None
    assert answer.reason == ("no connector reaches pose b: the child slides 400 mm without turning, and no two "
                             "parallel bars fit in the regions")
    assert answer.hint == "enlarge the regions or bring pose b closer"
    assert answer.describe() == f"base -> arm: {answer.reason}; {answer.hint}"


def test_unknown_connection():
    with pytest.raises(KeyError):
        chacra.feasibility(example("excavator"), "cab", "bucket")


@pytest.mark.parametrize("name", example_names())
def test_every_connection_of_the_examples_is_feasible(name):
    character = example(name)
    for connection in character.connections:
        answer = chacra.feasibility(character, connection.parent, connection.child)
        assert answer.feasible, answer.describe()
        assert answer.exact


def test_same_seed_same_answer(make_two_parts, turn_about):
    character = make_two_parts(turn_about((100.0, 200.0), 8.0), half=30.0)
    assert chacra.feasibility(character, "base", "arm", seed=4) == chacra.feasibility(character, "base", "arm",
                                                                                      seed=4)


def test_only_the_relative_motion_matters(make_two_parts, turn_about):
    """Moving the parent and child together in pose b changes nothing."""
    character = make_two_parts(turn_about((100.0, 0.0), 20.0))
    carried = Transform(33.0, (12.0, -40.0))
    moved = character.with_pose_b({"base": carried, "arm": carried.compose(character.transform("arm", "b"))})
    first, second = chacra.feasibility(character, "base", "arm"), chacra.feasibility(moved, "base", "arm")
    assert (first.feasible, first.connector) == (second.feasible, second.connector) == (True, "pin")
    assert np.isclose(first.margin_deg, second.margin_deg)

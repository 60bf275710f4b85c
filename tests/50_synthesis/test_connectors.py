"""chacra.synthesis.connectors: pins at the pole, parallel and cross couplings from perpendicular bisectors."""

import cmath
import math

import numpy as np
import pytest
import shapely

from chacra.geometry import Transform
from chacra.kinematics import Kinematics
from chacra.model import MechanismBuilder
from chacra.synthesis.connectors import (Connector, bar_tip_path, connector_frames, find_connectors,
                                         relative_frames)
from chacra.synthesis.frames import apply, compose, frame_of, invert
from chacra.synthesis.regions import connection_regions

EXACT = 1e-9


def near_region(region, point: complex, tolerance: float = 1e-6) -> bool:
    return shapely.distance(region, shapely.points(point.real, point.imag)) <= tolerance


def assert_frames_equal(frame, expected, tolerance=EXACT):
    assert abs(complex(np.asarray(frame[0]).item()) - expected[0]) < tolerance
    assert abs(complex(np.asarray(frame[1]).item()) - expected[1]) < tolerance


def connector_mechanism(character, connector: Connector):
    """Parent (ground), child and the connector's bars, the motor on the rotor: to count the freedom."""
    parent = character.transform(connector.parent, "a")
    child = character.transform(connector.child, "a")
    world = lambda transform, point: transform.apply(np.array([point.real, point.imag]))  # noqa: E731
    builder = MechanismBuilder(character.name, ground=connector.parent)
    for component in character.components:
        builder.add_body(component.id, "component", character.transform(component.id, "a"),
                         outline=component.outline)
    if connector.kind == "pin":
        builder.motor(builder.pin(connector.parent, connector.child, world(parent, connector.pivot)))
        return builder.build()
    joints = []
    for name, pivot, tip in (("bar1", connector.pivot, connector.tip),
                             ("bar2", connector.second_pivot, connector.second_tip)):
        builder.add_bar(name, "connector", world(parent, pivot), world(child, tip))
        joints.append(builder.pin(connector.parent, name, world(parent, pivot)))
        builder.pin(name, connector.child, world(child, tip))
    builder.motor(joints[0])
    return builder.build()


# ------------------------------------------------------------------ relative frames


def test_relative_frames_known_answer(make_two_parts):
    character = make_two_parts(Transform(90.0, (5.0, 0.0)), child_pose_a=Transform(0.0, (10.0, 0.0)))
    frame_a, frame_b = relative_frames(character, character.connections[0])
    assert_frames_equal(frame_a, (1 + 0j, 10 + 0j))
    # pose b of the arm is the rotation by 90 degrees then the shift, after its pose a
    assert_frames_equal(frame_b, (1j, 5 + 10j))


def test_relative_frames_are_relative_to_a_moving_parent():
    from chacra.model import Character, Component, Connection

    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    parent_b, child_b = Transform(30.0, (4.0, 5.0)), Transform(50.0, (1.0, -2.0))
    character = Character("moving", "root", (Component("root", square), Component("p", square),
                                             Component("c", square)),
                          (Connection("root", "p"), Connection("p", "c")), {}, {"p": parent_b, "c": child_b})
    frame_a, frame_b = relative_frames(character, character.connections[1])
    assert_frames_equal(frame_a, (1 + 0j, 0j))
    expected = compose(invert(frame_of(parent_b)), frame_of(child_b))
    assert_frames_equal(frame_b, expected)


# ------------------------------------------------------------------ pins


@pytest.mark.parametrize("centre, degrees", [((100.0, 0.0), 20.0), ((95.0, 4.0), -17.5), ((104.0, -6.0), 40.0)])
def test_pure_rotation_about_a_point_in_both_regions_is_a_pin_there(make_two_parts, turn_about, centre, degrees):
    character = make_two_parts(turn_about(centre, degrees))
    found, pole = find_connectors(character, character.connections[0])
    assert pole == pytest.approx(complex(*centre), abs=EXACT)
    pin = found[0]
    assert pin.kind == "pin"
    assert (pin.parent, pin.child) == ("base", "arm")
    assert pin.pivot == pytest.approx(complex(*centre), abs=EXACT)
    assert pin.tip == pytest.approx(complex(*centre), abs=EXACT)
    assert pin.sweep == pytest.approx(math.radians(degrees), abs=1e-12)
    assert pin.error_mm == 0.0
    assert [c.kind for c in found].count("pin") == 1


def test_pin_tip_is_in_the_childs_sketch_frame(make_two_parts, turn_about):
    sketch = Transform(-60.0, (30.0, 12.0))
    character = make_two_parts(turn_about((100.0, 0.0), 15.0), child_pose_a=sketch)
    found, pole = find_connectors(character, character.connections[0])
    pin = found[0]
    assert pin.kind == "pin"
    assert pin.pivot == pytest.approx(100 + 0j, abs=EXACT)
    expected_tip = sketch.inverse().apply(np.array([100.0, 0.0]))
    assert pin.tip == pytest.approx(complex(*expected_tip), abs=EXACT)
    assert pin.sweep == pytest.approx(math.radians(15.0), abs=1e-12)


def test_pole_outside_a_region_gives_no_pin(make_two_parts, turn_about):
    # the pole is in the parent's region but the regions are 5 mm squares around another point
    character = make_two_parts(turn_about((60.0, 0.0), 10.0), half=5.0)
    found, pole = find_connectors(character, character.connections[0])
    assert pole == pytest.approx(60 + 0j, abs=EXACT)
    assert all(c.kind != "pin" for c in found)


# ------------------------------------------------------------------ two bars

def two_bar_cases(make_two_parts, turn_about):
    return {
        "translation": make_two_parts(Transform(0.0, (0.0, 15.0)), half=30.0),
        "diagonal-translation": make_two_parts(Transform(0.0, (-8.0, 11.0)), half=30.0),
        "far-rotation-above": make_two_parts(turn_about((100.0, 200.0), 8.0), half=30.0),
        "far-rotation-below": make_two_parts(turn_about((100.0, -300.0), -6.0), half=30.0),
        "far-rotation-ahead": make_two_parts(turn_about((400.0, 0.0), 8.0), half=30.0),
        "sketched-far-rotation": make_two_parts(turn_about((100.0, 200.0), 8.0), half=30.0,
                                                child_pose_a=Transform(75.0, (-20.0, 40.0))),
    }


@pytest.fixture(scope="module")
def two_bar_results(make_two_parts, turn_about):
    results = {}
    for name, character in two_bar_cases(make_two_parts, turn_about).items():
        connection = character.connections[0]
        found, pole = find_connectors(character, connection, rng=np.random.default_rng(3))
        results[name] = (character, connection, found, pole)
    return results


def test_pure_translation_has_no_pole_and_needs_a_parallel_coupling(two_bar_results):
    for name in ("translation", "diagonal-translation"):
        _, _, found, pole = two_bar_results[name]
        assert pole is None
        assert found, name
        assert all(c.kind == "parallel" for c in found), [c.kind for c in found]


@pytest.mark.parametrize("name", ["far-rotation-above", "far-rotation-below", "far-rotation-ahead",
                                  "sketched-far-rotation"])
def test_rotation_about_a_far_point_gives_a_two_bar_coupling(two_bar_results, name, make_two_parts):
    character, connection, found, pole = two_bar_results[name]
    assert pole is not None
    frame_a, frame_b = relative_frames(character, connection)
    # the pole is the fixed point of the relative displacement
    displacement = compose(frame_b, invert(frame_a))
    assert apply(displacement, pole) == pytest.approx(pole, abs=1e-6)
    assert found
    assert {c.kind for c in found} <= {"parallel", "cross"}


@pytest.mark.parametrize("name", ["translation", "diagonal-translation", "far-rotation-above",
                                  "far-rotation-below", "far-rotation-ahead", "sketched-far-rotation"])
def test_two_bar_connectors_are_exact_and_inside_the_regions(two_bar_results, name):
    character, connection, found, _ = two_bar_results[name]
    regions = connection_regions(character, connection)
    frame_a, frame_b = relative_frames(character, connection)
    for connector in found:
        assert connector.kind in ("parallel", "cross")
        assert connector.branch in (-1.0, 1.0)
        assert connector.error_mm == 0.0
        for pivot, tip in ((connector.pivot, connector.tip), (connector.second_pivot, connector.second_tip)):
            # the parent's point is on the perpendicular bisector of the child point's two positions,
            # so the bar has the same length in both poses
            length_a, length_b = abs(apply(frame_a, tip) - pivot), abs(apply(frame_b, tip) - pivot)
            assert abs(length_a - length_b) < EXACT
            assert length_a > 1.0
            assert near_region(regions.parent, pivot)
            assert near_region(regions.child, tip)
        # the two bars are really two (not collapsed to one point on either side)
        assert abs(connector.tip - connector.second_tip) > 1.0
        assert abs(connector.pivot - connector.second_pivot) > 1e-3


@pytest.mark.parametrize("name", ["translation", "far-rotation-above", "far-rotation-ahead",
                                  "sketched-far-rotation"])
def test_two_bar_kind_tells_whether_the_bars_cross(two_bar_results, name):
    character, connection, found, _ = two_bar_results[name]
    frame_a, _ = relative_frames(character, connection)

    def side(a, b, c):
        return (np.conj(b - a) * (c - a)).imag

    for connector in found:
        p1, q1 = connector.pivot, apply(frame_a, connector.tip)
        p2, q2 = connector.second_pivot, apply(frame_a, connector.second_tip)
        crossing = side(p1, q1, p2) * side(p1, q1, q2) < 0 and side(p2, q2, p1) * side(p2, q2, q1) < 0
        assert connector.kind == ("cross" if crossing else "parallel")


def test_two_bar_margins_respect_the_minimum(two_bar_results):
    character, connection, _, _ = two_bar_results["far-rotation-above"]
    found, _ = find_connectors(character, connection, min_transmission_deg=40.0)
    assert found
    assert all(c.margin_deg >= 40.0 for c in found)
    assert all(0 < c.margin_deg <= 90.0 for c in found)


# ------------------------------------------------------------------ connector_frames


@pytest.mark.parametrize("name", ["translation", "far-rotation-above", "far-rotation-below",
                                  "far-rotation-ahead", "sketched-far-rotation"])
def test_connector_frames_go_from_pose_a_to_pose_b(two_bar_results, name):
    character, connection, found, _ = two_bar_results[name]
    frame_a, frame_b = relative_frames(character, connection)
    for connector in found:
        assert_frames_equal(connector_frames(connector, frame_a, np.array(0.0)), frame_a)
        assert_frames_equal(connector_frames(connector, frame_a, np.array(connector.sweep)), frame_b)
        # in between, the bars keep their lengths and the child stays rigid
        sweeps = np.linspace(0.0, connector.sweep, 9)
        rotation, translation = connector_frames(connector, frame_a, sweeps)
        np.testing.assert_allclose(np.abs(rotation), 1.0, atol=1e-9)
        for pivot, tip in ((connector.pivot, connector.tip), (connector.second_pivot, connector.second_tip)):
            lengths = np.abs(translation + rotation * tip - pivot)
            np.testing.assert_allclose(lengths, lengths[0], atol=1e-9)


def test_pin_connector_frames(make_two_parts, turn_about):
    character = make_two_parts(turn_about((98.0, 3.0), -22.0), child_pose_a=Transform(10.0, (2.0, 1.0)))
    connection = character.connections[0]
    frame_a, frame_b = relative_frames(character, connection)
    pin = find_connectors(character, connection)[0][0]
    assert pin.kind == "pin"
    assert_frames_equal(connector_frames(pin, frame_a, np.array(0.0)), frame_a)
    assert_frames_equal(connector_frames(pin, frame_a, np.array(pin.sweep)), frame_b)
    rotation, translation = connector_frames(pin, frame_a, np.linspace(0, pin.sweep, 7))
    np.testing.assert_allclose(translation + rotation * pin.tip, pin.pivot, atol=1e-9)


# ------------------------------------------------------------------ one degree of freedom


def test_each_connector_leaves_exactly_one_degree_of_freedom(two_bar_results, make_two_parts, turn_about):
    pin_character = make_two_parts(turn_about((100.0, 0.0), 20.0))
    pin = find_connectors(pin_character, pin_character.connections[0])[0][0]
    assert Kinematics(connector_mechanism(pin_character, pin)).degrees_of_freedom() == 1
    for name in ("translation", "far-rotation-above", "far-rotation-ahead"):
        character, _, found, _ = two_bar_results[name]
        for connector in found[:3]:
            assert Kinematics(connector_mechanism(character, connector)).degrees_of_freedom() == 1, name


# ------------------------------------------------------------------ bar_tip_path


def test_bar_tip_path_known_answer():
    # a parallelogram: pivots 0 and 10, tips 5i and 10 + 5i
    tip, second_tip, height_squared, sine = bar_tip_path(0j, 5j, 10 + 0j, 10 + 5j,
                                                         np.radians([0.0, -30.0, 30.0]), 1.0)
    np.testing.assert_allclose(tip, [5j, 5 * cmath.exp(1j * math.radians(60)),
                                     5 * cmath.exp(1j * math.radians(120))], atol=1e-12)
    np.testing.assert_allclose(second_tip, tip + 10, atol=1e-12)
    assert (height_squared > 0).all()
    # transmission angle at the second tip of a parallelogram: between coupler (horizontal) and rocker
    np.testing.assert_allclose(sine, np.abs(np.sin(np.radians([90.0, 60.0, 120.0]))), atol=1e-12)


def test_bar_tip_path_keeps_lengths_and_reports_when_it_cannot_close():
    pivot, tip_a, second_pivot, second_tip_a = 0j, 6 + 8j, 30 + 0j, 28 + 12j
    sweeps = np.linspace(-0.5, 0.5, 11)
    branch = 1.0 if ((np.conj(second_pivot - tip_a) * (second_tip_a - tip_a)).imag) >= 0 else -1.0
    tip, second_tip, height_squared, _ = bar_tip_path(pivot, tip_a, second_pivot, second_tip_a, sweeps, branch)
    assert tip[5] == pytest.approx(tip_a, abs=1e-12)
    assert second_tip[5] == pytest.approx(second_tip_a, abs=1e-9)
    np.testing.assert_allclose(np.abs(tip - pivot), 10.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(second_tip - tip), abs(second_tip_a - tip_a), atol=1e-9)
    np.testing.assert_allclose(np.abs(second_tip - second_pivot), abs(second_tip_a - second_pivot), atol=1e-9)
    # bar 1 turned to point away from the second pivot: the coupler and rocker cannot reach
    _, _, height_squared, _ = bar_tip_path(pivot, tip_a, second_pivot, second_tip_a, np.array([math.pi]), branch)
    assert height_squared[0] < 0


# ------------------------------------------------------------------ no fold-over


@pytest.mark.parametrize("name", ["translation", "diagonal-translation", "far-rotation-above",
                                  "far-rotation-below", "far-rotation-ahead", "sketched-far-rotation"])
def test_two_bar_couplings_keep_their_kind_all_the_way(two_bar_results, name):
    """The paper rules out couplings that fold over from parallel to cross (or back) between the poses."""
    character, connection, found, _ = two_bar_results[name]
    frame_a, _ = relative_frames(character, connection)

    def side(a, b, c):
        return (np.conj(b - a) * (c - a)).imag

    for connector in found:
        tip_a, second_tip_a = apply(frame_a, connector.tip), apply(frame_a, connector.second_tip)
        tip, second_tip, _, _ = bar_tip_path(connector.pivot, tip_a, connector.second_pivot, second_tip_a,
                                             np.linspace(0.0, connector.sweep, 97), connector.branch)
        p1, p2 = connector.pivot, connector.second_pivot
        crossing = (side(p1, tip, p2) * side(p1, tip, second_tip) < 0) & (
            side(p2, second_tip, p1) * side(p2, second_tip, tip) < 0)
        assert (crossing == (connector.kind == "cross")).all()


def test_the_fold_over_rule():
    from chacra.synthesis.connectors import _folds  # the rule itself, on bars drawn by hand

    pivot, second_pivot = np.array([[0j]]), np.array([[10 + 0j]])
    # bar 1 from 0 and bar 2 from 10: upright (parallel), then bar 1 leaning over past bar 2 (crossed)
    tip = np.array([[10j, 4 + 9j, 14 + 6j]])
    second_tip = np.array([[10 + 10j, 10 + 10j, 9 + 10j]])
    assert _folds(pivot, tip, second_pivot, second_tip).tolist() == [True]
    assert _folds(pivot, tip[:, :2], second_pivot, second_tip[:, :2]).tolist() == [False]
    assert _folds(pivot, tip[:, 2:], second_pivot, second_tip[:, 2:]).tolist() == [False]


def test_find_connectors_limit_keeps_the_best_and_the_draws():
    """With a limit, the first connectors are the same objects' values, and the generator ends in the same state."""
    from chacra.examples import chain_character, example

    for character in (example("dragon-neck"), chain_character(4, link_length=80.0, link_width=30.0)):
        for connection in character.connections:
            every_rng, limited_rng = np.random.default_rng(5), np.random.default_rng(5)
            every, pole = find_connectors(character, connection, rng=every_rng)
            limited, limited_pole = find_connectors(character, connection, rng=limited_rng, limit=2)
            assert limited_pole == pole
            two_bars = [c for c in every if c.kind != "pin"]
            assert [c for c in limited if c.kind != "pin"] == two_bars[:2]
            assert [c for c in limited if c.kind == "pin"] == [c for c in every if c.kind == "pin"]
            assert limited_rng.bit_generator.state == every_rng.bit_generator.state

"""chacra.synthesis.connectors: the paper's sampling, when no exact connector exists.

Exact connectors come first; only without one does ``find_connectors`` fall
back to approximate two-bar couplings (regularly spaced samples in both
regions, random pairs ranked by how little their distance varies, the best
combined two by two), each missing pose b by ``error_mm``, within the pose B
tolerance of verify. Such connectors flow through the design unchanged.
"""

import math

import numpy as np
import pytest
import shapely

import chacra
from chacra.analysis.verify import pose_b_tolerance
from chacra.geometry import Transform
from chacra.hardware import Hardware
from chacra.synthesis import DesignOptions
from chacra.model import Character, Component, Connection
from chacra.synthesis.connectors import (bar_tip_path, carried_points, connector_frames, coupling_frames,
                                         find_connectors, pose_b_error, relative_frames)
from chacra.synthesis.frames import apply
from chacra.synthesis.regions import connection_regions


#: The regions below are a few millimetres across: only thin pins fit two holes in them (2.2 mm apart).
THIN_PINS = Hardware(pin=1.0, hole=1.2, wall=1.0)
MIN_BAR = 4.0  # the sampling tests keep the bars at least this long ...
SPACING = (1e-3, 6.0)  # ... and their pivots and their tips this far apart (the algorithm, not the hardware)


def approximate_cases(make_two_parts, turn_about, make_square):
    """Regions apart from each other: no perpendicular bisector crosses the parent's region usefully."""
    return {
        # the child turns 2.4 degrees about a point 20 mm above the parent's region
        "parallel": make_two_parts(turn_about((84.0, 39.0), 2.4), parent_region=make_square((83.0, 19.0), 4.5),
                                   child_region=make_square((98.7, 2.1), 4.7)),
        # 8.5 degrees about a point between the regions
        "cross": make_two_parts(turn_about((93.0, -3.0), 8.5), parent_region=make_square((93.7, -12.4), 3.7),
                                child_region=make_square((115.6, 0.9), 7.8)),
    }


@pytest.fixture(scope="module")
def approximate(make_two_parts, turn_about, make_square):
    results = {}
    for name, character in approximate_cases(make_two_parts, turn_about, make_square).items():
        connection = character.connections[0]
        found, pole = find_connectors(character, connection, rng=np.random.default_rng(0), min_bar=MIN_BAR, spacing=SPACING)
        results[name] = (character, connection, found, pole)
    return results


def side(a, b, c):
    return (np.conj(b - a) * (c - a)).imag


def crossing(p1, q1, p2, q2):
    return (side(p1, q1, p2) * side(p1, q1, q2) < 0) & (side(p2, q2, p1) * side(p2, q2, q1) < 0)


# ------------------------------------------------------------------ small formulas


def test_pose_b_error_known_answer():
    points = np.array([0j, 10 + 0j, 10j])
    frame_b = (1 + 0j, 0j)
    # shifted by 3 + 4i: every point 5 mm off
    assert float(pose_b_error((1 + 0j, 3 + 4j), frame_b, points)) == pytest.approx(5.0, abs=1e-12)
    # turned by a small angle about the origin: the farthest point is off by 10 * |1 - exp(i theta)|
    theta = math.radians(2.0)
    turned = (complex(math.cos(theta), math.sin(theta)), 0j)
    assert float(pose_b_error(turned, frame_b, points)) == pytest.approx(20 * math.sin(theta / 2), abs=1e-12)
    # vectorized over frames, shape kept
    errors = pose_b_error((np.array([1 + 0j, 1 + 0j]), np.array([0j, 1j])), frame_b, points)
    np.testing.assert_allclose(errors, [0.0, 1.0], atol=1e-12)


def test_coupling_frames_known_answer():
    # the child's points 0 and 10 sit at 5 + 5i and 5 + 15i: turned by 90 degrees, shifted by 5 + 5i
    rotation, translation = coupling_frames(5 + 5j, 5 + 15j, 0j, 10 + 0j)
    assert complex(rotation) == pytest.approx(1j, abs=1e-12)
    assert complex(translation) == pytest.approx(5 + 5j, abs=1e-12)


def test_carried_points_include_the_parts_below_in_pose_b():
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    # the child is shifted by 100 in pose b, its child by 100 and 50 up: 50 above the child in the child's frame
    character = Character("carried", "root", (Component("root", square), Component("arm", square),
                                              Component("hand", square)),
                          (Connection("root", "arm"), Connection("arm", "hand")), {},
                          {"arm": Transform(0.0, (100.0, 0.0)), "hand": Transform(0.0, (100.0, 50.0))})
    points = carried_points(character, "arm")
    expected = {0j, 10 + 0j, 60j, 10 + 60j}  # the hull of both squares
    assert {complex(round(p.real, 9), round(p.imag, 9)) for p in points} == expected
    leaf = carried_points(character, "hand")
    assert {complex(round(p.real, 9), round(p.imag, 9)) for p in leaf} == {0j, 10 + 0j, 10j, 10 + 10j}


# ------------------------------------------------------------------ exact first


def test_no_exact_connector_exists_in_the_approximate_cases(approximate):
    for name, (character, connection, found, pole) in approximate.items():
        assert pole is not None
        assert found, name
        assert all(not c.exact and c.error_mm > 0 for c in found), name


def test_exact_connectors_are_preferred(make_two_parts, turn_about):
    # an exact pin and exact two-bar couplings exist: no approximate one is offered
    for character in (make_two_parts(turn_about((100.0, 0.0), 20.0)),
                      make_two_parts(turn_about((100.0, 200.0), 8.0), half=30.0)):
        found, _ = find_connectors(character, character.connections[0])
        assert found
        assert all(c.exact and c.error_mm == 0.0 for c in found)


# ------------------------------------------------------------------ approximate couplings


@pytest.mark.parametrize("name", ["parallel", "cross"])
def test_approximate_couplings_are_ranked_and_within_the_tolerance(approximate, name):
    character, connection, found, _ = approximate[name]
    tolerance = pose_b_tolerance(character.largest_extent())
    errors = [c.error_mm for c in found]
    assert errors == sorted(errors)
    assert 0 < errors[0] <= errors[-1] <= tolerance
    assert found[0].kind == name


@pytest.mark.parametrize("name", ["parallel", "cross"])
def test_approximate_couplings_are_what_they_say(approximate, name):
    """Inside the regions, pose a lengths, the turn that brings the child nearest pose b, no fold-over."""
    character, connection, found, _ = approximate[name]
    regions = connection_regions(character, connection)
    frame_a, frame_b = relative_frames(character, connection)
    points = carried_points(character, connection.child)
    for connector in found:
        assert connector.kind in ("parallel", "cross")
        assert connector.branch in (-1.0, 1.0)
        for pivot, tip in ((connector.pivot, connector.tip), (connector.second_pivot, connector.second_tip)):
            assert shapely.distance(regions.parent, shapely.points(pivot.real, pivot.imag)) <= 1e-6
            assert shapely.distance(regions.child, shapely.points(tip.real, tip.imag)) <= 1e-6
            assert abs(apply(frame_a, tip) - pivot) >= 4.0
        # starts in pose a exactly, and misses pose b by the error it reports
        start = connector_frames(connector, frame_a, np.array(0.0))
        assert complex(start[0]) == pytest.approx(frame_a[0], abs=1e-9)
        assert complex(start[1]) == pytest.approx(frame_a[1], abs=1e-9)
        arrival = connector_frames(connector, frame_a, np.array(connector.sweep))
        assert float(pose_b_error(arrival, frame_b, points)) == pytest.approx(connector.error_mm, abs=1e-9)
        # the first bar's turn is the best one to a few micrometres: a little more or less is no nearer pose b
        for step in (-2e-4, 2e-4):
            nearby = connector_frames(connector, frame_a, np.array(connector.sweep + step))
            assert float(pose_b_error(nearby, frame_b, points)) >= connector.error_mm - 0.005
        # along the way the bars keep their pose a lengths, the linkage closes, keeps its margin and its kind
        sweeps = np.linspace(0.0, connector.sweep, 41)
        tip_a, second_tip_a = apply(frame_a, connector.tip), apply(frame_a, connector.second_tip)
        tip, second_tip, height, sine = bar_tip_path(connector.pivot, tip_a, connector.second_pivot, second_tip_a,
                                                     sweeps, connector.branch)
        assert (height > 0).all()
        np.testing.assert_allclose(np.abs(second_tip - connector.second_pivot),
                                   abs(second_tip_a - connector.second_pivot), atol=1e-9)
        assert math.degrees(math.asin(min(1.0, sine.min()))) >= 20.0 - 0.5
        kinds = crossing(connector.pivot, tip, connector.second_pivot, second_tip)
        assert (kinds == kinds[0]).all()
        assert connector.kind == ("cross" if kinds[0] else "parallel")


def test_the_error_counts_the_parts_the_child_carries(approximate):
    """A child carrying a long part: the error is measured over both (the turn is chosen for both)."""
    character, connection, found, _ = approximate["cross"]
    hand = Component("hand", np.array([[170.0, -5.0], [600.0, -5.0], [600.0, 5.0], [170.0, 5.0]]))
    pose_b = dict(character.pose_b, hand=character.transform("arm", "b"))  # rigid with the arm
    carrying = Character(character.name, character.root, character.components + (hand,),
                         character.connections + (Connection("arm", "hand"),), dict(character.pose_a), pose_b)
    frame_a, frame_b = relative_frames(carrying, connection)
    points = carried_points(carrying, "arm")
    assert np.abs(points).max() > 590.0  # the hand's far end is among them
    longer, _ = find_connectors(carrying, connection, rng=np.random.default_rng(0), min_bar=MIN_BAR, spacing=SPACING)
    assert longer
    for connector in longer:
        arrival = connector_frames(connector, frame_a, np.array(connector.sweep))
        assert float(pose_b_error(arrival, frame_b, points)) == pytest.approx(connector.error_mm, abs=1e-9)
        assert connector.error_mm >= float(pose_b_error(arrival, frame_b, carried_points(character, "arm"))) - 1e-9


def test_sampling_is_reproducible(approximate):
    character, connection, found, _ = approximate["cross"]
    again, _ = find_connectors(character, connection, rng=np.random.default_rng(0), min_bar=MIN_BAR, spacing=SPACING)
    assert again == found


def test_nothing_when_even_the_best_approximation_misses_by_more_than_the_tolerance(make_two_parts, make_square):
    # a 40 mm slide away from the parent's region: no bar keeps its length, nothing comes near
    character = make_two_parts(Transform(0.0, (40.0, 0.0)), parent_region=make_square((60.0, 0.0), 5.0),
                               child_region=make_square((100.0, 0.0), 5.0))
    found, pole = find_connectors(character, character.connections[0])
    assert pole is None
    assert found == []


# ------------------------------------------------------------------ through the design


@pytest.mark.parametrize("name", ["parallel", "cross"])
def test_approximate_connectors_flow_through_the_design(make_two_parts, turn_about, make_square, name):
    character = approximate_cases(make_two_parts, turn_about, make_square)[name]
    # a turn of 2 to 8 degrees between regions a few millimetres across: even 1 mm pins get no long enough
    # crank, so the design is refused; allowed anyway, it is built and the report says why it cannot be made
    with pytest.raises(chacra.DesignError) as refused:
        chacra.synthesis.design_with_report(character, DesignOptions(hardware=THIN_PINS))
    assert "no arm reaches the 2.2 mm two holes need" in str(refused.value)
    mechanism, report = chacra.synthesis.design_with_report(character, DesignOptions(hardware=THIN_PINS,
                                                                                     allow_unbuildable=True))
    assert not report.buildable and report.problems
    assert report.connections[0].connector in ("parallel", "cross")
    verification = chacra.verify(mechanism, character)
    assert verification.ok, verification.problems
    # approximate: not to 0.01 mm like an exact connector, but within the spec's tolerance
    assert 0.01 < verification.pose_b_error_mm <= verification.tolerance_mm
    assert verification.return_error_mm < 1e-3

"""The faster layout keeps its answers: batched outlines, the slot's cut made once, quick refusals, pins by batch."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from chacra.fabrication import FabricationSettings
from chacra.fabrication.layers import local_path, pins_inside
from chacra.fabrication.parts import Hole, Part, generated_outline, generated_outlines
from chacra.fabrication.slots import fit_slot, hole_in_the_way, slot_cut, slot_radius

_SETTINGS = FabricationSettings()


def _there_and_back(start, end, steps=180):
    phase = (1 - np.cos(np.linspace(0, 2 * np.pi, steps, endpoint=False))) / 2
    return np.asarray(start) + phase[:, None] * (np.asarray(end) - np.asarray(start))


def _bar(length=40.0):
    points = np.array([[0.0, 0.0], [length, 0.0]])
    holes = tuple(Hole(point, _SETTINGS.hole, f"pin {index + 1}") for index, point in enumerate(points))
    return Part("bar", "trimmer", generated_outline(points, _SETTINGS), holes)


def test_outlines_made_at_once_are_those_made_one_by_one():
    point_sets = [np.zeros((0, 2)), np.array([[3.0, 4.0]]), np.array([[0.0, 0.0], [30.0, 5.0]]),
                  np.array([[0.0, 0.0], [30.0, 5.0], [-10.0, 25.0]]), np.array([[1.0, 1.0], [1.0, 1.0], [9.0, 2.0]]),
                  np.array([[5.0, 0.0], [0.0, 7.0], [-6.0, 0.0], [0.0, -8.0]])]
    together = generated_outlines(point_sets, _SETTINGS)
    assert len(together) == len(point_sets)
    for points, outline in zip(point_sets, together):
        alone = generated_outline(points, _SETTINGS)
        assert outline.shape == alone.shape and np.array_equal(outline, alone)
    assert generated_outlines([], _SETTINGS) == []


def test_a_given_cut_gives_the_slot_that_fit_slot_cuts_itself():
    path = _there_and_back([15.0, 0.0], [25.0, 0.0])
    radius = slot_radius(3.0, _SETTINGS)
    cut, length = slot_cut(path, radius, _SETTINGS)
    assert length == pytest.approx(10.0, abs=0.01)
    inner = {}
    plain, why = fit_slot(_bar(), path, radius, "pin 9", _SETTINGS)
    given, given_why = fit_slot(_bar(), path, radius, "pin 9", _SETTINGS, cut=(cut, length), inner=inner)
    assert why == given_why == "" and len(inner) == 1
    assert np.array_equal(plain.outline, given.outline)
    assert np.array_equal(plain.slots[0].outline, given.slots[0].outline) and plain.slots[0].length == given.slots[0].length


@pytest.mark.parametrize("start, end, in_the_way", [
    ([15.0, 0.0], [25.0, 0.0], False),  # mid-bar, far from both holes: a slot fits
    ([2.0, 0.0], [20.0, 0.0], True),  # runs over the hole of pin 1
    ([6.0, 0.0], [20.0, 0.0], True),  # ends 6 mm from the hole's centre: about 1.6 + 2.6 + 2 mm are needed
    ([6.4, 0.0], [20.0, 0.0], False),  # too near, but within the quick test's margin: left to fit_slot
    ([9.0, 0.0], [20.0, 0.0], False),  # far enough
])
def test_a_hole_in_the_way_is_one_that_fit_slot_refuses(start, end, in_the_way):
    path = _there_and_back(start, end)
    radius = slot_radius(3.0, _SETTINGS)
    assert hole_in_the_way(_bar(), path, radius, _SETTINGS) is in_the_way
    _, why = fit_slot(_bar(), path, radius, "pin 9", _SETTINGS)
    if in_the_way:  # never refused by the quick test when fit_slot would cut a slot
        assert "wall to the hole" in why
    assert not hole_in_the_way(Part("plain", "trimmer", _bar().outline, ()), path, radius, _SETTINGS)


def test_pins_inside_finds_the_parts_a_pin_passes_under_and_only_those():
    square = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    steps = 36
    still = np.zeros((steps, 3))
    turning = np.column_stack([np.linspace(0.0, 350.0, steps), np.full(steps, 50.0), np.zeros(steps)])
    rows = {"still": still, "turning": turning, "far": still + [0.0, 200.0, 0.0]}
    outlines = {"still": square, "turning": square, "far": square}
    paths = {"inside": np.tile([5.0, 5.0], (steps, 1)), "edge": np.tile([11.5, 5.0], (steps, 1)),
             "orbit": np.column_stack([50.0 + 8.0 * np.cos(np.linspace(0, 2 * np.pi, steps)), np.zeros(steps)]),
             "none": np.tile([-30.0, -30.0], (steps, 1))}
    candidates = {pin: {"still", "turning", "far"} for pin in paths}
    radii = {pin: 2.0 for pin in paths}
    found = pins_inside(outlines, rows, paths, candidates, radii)
    # the plain test, point by point: a part is over a pin when its outline comes within the radius at a step
    for pin, bodies in candidates.items():
        expected = {body for body in bodies
                    if np.any(shapely.dwithin(Polygon(outlines[body]), shapely.points(local_path(paths[pin], rows[body])),
                                              radii[pin] - 1e-6))}
        assert found[pin] == expected
    assert found["inside"] == {"still"} and found["edge"] == {"still"} and found["none"] == set()
    assert "turning" in found["orbit"]
    assert pins_inside(outlines, rows, paths, {"inside": set()}, radii) == {"inside": set()}


@settings(max_examples=120, deadline=None)
@given(seed=st.integers(0, 100_000), gap=st.floats(-1.0, 3.0), steps=st.sampled_from([12, 36, 180]),
       pin=st.sampled_from([2.0, 3.0]))
def test_a_hole_surely_in_the_way_is_never_one_a_slot_clears(seed, gap, steps, pin):
    # paths that end, turn or pass near a hole, with few or many steps (the path's points far apart or close),
    # walls around the limit: when the quick test says no slot fits, fit_slot (which cuts it) finds none either
    rng = np.random.default_rng(seed)
    radius = slot_radius(pin, _SETTINGS)
    start = np.array([20.0, 0.0])
    end = start + rng.uniform(5.0, 15.0) * np.array([-1.0, rng.uniform(-0.3, 0.3)])
    path = _there_and_back(start, end, steps) + rng.normal(size=(steps, 2)) * rng.uniform(0.0, 0.3)
    # a hole this far beyond the slot's edge from the path's nearest point (the wall the check wants is 2 mm)
    towards = rng.normal(size=2)
    towards /= np.hypot(*towards)
    nearest = path[np.argmin(path @ towards)]
    centre = nearest - towards * (radius + _SETTINGS.hole / 2 + gap + 0.1)
    part = Part("bar", "trimmer", generated_outline(np.array([centre, [40.0, 0.0]]), _SETTINGS),
                (Hole(centre, _SETTINGS.hole, "pin 1"),))
    if hole_in_the_way(part, path, radius, _SETTINGS):
        slotted, why = fit_slot(part, path, radius, "pin 9", _SETTINGS)
        assert slotted is None and why

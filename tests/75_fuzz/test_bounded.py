"""Issue 14: memory proportional to what is needed, not to steps x vertices."""

import json
import math
import tracemalloc

import numpy as np
import pytest

from chacra.analysis import verify
from chacra.examples import example
from chacra.formats import character_to_json, parse_character
from chacra.geometry import Transform, regular_samples
from chacra.limits import MAX_POLYGON_VERTICES


def _fine_bird(vertices):
    """The nodding bird whose body is drawn with ``vertices`` points on a wavy ellipse (a convex hull of them all)."""
    document = json.loads(character_to_json(example("nodding-bird")))
    t = np.linspace(0, 2 * np.pi, vertices, endpoint=False)
    radius = 70 + 3 * np.sin(7 * t)
    x, y = 60 + 1.2 * radius * np.cos(t), 40 + 0.55 * radius * np.sin(t)
    document["components"][0]["outline"] = np.round(np.column_stack([x, y]), 4).tolist()
    return parse_character(json.dumps(document))


@pytest.fixture(scope="module")
def designed():
    from chacra.synthesis import design

    character = _fine_bird(MAX_POLYGON_VERTICES)
    return character, design(character)


def test_verify_memory_does_not_grow_with_steps_times_vertices(designed):
    character, mechanism = designed
    tracemalloc.start()
    try:
        report = verify(mechanism, character, steps=360)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert report.ok
    # 360 steps x 20,000 vertices of complex numbers alone would be 115 MB per array
    assert peak < 60e6, f"verify peaked at {peak / 1e6:.0f} MB"


def test_pose_errors_on_the_hull_are_those_of_the_whole_outline():
    from chacra.analysis.verify import _hull

    rng = np.random.default_rng(3)
    outline = rng.normal(size=(300, 2)) * [40, 15]
    hull = _hull(outline)
    assert len(hull) < 40
    for _ in range(20):
        moved = Transform(float(rng.uniform(-180, 180)), tuple(rng.normal(size=2) * 30))
        target = Transform(float(rng.uniform(-180, 180)), tuple(rng.normal(size=2) * 30))
        whole = np.max(np.hypot(*(moved.apply(outline) - target.apply(outline)).T))
        on_hull = np.max(np.hypot(*(moved.apply(hull) - target.apply(hull)).T))
        assert math.isclose(whole, on_hull, rel_tol=1e-12)


def test_sampling_a_sliver_across_a_huge_box_is_cheap():
    tracemalloc.start()
    try:
        points = regular_samples(np.array([[0.0, 0.0], [1e6, 1e6], [1e6, 1e6 + 1.0]]), 40)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert len(points) >= 1 and peak < 10e6  # the 1 mm grid over a 1 km box would be 10^12 points
    assert len(regular_samples(np.array([[0, 0], [10, 0], [10, 10], [0, 10]]), 40)) == 36  # a square: as before

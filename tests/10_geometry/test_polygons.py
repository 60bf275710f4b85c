"""Tests of chacra.geometry.polygons: simple-polygon checks, area, centroid, regular samples."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from chacra.geometry import polygon_area, polygon_centroid, polygon_gap, polygon_problem, regular_samples

PROPERTY = settings(max_examples=40, deadline=None, database=None)

SQUARE = [[0, 0], [10, 0], [10, 10], [0, 10]]
L_SHAPE = [[0, 0], [30, 0], [30, 10], [10, 10], [10, 30], [0, 30]]


# ------------------------------------------------------------ polygon_problem


@pytest.mark.parametrize("points", [SQUARE, SQUARE[::-1], L_SHAPE, [[0, 0], [4, 0], [0, 3]],
                                    [[0, 0], [10, 0], [10, 0], [0, 10]]])
def test_simple_polygons_have_no_problem(points):
    assert polygon_problem(points) is None


@pytest.mark.parametrize("points, expected", [
    ([], "a polygon needs at least 3 vertices, got 0"),
    ([[0, 0], [10, 0]], "a polygon needs at least 3 vertices, got 2"),
    ([[0, 0], [10, 0], [20, 0]], "polygon has zero area"),
    ([[1, 1], [1, 1], [1, 1], [1, 1]], "polygon has zero area"),
    ([[0, 0], [10, 10], [10, 0], [0, 20]], "polygon intersects itself at (6.7, 6.7)"),
    ([[0, 0], [30, 0], [0, 10], [10, 10]], "polygon intersects itself at (7.5, 7.5)"),
    ([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]], "polygon intersects itself at (2.0, 0.0)"),
])
def test_polygon_problems(points, expected):
    assert polygon_problem(np.asarray(points, dtype=float).reshape(-1, 2)) == expected


def test_closing_vertex_repeated_is_allowed():
    assert polygon_problem(SQUARE + [[0, 0]]) is None


def test_symmetric_bow_tie_is_self_intersecting_not_zero_area():
    """The shoelace sum of a symmetric bow tie is 0, but its two lobes cover 50 mm^2: it intersects itself."""
    assert polygon_problem([[0, 0], [10, 10], [10, 0], [0, 10]]) == "polygon intersects itself at (5.0, 5.0)"
    assert polygon_problem([[0, 0], [20, 10], [20, 0], [0, 10]]) == "polygon intersects itself at (10.0, 5.0)"


# ------------------------------------------------------------ area and centroid


def test_area_and_centroid():
    assert polygon_area(SQUARE) == pytest.approx(100.0)
    assert polygon_area(SQUARE[::-1]) == pytest.approx(100.0)
    assert polygon_area(L_SHAPE) == pytest.approx(500.0)
    assert np.allclose(polygon_centroid(SQUARE), [5.0, 5.0])
    assert np.allclose(polygon_centroid(L_SHAPE), Polygon(L_SHAPE).centroid.coords[0])


# ------------------------------------------------------------ regular_samples


@pytest.mark.parametrize("points", [SQUARE, L_SHAPE, [[0, 0], [40, 0], [0, 5]],
                                    [[0, 0], [100, 0], [100, 0.001]]])
@pytest.mark.parametrize("count", [1, 5, 25, 200])
def test_regular_samples_are_inside(points, count):
    samples = regular_samples(points, count)
    assert samples.ndim == 2 and samples.shape[1] == 2 and len(samples) >= 1
    polygon = Polygon(points)
    assert np.all(shapely.intersects_xy(polygon, samples[:, 0], samples[:, 1]))


def test_square_samples_form_a_grid():
    samples = regular_samples(SQUARE, 25)
    assert len(samples) == 25
    assert np.allclose(np.unique(samples[:, 0]), [1, 3, 5, 7, 9])
    assert np.allclose(np.unique(samples[:, 1]), [1, 3, 5, 7, 9])


@PROPERTY
@given(st.floats(5.0, 200.0), st.floats(5.0, 200.0), st.integers(4, 400))
def test_rectangle_sample_count_is_about_right(width, height, count):
    rectangle = [[0, 0], [width, 0], [width, height], [0, height]]
    samples = regular_samples(rectangle, count)
    assert np.all((samples > 0) & (samples < [width, height]))
    aspect = max(width, height) / min(width, height)
    if aspect < 4:
        assert count / 4 <= len(samples) <= 2 * count


def test_polygon_gap_is_the_distance_between_polygons():
    square = [[0, 0], [10, 0], [10, 10], [0, 10]]
    assert polygon_gap(square, [[13, 0], [20, 0], [20, 4]]) == pytest.approx(3.0)
    assert polygon_gap(square, [[13, 14], [20, 14], [20, 20]]) == pytest.approx(5.0)  # corner to corner: 3-4-5
    assert polygon_gap(square, [[10, 0], [20, 0], [20, 10]]) == 0.0  # touching
    assert polygon_gap(square, [[2, 2], [4, 2], [4, 4]]) == 0.0  # inside

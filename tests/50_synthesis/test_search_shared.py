"""The search's shortcuts give the plain computation's numbers bit for bit (the same designs): values shared
between calls, arrays read in place, couplings simulated only as far as their ranking needs."""

import cmath
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.examples import chain_character, example
from chacra.synthesis.connectors import (_best_couplings, _branch, _ranked_couplings, _two_bar_connectors,
                                         _two_bar_ranks, relative_frames)
from chacra.synthesis.design import (_ArmGrid, _geared_pivots, _meeting_of, _pose_screen, _ranked_pairs,
                                     _unit_steps)
from support.rotors import random_rotors
from chacra.synthesis.dyads import circle_meet, drive_rotor, meet_rotor
from chacra.synthesis.regions import connection_regions
from chacra.synthesis.trimmers import offset_bounds, offset_bounds_toward


def _same(first, second) -> bool:
    return np.asarray(first).tobytes() == np.asarray(second).tobytes()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 80))
def test_offset_bounds_from_the_shared_values_are_offset_bounds(seed, count):
    rng = np.random.default_rng(seed)
    o = complex(*rng.normal(size=2) * 20)
    rocker_a = np.exp(1j * rng.uniform(-3, 3, 1))[0]
    rocker_b = rocker_a * cmath.exp(1j * rng.uniform(-1, 1))
    x_a = (rng.normal(size=count) + 1j * rng.normal(size=count)) * 30
    x_b = x_a * np.exp(1j * rng.uniform(-1, 1, count)) + rng.normal(size=count)
    x_b[::4] = x_a[::4]
    v_a, v_b = x_a - o, x_b - o
    distance_a, distance_b = np.abs(v_a), np.abs(v_b)
    shared = offset_bounds_toward(v_a, v_b, distance_a ** 2 - distance_b ** 2, distance_a, distance_b, rocker_a,
                                  rocker_b)
    for mine, plain in zip(shared, offset_bounds(o, rocker_a, rocker_b, x_a, x_b)):
        assert _same(mine, plain)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2 ** 31), first=st.floats(0.5, 80.0), second=st.floats(0.5, 80.0))
def test_a_rockers_circles_met_without_finite_arrays_give_circle_meets_verdicts(seed, first, second):
    """rocker() keeps the meeting points, whether the circles always meet and the margin: the same as
    circle_meet's (whose arrays are made finite first), including paths that do not meet everywhere."""
    rng = np.random.default_rng(seed)
    centre = complex(*rng.normal(size=2) * 30)
    path = centre + rng.uniform(0.0, 120.0) * np.exp(1j * np.linspace(0.0, rng.uniform(0.1, 3.0), 121))
    path[rng.integers(0, 121, 3)] = centre if rng.uniform() < 0.2 else path[0]  # a pivot on the centre: 0 / 0
    branch = np.where(rng.uniform() < 0.5, 1.0, -1.0)
    meeting, height_squared, sine = circle_meet(path, first, centre, second, branch)
    mine, closes, least = _meeting_of(path, first, centre, second, branch)
    assert _same(mine, meeting)
    assert closes == (not height_squared.min() <= 0)
    plain = float(np.degrees(np.arcsin(np.clip(sine.min(), 0.0, 1.0))))
    assert float(np.degrees(np.arcsin(min(max(least, 0.0), 1.0)))) == plain


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2 ** 31), rows=st.integers(1, 30), columns=st.integers(1, 40))
def test_ranked_pairs_visit_what_a_loop_over_the_order_visits(seed, rows, columns):
    rng = np.random.default_rng(seed)
    value = rng.normal(size=(rows, columns))
    value[rng.uniform(size=value.shape) < 0.3] = -np.inf
    value[rng.uniform(size=value.shape) < 0.05] = np.nan
    order = np.argsort(-value, axis=None, kind="stable")
    plain = []
    for flat in order:
        i, j = divmod(int(flat), columns)
        if not np.isfinite(value[i, j]):
            break
        plain.append((i, j))
    assert list(_ranked_pairs(order, value, columns, chunk=int(rng.integers(1, 40)))) == plain


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2 ** 31), height=st.integers(1, 12), width=st.integers(1, 20))
def test_an_arm_grid_reads_its_block_in_place(seed, height, width):
    rng = np.random.default_rng(seed)
    arrays = {"keep": rng.uniform(size=(height, width)) < 0.5, "size": rng.normal(size=(height, width)),
              "turn": rng.normal(size=(height, width)) + 1j * rng.normal(size=(height, width))}
    top, left = int(rng.integers(0, height)), int(rng.integers(0, width))
    rows = slice(top, int(rng.integers(top + 1, height + 1)))
    columns = slice(left, None) if rng.uniform() < 0.3 else slice(left, int(rng.integers(left + 1, width + 1)))
    grid = _ArmGrid(arrays, rows, columns)
    for name, array in arrays.items():
        block = array[rows, columns]
        assert grid.shape == block.shape and _same(grid.view(name), block)
        positions = np.flatnonzero(rng.uniform(size=block.size) < 0.5)
        assert _same(grid.at(name, grid.locate(positions)), block.ravel()[positions])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 60), pose_b=st.integers(1, 119))
def test_the_pose_screen_on_the_two_pose_ends_is_the_screen_on_every_sample(seed, count, pose_b):
    """evaluate_arms screens on the arm's ends at the poses alone: the same numbers as those columns of the whole."""
    rng = np.random.default_rng(seed)
    o = complex(*rng.normal(size=2) * 10)
    reach = rng.uniform(3, 20, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    direction = np.exp(1j * np.linspace(0.0, rng.uniform(0.2, 1.2), 121))
    whole = o + reach[:, None] * direction[None, :]
    ends = o + reach[:, None] * direction[None, [0, pose_b]]
    assert _same(ends, whole[:, [0, pose_b]])
    x_a = rng.normal(size=count) * 20 + 1j * rng.normal(size=count) * 20
    x_b = x_a * np.exp(1j * rng.uniform(-1, 1, count))
    assert _same(_pose_screen(ends, x_a, x_b, 3 + 4j, 1, 20.0), _pose_screen(whole, x_a, x_b, 3 + 4j, pose_b, 20.0))


def _rotors(seed: int, count: int, samples: int = 121):
    return random_rotors(seed, count, samples, short_couplers=0.2)


def _couplings(seed: int, count: int):
    """Random four-bars (as _two_bar_connectors builds them): (pivot, tip_a, second_pivot, second_tip_a, sweep,
    branch, second_tip_b)."""
    rng = np.random.default_rng(seed)
    pivot = rng.normal(size=count) * 20 + 1j * rng.normal(size=count) * 20
    tip_a = pivot + rng.uniform(5, 40, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    second_pivot = pivot + rng.uniform(5, 40, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    second_tip_a = tip_a + rng.uniform(5, 40, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    sweep = rng.uniform(-1.5, 1.5, count)
    branch = _branch(tip_a, second_pivot, second_tip_a)
    from chacra.synthesis.connectors import bar_tip_path
    _, second_tip_b, _, _ = bar_tip_path(pivot, tip_a, second_pivot, second_tip_a, sweep, branch)
    second_tip_b = np.where(rng.uniform(size=count) < 0.1, second_tip_b + 1.0, second_tip_b)  # some miss pose b
    return pivot, tip_a, second_pivot, second_tip_a, sweep, branch, second_tip_b


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 400), limit=st.integers(1, 8), chunk=st.integers(1, 64))
def test_the_best_couplings_are_the_first_of_the_plain_ranking(seed, count, limit, chunk):
    columns = _couplings(seed, count)
    plain, margins = _ranked_couplings(columns, 20.0, np.arange(count))
    best, best_margins = _best_couplings(columns, 20.0, limit, chunk)
    assert best[:limit].tolist() == plain[:limit].tolist()
    assert _same(best_margins[best[:limit]], margins[plain[:limit]])
    # a coupling's rank is never better than a 60 degree margin's: the bound the shortcut rests on
    good = np.isfinite(margins)
    assert (_two_bar_ranks(margins[good], columns[4][good])
            >= _two_bar_ranks(np.full(good.sum(), 60.0), columns[4][good])).all()


@pytest.mark.parametrize("character", [example("dragon-neck"), example("ballerina"),
                                       chain_character(4, link_length=80.0, link_width=30.0, turn_deg=20.0)])
def test_two_bar_connectors_with_a_limit_are_the_first_of_all(character):
    for connection in character.connections:
        regions = connection_regions(character, connection)
        frame_a, frame_b = relative_frames(character, connection)
        everything = _two_bar_connectors(connection, regions, frame_a, frame_b, np.random.default_rng(7), 400, 20.0)
        first = _two_bar_connectors(connection, regions, frame_a, frame_b, np.random.default_rng(7), 400, 20.0,
                                    limit=3)
        assert first == everything[:3]


def test_geared_pivots_on_the_designers_polygon_are_those_of_the_outline():
    import shapely

    outline = np.array([[0.0, 0.0], [80.0, 0.0], [80.0, 40.0], [0.0, 40.0]])
    rng = np.random.default_rng(3)
    attach_a = rng.uniform(0, 80, 30) + 1j * rng.uniform(0, 40, 30)
    attach_b = attach_a + rng.normal(size=30) * 5
    plain = _geared_pivots(outline, attach_a, attach_b, 2.0, 40 + 20j, 30.0)
    shared = _geared_pivots(outline, attach_a, attach_b, 2.0, 40 + 20j, 30.0, shapely.Polygon(outline))
    assert all(_same(first, second) for first, second in zip(plain, shared))


def test_unit_steps_are_linspace_and_read_only():
    assert _same(_unit_steps(61), np.linspace(0.0, 1.0, 61)) and not _unit_steps(61).flags.writeable
    assert math.isclose(_unit_steps(20)[-1], 1.0)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), count=st.integers(1, 200), both_ways=st.booleans())
def test_meet_rotors_margin_is_the_least_sine_of_every_sample(seed, count, both_ways):
    """meet_rotor divides the least of each row's products by the row's factor (dividing by a positive number
    keeps the order): the margins of dividing every sample first, bit for bit; the rows all hopeful or not."""
    pivot, x_a, x_b, arm_end, coupler, half = _rotors(seed, count)
    met = meet_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=20.0, both_ways=both_ways)
    p, a = pivot[:, None], x_a[:, None]
    span = arm_end - p
    span_squared = np.abs(span) ** 2
    radius = np.abs(a - p)
    with np.errstate(divide="ignore", invalid="ignore"):
        along = (0.5 * (radius ** 2 - coupler[:, None] ** 2)) / span_squared + 0.5
        height = np.sqrt(np.maximum(radius ** 2 / span_squared - along ** 2, 0.0))
        sine = span_squared * height
        sine /= radius * coupler[:, None]
    least = sine.min(axis=1)
    least[least != least] = 0.0
    assert _same(met.margin_deg, np.degrees(np.arcsin(np.clip(least, 0.0, 1.0))))
    # the rows that may be valid are drive_rotor's: hopeful rows whose sweep moves are exactly its valid rows
    motion = drive_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=20.0)
    rows = np.flatnonzero(met.hopeful)
    moves, _ = met.sweeps(rows, half)
    assert np.array_equal(np.sort(rows[moves]), np.flatnonzero(motion.valid & (motion.margin_deg >= 20.0)))

"""The fabrication's quick ways give what the plain ways give, value for value (speed: benchmarks/layout.py)."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from chacra.fabrication import plan_fabrication
from chacra.fabrication.check import _frames, _local, _occupants, _pin_paths, _tracks
from chacra.fabrication.collisions import _boxes_and_radii, point_bounds, pose_rows, step_motion, step_motions
from chacra.fabrication.layers import _Search, _shared_beginnings
from chacra.fabrication.parts import _valid, polygon_of


def _poses(rng, steps):
    return np.column_stack([rng.normal(size=steps).cumsum() * 5, rng.normal(size=steps).cumsum(),
                            rng.normal(size=steps).cumsum()])


def test_step_motions_are_step_motion_body_by_body():
    rng = np.random.default_rng(3)
    # outlines of many sizes (some above step_motion's hull limit), a point, nothing, and one of too few steps
    point_sets = [rng.normal(size=(int(n), 2)) * 40 for n in rng.integers(1, 400, 120)]
    point_sets += [np.zeros((1, 2)), np.zeros((0, 2)), rng.normal(size=(5, 2))]
    row_sets = [_poses(rng, 180) for _ in point_sets[:-1]] + [_poses(rng, 1)]
    expected = np.array([step_motion(points, rows) for points, rows in zip(point_sets, row_sets)])
    found = step_motions(point_sets, row_sets)
    assert found.shape == (len(point_sets),)
    assert np.array_equal(found, expected)  # the same floats, not nearly
    assert found[-2] == 0.0 and found[-1] == 0.0
    assert np.array_equal(step_motions(point_sets[:10], row_sets[:10]), expected[:10])  # a few bodies
    assert step_motions([], []).shape == (0,)


def test_boxes_and_radii_are_those_of_each_outline():
    rng = np.random.default_rng(5)
    outlines = [rng.normal(size=(int(n), 2)) * 50 + rng.normal(size=2) * 100 for n in rng.integers(3, 600, 80)]
    centres, radii, extents = _boxes_and_radii(outlines)
    for outline, centre, radius, extent in zip(outlines, centres, radii, extents):
        low, high = point_bounds(outline)
        assert np.array_equal(centre, (low + high) / 2)
        assert np.array_equal(extent, (high - low) / 2)
        assert radius == float(np.max(np.hypot(*(outline - centre).T)))
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0], [0.0, 4.0]])  # known answer
    centres, radii, extents = _boxes_and_radii([square])
    assert centres.tolist() == [[1.0, 2.0]] and extents.tolist() == [[1.0, 2.0]]
    assert radii[0] == np.hypot(1.0, 2.0)


def test_valid_outline_is_the_polygon_of_its_exterior():
    from shapely.geometry import Point

    clockwise = Polygon([(0, 0), (0, 3), (4, 3), (4, 0)])
    for shape in (clockwise, clockwise.reverse(), Point(1, 1).buffer(3).union(Point(5, 1).buffer(2))):
        found = _valid(shape, "part x")
        assert shapely.get_coordinates(found).tolist() == \
            shapely.get_coordinates(Polygon(polygon_of(shape))).tolist()
        assert found.exterior.is_ccw


def test_stacked_tracks_and_frames_hold_each_pin_and_body(designed):
    plan = plan_fabrication(designed["dragon-neck"])
    rows = pose_rows(plan.mechanism, plan.motion)
    paths = _pin_paths(plan, rows)
    index, tracks = _tracks(paths)
    for pin, path in paths.items():
        low, high = point_bounds(path)
        assert np.array_equal(tracks.paths[index[pin]], path)
        assert np.array_equal(tracks.low[index[pin]], low) and np.array_equal(tracks.high[index[pin]], high)
    for occupants in _occupants(plan, paths).values():
        for occupant in occupants:
            assert np.array_equal(tracks.paths[occupant.track], occupant.path)
    bodies = [part.body for part in plan.parts]
    frames = _frames(bodies, rows)
    for body in bodies:
        at = frames.index[body]
        angle = np.radians(rows[body][:, 0])
        assert np.array_equal(frames.cos[at], np.cos(angle)) and np.array_equal(frames.sin[at], np.sin(angle))
        assert np.array_equal(frames.origins[at], rows[body][:, 1:3])
        assert np.array_equal(frames.origin_x[at], rows[body][:, 1])
        low, high = point_bounds(rows[body][:, 1:3])
        assert np.array_equal(frames.low[at], low) and np.array_equal(frames.high[at], high)
        # what the bodies' frames are for: a path seen from a body, as _local sees it
        path = next(iter(paths.values()))
        dx, dy = path[:, 0] - frames.origin_x[at], path[:, 1] - frames.origin_y[at]
        local = np.column_stack([frames.cos[at] * dx + frames.sin[at] * dy, -frames.sin[at] * dx + frames.cos[at] * dy])
        assert np.array_equal(local, _local(path, rows[body]))


def test_shared_beginnings_known_answer():
    orders = [list("gabcd"), list("gabdc"), list("gbacd"), list("gabdc"), list("xabcd")]
    assert _shared_beginnings(orders) == [(None, 0), (0, 3), (0, 1), (1, 5), (None, 0)]


def test_a_run_from_a_kept_state_places_as_a_run_from_the_start(plans):
    for name in ("dragon-neck", "ballerina"):
        search = _Search(plans[name].constraints)
        orders = [order for order, _ in zip(search.orders(np.random.default_rng(1)), range(6))]
        for compact in (False, True):
            for order in orders:
                whole = search.run(order, compact=compact)
                for length in (1, len(order) // 2, len(order) - 1):
                    keep = {length: None}
                    assert search.run(order, compact=compact, keep=keep) == whole
                    other = order[:length] + sorted(order[length:])  # the same beginning, then another order
                    assert search.run(other, compact=compact, start=keep[length]) == \
                        search.run(other, compact=compact), (name, length)


def test_layers_are_those_of_the_plain_search(plans):
    """assign_layers' orders sharing beginnings give the layers that every order run from the start gives."""
    from chacra.fabrication.layers import assign_layers

    plan = plans["dragon-neck"]
    search = _Search(plan.constraints)
    rng = np.random.default_rng(0)
    scores = []
    for tried, order in zip(range(24), search.orders(rng)):
        layer_of, count, span, _ = search.run(order)
        scores.append(((search.blocked(layer_of), count, span), tried))
    found = assign_layers(plan.constraints)
    assert found.orders == 24
    best = min(scores)[0]
    assert search.score({n: found.layers[search.members[n][0]] for n in search.nodes}) <= (best[0], best[1], best[2])


def test_points_surely_farther_than_a_distance_are_so():
    from chacra.fabrication.collisions import outline_supports, surely_farther

    rng = np.random.default_rng(11)
    outlines = [shapely.get_coordinates(shapely.Point(rng.uniform(0, 1, 2)).buffer(rng.uniform(1, 15), 4)
                                        .union(shapely.box(0, 0, rng.uniform(1, 40), rng.uniform(1, 5))).exterior)[:-1]
                for _ in range(30)]
    supports = outline_supports(outlines)
    assert supports.shape == (30, 8, 2)
    polygons = [Polygon(outline) for outline in outlines]
    owner = rng.integers(0, 30, 4000)
    x, y = rng.uniform(-60, 80, 4000), rng.uniform(-60, 60, 4000)
    distance = rng.uniform(0.0, 10.0, 4000)
    beyond = surely_farther(x, y, supports[owner], distance)
    exact = np.array([polygons[k].distance(shapely.Point(px, py)) for k, px, py in zip(owner, x, y)])
    assert np.all(exact[beyond] > distance[beyond])  # never says so of a point within the distance
    assert beyond.sum() > 1000 and (~beyond & (exact > distance + 5)).sum() < beyond.sum()  # and says it often
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])  # known answers
    found = surely_farther(np.array([5.0, 3.0, 1.0]), np.array([1.0, 1.0, 1.0]), outline_supports([square])[[0, 0, 0]],
                           1.5)
    assert found.tolist() == [True, False, False]


def test_rings_that_meet_are_those_every_pair_of_a_layer_shows(designed):
    """The check finds meeting rings among the pairs whose boxes come near: the pairs that comparing every pair finds."""
    import dataclasses

    from chacra.fabrication import FabricationSettings
    from chacra.fabrication.check import check_plan

    settings = dataclasses.replace(FabricationSettings(), motion_clearance=6.0)  # wide rings' reach: some meet
    plan = plan_fabrication(designed["dragon-neck"], settings)
    rows = pose_rows(plan.mechanism, plan.motion)
    degrees = np.asarray(plan.motion.motor_deg, dtype=float)
    expected = []
    for layer, items in sorted(_occupants(plan, _pin_paths(plan, rows)).items()):
        for i in range(len(items)):
            for j in range(i + 1, len(items)):
                first, second = items[i], items[j]
                if not (first.spacer or second.spacer):
                    continue
                need = first.radius + second.radius + settings.motion_clearance
                apart = np.hypot(*(second.path - first.path).T)
                close = np.flatnonzero(apart < need - 1e-6)
                if len(close):
                    expected.append((layer, first.pin.id, second.pin.id, float(degrees[close[0]])))
    found = [(int(problem.subject.split()[-1]), problem.parts, problem.motor_deg) for problem in check_plan(plan).problems
             if problem.kind == "spacer" and " meet at " in problem.reason]
    assert expected  # the case holds some
    assert [(layer, degree) for layer, _, _, degree in expected] == [(layer, degree) for layer, _, degree in found]



def test_first_close_pair_is_the_first_that_every_pair_one_by_one_finds():
    from chacra.fabrication.pins import _BEYOND, _closest_approaches, _first_close_pair, _Tracks

    rng = np.random.default_rng(7)
    phase = np.linspace(0.0, 2 * np.pi, 90, endpoint=False)
    need = 9.0
    met = 0
    for trial in range(40):
        count = int(rng.integers(2, 25))
        spread = rng.uniform(20, 300)
        paths = {f"p{k}": np.column_stack([rng.uniform(-spread, spread) + rng.uniform(0, 15) * np.cos(phase + k),
                                           rng.uniform(-spread, spread) + rng.uniform(0, 15) * np.sin(phase)])
                 for k in range(count)}
        pins = list(paths)
        apart: dict = {}
        pairs = [(pins[i], pins[j]) for i in range(count) for j in range(i + 1, count)]
        _closest_approaches(pairs, paths, apart)  # the plain figures, every pair
        expected = next((j for i in range(count) for j in range(i + 1, count) if apart[(pins[i], pins[j])] < need),
                        None)
        found = _first_close_pair(pins, _Tracks.of(paths, need + _BEYOND), need)
        assert found == expected, trial
        met += expected is not None
    assert 5 < met < 40  # both kinds of case were met


def test_places_among_many_layers_are_those_scored_in_turn(plans, monkeypatch):
    """_place_quick's way for many layers (taken here for any count) places every part as scoring every place does."""
    from chacra.fabrication import layers as layer_module

    for name in ("dragon-neck", "ballerina", "nodding-bird"):
        search = _Search(plans[name].constraints)
        orders = [order for order, _ in zip(search.orders(np.random.default_rng(2)), range(8))]
        for compact in (False, True):
            plain = [search.run(order, compact=compact) for order in orders]
            with monkeypatch.context() as patched:
                patched.setattr(layer_module, "_MANY_LAYERS", 0)
                assert [search.run(order, compact=compact) for order in orders] == plain, (name, compact)


def _plain_step_motion(points, rows):
    """step_motion's largest move over every point and every step (no step left out), the same sums."""
    points, rows = np.asarray(points, dtype=float).reshape(-1, 2), np.asarray(rows, dtype=float)
    if len(rows) < 2 or not len(points):
        return 0.0
    angle = np.radians(rows[:, 0])
    cos, sin = np.cos(angle), np.sin(angle)
    following = np.r_[np.arange(1, len(rows)), 0]
    d_cos, d_sin = (cos[following] - cos)[:, None], (sin[following] - sin)[:, None]
    d_x, d_y = (rows[following, 1] - rows[:, 1])[:, None], (rows[following, 2] - rows[:, 2])[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    move_x = d_cos * x - d_sin * y + d_x
    move_y = d_sin * x + d_cos * y + d_y
    return float(np.sqrt(np.max(move_x * move_x + move_y * move_y)))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), count=st.integers(1, 120), steps=st.integers(2, 200),
       turn=st.floats(0.0, 30.0), shift=st.floats(0.0, 20.0), far=st.floats(0.0, 500.0),
       uniform=st.booleans())
def test_step_motion_over_the_steps_that_may_lead_is_over_all(seed, count, steps, turn, shift, far, uniform):
    # smooth and jerky motions, a crank turning evenly (every step alike: all kept), outlines near and far
    # from their frame's origin: the largest move is the very float of every point at every step
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(count, 2)) * rng.uniform(0.1, 60.0) + rng.normal(size=2) * far
    if uniform:
        angles = np.linspace(0.0, 360.0, steps, endpoint=False)
        rows = np.column_stack([angles, 30 * np.cos(np.radians(angles)), 30 * np.sin(np.radians(angles))])
    else:
        rows = np.column_stack([np.sin(np.linspace(0, 2 * np.pi, steps)) * turn + rng.normal(size=steps) * turn / 10,
                                rng.normal(size=steps).cumsum() * shift, rng.normal(size=steps).cumsum() * shift])
    expected = _plain_step_motion(points, rows)
    assert step_motion(points, rows) == expected
    many = [points + rng.normal(size=2) * k for k in range(70)]  # above step_motions' few bodies: batched
    found = step_motions(many, [rows] * len(many))
    assert found.tolist() == [_plain_step_motion(p, rows) for p in many]


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), spread=st.floats(5.0, 200.0))
def test_surely_apart_never_says_apart_of_outlines_that_meet(seed, spread):
    from chacra.fabrication.collisions import _surely_apart, outline_supports

    # star-shaped outlines of many sizes and turns, some touching, some far: where the half-planes call a
    # pair apart, the exact predicate finds them apart; and pairs far apart are mostly found so
    rng = np.random.default_rng(seed)
    first = [_star(rng, rng.uniform(2, 40)) for _ in range(20)]
    second = [_star(rng, rng.uniform(2, 40)) + rng.normal(size=2) * spread for _ in range(20)]
    x, y = np.concatenate(second)[:, 0], np.concatenate(second)[:, 1]
    sizes = np.array([len(outline) for outline in second])
    apart = _surely_apart(x, y, np.cumsum(sizes) - sizes, outline_supports(first))
    meet = shapely.intersects(np.array([Polygon(o) for o in first]), np.array([Polygon(o) for o in second]))
    assert not np.any(apart & meet)
    touching = second[0] - second[0][np.argmin(second[0][:, 0])] + first[0][np.argmax(first[0][:, 0])]
    single = _surely_apart(touching[:, 0], touching[:, 1], np.array([0]), outline_supports(first[:1]))
    assert not single[0]  # sharing a vertex: they meet


def _star(rng, radius):
    count = int(rng.integers(3, 40))
    angles = np.sort(rng.uniform(0, 2 * np.pi, count))
    lengths = radius * rng.uniform(0.3, 1.0, count)
    return np.column_stack([lengths * np.cos(angles), lengths * np.sin(angles)])


def test_close_pairs_test_only_what_the_half_planes_leave_open_the_same_pairs(monkeypatch):
    # the close pairs (and their steps) of mechanisms are those found when every entry goes to shapely
    from chacra.examples import chain_character, example
    from chacra.fabrication import collisions
    from chacra.fabrication.collisions import MotionShapes, collision_outline
    from chacra.kinematics.solve import simulate

    for mechanism in (chacra_design(example("dragon-neck")), chacra_design(example("ballerina")),
                      chacra_design(chain_character(6, link_length=80.0, link_width=30.0, turn_deg=20.0))):
        plan = plan_fabrication(mechanism)
        rows = pose_rows(plan.mechanism, simulate(plan.mechanism, steps=plan.settings.check_steps))
        outlines = {part.body: collision_outline(part.outline, part.role) for part in plan.parts}
        found = MotionShapes.build(outlines, rows, clearance=plan.settings.motion_clearance).close_pairs()
        with monkeypatch.context() as patch:
            patch.setattr(collisions, "_surely_apart", lambda x, y, starts, supports: np.zeros(len(starts), bool))
            expected = MotionShapes.build(outlines, rows, clearance=plan.settings.motion_clearance).close_pairs()
        assert found == expected and found


def chacra_design(character):
    from chacra.app.design import design_checked

    mechanism, _, _ = design_checked(character, fabricate=False, allow_unbuildable=True)
    return mechanism


def test_the_checks_material_and_reaches_made_at_once_are_those_made_one_by_one():
    from chacra.examples import chain_character
    from chacra.fabrication.check import _material, _reaches

    # a chain of 6 whose layers leave two parts with clearance slots (made one by one) among plain ones
    plan = plan_fabrication(chacra_design(chain_character(6, link_length=80.0, link_width=30.0, turn_deg=20.0)))
    assert 0 < sum(bool(part.slots) for part in plan.parts) < len(plan.parts)
    material, reaches = _material(plan.parts), _reaches(plan.parts)
    assert list(material) == [part.body for part in plan.parts] == list(reaches)
    for part in plan.parts:
        expected = Polygon(np.asarray(part.outline, dtype=float),
                           holes=[np.asarray(slot.outline, dtype=float) for slot in part.slots])
        assert np.array_equal(shapely.get_coordinates(material[part.body]), shapely.get_coordinates(expected))
        assert shapely.equals_exact(material[part.body], expected, tolerance=0.0)
        assert reaches[part.body] == float(np.max(np.hypot(part.outline[:, 0], part.outline[:, 1])))
    assert _material(()) == {} and _reaches(()) == {}

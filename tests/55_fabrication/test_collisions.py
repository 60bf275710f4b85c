"""The collision search in the bodies' own frames against a brute force over every step in the world frame."""

import numpy as np
import shapely

from chacra.fabrication.collisions import MotionShapes, step_motion, sweep

_STEPS = 48


def _motion(seed: int, bodies: int) -> tuple[dict, dict]:
    """Rectangles and slender bars turning and sliding past each other, some close, some touching, some apart."""
    rng = np.random.default_rng(seed)
    outlines, rows = {}, {}
    phase = np.linspace(0.0, 2 * np.pi, _STEPS, endpoint=False)
    for b in range(bodies):
        width, height = rng.uniform(4.0, 40.0), rng.uniform(2.0, 12.0)
        outlines[f"b{b}"] = np.array([[0, 0], [width, 0], [width, height], [0, height]], dtype=float) - [2.0, 1.0]
        centre = rng.uniform(-40.0, 40.0, size=2)
        swing = rng.uniform(0.0, 25.0)
        rows[f"b{b}"] = np.column_stack([rng.uniform(-60, 60) * np.sin(phase + rng.uniform(0, 6)),
                                         centre[0] + swing * np.cos(phase), centre[1] + swing * np.sin(phase)])
    return outlines, rows


def _world(shapes: MotionShapes, body: str) -> np.ndarray:
    index = shapes.bodies.index(body)
    return shapely.polygons(sweep(shapes.outlines[index], shapes.rows[body]))


def test_close_pairs_are_those_a_brute_force_finds():
    for seed in range(4):
        outlines, rows = _motion(seed, 9)
        shapes = MotionShapes.build(outlines, rows, clearance=1.0, reach=5.0)
        found = shapes.close_pairs()
        placed = {body: _world(shapes, body) for body in shapes.bodies}
        expected = set()
        for i, first in enumerate(shapes.bodies):
            for second in shapes.bodies[i + 1:]:
                if shapely.intersects(placed[first], placed[second]).any():
                    expected.add((first, second))
        assert set(found) == expected, seed
        assert expected and len(expected) < 36  # some pairs meet, some never do
        for (first, second), step in found.items():  # the step given is one where they meet
            assert shapely.intersects(placed[first][step], placed[second][step])


def test_near_paths_are_those_a_brute_force_finds():
    for seed in range(4):
        outlines, rows = _motion(seed, 7)
        shapes = MotionShapes.build(outlines, rows, clearance=1.0, reach=5.0)
        rng = np.random.default_rng(100 + seed)
        phase = np.linspace(0.0, 2 * np.pi, _STEPS, endpoint=False)
        paths = {f"p{k}": np.column_stack([rng.uniform(-40, 40) + 20 * np.cos(phase + k),
                                           rng.uniform(-40, 40) + 20 * np.sin(2 * phase)]) for k in range(6)}
        near = shapes.near_paths(paths, 2.0)
        for name, path in paths.items():
            reach = 2.0 + step_motion(path[:, None, :]) / 2
            points = shapely.points(path)
            expected = {body for body in shapes.bodies if shapely.dwithin(_world(shapes, body), points, reach).any()}
            assert near[name] == expected, (seed, name)


def test_nothing_meets_where_the_discs_meet_but_the_outlines_never_do():
    # two thin bars side by side that turn the same way: their discs always overlap, the bars never touch
    bar = np.array([[-20.0, -1.0], [20.0, -1.0], [20.0, 1.0], [-20.0, 1.0]])
    angle = 15.0 * np.sin(np.linspace(0.0, 2 * np.pi, _STEPS, endpoint=False))
    turn = np.column_stack([angle, np.zeros(_STEPS), np.zeros(_STEPS)])
    shifted = turn.copy()
    shifted[:, 1:] = np.column_stack([-np.sin(np.radians(angle)), np.cos(np.radians(angle))]) * 6.0
    shapes = MotionShapes.build({"a": bar, "b": bar}, {"a": turn, "b": shifted}, clearance=1.0)
    assert shapes.close_pairs() == {}
    assert shapes.near_paths({"pin": np.tile([[0.0, 3.0]], (_STEPS, 1))}, 0.1) == {"pin": set()}


def test_box_pairs_compared_directly_are_those_a_tree_finds(monkeypatch):
    """Boxes that touch meet; the pairs (in the order of the first then the second box) are the same either way."""
    from chacra.fabrication import collisions

    rng = np.random.default_rng(3)
    for _ in range(50):
        low = rng.integers(0, 12, (int(rng.integers(1, 30)), 2)).astype(float)
        first = np.column_stack([low, low + rng.integers(0, 4, low.shape)])
        low = rng.integers(0, 12, (int(rng.integers(1, 30)), 2)).astype(float)
        second = np.column_stack([low, low + rng.integers(0, 4, low.shape)])
        direct = collisions._box_pairs(first, second)
        monkeypatch.setattr(collisions, "_BOX_PAIRS_AT_ONCE", 0)  # through the tree
        tree = collisions._box_pairs(first, second)
        monkeypatch.undo()
        expected = [(i, j) for i in range(len(first)) for j in range(len(second))
                    if first[i, 0] <= second[j, 2] and second[j, 0] <= first[i, 2]
                    and first[i, 1] <= second[j, 3] and second[j, 1] <= first[i, 3]]
        assert list(zip(*map(np.ndarray.tolist, direct))) == expected
        assert all(np.array_equal(a, b) and a.dtype == b.dtype for a, b in zip(direct, tree))


def test_flat_poses_hold_every_body_at_every_step():
    rows = {"a": np.array([[0.0, 1.0, 2.0], [90.0, 3.0, 4.0]]), "b": np.array([[30.0, -1.0, 0.5], [45.0, 0.0, 0.0]])}
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    shapes = MotionShapes.build({"a": square, "b": square}, rows)
    degrees, shift_x, shift_y, cos, sin = shapes.flat_poses
    assert degrees.tolist() == [0.0, 90.0, 30.0, 45.0]
    assert shift_x.tolist() == [1.0, 3.0, -1.0, 0.0] and shift_y.tolist() == [2.0, 4.0, 0.5, 0.0]
    assert np.allclose(cos, np.cos(np.radians(degrees))) and np.allclose(sin, np.sin(np.radians(degrees)))


def test_near_paths_twice_are_two_calls_the_second_among_the_first():
    # one pass for both distances: the answers of near_paths at the far one, then at the close one among those
    for seed in range(6):
        outlines, rows = _motion(seed, 9)
        shapes = MotionShapes.build(outlines, rows, clearance=1.0, reach=5.0)
        rng = np.random.default_rng(300 + seed)
        phase = np.linspace(0.0, 2 * np.pi, _STEPS, endpoint=False)
        paths = {f"p{k}": np.column_stack([rng.uniform(-40, 40) + 20 * np.cos(phase + k),
                                           rng.uniform(-40, 40) + 20 * np.sin(2 * phase)]) for k in range(10)}
        for far, close in ((3.6, 2.0), (8.0, 0.5), (2.0, 2.0)):
            expected_far = shapes.near_paths(paths, far)
            expected_close = shapes.near_paths(paths, close, among=expected_far)
            assert shapes.near_paths_twice(paths, far, close) == (expected_far, expected_close), (seed, far, close)
        assert any(expected_far.values())
    assert MotionShapes.build(outlines, rows).near_paths_twice({}, 3.0, 1.0) == ({}, {})

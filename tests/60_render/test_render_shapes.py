"""What is drawn for each body, and where."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point, Polygon

from chacra.geometry import Transform
from chacra.model import Body, Joint
from chacra.render.shapes import (
    BAR_HALF_WIDTH_MM,
    body_shape,
    frame_bounds,
    pin_trails,
    pose_rows,
    world_shapes,
)


def bar_joints(*points) -> tuple[Joint, ...]:
    return tuple(Joint(f"j{index}", "bar", np.asarray(point, float), "other", np.zeros(2))
                 for index, point in enumerate(points))


def test_outline_is_used_when_present(four_bar):
    mechanism, _ = four_bar
    base = mechanism.body("base")
    assert np.array_equal(body_shape(base, mechanism.joints), base.outline)


def test_two_pins_give_a_rounded_bar():
    bar = Body("bar", "connector", Transform())
    shape = body_shape(bar, bar_joints((0, 0), (40, 0)))
    assert shape.ndim == 2 and shape.shape[1] == 2 and len(shape) >= 8
    distances = [LineString([(0, 0), (40, 0)]).distance(Point(point)) for point in shape]
    assert np.allclose(distances, BAR_HALF_WIDTH_MM, atol=0.05)
    assert np.isclose(shape[:, 0].max(), 40 + BAR_HALF_WIDTH_MM, atol=0.05)


def test_three_pins_give_a_grown_hull():
    plate = Body("bar", "rocker", Transform())
    corners = [(0, 0), (30, 0), (0, 20)]
    polygon = Polygon(body_shape(plate, bar_joints(*corners)))
    assert polygon.is_valid
    assert all(polygon.contains(Point(corner).buffer(BAR_HALF_WIDTH_MM - 0.1)) for corner in corners)


def test_a_lone_body_is_a_small_disc():
    lone = Body("bar", "gear", Transform())
    shape = body_shape(lone, bar_joints((5, 5)))
    assert np.allclose(np.hypot(*(shape - [5, 5]).T), 4.0, atol=1e-6)
    assert np.allclose(body_shape(lone, ()).mean(axis=0), 0.0, atol=1e-6)


def test_world_shapes_follow_the_pose_row(four_bar):
    mechanism, motion = four_bar
    shapes = world_shapes(mechanism, motion, 7)
    assert set(shapes) == {body.id for body in mechanism.bodies}
    flag = mechanism.body("flag")
    expected = Transform.from_row(motion.poses["flag"][7]).apply(flag.outline)
    assert np.allclose(shapes["flag"], expected)


def test_joints_meet_in_the_world(four_bar):
    mechanism, motion = four_bar
    for step in (0, 11, 29):
        rows = {body_id: Transform.from_row(rows[step]) for body_id, rows in motion.poses.items()}
        for joint in mechanism.joints:
            assert np.allclose(rows[joint.body_a].apply(joint.point_a), rows[joint.body_b].apply(joint.point_b))


def test_unlisted_bodies_stay_in_pose_a(four_bar):
    mechanism, motion = four_bar
    poses = {body_id: rows for body_id, rows in motion.poses.items() if body_id != "base"}
    rows = pose_rows(mechanism, type(motion)(motion.mechanism, motion.motor_deg, poses))
    assert rows["base"].shape == (motion.steps, 3)
    assert np.allclose(rows["base"], 0.0)


def test_frame_bounds_hold_every_step_with_a_margin(four_bar):
    mechanism, motion = four_bar
    xmin, ymin, xmax, ymax = frame_bounds(mechanism, motion)
    for step in range(motion.steps):
        for shape in world_shapes(mechanism, motion, step).values():
            assert shape[:, 0].min() > xmin + 1 and shape[:, 0].max() < xmax - 1
            assert shape[:, 1].min() > ymin + 1 and shape[:, 1].max() < ymax - 1


def test_pin_trails_skip_still_and_repeated_pins(ten_bodies):
    mechanism, motion = ten_bodies
    trails = pin_trails(mechanism, motion)
    assert "motor" not in trails and "j4" not in trails
    assert set(trails) == {"j2", "j3"}
    assert trails["j2"].shape == (motion.steps, 2)

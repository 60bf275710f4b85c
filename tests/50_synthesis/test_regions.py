"""chacra.synthesis.regions: the connection regions, given or by the documented default."""

import numpy as np
import pytest
from shapely.affinity import affine_transform
from shapely.geometry import Point, Polygon

from chacra.geometry import Transform
from chacra.model import Character, Component, Connection
from chacra.synthesis.regions import DEFAULT_REACH, ConnectionRegions, connection_regions


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def character(arm_outline, parent_region=None, child_region=None, arm_pose_a=None, arm_pose_b=None):
    base = Component("base", rect(0, -30, 100, 30))
    arm = Component("arm", np.asarray(arm_outline, dtype=float))
    pose_a = {"arm": arm_pose_a} if arm_pose_a is not None else {}
    pose_b = {"arm": arm_pose_b or Transform(10.0, (0.0, 0.0))}
    return Character("regions", "base", (base, arm), (Connection("base", "arm", parent_region, child_region),),
                     pose_a, pose_b)


def to_world(transform: Transform, geometry):
    c, s = np.cos(np.radians(transform.rotation_deg)), np.sin(np.radians(transform.rotation_deg))
    return affine_transform(geometry, [c, -s, s, c, transform.translation[0], transform.translation[1]])


def test_explicit_regions_are_kept():
    parent_region, child_region = rect(80, -10, 100, 10), rect(90, -5, 110, 5)
    c = character(rect(90, -10, 180, 10), parent_region, child_region)
    regions = connection_regions(c, c.connections[0])
    assert isinstance(regions, ConnectionRegions)
    assert regions.default is False
    assert regions.parent.equals(Polygon(parent_region))
    assert regions.child.equals(Polygon(child_region))


def test_default_is_the_overlap_in_pose_a():
    c = character(rect(90, -10, 180, 10))
    regions = connection_regions(c, c.connections[0])
    assert regions.default is True
    overlap = Polygon(rect(90, -10, 100, 10))
    assert regions.parent.symmetric_difference(overlap).area == pytest.approx(0.0, abs=1e-9)
    assert regions.child.symmetric_difference(overlap).area == pytest.approx(0.0, abs=1e-9)


def test_default_region_is_in_the_childs_sketch_frame():
    pose_a = Transform(40.0, (12.0, -7.0))
    world = rect(90, -10, 180, 10)
    c = character(pose_a.inverse().apply(world), arm_pose_a=pose_a, arm_pose_b=Transform(50.0, (12.0, -7.0)))
    regions = connection_regions(c, c.connections[0])
    overlap = Polygon(rect(90, -10, 100, 10))
    assert regions.parent.symmetric_difference(overlap).area == pytest.approx(0.0, abs=1e-6)
    assert to_world(pose_a, regions.child).symmetric_difference(overlap).area == pytest.approx(0.0, abs=1e-6)


def test_default_when_the_outlines_do_not_overlap():
    gap = 10.0
    arm = rect(100 + gap, -10, 200, 10)
    c = character(arm)
    regions = connection_regions(c, c.connections[0])
    assert regions.default is True
    reach = gap + DEFAULT_REACH
    base, child = Polygon(rect(0, -30, 100, 30)), Polygon(arm)
    for region, own, other in ((regions.parent, base, child), (regions.child, child, base)):
        assert region.area > 0
        assert own.buffer(1e-6).contains(region)
        # every point of the region lies within the reach of the other outline
        assert other.buffer(reach + 1e-6).contains(region)
    assert regions.parent.contains(Point(100 - DEFAULT_REACH / 2, 0))
    assert not regions.parent.contains(Point(100 - DEFAULT_REACH - 1, 0))
    assert regions.child.contains(Point(100 + gap + DEFAULT_REACH / 2, 0))
    assert not regions.child.contains(Point(100 + gap + DEFAULT_REACH + 1, 0))


def test_one_region_given_one_default():
    child_region = rect(92, -4, 98, 4)
    c = character(rect(90, -10, 180, 10), child_region=child_region)
    regions = connection_regions(c, c.connections[0])
    assert regions.default is True
    assert regions.child.equals(Polygon(child_region))
    assert regions.parent.symmetric_difference(Polygon(rect(90, -10, 100, 10))).area == pytest.approx(0, abs=1e-9)


def test_regions_do_not_depend_on_pose_b_and_follow_the_outline():
    first = character(rect(90, -10, 180, 10), arm_pose_b=Transform(5.0, (0, 0)))
    second = character(rect(90, -10, 180, 10), arm_pose_b=Transform(-20.0, (3, 4)))
    a = connection_regions(first, first.connections[0])
    b = connection_regions(second, second.connections[0])
    assert a.parent.equals(b.parent) and a.child.equals(b.child)
    # a changed outline (same ids) must not be answered from a stale cache
    third = character(rect(95, -10, 180, 10))
    c = connection_regions(third, third.connections[0])
    assert c.parent.area == pytest.approx(5 * 20, abs=1e-9)
    assert a.parent.area == pytest.approx(10 * 20, abs=1e-9)

"""Pictures draw the parts as they are cut: a lever's pin sits on its tab, not beside its part."""

from __future__ import annotations

import dataclasses
import re

import numpy as np

import pytest
import shapely

import chacra
from chacra.app.jobs import write_motion_outputs
from chacra.app.pictures import drawn_as_cut
from chacra.examples import example
from chacra.kinematics import simulate


@pytest.fixture(scope="module")
def fish():
    """The Fish tail: its tail1 carries a lever (a pin beyond its sketch)."""
    return chacra.design(example("fish-tail"))


def _outside_pins(mechanism, body_id: str) -> list:
    """The joint points of ``body_id`` lying more than 0.5 mm outside its outline."""
    outline = shapely.Polygon(mechanism.body(body_id).outline)
    points = [joint.point_a for joint in mechanism.joints if joint.body_a == body_id]
    points += [joint.point_b for joint in mechanism.joints if joint.body_b == body_id]
    return [p for p in points if outline.distance(shapely.Point(p)) > 0.5]


def test_a_lever_pin_lies_beside_its_sketch_but_on_its_drawn_part(fish):
    drawn = drawn_as_cut(fish)
    sketched = [body.id for body in fish.components if _outside_pins(fish, body.id)]
    assert sketched, "the Fish tail's lever puts a pin beyond its part's sketch"
    for body_id in sketched:
        assert _outside_pins(drawn, body_id) == []
        # the drawn part holds its sketch: only tabs and bosses are added
        grown = shapely.Polygon(drawn.body(body_id).outline).buffer(1e-6)
        assert grown.covers(shapely.Polygon(fish.body(body_id).outline))


def test_only_outlines_change(fish):
    drawn = drawn_as_cut(fish)
    assert [b.id for b in drawn.bodies] == [b.id for b in fish.bodies]
    assert drawn.joints is fish.joints and drawn.motor == fish.motor
    for before, after in zip(fish.bodies, drawn.bodies):
        assert after.pose_a == before.pose_a and after.role == before.role
        if before.role != "component":
            assert after is before


def test_a_mechanism_with_nothing_widened_is_returned_as_it_is(fish):
    # every part drawn as a roomy box around its holes: the fabrication widens nothing, the drawing is the file's
    def roomy(body):
        points = [joint.point_a for joint in fish.joints if joint.body_a == body.id]
        points += [joint.point_b for joint in fish.joints if joint.body_b == body.id]
        (x0, y0), (x1, y1) = np.min(points, axis=0) - 20.0, np.max(points, axis=0) + 20.0
        return dataclasses.replace(body, outline=np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]))

    boxed = dataclasses.replace(fish, bodies=tuple(roomy(b) if b.role == "component" else b for b in fish.bodies))
    assert drawn_as_cut(boxed) is boxed


def test_the_simulation_pictures_show_the_tab(fish, tmp_path):
    motion = simulate(fish, steps=24)
    outputs = write_motion_outputs(fish, motion, tmp_path / "fish")
    text = outputs.svg.read_text()
    lever_body = next(body.id for body in fish.components if _outside_pins(fish, body.id))
    group = re.search(r'data-body="%s".*?<path d="([^"]+)"' % re.escape(lever_body), text, re.S)
    assert group is not None, "the animation draws every body with its id"
    vertices = group.group(1).count(" L") + 1
    assert vertices == len(drawn_as_cut(fish).body(lever_body).outline) > len(fish.body(lever_body).outline)

"""Animated and still SVG."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

from chacra.geometry import Transform
from chacra.model import Body, Joint, Mechanism
from chacra.render import animated_svg, still_svg
from chacra.render.svg import loop_rows

SVG = "{http://www.w3.org/2000/svg}"


def parse(document: bytes) -> ElementTree.Element:
    assert document.startswith(b"<?xml")
    return ElementTree.fromstring(document)


def body_groups(root: ElementTree.Element) -> list[ElementTree.Element]:
    return [group for group in root.iter(f"{SVG}g") if group.get("class") == "body"]


def animations(group: ElementTree.Element) -> list[ElementTree.Element]:
    return list(group.iter(f"{SVG}animateTransform"))


def test_svg_has_size_and_view_box(four_bar):
    root = parse(animated_svg(*four_bar, width_px=640))
    assert root.tag == f"{SVG}svg"
    assert root.get("width") == "640"
    assert float(root.get("height")) > 100
    assert root.get("viewBox") == f"0 0 640 {root.get('height')}"


def test_one_group_per_body_drawn_components_first(four_bar):
    mechanism, _ = four_bar
    groups = body_groups(parse(animated_svg(*four_bar)))
    assert sorted(group.get("data-body") for group in groups) == sorted(body.id for body in mechanism.bodies)
    roles = [group.get("data-role") for group in groups]
    assert roles[:2] == ["component", "component"]
    assert all(len(list(group.iter(f"{SVG}path"))) == 1 for group in groups)


def test_moving_bodies_are_animated_with_one_value_per_step_and_a_closing_one(four_bar):
    mechanism, motion = four_bar
    groups = {group.get("data-body"): group for group in body_groups(parse(animated_svg(*four_bar, duration_s=4)))}
    assert animations(groups["base"]) == []
    assert [element.get("type") for element in animations(groups["coupler"])] == ["translate", "rotate"]
    assert [element.get("type") for element in animations(groups["flag"])] == ["rotate"]
    for body_id in ("crank", "coupler", "flag"):
        for element in animations(groups[body_id]):
            values = element.get("values").split(";")
            assert len(values) == motion.steps + 1
            assert len(element.get("keyTimes").split(";")) == motion.steps + 1
            assert element.get("dur") == "4s"
            assert element.get("repeatCount") == "indefinite"
            assert element.get("calcMode") == "linear"
            assert values[0] == values[-1] or element.get("type") == "rotate"


def test_the_crank_keeps_turning_one_way(four_bar):
    groups = {group.get("data-body"): group for group in body_groups(parse(animated_svg(*four_bar)))}
    (rotate,) = animations(groups["crank"])
    angles = np.array([float(value) for value in rotate.get("values").split(";")])
    assert np.all(np.diff(angles) > 0)
    assert np.isclose(angles[-1] - angles[0], 360.0)


def test_loop_rows_unwraps_and_closes():
    rows = np.array([[350.0, 0, 0], [5.0, 1, 0], [20.0, 2, 0]])
    looped = loop_rows(rows)
    assert looped.shape == (4, 3)
    assert np.allclose(looped[:, 0], [350, 365, 380, 350])
    assert np.allclose(looped[-1, 1:], rows[0, 1:])


def test_pins_legend_and_title(four_bar):
    mechanism, _ = four_bar
    root = parse(animated_svg(*four_bar))
    pins = [circle for circle in root.iter(f"{SVG}circle") if (circle.get("class") or "").startswith("pin")]
    legend = next(group for group in root.iter(f"{SVG}g") if group.get("class") == "legend")
    labels = [text.text for text in legend.iter(f"{SVG}text")]
    assert len(pins) == len(mechanism.joints) + 1  # one motor swatch in the legend
    assert labels == ["character part", "crank", "connector", "motor"]
    assert root.find(f"{SVG}title").text == "Waving flag"
    assert any(text.text == "Waving flag" for text in root.iter(f"{SVG}text"))


def test_the_drawing_flips_the_y_axis(four_bar):
    root = parse(animated_svg(*four_bar))
    flipped = [group for group in root.iter(f"{SVG}g") if "scale(" in (group.get("transform") or "")]
    assert flipped and all(",-" in group.get("transform") for group in flipped)


def test_still_svg_places_bodies_at_the_step(four_bar):
    mechanism, motion = four_bar
    root = parse(still_svg(mechanism, motion, 9))
    assert not list(root.iter(f"{SVG}animateTransform"))
    groups = {group.get("data-body"): group for group in body_groups(root)}
    row = motion.poses["coupler"][9]
    shift = [float(value) for value in groups["coupler"].get("transform")[10:-1].split(",")]
    assert np.allclose(shift, row[1:], atol=1e-3)
    inner = groups["coupler"].find(f"{SVG}g")
    assert np.isclose(float(inner.get("transform")[7:-1]), row[0], atol=1e-3)
    with pytest.raises(IndexError):
        still_svg(mechanism, motion, motion.steps)


def test_odd_names_are_escaped(four_bar):
    _, motion = four_bar
    body = Body('a<&>"b', "component", Transform(), outline=np.array([[0, 0], [10, 0], [0, 10]], float))
    bar = Body("x/y:bar", "mystery", Transform())
    joint = Joint("j", body.id, np.zeros(2), bar.id, np.array([5.0, 0]))
    mechanism = Mechanism("Fish & <chips>", body.id, (body, bar), (joint,), (), "")
    root = parse(animated_svg(mechanism, motion))
    assert root.find(f"{SVG}title").text == "Fish & <chips>"
    assert {group.get("data-body") for group in body_groups(root)} == {body.id, bar.id}


def test_svg_artifact(four_bar, artifacts):
    """The files kept for a person to look at: the animation and a still of step 12."""
    mechanism, motion = four_bar
    animated = animated_svg(mechanism, motion)
    root = parse(animated)
    groups = {group.get("data-body"): group for group in body_groups(root)}
    assert set(groups) == {body.id for body in mechanism.bodies}
    assert all(len(list(group.iter(f"{SVG}path"))) == 1 for group in groups.values())
    moving = [body for body, group in groups.items() if animations(group)]
    assert sorted(moving) == ["coupler", "crank", "flag"]
    assert root.find(f"{SVG}title").text == "Waving flag"
    (artifacts / "render_animation.svg").write_bytes(animated)
    still = still_svg(mechanism, motion, 12)
    root = parse(still)
    assert not list(root.iter(f"{SVG}animateTransform"))
    assert {group.get("data-body") for group in body_groups(root)} == set(groups)
    assert len([c for c in root.iter(f"{SVG}circle") if (c.get("class") or "").startswith("pin")]) >= len(
        mechanism.joints)
    (artifacts / "render_still.svg").write_bytes(still)

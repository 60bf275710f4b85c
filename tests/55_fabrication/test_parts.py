import math

import numpy as np

from chacra.fabrication.check import part_problems
import pytest
from shapely.geometry import Point, Polygon

from chacra.examples import four_bar
from chacra.fabrication import FabricationSettings
from chacra.fabrication.parts import generated_outline, physical_parts
from chacra.fabrication.pins import pin_groups
from chacra.geometry import Transform, spur_gear_outline
from chacra.model import MechanismBuilder


def _parts(mechanism, settings=FabricationSettings()):
    parts, problems = physical_parts(mechanism, pin_groups(mechanism), settings)
    return {part.body: part for part in parts}, problems


def test_a_bar_is_a_rounded_slot_through_its_two_pins():
    settings = FabricationSettings()
    parts, problems = _parts(four_bar(20, 70, 50, 60), settings)
    coupler = parts["coupler"]
    width = settings.slot_width
    assert Polygon(coupler.outline).area == pytest.approx(70 * width + math.pi * (width / 2) ** 2, rel=2e-3)
    assert len(coupler.holes) == 2
    for hole in coupler.holes:
        assert Polygon(coupler.outline).contains(Point(hole.centre).buffer(hole.diameter / 2 + settings.min_wall))
    assert not [p for p in problems if p.severity == "error"]


def test_a_plate_joins_three_pins_in_one_piece():
    settings = FabricationSettings()
    points = np.array([[0.0, 0.0], [30.0, 0.0], [-5.0, 25.0]])
    plate = Polygon(generated_outline(points, settings))
    assert plate.is_valid and plate.geom_type == "Polygon"
    for point in points:
        assert plate.contains(Point(point).buffer(settings.slot_width / 2 - 2 * settings.arc_tolerance))
    # the arms meet in a rounded hub: more than the bare spokes, less than their hull
    assert plate.area < plate.convex_hull.area


def test_every_joint_makes_a_hole_in_both_of_its_parts(plans):
    for name, plan in plans.items():
        mechanism = plan.mechanism
        expected = set()
        for joint in mechanism.joints:
            expected.add((joint.body_a, tuple(np.round(joint.point_a, 3))))
            expected.add((joint.body_b, tuple(np.round(joint.point_b, 3))))
        found = {(part.body, tuple(np.round(hole.centre, 3))) for part in plan.parts for hole in part.holes}
        assert found == expected, name
        motor = mechanism.joint(mechanism.motor)
        driven = motor.body_b if motor.body_a == mechanism.ground else motor.body_a
        kinds = [hole.kind for part in plan.parts for hole in part.holes if part.body == driven
                 and hole.pin == "motor shaft"]
        assert kinds == ["shaft"], name


def test_every_added_body_gets_its_physical_outline(designed):
    for name, mechanism in designed.items():
        for body in mechanism.bodies:
            assert body.outline is not None and len(body.outline) >= 3, (name, body.id)
            assert Polygon(body.outline).is_valid, (name, body.id)
            assert body.layer is not None and body.layer >= 0


def _arm_off_the_plate(point):
    builder = MechanismBuilder("test", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[0, 0], [100, 0], [100, 40], [0, 40]])
    builder.add_bar("crank", "crank", [20, 20], [20, 45])
    builder.motor(builder.pin("plate", "crank", [20, 20]))
    builder.add_body("arm", "component", Transform(), outline=[[60, 50], [120, 50], [120, 70], [60, 70]])
    builder.pin("crank", "arm", [20, 45])
    builder.pin("plate", "arm", point)
    return builder.build()


def test_a_component_too_thin_at_a_pin_is_widened_with_a_boss():
    settings = FabricationSettings()
    parts, problems = _parts(_arm_off_the_plate([80, 39]), settings)  # 1 mm from the plate's edge
    plate = Polygon(parts["plate"].outline)
    assert plate.contains(Point(80, 39).buffer(settings.hole / 2 + settings.min_wall - 1e-6))
    assert plate.area > 100 * 40
    notes = [p.describe() for p in problems if p.severity == "note"]
    assert any(n.startswith("part plate: widened around pin") for n in notes)
    # the arm's pin at (20, 45) lies outside its outline: bridged to it
    arm = Polygon(parts["arm"].outline)
    assert arm.geom_type == "Polygon" and arm.contains(Point(20, 45).buffer(settings.hole / 2 + 1.9))


def test_holes_too_close_are_reported_with_the_distances():
    builder = MechanismBuilder("test", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[0, 0], [100, 0], [100, 40], [0, 40]])
    builder.add_bar("crank", "crank", [20, 20], [22.5, 20])
    builder.motor(builder.pin("plate", "crank", [20, 20]))
    builder.add_bar("rod", "trimmer", [22.5, 20], [80, 30])
    builder.pin("crank", "rod", [22.5, 20])
    parts, problems = _parts(builder.build())
    assert not [p for p in problems if p.severity == "error"]  # the check reports them, not the parts
    errors = [p.describe() for p in part_problems(parts.values(), FabricationSettings()) if p.kind == "wall"]
    assert errors == ["part crank: the holes of motor shaft and pin 1 are 2.5 mm apart: they merge into one (3 and "
                      "3.2 mm holes with 2 mm of wall between them need 5.1 mm); the mechanism needs a longer arm "
                      "there, or thinner pins (--pin, --hole)"]


def test_a_gear_keeps_its_teeth_and_reports_a_pin_too_near_them():
    builder = MechanismBuilder("test", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[-40, -40], [40, -40], [40, 40], [-40, 40]])
    teeth = spur_gear_outline(20, 1.5)
    builder.add_body("gear", "gear", Transform(), outline=teeth)
    builder.motor(builder.pin("plate", "gear", [0, 0]))
    builder.add_bar("rod", "trimmer", [13.5, 0], [60, 10])
    builder.pin("gear", "rod", [13.5, 0])
    parts, problems = _parts(builder.build())
    assert np.array_equal(parts["gear"].outline.shape, teeth.shape)
    found = [p.describe() for p in part_problems(parts.values(), FabricationSettings()) if p.kind == "rim"]
    assert found == ["part gear: the hole of pin 1 cuts 2.0 mm into the teeth (its edge is 15.1 mm from the centre, "
                     "the tooth roots 13.1 mm); the crank pin must sit at most 10.0 mm from the gear's centre: use a "
                     "larger gear or a shorter crank"]


def test_bosses_are_the_discs_and_bosses_made_one_point_at_a_time():
    from shapely.geometry import Point

    from chacra.fabrication.parts import _bosses

    centres, radii, quarter = np.array([[0.0, 0.0], [12.5, -3.25]]), np.array([3.6, 5.0]), 4
    discs, bosses = _bosses(centres, radii, quarter)
    for centre, radius, disc, boss in zip(centres, radii, discs, bosses):
        assert disc.equals_exact(Point(centre).buffer(radius, quad_segs=quarter), 0.0)
        circumscribed = float(radius) / np.cos(np.pi / (4 * quarter))
        assert boss.equals_exact(Point(centre).buffer(circumscribed, quad_segs=quarter), 0.0)
        assert boss.contains(Point(centre).buffer(radius - 1e-6, quad_segs=64))  # never thinner than asked

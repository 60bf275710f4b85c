"""The fabrication check on hand-made mechanisms, one problem each, with its full message and the exit codes."""

from dataclasses import replace

import numpy as np
import pytest

from chacra.cli.main import main
from chacra.fabrication import FabricationSettings
from chacra.fabrication.check import check_fabrication
from chacra.geometry import Transform, spur_gear_outline
from chacra.model import MechanismBuilder

_PLATE = [[-30, -30], [90, -30], [90, 40], [-30, 40]]


def _still(mechanism, layers=None):
    """Pose B as pose A (the check needs only the motion), and the layers given by body."""
    bodies = []
    for body in mechanism.bodies:
        body = replace(body, pose_b=body.pose_a)
        if layers is not None:
            body = replace(body, layer=layers[body.id])
        bodies.append(body)
    return replace(mechanism, bodies=tuple(bodies))


def four_bar(crank=(6.0, 0.0), pivot=(53.0, 0.0), top=(59.43, 2.77), gear=None):
    """Plate, crank (or a gear turned by the motor), rod and lever: a crank-rocker."""
    builder = MechanismBuilder("hand-made", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=_PLATE)
    if gear is None:
        builder.add_bar("crank", "crank", [0, 0], list(crank))
    else:
        builder.add_body("crank", "gear", Transform(), outline=gear)
    builder.motor(builder.pin("plate", "crank", [0, 0]))
    builder.add_bar("rod", "trimmer", list(crank), list(top))
    builder.add_bar("lever", "rocker", list(pivot), list(top))
    builder.pin("crank", "rod", list(crank))
    builder.pin("rod", "lever", list(top))
    builder.pin("plate", "lever", list(pivot))
    return builder.build()


def messages(check):
    return [problem.describe() for problem in check.problems]


def test_a_sound_four_bar_passes():
    check = check_fabrication(_still(four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10))))
    assert check.ok and check.problems == ()
    assert check.figures()["layers"] == check.plan.layering.count >= 2


def test_two_merged_holes():
    check = check_fabrication(_still(four_bar(crank=(2.5, 0.0), pivot=(60, -20), top=(60, 10))))
    assert messages(check) == [
        "part crank: the holes of motor shaft and pin 1 are 2.5 mm apart: they merge into one (3 and 3.2 mm holes "
        "with 2 mm of wall between them need 5.1 mm); the mechanism needs a longer arm there, or thinner pins "
        "(--pin, --hole)"]
    problem = check.problems[0]
    assert (problem.kind, problem.parts, problem.pin, problem.motor_deg) == ("wall", ("crank",), "motor shaft", None)


def test_a_crank_pin_on_the_teeth_of_a_gear():
    teeth = spur_gear_outline(20, 1.5)  # tooth roots 13.1 mm from the centre
    check = check_fabrication(_still(four_bar(crank=(12.0, 0.0), pivot=(60, -20), top=(60, 10), gear=teeth)))
    assert messages(check) == [
        "part crank: the hole of pin 1 cuts 0.5 mm into the teeth (its edge is 13.6 mm from the centre, the tooth "
        "roots 13.1 mm); the crank pin must sit at most 10.0 mm from the gear's centre: use a larger gear or a "
        "shorter crank"]
    assert check.problems[0].kind == "rim" and check.problems[0].pin == "pin 1"


def test_a_part_sweeping_over_a_pin():
    # the rod (layer 1) passes over the motor's shaft, which runs from the plate (0) to the crank (2): no ring
    # goes there (the rod would hit it), and the rod hits the bare shaft
    mechanism = four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10))
    check = check_fabrication(_still(mechanism, {"plate": 0, "rod": 1, "crank": 2, "lever": 3}))
    assert messages(check) == [
        "part rod: in layer 1 passes over motor shaft at motor angle 140.0 degrees (motor shaft runs through "
        "layers 0 to 2); the file's layers put it in the way of motor shaft and no clearance slot fits (motor shaft "
        "goes round inside it): change --seed or --alpha and design again, or move the joints near motor shaft "
        "in the drawing; thinner pins (--pin) need smaller slots"]
    assert check.problems[0].describe("page").endswith(
        "change the seed in Build options or the safety angle in Build options and design again, or move the "
        "joints near motor shaft in the drawing; thinner pins (the pin size in Build options) need smaller slots")
    problem = check.problems[0]
    assert (problem.kind, problem.pin, problem.motor_deg) == ("pin", "motor shaft", 140.0)
    assert problem.parts[0] == "rod"
    shaft = next(pin for pin in check.plan.pins if pin.motor)
    assert shaft.spacers == () and shaft.describe_stack() == "L0 plate | L1 free | L2 crank"


def _with_every_ring(plan):
    """The plan with a spacer ring in every empty layer of every pin (as if no part passed them)."""
    from chacra.fabrication.pins import pin_groups, plan_pins

    pins = plan_pins(plan.mechanism, pin_groups(plan.mechanism), plan.layers, plan.settings)
    return replace(plan, pins=pins)


def test_a_part_sweeping_over_a_spacer_ring():
    # the same rod over a ring on the shaft: the check still sees it (rings 6.2 mm across: hole and rim)
    from chacra.fabrication.check import check_plan

    mechanism = four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10))
    plan = check_fabrication(_still(mechanism, {"plate": 0, "rod": 1, "crank": 2, "lever": 3})).plan
    assert FabricationSettings().spacer_diameter == pytest.approx(3.2 + 2 * 1.5)
    check = check_plan(_with_every_ring(plan))
    assert messages(check)[0] == (
        "part rod: in layer 1 passes over the spacer ring of motor shaft at motor angle 132.0 degrees (motor shaft "
        "runs through layers 0 to 2); the mechanism needs longer arms there so that its pins stand apart: design it "
        "again with another --seed or --alpha")
    problem = check.problems[0]
    assert (problem.kind, problem.pin, problem.motor_deg) == ("spacer", "motor shaft", 132.0)


def test_two_overlapping_spacer_rings():
    # the lever's pins stand 7 mm apart: rings of 6.2 mm on both, in layer 2, meet
    from chacra.fabrication.check import check_plan

    plan = check_fabrication(_still(four_bar(), {"plate": 0, "crank": 4, "rod": 1, "lever": 3})).plan
    check = check_plan(_with_every_ring(plan))
    found = [p for p in check.problems if p.subject == "layer 2"]
    assert [p.describe() for p in found] == [
        "layer 2: the spacer rings of motor shaft and pin 1 meet at motor angle 0.0 degrees (the pins come 6.0 mm "
        "apart, 7.2 mm needed); the mechanism needs longer arms there so that its pins stand apart: design it again "
        "with another --seed or --alpha",
        "layer 2: the spacer rings of pin 2 and pin 3 meet at motor angle 0.0 degrees (the pins come 7.0 mm apart, "
        "7.2 mm needed); the mechanism needs longer arms there so that its pins stand apart: design it again "
        "with another --seed or --alpha"]
    assert found[0].kind == "spacer"
    # the plan itself leaves a ring out where the rod passes it (the shaft, pin 3) and so no rings meet
    planned = check_fabrication(_still(four_bar(), {"plate": 0, "crank": 4, "rod": 1, "lever": 3}))
    assert not [p for p in planned.problems if p.subject == "layer 2"]
    assert [pin.describe_stack() for pin in planned.plan.pins] == [
        "L0 plate | L1 free | L2 free | L3 free | L4 crank", "L1 rod | L2 spacer | L3 spacer | L4 crank",
        "L1 rod | L2 spacer | L3 lever", "L0 plate | L1 free | L2 free | L3 lever"]


def test_rings_that_would_meet_leave_one_pin_free():
    from chacra.fabrication.layers import pin_paths
    from chacra.fabrication.collisions import pose_rows
    from chacra.fabrication.pins import pin_groups, plan_pins

    mechanism = _still(four_bar(), {"plate": 0, "crank": 4, "rod": 1, "lever": 3})
    plan = check_fabrication(mechanism).plan
    groups = pin_groups(plan.mechanism)
    paths = pin_paths(plan.mechanism, groups, pose_rows(plan.mechanism, plan.motion))
    pins = plan_pins(plan.mechanism, groups, plan.layers, plan.settings, paths=paths)  # no part passes: rings only
    # the shaft's and pin 1's rings (6.0 mm apart) meet, and pin 2's and pin 3's (7.0 mm): the later pin goes free
    assert [pin.describe_stack() for pin in pins] == [
        "L0 plate | L1 spacer | L2 spacer | L3 spacer | L4 crank", "L1 rod | L2 free | L3 free | L4 crank",
        "L1 rod | L2 spacer | L3 lever", "L0 plate | L1 free | L2 free | L3 lever"]


def test_parts_of_one_layer_that_collide():
    mechanism = four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10))
    check = check_fabrication(_still(mechanism, {"plate": 0, "crank": 1, "rod": 2, "lever": 2}))
    assert [p.kind for p in check.problems] == ["layer"]
    assert messages(check)[0].startswith("parts rod and lever: in layer 2 overlap at motor angle 0.0 degrees (1 mm "
                                         "of clearance needed); put them in different layers")


def test_verify_and_export_refuse_a_file_with_problems(tmp_path, capsys):
    mechanism = four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10))
    path = tmp_path / "m.mechanism.json"
    _still(mechanism, {"plate": 0, "rod": 1, "crank": 2, "lever": 3}).save(path)
    assert main(["verify", str(path)]) == 1
    out = capsys.readouterr().out
    assert "  fabrication: 1 problem(s) (1 pin): 4 parts in 4 layers" in out
    assert "    part rod: in layer 1 passes over motor shaft at motor angle 140.0 degrees" in out
    assert out.splitlines()[-1] == ("m.mechanism.json: moves as designed, but its parts cannot be cut and assembled "
                                    "as laid out (the problems above)")
    assert main(["verify", str(path), "--allow-unbuildable"]) == 0
    capsys.readouterr()
    # export keeps sound layers only: it lays the parts out anew, and they pass
    assert main(["export", str(path), "-o", str(tmp_path / "out")]) == 0
    assert "laid out in new layers" not in capsys.readouterr().err


def test_the_check_takes_the_hardware_of_the_settings():
    mechanism = _still(four_bar(crank=(5.5, 0.0), pivot=(60, -20), top=(60, 10)))
    assert check_fabrication(mechanism).ok  # 5.5 mm >= 3 / 2 + 3.2 / 2 + 2
    thick = check_fabrication(mechanism, FabricationSettings(pin=4.0, hole=4.2))
    assert [p.kind for p in thick.problems][:1] == ["wall"]


def test_degenerate_geometry_is_a_problem_never_a_crash(tmp_path, capsys):
    from pathlib import Path

    from chacra.fabrication.parts import generated_outline, polygon_of
    from shapely.geometry import GeometryCollection, LineString, Point

    settings = FabricationSettings()
    for points in ([[0, 0], [2.4, 0], [-1.2, 7e-15]], [[0, 0], [0, 0]], [[0, 0], [0, 0], [0, 0]], [[1, 1]]):
        outline = generated_outline(np.array(points, dtype=float), settings)
        assert len(outline) >= 8  # a slot or a disc, never an error
    collection = GeometryCollection([Point(0, 0).buffer(2), LineString([(0, 0), (5, 0)])])
    assert len(polygon_of(collection)) > 8
    with pytest.raises(ValueError, match="the outline has no area"):
        polygon_of(LineString([(0, 0), (5, 0)]))
    # the repro of issue 14: collinear pins on one part
    source = Path(__file__).parent / "data" / "collinear-pins.chacra.json"
    code = main(["design", str(source), "-o", str(tmp_path / "x.mechanism.json")])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if code:  # what synthesis builds there may change; it is refused in one line naming the parts, or it passes
        assert code == 1 and len(err.strip().splitlines()) == 1
        assert err.startswith(("error: part ", "error: parts ", "error: layer ", "error: connection "))


def test_a_label_without_room_refuses_the_export(tmp_path):
    from chacra.app.export import export_mechanism
    from chacra.fabrication.errors import UnbuildableError

    mechanism = _still(four_bar(crank=(13.5, 0.0), pivot=(60, -20), top=(60, 10)))
    settings = FabricationSettings(sheet_width=200, sheet_height=120, label_height=40.0, min_label_height=40.0)
    with pytest.raises(UnbuildableError) as caught:
        export_mechanism(mechanism, tmp_path / "out", settings)
    labels = [p for p in caught.value.problems if p.kind == "label"]
    assert labels and labels[0].describe() == (
        f"part {labels[0].parts[0]}: has no room for a label of at least 40 mm, inside it or beside it on sheet 1; "
        "use a larger sheet, or larger parts")
    assert not (tmp_path / "out").exists()
    report = export_mechanism(mechanism, tmp_path / "anyway", settings, allow_unbuildable=True)
    assert any(p.kind == "label" for p in report.problems) and not report.ok


def test_small_parts_get_their_label_beside_them_with_a_leader():
    from chacra.fabrication.outputs import export_files

    export = export_files(_still(four_bar(crank=(6.0, 0.0), pivot=(60, -20), top=(60, 10))))
    crank = export.sheets.labels["crank"]
    assert crank is not None and crank.beside and crank.height >= 2.0
    drawing = next(d for sheet in export.sheets.drawings for d in sheet.parts if d.name == "crank")
    from shapely.geometry import LineString, Polygon

    part = Polygon(drawing.outline)
    letters = [LineString(s) for s in drawing.engrave[:-1] if len(s) > 1]
    assert all(not part.intersects(letter) for letter in letters)  # on the sheet, not on the part
    leader = LineString(drawing.engrave[-1])
    assert 0.3 < leader.distance(part) < 1.0  # it points at the part, stopping short of its cut line


def test_pin_paths_sweep_every_pin_hole_as_sweep_does(plans):
    """All pins at once, the same values as sweeping each pin's hole in its first part on its own."""
    from chacra.fabrication.check import _pin_paths
    from chacra.fabrication.collisions import pose_rows, sweep

    plan = plans["dragon-neck"]
    rows = pose_rows(plan.mechanism, plan.motion)
    paths = _pin_paths(plan, rows)
    assert set(paths) == {pin.id for pin in plan.pins}
    for pin in plan.pins:
        hole = next(h for h in plan.part(pin.bodies[0]).holes if h.pin == pin.id)
        alone = sweep(np.asarray(hole.centre, dtype=float).reshape(1, 2), rows[pin.bodies[0]])[:, 0, :]
        assert paths[pin.id].shape == (plan.settings.check_steps, 2)
        assert np.array_equal(paths[pin.id], alone)

"""Clearance slots: where no layering keeps a part off a pin, the part gets a slot along the pin's path."""

import subprocess

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from chacra.fabrication import FabricationSettings
from chacra.fabrication.check import check_fabrication, check_plan
from chacra.fabrication.parts import Hole, Part, generated_outline
from chacra.fabrication.slots import fit_slot, slot_radius
from chacra.fabrication.stl import closed_manifold, part_solid
from chacra.geometry import spur_gear_outline

_SETTINGS = FabricationSettings()


def _bar(length=40.0, role="trimmer"):
    points = np.array([[0.0, 0.0], [length, 0.0]])
    holes = tuple(Hole(point, _SETTINGS.hole, f"pin {index + 1}") for index, point in enumerate(points))
    return Part("bar", role, generated_outline(points, _SETTINGS), holes)


def _there_and_back(start, end, steps=180):
    """A pin's path that goes from ``start`` to ``end`` and back over one cycle, shape (steps, 2)."""
    phase = (1 - np.cos(np.linspace(0, 2 * np.pi, steps, endpoint=False))) / 2
    return np.asarray(start) + phase[:, None] * (np.asarray(end) - np.asarray(start))


def test_the_slot_is_as_wide_as_the_pin_and_the_clearance():
    assert slot_radius(3.0, _SETTINGS) == pytest.approx(1.5 + 1.0)
    path = _there_and_back([15.0, 0.0], [25.0, 0.0])
    slotted, why = fit_slot(_bar(), path, slot_radius(3.0, _SETTINGS), "pin 9", _SETTINGS)
    assert why == "" and [slot.pin for slot in slotted.slots] == ["pin 9"]
    slot = slotted.slots[0]
    assert slot.length == pytest.approx(10.0, abs=0.01)
    cut = Polygon(slot.outline)
    # every point of the path has the pin's radius and the clearance of free room around it, and a little more
    material = slotted.polygon
    assert material.is_valid and len(material.interiors) == 3  # two holes and the slot
    distances = shapely.distance(material, shapely.points(path))
    assert distances.min() >= 2.5 and distances.min() < 2.5 + 0.2
    assert cut.bounds == pytest.approx((15 - 2.6, -2.6, 25 + 2.6, 2.6), abs=0.05)
    # the generated bar (8 mm wide) is widened so that the slot keeps its rim
    assert Polygon(slotted.outline).buffer(-_SETTINGS.rim).contains(cut)
    assert Polygon(slotted.outline).area > Polygon(_bar().outline).area


def test_a_slot_keeps_its_wall_to_the_part_holes():
    path = _there_and_back([4.0, 0.0], [10.0, 0.0])  # within 4 mm of the hole of pin 1
    slotted, why = fit_slot(_bar(), path, slot_radius(3.0, _SETTINGS), "pin 9", _SETTINGS)
    assert slotted is None
    assert why == "a slot for pin 9 leaves 0.0 mm of wall to the hole of pin 1 (2 mm needed)"


def test_no_slot_for_a_pin_that_goes_round_inside_a_part():
    angles = np.linspace(0, 2 * np.pi, 180, endpoint=False)
    path = np.column_stack([20 + 8 * np.cos(angles), 8 * np.sin(angles)])
    part = Part("plate", "component", np.array([[-5.0, -20], [45, -20], [45, 20], [-5, 20]]), ())
    slotted, why = fit_slot(part, path, slot_radius(3.0, _SETTINGS), "pin 4", _SETTINGS)
    assert slotted is None and why == "pin 4 goes round inside it"


def test_a_gear_is_never_slotted_through_its_teeth():
    teeth = spur_gear_outline(20, 1.5)  # tooth roots 13.1 mm from the centre
    gear = Part("gear", "gear", teeth, (Hole(np.zeros(2), 3.2, "pin 1"),))
    path = _there_and_back([9.0, -2.0], [11.0, 2.0])
    slotted, why = fit_slot(gear, path, slot_radius(3.0, _SETTINGS), "pin 7", _SETTINGS)
    assert slotted is None and why == "a slot for pin 7 would cut its teeth"
    inner, why = fit_slot(gear, _there_and_back([7.5, -1.0], [8.5, 0.5]), 2.5, "pin 7", _SETTINGS)
    assert why == "" and np.allclose(inner.outline, gear.outline)  # a gear is never widened


def test_a_sketched_part_must_hold_its_slot_almost_as_drawn():
    plate = Part("plate", "component", np.array([[0.0, 0], [30, 0], [30, 6], [0, 6]]), ())
    # a slot along the middle of a 6 mm strip needs 2 x (2.6 + 1.5) mm: the strip would grow by far too much
    slotted, why = fit_slot(plate, _there_and_back([5.0, 3.0], [25.0, 3.0]), 2.5, "pin 2", _SETTINGS)
    assert slotted is None and why == "a slot for pin 2 leaves less than the 1.5 mm rim to its outline"
    wide = Part("plate", "component", np.array([[0.0, -20], [30, -20], [30, 20], [0, 20]]), ())
    slotted, why = fit_slot(wide, _there_and_back([5.0, 3.0], [25.0, 3.0]), 2.5, "pin 2", _SETTINGS)
    assert why == "" and np.allclose(slotted.outline, wide.outline)


def test_a_slotted_part_is_one_watertight_solid():
    slotted, _ = fit_slot(_bar(), _there_and_back([15.0, 0.0], [25.0, 3.0]), 2.5, "pin 9", _SETTINGS)
    vertices, triangles = part_solid(slotted, _SETTINGS)
    assert closed_manifold(triangles)
    volume = slotted.polygon.area * _SETTINGS.thickness
    # the solid's volume is the slotted material's (the slot is cut, not only drawn)
    v = vertices[triangles]
    solid_volume = abs(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum()) / 6
    assert solid_volume == pytest.approx(volume, rel=0.02)


# -- the examples ------------------------------------------------------------------------------------------------


def test_the_nodding_bird_gets_its_slots_and_passes(plans):
    plan = plans["nodding-bird"]
    slots = {(part.body, slot.pin) for part in plan.parts for slot in part.slots}
    assert slots == {("neck:propagator", "motor shaft"), ("neck/head:trimmer", "pin 4")}
    notes = [p.describe() for p in plan.problems if p.severity == "note" and "slot" in p.reason]
    assert notes == [
        "part neck:propagator: slot for motor shaft cut through it (motor shaft crosses its layer; it travels "
        "0.5 mm along the slot)",
        "part neck/head:trimmer: slot for pin 4 cut through it (pin 4 crosses its layer; it travels 9.8 mm along "
        "the slot)"]
    assert check_plan(plan).ok


def test_a_file_with_layers_gets_its_slots_again(plans):
    # the mechanism file keeps simple outlines and the layers: the check derives the same slots from the motion
    for name, plan in plans.items():
        again = check_fabrication(plan.mechanism)
        assert again.ok or name == "flapping-bird", (name, again.describe())
        assert {(p.body, s.pin) for p in again.plan.parts for s in p.slots} == \
            {(p.body, s.pin) for p in plan.parts for s in p.slots}, name


def test_every_slot_is_cut_in_the_svg_and_the_guide_lists_it(exports):
    export = exports["nodding-bird"]
    svg = export.files["nodding-bird-sheet-1.svg"].decode()
    # the propagator: two round holes and the slot (a closed path) in its inner cut
    start = svg.index('id="part-2" data-body="neck:propagator"')
    group = svg[start:svg.index('class="outer-cut"', start)]
    assert group.count("<circle") == 2 and group.count("<path d=") == 1
    text = subprocess.run(["pdftotext", "-layout", "-", "-"], input=export.files["nodding-bird-assembly.pdf"],
                          capture_output=True, check=True).stdout.decode()
    assert "part neck/head:trimmer: slot for pin 4 cut through it" in text

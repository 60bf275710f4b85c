"""Tests of chacra.geometry.gears: involute spur-gear outlines and the phase that makes two gears mesh."""

import cmath
import math

import numpy as np
import pytest
import shapely

from chacra.geometry import MIN_TEETH, mesh_phase, pitch_radius, spur_gear_outline
from chacra.geometry.gears import min_teeth


def placed(outline: np.ndarray, centre: complex, rotation: float) -> shapely.Polygon:
    turned = (outline[:, 0] + 1j * outline[:, 1]) * cmath.exp(1j * rotation) + centre
    return shapely.Polygon(np.column_stack([turned.real, turned.imag]))


def test_minimum_teeth_without_undercut():
    # 2 / sin^2(20 deg) = 17.097...: the textbook 17 teeth for a 20-degree full-depth gear (18 to be safe)
    assert min_teeth(20.0) == 18
    assert min_teeth(14.5) == 32
    assert MIN_TEETH == 18


def test_pitch_radius_is_module_times_teeth_over_two():
    assert pitch_radius(24, 1.5) == 18.0
    assert pitch_radius(18, 1.0) == 9.0


@pytest.mark.parametrize("teeth, module", [(18, 1.0), (24, 1.5), (40, 2.0)])
def test_outline_radii_and_tooth_count(teeth, module):
    outline = spur_gear_outline(teeth, module)
    radius = np.hypot(outline[:, 0], outline[:, 1])
    pitch = pitch_radius(teeth, module)
    assert radius.max() == pytest.approx(pitch + module)  # addendum: one module
    assert radius.min() == pytest.approx(pitch - 1.25 * module)  # dedendum: 1.25 modules
    polygon = shapely.Polygon(outline)
    assert polygon.is_valid
    # one tooth tip crosses the pitch circle twice: count the crossings
    ring = shapely.LinearRing(outline)
    crossings = shapely.intersection(ring, shapely.Point(0, 0).buffer(pitch, 256).exterior)
    assert len(shapely.get_parts(crossings)) == 2 * teeth


def test_tooth_thickness_at_the_pitch_circle_is_half_the_pitch_minus_backlash():
    teeth, module, backlash = 24, 1.5, 0.1
    outline = spur_gear_outline(teeth, module, backlash=backlash)
    pitch = pitch_radius(teeth, module)
    circle = shapely.Point(0, 0).buffer(pitch, 4096).exterior
    inside = shapely.intersection(shapely.Polygon(outline), circle)
    arc = inside.length / teeth  # pitch-circle arc through one tooth
    assert arc == pytest.approx(math.pi * module / 2 - backlash, rel=5e-3)  # flanks are polylines


@pytest.mark.parametrize("driver_teeth, driven_teeth, module", [(24, 24, 1.5), (18, 40, 1.0), (30, 19, 2.0)])
def test_meshing_gears_roll_without_overlap(driver_teeth, driven_teeth, module):
    driver_outline, driven_outline = spur_gear_outline(driver_teeth, module), spur_gear_outline(driven_teeth, module)
    centre_distance = pitch_radius(driver_teeth, module) + pitch_radius(driven_teeth, module)
    driven_centre = centre_distance * cmath.exp(0.7j)
    start = 0.3
    phase = mesh_phase(start, driver_teeth, 0j, driven_teeth, driven_centre)
    ratio = -driver_teeth / driven_teeth
    for turn in np.linspace(0, 2 * math.pi / driver_teeth, 13):  # one tooth of rolling covers every contact
        driver = placed(driver_outline, 0j, start + turn)
        driven = placed(driven_outline, driven_centre, phase + ratio * turn)
        assert driver.intersection(driven).area < 1e-6 * driver.area
        assert driver.distance(driven) < 0.2 * module  # and they stay in contact (backlash only)


def test_a_wrong_phase_overlaps():
    outline = spur_gear_outline(24, 1.5)
    centre = 2 * pitch_radius(24, 1.5)
    right = mesh_phase(0.0, 24, 0j, 24, centre)
    wrong = right + math.pi / 24  # half a tooth off: tooth on tooth
    assert placed(outline, 0j, 0.0).intersection(placed(outline, centre, wrong)).area > 1.0
    assert placed(outline, 0j, 0.0).intersection(placed(outline, centre, right)).area < 1e-6

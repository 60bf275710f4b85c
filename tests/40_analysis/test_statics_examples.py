"""chacra analyze on every built-in example: gravity's torque is the rate of the potential energy."""

import math

import numpy as np
import pytest

import chacra
from chacra.analysis.motor import motor_need, motor_requirement
from chacra.analysis.statics import GRAVITY, mass_properties
from chacra.app.analysis import analysis_settings, part_shapes
from chacra.examples import example, example_names
from chacra.fabrication import FabricationSettings
from chacra.fabrication.parts import physical_parts
from chacra.fabrication.pins import pin_groups
from chacra.kinematics import Kinematics


@pytest.fixture(scope="module")
def designed():
    return {name: chacra.design(example(name), allow_unbuildable=True) for name in example_names()}  # masses as cut; the layers have their own tests


@pytest.mark.parametrize("name", example_names())
def test_gravity_torque_is_the_finite_difference_of_the_potential_energy(designed, name):
    mechanism = designed[name]
    analysis = chacra.analyze(mechanism, friction=0.0)
    settings = analysis_settings()
    shapes = part_shapes(mechanism, settings)
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.radians(analysis.motor_deg))
    energy = np.zeros(len(analysis.motor_deg))  # N*mm
    for b, body in enumerate(mechanism.bodies):
        properties = mass_properties(shapes[body.id], settings.thickness, settings.density)
        c, s = np.cos(trace.angles[:, b]), np.sin(trace.angles[:, b])
        height = trace.positions[:, b, 1] + s * properties.centroid[0] + c * properties.centroid[1]
        energy += properties.mass_g * 1e-3 * GRAVITY * height
    step = math.radians(360.0 / len(energy))
    rate = (np.roll(energy, -1) - np.roll(energy, 1)) / (2 * step)  # one full revolution: periodic
    peak = np.abs(analysis.gravity_torque_nmm).max()
    assert peak > 0
    np.testing.assert_allclose(analysis.gravity_torque_nmm, rate, atol=2e-3 * peak)


@pytest.mark.parametrize("name", example_names())
def test_every_example_reports_its_torque_bars_and_play(designed, name):
    analysis = chacra.analyze(designed[name])
    data = analysis.to_dict()
    assert len(data["motor_deg"]) == len(data["gravity_torque_nmm"]) == len(data["torque_nmm"]) == 360
    assert data["peak_torque_nmm"] == pytest.approx(max(data["torque_nmm"]), abs=1e-6)
    assert data["rms_torque_nmm"] == pytest.approx(math.sqrt(np.mean(np.square(data["torque_nmm"]))), abs=1e-6)
    # friction only ever costs torque
    assert all(t >= g - 1e-9 for t, g in zip(data["torque_nmm"], data["gravity_torque_nmm"]))
    assert set(data["parts"]) == {body.id for body in designed[name].bodies}
    assert all(part["mass_g"] > 0 for part in data["parts"].values())
    assert data["parts"][designed[name].ground]["play_mm"] == 0.0
    clearance = (3.2 - 3.0) / 2
    for body in designed[name].components:
        if body.id != designed[name].ground:
            assert data["parts"][body.id]["play_mm"] >= clearance - 1e-9  # at least its own pin's clearance
    assert data["bars"]
    for bar in data["bars"].values():
        assert bar["max_tension_n"] >= 0 and bar["max_compression_n"] >= 0
        assert bar["buckling_safety"] is None or bar["buckling_safety"] > 1


def test_masses_are_those_of_the_parts_as_fabrication_cuts_them(designed):
    """Added parts: their outline less their holes, as fabrication's parts (components may get bosses there)."""
    mechanism = designed["dragon-neck"]
    analysis = chacra.analyze(mechanism)
    fabrication = FabricationSettings()
    parts, _ = physical_parts(mechanism, pin_groups(mechanism), fabrication)
    for part in parts:
        cut = part.polygon.area * fabrication.thickness * 0.68e-3
        if part.role != "component":
            assert analysis.parts[part.body].mass_g == pytest.approx(cut, rel=0.02), part.body


def test_more_clearance_more_play(designed):
    mechanism = designed["nodding-bird"]
    tight, loose = chacra.analyze(mechanism, hole=3.1), chacra.analyze(mechanism, hole=3.4)
    for body in tight.parts:
        assert loose.parts[body].play_mm == pytest.approx(4 * tight.parts[body].play_mm)  # linear in the clearance


def test_thicker_and_denser_plates_need_proportionally_more_torque(designed):
    mechanism = designed["fish-tail"]
    base = chacra.analyze(mechanism, friction=0.0)
    heavy = chacra.analyze(mechanism, friction=0.0, density=1.36)
    np.testing.assert_allclose(heavy.gravity_torque_nmm, 2 * base.gravity_torque_nmm, rtol=1e-9, atol=1e-12)
    assert heavy.mass_g == pytest.approx(2 * base.mass_g)


def test_the_motor_requirement_for_the_guide(designed):
    analysis = chacra.analyze(designed["dragon-neck"])
    need = motor_need(analysis)
    peak = max(analysis.peak_torque_nmm, analysis.largest_braking_nmm)
    assert need.torque_nmm == pytest.approx(2 * peak)
    lines = motor_requirement(analysis).splitlines()
    assert len(lines) == 2
    # "at least": rounded up (the Dragon's 2 x 8.2 N*mm is 16.4: 17), and the kg*cm of the figure shown, rounded up
    shown = math.ceil(2 * peak)
    assert shown == 17
    assert lines[0] == (f"Motor torque: at least {shown} N*mm ({math.ceil(shown / 98.0665 * 100) / 100:.2f} kg*cm), "
                        f"twice the {peak:.1f} N*mm the mechanism needs at its peak, for the friction and the plywood "
                        "that vary from build to build.")
    assert "at least 17 N*mm (0.18 kg*cm)" in lines[0]
    # at the fastest smooth speed the inertia torque 1/2 dI/dmotor w^2 is a tenth of the peak
    inertia = analysis.inertia_g_mm2
    slope = np.abs((np.roll(inertia, -1) - np.roll(inertia, 1)) / (2 * math.radians(1.0))).max()
    speed = need.fastest_rpm * 2 * math.pi / 60
    assert 0.5 * slope * speed ** 2 * 1e-6 == pytest.approx(0.1 * peak, rel=1e-9)
    assert lines[1] == (f"Speed: 1 to {need.fastest_rpm:.0f} rpm keeps the motion smooth; faster, the parts' inertia "
                        "adds more than 10% to the torque (a geared motor of a few rpm suits it best).")



def test_a_part_that_sits_visibly_off_its_pose_is_warned_of(designed):
    """The Dragon's neck4 may sit 10.6 degrees off pose B (the play of 0.1 mm per pin): said, with the fixes; the
    holes it advises halve that, as the play is linear in the clearance; the Excavator's 4.2 degrees pass."""
    analysis = chacra.analyze(designed["dragon-neck"])
    part = analysis.most_range_lost
    assert part.body == "neck4" and part.range_lost_deg == pytest.approx(10.63, abs=0.01)
    assert part.turn_deg == pytest.approx(4.0, abs=0.01)  # its own turn: a part turning little can still sit off
    assert analysis.play_warning() == (
        "at pose B neck4 may sit up to 11 degrees off its pose through the play of the pins (at worst, with 0.1 mm "
        "of clearance per pin): it looks loose and falls short of the motion drawn; holes of 3.1 mm ({hole=3.1}) "
        "halve the play")
    tighter = chacra.analyze(designed["dragon-neck"], hole=3.1)
    assert tighter.most_range_lost.range_lost_deg == pytest.approx(part.range_lost_deg / 2, rel=1e-3)
    # at 0.05 mm per pin the holes are as tight as a laser cuts: larger parts are the advice
    assert tighter.play_warning().endswith("(at worst, with 0.05 mm of clearance per pin): it looks loose and falls "
                                           "short of the motion drawn; the parts drawn larger (longer arms) play less")
    assert chacra.analyze(designed["excavator"]).play_warning() is None
    assert analysis.to_dict()["play_warning"] == analysis.play_warning()
    assert analysis.to_dict()["parts"]["neck4"]["turn_deg"] == pytest.approx(4.0, abs=0.01)

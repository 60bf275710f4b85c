"""Tests of chacra.kinematics.plan: ordering a mechanism into crank, gear and dyad units."""

import math

import numpy as np
import pytest

from chacra.examples.linkages import JANSEN_LENGTHS, four_bar, gear_pair, geared_coupler, jansen_leg
from chacra.formats import load_mechanism
from chacra.geometry import Transform
from chacra.kinematics import Kinematics, compile_mechanism, make_plan, motor_angles, simulate
from chacra.kinematics.plan import DyadUnit, angle_coefficients, linear_angle
from chacra.model import MechanismBuilder


def triad_mechanism():
    """A plate held by two rockers and pushed by a bar from the crank: an Assur triad, not a chain of dyads."""
    builder = MechanismBuilder("triad", ground="frame")
    axle, left_pivot, right_pivot = np.array([-30.0, 30.0]), np.array([-10.0, 80.0]), np.array([30.0, 85.0])
    tip = np.array([-25.0, 30.0])
    left, right, push = np.array([-10.0, 50.0]), np.array([30.0, 50.0]), np.array([5.0, 30.0])
    builder.add_body("frame", "component", Transform(), Transform(), outline=[[-50, 0], [50, 0], [50, 100], [-50, 100]])
    builder.add_bar("crank", "crank", axle, tip)
    builder.add_body("plate", "component", Transform(0.0, tuple(push)), Transform(0.0, tuple(push)),
                     outline=[left - push, right - push, [0.0, -5.0]])
    builder.add_bar("left", "rocker", left_pivot, left)
    builder.add_bar("right", "rocker", right_pivot, right)
    builder.add_bar("push", "bar", tip, push)
    builder.motor(builder.pin("frame", "crank", axle, "motor"))
    builder.pin("frame", "left", left_pivot)
    builder.pin("left", "plate", left)
    builder.pin("frame", "right", right_pivot)
    builder.pin("right", "plate", right)
    builder.pin("crank", "push", tip)
    builder.pin("push", "plate", push)
    return builder.build()


def plan_of(mechanism):
    compiled = compile_mechanism(mechanism)
    return compiled, make_plan(compiled)


def kinds(plan):
    return [type(unit).__name__ for unit in plan.units]


# ------------------------------------------------------------ the examples decompose


@pytest.mark.parametrize("make, expected", [
    (lambda: four_bar(20.0, 50.0, 40.0, 50.0), ["CrankUnit", "DyadUnit"]),
    (lambda: four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0), ["CrankUnit", "DyadUnit"]),
    (jansen_leg, ["CrankUnit", "DyadUnit", "DyadUnit", "DyadUnit"]),
    (lambda: gear_pair(-0.5), ["CrankUnit", "GearUnit", "DyadUnit"]),
])
def test_examples_decompose_completely(make, expected):
    compiled, plan = plan_of(make())
    assert plan.complete
    assert plan.unplaced == () and plan.unused_joints == () and plan.unused_gears == ()
    assert kinds(plan) == expected
    placed = {compiled.ground}
    for unit in plan.units:
        placed |= {unit.first, unit.second} if isinstance(unit, DyadUnit) else {unit.body}
    assert placed == set(range(compiled.body_count))


def test_shared_example_decomposes(shared_examples):
    _, plan = plan_of(load_mechanism(shared_examples / "two-links.mechanism.json"))
    assert plan.complete
    assert kinds(plan) == ["CrankUnit", "DyadUnit", "DyadUnit", "DyadUnit"]


def test_four_bar_units():
    compiled, plan = plan_of(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0))
    ids = compiled.body_ids
    crank, dyad = plan.units
    assert ids[crank.body] == "crank" and crank.ground == compiled.ground
    assert crank.sign == 1.0 and crank.offset == pytest.approx(math.radians(30.0))
    assert {ids[dyad.first], ids[dyad.second]} == {"coupler", "rocker"}
    lengths = {ids[dyad.first]: dyad.first_length, ids[dyad.second]: dyad.second_length}
    assert lengths == pytest.approx({"coupler": 50.0, "rocker": 40.0})
    assert compiled.joint_ids[dyad.joint] == "coupler-rocker"
    assert dyad.branch in (1.0, -1.0)
    assert plan.linear == frozenset({compiled.ground, crank.body})


@pytest.mark.parametrize("branch", [1.0, -1.0])
def test_dyad_branch_is_the_assembly_of_pose_a(branch):
    compiled, plan = plan_of(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0, branch=branch))
    _, other_plan = plan_of(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0, branch=-branch))
    assert plan.units[1].branch == -other_plan.units[1].branch


def test_jansen_dyads_have_the_holy_lengths():
    compiled, plan = plan_of(jansen_leg())
    lengths = sorted(round(length, 6) for unit in plan.units if isinstance(unit, DyadUnit)
                     for length in (unit.first_length, unit.second_length))
    n = JANSEN_LENGTHS
    # the bars j, k, f, the side b of the back triangle, c of the hip bar and g of the foot triangle
    assert lengths == pytest.approx(sorted([n["j"], n["b"], n["k"], n["c"], n["f"], n["g"]]), abs=1e-6)


def test_gear_pair_units_and_linear_angles():
    compiled, plan = plan_of(gear_pair(-0.5))
    ids = compiled.body_ids
    crank, gear, dyad = plan.units
    assert ids[crank.body] == "driver"
    assert ids[gear.body] == "driven" and ids[gear.known] == "plate"
    assert gear.ratio == pytest.approx(-0.5) and gear.body_is_b
    assert {ids[dyad.first], ids[dyad.second]} == {"coupler", "rocker"}
    coefficients = linear_angle(compiled, plan)
    assert coefficients[ids.index("driver")] == pytest.approx((0.0, 1.0))
    assert coefficients[ids.index("driven")] == pytest.approx((0.0, -0.5))
    assert set(coefficients) == {ids.index("plate"), ids.index("driver"), ids.index("driven")}


# ------------------------------------------------------------ what does not decompose


def test_dangling_bar_leaves_a_body_unplaced():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0)
    builder = MechanismBuilder("dangling", ground="frame")
    for body in mechanism.bodies:
        builder.add_body(body.id, body.role, body.pose_a, body.pose_b, body.outline)
    builder.joints = list(mechanism.joints)
    builder.add_bar("loose", "bar", [20.0, 0.0], [30.0, 10.0])
    builder.pin("crank", "loose", [20.0, 0.0])
    builder.motor(mechanism.motor)
    compiled, plan = plan_of(builder.build())
    assert not plan.complete
    assert [compiled.body_ids[b] for b in plan.unplaced] == ["loose"]
    assert len(plan.unused_joints) == 1


def test_triad_gives_an_incomplete_plan():
    compiled, plan = plan_of(triad_mechanism())
    assert not plan.complete
    assert kinds(plan) == ["CrankUnit"]
    assert {compiled.body_ids[b] for b in plan.unplaced} == {"plate", "left", "right", "push"}
    assert len(plan.unused_joints) == 6


def test_triad_still_simulates_through_newton():
    mechanism = triad_mechanism()
    kinematics = Kinematics(mechanism)
    assert kinematics.degrees_of_freedom() == 1
    motor = np.radians(motor_angles(360, full_turn=True))
    trace = kinematics.trace(motor)
    assert trace.solver == "newton"
    assert trace.findings == ()
    assert len(trace.motor_rad) == 361
    system = kinematics.system
    for angles, positions, turn in zip(trace.angles, trace.positions, trace.motor_rad):
        assert np.max(np.abs(system.residual(system.state_from_poses(angles, positions), turn))) < 1e-9
    crank = kinematics.compiled.body_ids.index("crank")
    assert np.allclose(trace.angles[:, crank], motor)
    # a full turn brings every body back, the crank one revolution on
    back = trace.angles[-1] - trace.angles[0]
    back[crank] -= 2 * math.pi
    assert np.max(np.abs(back)) < 1e-9
    assert np.max(np.abs(trace.positions[-1] - trace.positions[0])) < 1e-8
    # continuity: no step moves a point far
    assert np.max(np.abs(np.diff(trace.positions, axis=0))) < 2.0
    motion = simulate(mechanism, steps=90)
    assert motion.steps == 90 and motion.findings == ()


def test_motor_with_the_ground_as_body_b_turns_the_other_way():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)
    builder = MechanismBuilder("reversed", ground="frame")
    for body in mechanism.bodies:
        builder.add_body(body.id, body.role, body.pose_a, body.pose_b, body.outline)
    motor = mechanism.joint("motor")
    from chacra.model import Joint

    builder.joints = [Joint("motor", motor.body_b, motor.point_b, motor.body_a, motor.point_a)]
    builder.joints += [j for j in mechanism.joints if j.id != "motor"]
    builder.motor("motor")
    compiled, plan = plan_of(builder.build())
    assert plan.complete and plan.units[0].sign == -1.0
    kinematics = Kinematics(builder.build())
    trace = kinematics.trace(np.radians([0.0, 10.0, 20.0]))
    crank = compiled.body_ids.index("crank")
    assert np.allclose(np.degrees(trace.angles[:, crank]), [30.0, 20.0, 10.0])


def test_gear_on_a_coupler_simulates_like_newton():
    mechanism = geared_coupler()
    kinematics = Kinematics(mechanism)
    motor = np.radians(motor_angles(36, full_turn=True))
    reference = kinematics.trace(motor, "newton")
    assert reference.findings == ()
    closed = kinematics.trace(motor)  # the plan claims to be complete, so this is the closed form
    assert np.max(np.abs(closed.positions - reference.positions)) < 1e-8


def test_gear_on_a_coupler_newton_reference():
    """The same mechanism is fine for the Newton solver: the gear turns twice the crank, relative to the coupler."""
    mechanism = geared_coupler()
    kinematics = Kinematics(mechanism)
    motor = np.radians(motor_angles(36, full_turn=True))
    trace = kinematics.trace(motor, "newton")
    ids = kinematics.compiled.body_ids
    relative = trace.angles[:, ids.index("gear")] - trace.angles[:, ids.index("coupler")]
    assert np.allclose(relative - relative[0], 2.0 * motor, atol=1e-9)


def test_gear_on_a_coupler_plan():
    """The gear is placed by a gear unit on the coupler, which a dyad placed: its angle is not linear in the motor."""
    compiled, plan = plan_of(geared_coupler())
    ids = compiled.body_ids
    assert plan.complete
    assert kinds(plan) == ["CrankUnit", "DyadUnit", "GearUnit"]
    gear = plan.units[2]
    assert ids[gear.body] == "gear" and ids[gear.known] == "coupler" and gear.ratio == 2.0
    assert plan.linear == frozenset({compiled.ground, ids.index("crank")})
    linear, relative = angle_coefficients(compiled, plan)
    assert set(linear) == {ids.index("frame"), ids.index("crank")}
    # angle(gear) = angle(coupler) + (their pose A difference) + 2 motor
    offset = compiled.angle_a[ids.index("gear")] - compiled.angle_a[ids.index("coupler")]
    assert relative == {ids.index("gear"): (ids.index("coupler"), pytest.approx(offset), pytest.approx(2.0))}


def test_gear_driven_through_a_chain_of_gears_on_a_coupler():
    """A second gear meshing with the first (on the same coupler) follows it: the carrier of a carrier."""
    mechanism = geared_coupler()
    builder = MechanismBuilder("gear-train-on-a-coupler", ground="frame")
    for body in mechanism.bodies:
        builder.add_body(body.id, body.role, body.pose_a, body.pose_b, body.outline)
    builder.joints = list(mechanism.joints)
    builder.gears = list(mechanism.gears)
    builder.motor(mechanism.motor)
    axle = mechanism.body("gear").pose_a.apply([0.0, 0.0])
    builder.add_body("idler", "gear", Transform(0.0, tuple(axle)))
    builder.gear("gear-axle", builder.pin("gear", "idler", axle, "idler-axle"), -1.0)
    kinematics = Kinematics(builder.build())
    motor = np.radians(motor_angles(36, full_turn=True))
    # the idler's driving joint (the gear on the coupler) is not linear in the motor: Newton places it
    assert not kinematics.plan.complete
    trace = kinematics.trace(motor)
    assert trace.solver == "newton" and trace.findings == ()
    ids = kinematics.compiled.body_ids
    relative = trace.angles[:, ids.index("idler")] - trace.angles[:, ids.index("gear")]
    assert np.allclose(relative - relative[0], -2.0 * motor, atol=1e-9)


@pytest.mark.parametrize("ratio", [2.0, -0.5, 3.0])
def test_gear_on_a_coupler_over_a_turn_both_solvers(ratio):
    mechanism = geared_coupler()
    mechanism = type(mechanism)(mechanism.character, mechanism.ground, mechanism.bodies, mechanism.joints,
                                (type(mechanism.gears[0])(mechanism.gears[0].joint_a, mechanism.gears[0].joint_b,
                                                          ratio),), mechanism.motor)
    kinematics = Kinematics(mechanism)
    motor = np.radians(motor_angles(360, full_turn=True))
    closed, newton = kinematics.trace(motor, "closed-form"), kinematics.trace(motor, "newton")
    assert closed.findings == () and newton.findings == ()
    assert np.max(np.abs(closed.angles - newton.angles)) < 1e-9
    ids = kinematics.compiled.body_ids
    relative = closed.angles[:, ids.index("gear")] - closed.angles[:, ids.index("coupler")]
    assert np.allclose(relative - relative[0], ratio * motor, atol=1e-12)
    # after the turn the coupler is back and the gear has turned ratio turns relative to it
    assert relative[-1] - relative[0] == pytest.approx(2 * math.pi * ratio)

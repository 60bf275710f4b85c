"""Tests of chacra.kinematics.solve: simulate, degrees of freedom, errors, and hand-written mechanism files."""

import json
import math

import numpy as np
import pytest

from chacra.errors import DegreesOfFreedomError, KinematicsError, LockError
from chacra.examples import four_bar, gear_pair, jansen_leg
from chacra.formats import load_mechanism, parse_mechanism
from chacra.geometry import Transform
from chacra.kinematics import (Kinematics, degrees_of_freedom, joint_gaps, motion_from_trace, motor_angles,
                               simulate, trace)
from chacra.model import MechanismBuilder, Motion

FRAME_OUTLINE = [[-10, -10], [90, -10], [90, 70], [-10, 70]]


def meet(a, ra, b, rb, branch):
    """Circle intersection written out (independent of chacra), left of a -> b for branch +1."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    span = b - a
    d2 = span @ span
    along = 0.5 + (ra * ra - rb * rb) / (2 * d2)
    height = math.sqrt(ra * ra / d2 - along * along) * branch
    return a + along * span + height * np.array([-span[1], span[0]])


def heading(vector) -> float:
    return math.atan2(vector[1], vector[0])


def wrap(angle):
    return (np.asarray(angle) + math.pi) % (2 * math.pi) - math.pi


def place(row, point):
    return Transform.from_row(row).apply(np.asarray(point, float))


# ------------------------------------------------------------ hand-written mechanism files

FOUR_BAR_JSON = """
{
  "format": "chacra-mechanism", "version": 1, "units": "mm", "character": "hand four-bar", "ground": "frame",
  "bodies": [
    {"id": "frame", "role": "component", "outline": [[-10, -10], [60, -10], [60, 10], [-10, 10]],
     "pose_a": {"rotation_deg": 0, "translation": [0, 0]}, "pose_b": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "crank", "role": "crank", "pose_a": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "coupler", "role": "connector", "pose_a": {"rotation_deg": 0, "translation": [0, 20]}},
    {"id": "rocker", "role": "rocker", "pose_a": {"rotation_deg": 0, "translation": [50, 0]}}
  ],
  "joints": [
    {"id": "motor", "body_a": "frame", "point_a": [0, 0], "body_b": "crank", "point_b": [0, 0]},
    {"id": "tip", "body_a": "crank", "point_a": [0, 20], "body_b": "coupler", "point_b": [0, 0]},
    {"id": "elbow", "body_a": "coupler", "point_a": [30, 40], "body_b": "rocker", "point_b": [-20, 60]},
    {"id": "pivot", "body_a": "rocker", "point_a": [0, 0], "body_b": "frame", "point_b": [50, 0]}
  ],
  "motor": {"joint": "motor"}
}
"""

GEAR_TRAIN_JSON = """
{
  "format": "chacra-mechanism", "version": 1, "units": "mm", "character": "hand gears", "ground": "plate",
  "bodies": [
    {"id": "plate", "role": "component", "outline": [[-30, -30], [110, -30], [110, 70], [-30, 70]],
     "pose_a": {"rotation_deg": 0, "translation": [0, 0]}, "pose_b": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "small", "role": "gear", "pose_a": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "large", "role": "gear", "pose_a": {"rotation_deg": 15, "translation": [50, 0]}},
    {"id": "idler", "role": "gear", "pose_a": {"rotation_deg": -40, "translation": [80, 40]}}
  ],
  "joints": [
    {"id": "motor", "body_a": "plate", "point_a": [0, 0], "body_b": "small", "point_b": [0, 0]},
    {"id": "large-axle", "body_a": "large", "point_a": [0, 0], "body_b": "plate", "point_b": [50, 0]},
    {"id": "idler-axle", "body_a": "plate", "point_a": [80, 40], "body_b": "idler", "point_b": [0, 0]}
  ],
  "gears": [
    {"joint_a": "motor", "joint_b": "large-axle", "ratio": 0.5},
    {"joint_a": "idler-axle", "joint_b": "large-axle", "ratio": 0.8}
  ],
  "motor": {"joint": "motor"}
}
"""

TWO_GEARS_JSON = """
{
  "format": "chacra-mechanism", "version": 1, "units": "mm", "character": "two gears", "ground": "plate",
  "bodies": [
    {"id": "plate", "role": "component", "outline": [[-30, -30], [80, -30], [80, 30], [-30, 30]],
     "pose_a": {"rotation_deg": 0, "translation": [0, 0]}, "pose_b": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "pinion", "role": "gear", "outline": [[-18, -18], [18, -18], [18, 18], [-18, 18]],
     "pose_a": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "wheel", "role": "gear", "outline": [[-30, -30], [30, -30], [30, 30], [-30, 30]],
     "pose_a": {"rotation_deg": 0, "translation": [50, 0]}}
  ],
  "joints": [
    {"id": "motor", "body_a": "plate", "point_a": [0, 0], "body_b": "pinion", "point_b": [0, 0]},
    {"id": "wheel-axle", "body_a": "plate", "point_a": [50, 0], "body_b": "wheel", "point_b": [0, 0]}
  ],
  "gears": [{"joint_a": "motor", "joint_b": "wheel-axle", "ratio": -0.6}],
  "motor": {"joint": "motor"}
}
"""

DANGLING_JSON = """
{
  "format": "chacra-mechanism", "version": 1, "units": "mm", "character": "dangling", "ground": "frame",
  "bodies": [
    {"id": "frame", "role": "component", "outline": [[-10, -10], [10, -10], [10, 10], [-10, 10]],
     "pose_a": {"rotation_deg": 0, "translation": [0, 0]}, "pose_b": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "crank", "role": "crank", "pose_a": {"rotation_deg": 0, "translation": [0, 0]}},
    {"id": "flail", "role": "bar", "pose_a": {"rotation_deg": 45, "translation": [20, 0]}}
  ],
  "joints": [
    {"id": "motor", "body_a": "frame", "point_a": [0, 0], "body_b": "crank", "point_b": [0, 0]},
    {"id": "hinge", "body_a": "crank", "point_a": [20, 0], "body_b": "flail", "point_b": [0, 0]}
  ],
  "motor": {"joint": "motor"}
}
"""


def test_hand_written_four_bar_matches_closed_form():
    mechanism = parse_mechanism(FOUR_BAR_JSON, "four.mechanism.json")
    motion = simulate(mechanism, steps=360)
    assert motion.steps == 360 and motion.findings == ()
    rocker_length = math.hypot(20, 60)
    assert 20 + rocker_length <= 50 + 50  # Grashof, crank shortest: a crank-rocker
    pivot, elbow_a = np.array([50.0, 0.0]), np.array([30.0, 60.0])
    for step in range(0, 360, 7):
        turn = math.radians(motion.motor_deg[step])
        tip = 20.0 * np.array([math.cos(math.pi / 2 + turn), math.sin(math.pi / 2 + turn)])
        elbow = meet(tip, 50.0, pivot, rocker_length, +1.0)
        assert np.allclose(place(motion.poses["crank"][step], [0, 20]), tip, atol=1e-9)
        assert np.allclose(place(motion.poses["coupler"][step], [30, 40]), elbow, atol=1e-9)
        assert np.allclose(place(motion.poses["rocker"][step], [-20, 60]), elbow, atol=1e-9)
        assert np.allclose(motion.poses["coupler"][step][1:], tip, atol=1e-9)
        assert np.allclose(motion.poses["rocker"][step][1:], pivot, atol=1e-12)
        rocker_turn = heading(elbow - pivot) - heading(elbow_a - pivot)
        assert wrap(math.radians(motion.poses["rocker"][step][0]) - rocker_turn) == pytest.approx(0.0, abs=1e-9)
        coupler_turn = heading(elbow - tip) - heading([30.0, 40.0])
        assert wrap(math.radians(motion.poses["coupler"][step][0]) - coupler_turn) == pytest.approx(0.0, abs=1e-9)


def test_hand_written_four_bar_newton_equals_closed_form():
    mechanism = parse_mechanism(FOUR_BAR_JSON)
    closed, newton = simulate(mechanism, 360, "closed-form"), simulate(mechanism, 360, "newton")
    for body in ("crank", "coupler", "rocker"):
        assert np.max(np.abs(closed.poses[body] - newton.poses[body])) < 1e-8


def test_hand_written_two_gears():
    mechanism = parse_mechanism(TWO_GEARS_JSON, "two.mechanism.json")
    assert Kinematics(mechanism).plan.complete
    motion = simulate(mechanism, steps=72)
    assert np.allclose(motion.poses["pinion"][:, 0], motion.motor_deg)
    assert np.allclose(motion.poses["wheel"][:, 0], -0.6 * motion.motor_deg, atol=1e-9)
    assert np.allclose(motion.poses["wheel"][:, 1:], [50.0, 0.0])
    newton = simulate(mechanism, steps=72, solver="newton")
    assert np.allclose(newton.poses["wheel"], motion.poses["wheel"], atol=1e-9)


def test_hand_written_gear_train_with_idler():
    """Gear pairs listed either way round, axles with the plate on either side."""
    mechanism = parse_mechanism(GEAR_TRAIN_JSON, "train.mechanism.json")
    kinematics = Kinematics(mechanism)
    assert kinematics.plan.complete and kinematics.degrees_of_freedom() == 1
    motion = simulate(mechanism, steps=90)
    motor = motion.motor_deg
    # large-axle turns (plate - large): -(large turn) = 0.5 * motor
    large = 15.0 - 0.5 * motor
    # large-axle turn = 0.8 * idler-axle turn (idler - plate)
    idler = -40.0 + (0.5 * motor) / 0.8
    assert np.allclose(motion.poses["small"][:, 0], motor)
    assert np.allclose(motion.poses["large"][:, 0], large, atol=1e-9)
    assert np.allclose(motion.poses["idler"][:, 0], idler, atol=1e-9)
    assert np.allclose(motion.poses["idler"][:, 1:], [80.0, 40.0])
    newton = simulate(mechanism, steps=90, solver="newton")
    for body in ("small", "large", "idler"):
        assert np.allclose(newton.poses[body], motion.poses[body], atol=1e-9)


# ------------------------------------------------------------ simulate


@pytest.mark.parametrize("make", [lambda: four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0), jansen_leg,
                                  lambda: gear_pair(-0.5)])
@pytest.mark.parametrize("steps", [360, 36, 7])
def test_simulate_rows_start_at_pose_a(make, steps):
    mechanism = make()
    motion = simulate(mechanism, steps=steps)
    assert isinstance(motion, Motion)
    assert motion.steps == steps and motion.mechanism == mechanism.character
    assert np.allclose(motion.motor_deg, np.arange(steps) * 360.0 / steps)
    assert set(motion.poses) == {body.id for body in mechanism.bodies}
    for body in mechanism.bodies:
        rows = motion.poses[body.id]
        assert rows.shape == (steps, 3)
        assert Transform.from_row(rows[0]).is_close(body.pose_a, 1e-9)


def test_simulate_shared_example(shared_examples):
    mechanism = load_mechanism(shared_examples / "two-links.mechanism.json")
    motion = simulate(mechanism)
    assert motion.steps == 360 and motion.findings == ()
    for body in mechanism.bodies:
        assert Transform.from_row(motion.poses[body.id][0]).is_close(body.pose_a, 1e-9)
    assert np.allclose(motion.poses["C0"], [0.0, 0.0, 0.0])


def test_simulate_refuses_no_steps():
    with pytest.raises(ValueError):
        simulate(four_bar(20.0, 50.0, 40.0, 50.0), steps=0)


def test_lock_error_carries_the_motor_angle():
    with pytest.raises(LockError) as caught:
        simulate(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    error = caught.value
    expected = math.degrees(math.acos((40.0 ** 2 + 50.0 ** 2 - 75.0 ** 2) / (2 * 40.0 * 50.0))) - 60.0
    assert error.motor_deg == pytest.approx(expected, abs=1e-4)
    assert set(error.bodies) == {"coupler", "rocker"}
    assert str(error).startswith(f"the mechanism locks at motor angle {expected:.2f} degrees")
    assert isinstance(error, KinematicsError)


def test_lock_error_from_newton():
    with pytest.raises(LockError) as caught:
        simulate(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=-60.0), solver="newton")
    expected = 60.0 - math.degrees(math.acos((40.0 ** 2 + 50.0 ** 2 - 15.0 ** 2) / (2 * 40.0 * 50.0)))
    assert caught.value.motor_deg == pytest.approx(expected, abs=1e-4)
    assert f"{expected:.2f} degrees" in str(caught.value)


def test_singular_configuration_is_a_finding_not_an_error():
    motion = simulate(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=10.0))
    assert [f.kind for f in motion.findings] == ["singular"]
    assert motion.findings[0].motor_deg == pytest.approx(170.0)


# ------------------------------------------------------------ degrees of freedom


def with_extra(extra):
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0)
    builder = MechanismBuilder("extra", ground="frame")
    for body in mechanism.bodies:
        builder.add_body(body.id, body.role, body.pose_a, body.pose_b, body.outline)
    builder.joints = list(mechanism.joints)
    builder.motor(mechanism.motor)
    tip = mechanism.body("coupler").pose_a.apply([0.0, 0.0])
    elbow = mechanism.body("rocker").pose_a.apply([40.0, 0.0])
    extra(builder, 0.5 * (tip + elbow))
    return builder.build()


def dangling(builder, middle):
    builder.add_bar("dangler", "bar", middle, middle + [10.0, 5.0])
    builder.pin("coupler", "dangler", middle)


def brace(builder, middle):
    builder.add_bar("brace", "bar", [25.0, -20.0], middle)
    builder.pin("frame", "brace", [25.0, -20.0])
    builder.pin("brace", "coupler", middle)


def test_bar_pinned_at_one_end_has_two_degrees_of_freedom():
    mechanism = with_extra(dangling)
    assert degrees_of_freedom(mechanism) == 2
    assert Kinematics(mechanism).free_bodies() == ("dangler",)
    with pytest.raises(DegreesOfFreedomError) as caught:
        simulate(mechanism)
    assert caught.value.dof == 2 and caught.value.free_bodies == ("dangler",)
    assert str(caught.value) == ("the mechanism has 2 degrees of freedom, not 1: the motor does not determine "
                                 "every body; free to move: dangler")


def test_hand_written_dangling_bar():
    mechanism = parse_mechanism(DANGLING_JSON)
    assert degrees_of_freedom(mechanism) == 2
    with pytest.raises(DegreesOfFreedomError) as caught:
        simulate(mechanism, steps=10)
    assert caught.value.dof == 2
    assert "free to move: flail" in str(caught.value)


def test_over_constrained_has_no_degree_of_freedom():
    mechanism = with_extra(brace)
    assert degrees_of_freedom(mechanism) == 0
    with pytest.raises(DegreesOfFreedomError) as caught:
        simulate(mechanism)
    assert caught.value.dof == 0 and caught.value.free_bodies == ()
    assert str(caught.value) == ("the mechanism has 0 degrees of freedom, not 1: its constraints leave the motor "
                                 "no room to turn")


def test_examples_have_one_degree_of_freedom(shared_examples):
    for mechanism in (four_bar(20.0, 50.0, 40.0, 50.0), jansen_leg(), gear_pair(), gear_pair(1.5),
                      parse_mechanism(FOUR_BAR_JSON), parse_mechanism(GEAR_TRAIN_JSON),
                      load_mechanism(shared_examples / "two-links.mechanism.json")):
        assert degrees_of_freedom(mechanism) == 1


def test_unconnected_body_adds_three_degrees_of_freedom():
    def loose(builder, middle):
        builder.add_bar("loose", "bar", [0.0, 30.0], [10.0, 30.0])

    assert degrees_of_freedom(with_extra(loose)) == 4


# ------------------------------------------------------------ helpers


def test_motor_angles():
    assert np.allclose(motor_angles(4), [0.0, 90.0, 180.0, 270.0])
    assert np.allclose(motor_angles(4, full_turn=True), [0.0, 90.0, 180.0, 270.0, 360.0])
    assert len(motor_angles(360)) == 360 and motor_angles(360)[-1] == pytest.approx(359.0)


def test_joint_gaps(shared_examples):
    mechanism = load_mechanism(shared_examples / "two-links.mechanism.json")
    gaps = joint_gaps(mechanism, "a")
    assert set(gaps) == {joint.id for joint in mechanism.joints}
    assert max(gaps.values()) < 1e-9
    assert max(joint_gaps(mechanism, "b").values()) < 1e-9
    document = json.loads((shared_examples / "two-links.mechanism.json").read_text())
    document["joints"][9]["point_b"] = [18.0, 12.0]  # 5 mm from where it was
    gaps = joint_gaps(parse_mechanism(json.dumps(document)), "a")
    assert gaps["j9"] == pytest.approx(5.0)
    # bodies without a pose B are left out of the pose B gaps
    assert joint_gaps(four_bar(20.0, 50.0, 40.0, 50.0), "b") == {}


def test_trace_in_degrees_and_motion_from_trace():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0)
    result = trace(mechanism, [0.0, 90.0, 180.0])
    assert result.solver == "closed-form"
    assert np.allclose(result.motor_rad, np.radians([0.0, 90.0, 180.0]))
    motion = motion_from_trace(Kinematics(mechanism), result)
    assert np.allclose(motion.motor_deg, [0.0, 90.0, 180.0])
    assert np.allclose(motion.poses["crank"][:, 0], [0.0, 90.0, 180.0])
    assert trace(mechanism, [0.0, 90.0], solver="newton").solver == "newton"


@pytest.mark.parametrize("solver", ["closed-form", "newton"])
@pytest.mark.parametrize("make", [jansen_leg, lambda: gear_pair(-0.5), lambda: four_bar(20.0, 50.0, 40.0, 50.0)])
def test_motion_rows_are_the_trace(make, solver):
    """Every body's [rotation_deg, tx, ty] row, step by step, whichever solver traced it."""
    kinematics = Kinematics(make())
    result = kinematics.trace(np.radians(motor_angles(24)), solver)
    motion = motion_from_trace(kinematics, result)
    for b, body in enumerate(kinematics.compiled.body_ids):
        expected = np.column_stack([np.degrees(result.angles[:, b]), result.positions[:, b]])
        assert motion.poses[body].shape == (24, 3)
        assert np.array_equal(motion.poses[body], expected)
    assert np.array_equal(result.body_angles, result.angles.T)

"""The motor torque against gravity, cross-checked with MuJoCo: the mechanism driven slowly, gravity on.

The model is built as ``chacra verify --dynamics`` builds it (pins along a
spanning tree as hinges, the other pins as equality constraints, the motor a
position servo), with the analysis's own masses, centroids and inertias, no
joint damping, and gravity along -y. Driven at a tenth of a turn per second
the dynamic torque is far below a per cent of the static one, so the
actuator's force is the torque the mechanism needs against gravity.
"""

import math

import mujoco  # a test dependency: never skipped
import numpy as np
import pytest

import chacra
from chacra.analysis.dynamics import _spanning_tree
from chacra.analysis.statics import mass_properties
from chacra.app.analysis import analysis_settings, part_shapes
from chacra.examples import example, four_bar

_METRE = 0.001
_TIMESTEP = 0.0005
_SECONDS_PER_TURN = 10.0


def _model_xml(mechanism, properties) -> str:
    parent, loops = _spanning_tree(mechanism)
    bodies = {b.id: b for b in mechanism.bodies}
    joints = {j.id: j for j in mechanism.joints}
    children = {}
    for child, (above, _) in parent.items():
        children.setdefault(above, []).append(child)
    names = {body_id: f"b{i}" for i, body_id in enumerate(bodies)}

    def body_xml(body_id):
        body, (above, joint_id) = bodies[body_id], parent[body_id]
        relative = body.pose_a.relative_to(bodies[above].pose_a)
        half = math.radians(relative.rotation_deg) / 2
        joint = joints[joint_id]
        point = joint.point_b if joint.body_b == body_id else joint.point_a
        mass = properties[body_id].mass_g * 1e-3
        centre = properties[body_id].centroid
        inertia = max(properties[body_id].inertia_g_mm2 * 1e-9, 1e-12)
        inner = "".join(body_xml(c) for c in children.get(body_id, []))
        return (f'<body name="{names[body_id]}" pos="{relative.translation[0] * _METRE} '
                f'{relative.translation[1] * _METRE} 0" quat="{math.cos(half)} 0 0 {math.sin(half)}">'
                f'<joint name="{joint_id}" type="hinge" axis="0 0 1" pos="{point[0] * _METRE} {point[1] * _METRE} 0" '
                f'damping="0" armature="1e-6"/>'
                f'<inertial pos="{centre[0] * _METRE} {centre[1] * _METRE} 0" mass="{mass}" '
                f'diaginertia="{inertia} {inertia} {inertia}"/>{inner}</body>')

    tree = "".join(body_xml(c) for c in children.get(mechanism.ground, []))
    ground = bodies[mechanism.ground].pose_a
    half = math.radians(ground.rotation_deg) / 2
    equalities = []
    for joint_id in loops:
        joint = joints[joint_id]
        equalities.append(f'<connect body1="{names[joint.body_a]}" body2="{names[joint.body_b]}" '
                          f'anchor="{joint.point_a[0] * _METRE} {joint.point_a[1] * _METRE} 0" solref="0.002 1"/>')
    for gear in mechanism.gears:
        equalities.append(f'<joint joint1="{gear.joint_b}" joint2="{gear.joint_a}" '
                          f'polycoef="0 {gear.ratio} 0 0 0" solref="0.002 1"/>')
    return (f'<mujoco><option gravity="0 -9.81 0" timestep="{_TIMESTEP}" integrator="implicitfast"/>'
            f'<worldbody><body name="{names[mechanism.ground]}" pos="{ground.translation[0] * _METRE} '
            f'{ground.translation[1] * _METRE} 0" quat="{math.cos(half)} 0 0 {math.sin(half)}">{tree}</body>'
            f'</worldbody><equality>{"".join(equalities)}</equality>'
            f'<actuator><position name="motor" joint="{mechanism.motor}" kp="1" kv="0.01"/></actuator></mujoco>')


def _driven(mechanism, properties):
    """(motor angle in radians, actuator torque in N*mm) while the servo turns the motor one revolution."""
    model = mujoco.MjModel.from_xml_string(_model_xml(mechanism, properties))
    data = mujoco.MjData(model)
    address = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, mechanism.motor)]
    settle, steps = int(1.0 / _TIMESTEP), int(_SECONDS_PER_TURN / _TIMESTEP)
    angles, torques = [], []
    # a tenth of a turn more than one, recorded from where the start's jolt has died down
    for step in range(settle + int(1.1 * steps)):
        data.ctrl[0] = 2 * math.pi * max(step - settle, 0) / steps
        mujoco.mj_step(model, data)
        if step > settle + 0.1 * steps and step % 20 == 0:
            angles.append(float(data.qpos[address]))
            torques.append(float(data.actuator_force[0]) / _METRE)
    return np.array(angles), np.array(torques)


def _four_bar_with_plates():
    return four_bar(20, 50, 40, 50)


CASES = {"four-bar": _four_bar_with_plates, "nodding-bird": lambda: chacra.design(example("nodding-bird"), allow_unbuildable=True),
         "dragon-neck": lambda: chacra.design(example("dragon-neck"), allow_unbuildable=True)}


@pytest.mark.parametrize("name", CASES)
def test_the_torque_against_gravity_agrees_with_mujoco(name):
    mechanism = CASES[name]()
    assert mechanism.joint(mechanism.motor).body_a == mechanism.ground  # MuJoCo's hinge turns as the motor does
    analysis = chacra.analyze(mechanism, friction=0.0)
    settings = analysis_settings(friction=0.0)
    shapes = part_shapes(mechanism, settings)
    properties = {b.id: mass_properties(shapes[b.id], settings.thickness, settings.density) for b in mechanism.bodies}
    angles, torques = _driven(mechanism, properties)
    expected = np.interp(np.degrees(angles) % 360, np.append(analysis.motor_deg, 360.0),
                         np.append(analysis.gravity_torque_nmm, analysis.gravity_torque_nmm[0]))
    peak = np.abs(analysis.gravity_torque_nmm).max()
    assert np.abs(torques - expected).max() <= 0.05 * peak, (np.abs(torques - expected).max(), peak)

"""``chacra verify --dynamics``: drive the mechanism in a physics engine (MuJoCo).

A mechanism that only just avoids a singular configuration is valid on paper
but not in plywood: driven for real it can take the other branch there. This
check builds a MuJoCo model of the mechanism (pins along a spanning tree as
hinges, the other pins and the gear pairs as equality constraints, no
gravity, the motor as a stiff position servo turning slowly), drives it one
full revolution, and compares every component with the kinematic solution
at the same motor angle.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from chacra.errors import ChacraError
from chacra.geometry import polygon_area
from chacra.kinematics import Kinematics
from chacra.model import Character, Mechanism

__all__ = ["DynamicsReport", "require_mujoco", "verify_dynamics"]

_METRE = 0.001  # the model is in metres
_DENSITY = 600.0  # kg / m^3, plywood
_THICKNESS = 0.004  # m
_BAR_MASS = 0.002  # kg, for bodies without an outline
_TIMESTEP = 0.0005  # s
_SECONDS_PER_TURN = 6.0


@dataclass(frozen=True)
class DynamicsReport:
    """What the physics run found.

    Attributes
    ----------
    ok : bool
    largest_deviation_mm : float
        Largest distance, over the run, between a component vertex in the physics run and in the
        kinematic solution at the same motor angle.
    pose_b_error_mm : float
        Distance from pose B where the kinematic solution reaches it.
    return_error_mm : float
        Distance from pose A after the full turn.
    tolerance_mm : float
    problems : tuple of str
    """

    ok: bool
    largest_deviation_mm: float
    pose_b_error_mm: float
    return_error_mm: float
    tolerance_mm: float
    problems: tuple[str, ...]

    def describe(self) -> str:
        lines = [f"  dynamics (MuJoCo): {'passes' if self.ok else 'fails'}: largest deviation from the kinematic "
                 f"motion {self.largest_deviation_mm:.3f} mm, pose B error {self.pose_b_error_mm:.3f} mm, "
                 f"back in pose A within {self.return_error_mm:.3f} mm (tolerance {self.tolerance_mm:.2f} mm)"]
        lines += [f"  problem: {p}" for p in self.problems]
        return "\n".join(lines)


def _spanning_tree(mechanism: Mechanism) -> tuple[dict[str, tuple[str, str]], list[str]]:
    """Parent and hinge joint of every body reached from the ground; the joints left over close loops.

    The motor joint and the gear pairs' joints are taken into the tree first, since MuJoCo's
    actuators and joint equalities act on hinges.
    """
    preferred = {mechanism.motor} | {g.joint_a for g in mechanism.gears} | {g.joint_b for g in mechanism.gears}
    joints = sorted(mechanism.joints, key=lambda j: j.id not in preferred)
    parent: dict[str, tuple[str, str]] = {}
    reached, queue = {mechanism.ground}, deque([mechanism.ground])
    while queue:
        body = queue.popleft()
        for joint in joints:
            for near, far in ((joint.body_a, joint.body_b), (joint.body_b, joint.body_a)):
                if near == body and far not in reached:
                    reached.add(far)
                    parent[far] = (body, joint.id)
                    queue.append(far)
    tree_joints = {joint for _, joint in parent.values()}
    return parent, [j.id for j in mechanism.joints if j.id not in tree_joints]


def _mass(body) -> float:
    if body.outline is None:
        return _BAR_MASS
    return max(polygon_area(body.outline) * _METRE ** 2 * _THICKNESS * _DENSITY, _BAR_MASS)


def _model_xml(mechanism: Mechanism, bars_as_cut: bool = False) -> str:
    parent, loops = _spanning_tree(mechanism)
    bodies = {b.id: b for b in mechanism.bodies}
    joints = {j.id: j for j in mechanism.joints}
    children: dict[str, list[str]] = {}
    for child, (above, _) in parent.items():
        children.setdefault(above, []).append(child)
    names = {body_id: f"b{i}" for i, body_id in enumerate(bodies)}
    points: dict[str, list] = {}
    for joint in mechanism.joints:
        points.setdefault(joint.body_a, []).append(np.asarray(joint.point_a, dtype=float))
        points.setdefault(joint.body_b, []).append(np.asarray(joint.point_b, dtype=float))
    holes = {body_id: np.mean(found, axis=0) for body_id, found in points.items()}  # the middle of each body's holes

    def body_xml(body_id: str) -> str:
        body, (above, joint_id) = bodies[body_id], parent[body_id]
        outer = bodies[above].pose_a
        relative = body.pose_a.relative_to(outer)
        half = math.radians(relative.rotation_deg) / 2
        joint = joints[joint_id]
        point = joint.point_b if joint.body_b == body_id else joint.point_a
        if body.outline is not None:
            centre = body.outline.mean(axis=0)
        elif bars_as_cut:  # its mass between its holes, as the plywood bar cut for it has it
            centre = holes.get(body_id, np.asarray(point))
        else:
            centre = np.asarray(point)
        mass = _mass(body)
        inner = "".join(body_xml(c) for c in children.get(body_id, []))
        return (f'<body name="{names[body_id]}" pos="{relative.translation[0] * _METRE} '
                f'{relative.translation[1] * _METRE} 0" quat="{math.cos(half)} 0 0 {math.sin(half)}">'
                f'<joint name="{joint_id}" type="hinge" axis="0 0 1" pos="{point[0] * _METRE} {point[1] * _METRE} 0" '
                f'damping="0.0005" armature="1e-6"/>'
                f'<inertial pos="{centre[0] * _METRE} {centre[1] * _METRE} 0" mass="{mass}" '
                f'diaginertia="{mass * 1e-3} {mass * 1e-3} {mass * 1e-3}"/>{inner}</body>')

    tree = "".join(body_xml(c) for c in children.get(mechanism.ground, []))
    ground_pose = bodies[mechanism.ground].pose_a
    half = math.radians(ground_pose.rotation_deg) / 2
    equalities = []
    for joint_id in loops:
        joint = joints[joint_id]
        anchor = joint.point_a
        equalities.append(f'<connect body1="{names[joint.body_a]}" body2="{names[joint.body_b]}" '
                          f'anchor="{anchor[0] * _METRE} {anchor[1] * _METRE} 0" solref="0.002 1"/>')
    for gear in mechanism.gears:
        equalities.append(f'<joint joint1="{gear.joint_b}" joint2="{gear.joint_a}" '
                          f'polycoef="0 {gear.ratio} 0 0 0" solref="0.002 1"/>')
    return (f'<mujoco><option gravity="0 0 0" timestep="{_TIMESTEP}" integrator="implicitfast"/>'
            f'<worldbody><body name="{names[mechanism.ground]}" pos="{ground_pose.translation[0] * _METRE} '
            f'{ground_pose.translation[1] * _METRE} 0" quat="{math.cos(half)} 0 0 {math.sin(half)}">{tree}</body>'
            f'</worldbody><equality>{"".join(equalities)}</equality>'
            f'<actuator><position name="motor" joint="{mechanism.motor}" kp="20" kv="0.5"/></actuator></mujoco>')


def require_mujoco():
    """The ``mujoco`` module (a dependency of chacra; a broken install gets this one-line message instead).

    Raises
    ------
    ChacraError
        When MuJoCo cannot be imported.
    """
    try:
        import mujoco
    except ImportError as error:  # pragma: no cover - depends on the environment
        raise ChacraError("verify --dynamics needs MuJoCo, which chacra installs: pip install mujoco") from error
    return mujoco


def verify_dynamics(mechanism: Mechanism, character: Character | None = None, *, turns: float = 1.0,
                    samples: int = 240, bars_as_cut: bool = False) -> DynamicsReport:
    """Drive the mechanism in MuJoCo one full revolution and compare it with the kinematic motion.

    With ``bars_as_cut``, a body without an outline (a bare mechanism's bar) has its mass in the middle of
    its holes, as the plywood part cut for it will, rather than on its hinge: the synthesis drives its
    candidates so, to judge them as they will be built.

    Raises
    ------
    ChacraError
        When MuJoCo is not installed, or the mechanism's motor joint is not a hinge of the tree.
    """
    mujoco = require_mujoco()
    from chacra.analysis.verify import verify

    kinematic = verify(mechanism, character)
    tolerance = kinematic.tolerance_mm
    model = mujoco.MjModel.from_xml_string(_model_xml(mechanism, bars_as_cut))
    data = mujoco.MjData(model)
    motor_address = model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, mechanism.motor)]
    names = {body.id: f"b{i}" for i, body in enumerate(mechanism.bodies)}
    body_index = {body.id: mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, names[body.id])
                  for body in mechanism.bodies}
    steps = int(_SECONDS_PER_TURN * turns / _TIMESTEP)
    every = max(steps // samples, 1)
    recorded_motor, recorded = [], []
    components = [b for b in mechanism.components if b.outline is not None]
    settle = int(0.5 / _TIMESTEP)
    for step in range(steps + settle):
        data.ctrl[0] = 2 * math.pi * turns * min(step / steps, 1.0)
        mujoco.mj_step(model, data)
        if step % every == 0 or step == steps + settle - 1:
            recorded_motor.append(float(data.qpos[motor_address]))
            recorded.append([(data.xpos[body_index[b.id]][:2].copy() / _METRE,
                              2 * math.atan2(data.xquat[body_index[b.id]][3], data.xquat[body_index[b.id]][0]))
                             for b in components])
    motor = np.array(recorded_motor)
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.maximum.accumulate(motor))
    problems = []
    if trace.locked is not None:
        problems.append(f"the kinematic motion {trace.locked.describe()}")
        return DynamicsReport(False, math.inf, math.inf, math.inf, tolerance, tuple(problems))
    index = {b: i for i, b in enumerate(kinematics.compiled.body_ids)}
    deviation = np.zeros(len(motor))
    for k, body in enumerate(components):
        local = body.outline[:, 0] + 1j * body.outline[:, 1]
        physical = np.array([complex(*r[k][0]) + np.exp(1j * r[k][1]) * local for r in recorded])
        column = index[body.id]
        rotation = np.exp(1j * trace.angles[:, column])[:, None]
        placed = (trace.positions[:, column, 0] + 1j * trace.positions[:, column, 1])[:, None] + rotation * local
        deviation = np.maximum(deviation, np.abs(physical - placed).max(axis=1))
    largest = float(deviation.max())
    pose_b_error = _pose_error(components, recorded, motor, kinematic.pose_b_motor_deg, character, "b")
    return_error = _pose_error(components, recorded[-1:], motor[-1:], None, character, "a")
    if largest > tolerance:
        where = math.degrees(motor[int(np.argmax(deviation))])
        problems.append(f"the physical motion leaves the kinematic one by {largest:.2f} mm near motor angle "
                        f"{where:.1f} degrees (another assembly branch?)")
    if pose_b_error > tolerance:
        problems.append(f"pose B is missed by {pose_b_error:.2f} mm when driven")
    if return_error > tolerance:
        problems.append(f"the character is {return_error:.2f} mm from pose A after the driven turn")
    return DynamicsReport(not problems, largest, pose_b_error, return_error, tolerance, tuple(problems))


def _pose_error(components, recorded, motor, target_deg, character, pose) -> float:
    """Largest vertex distance to pose a or b, at the recorded sample nearest ``target_deg`` (or the last)."""
    if target_deg is None:
        sample = len(recorded) - 1
    else:
        sample = int(np.argmin(np.abs(np.degrees(motor) - target_deg)))
    worst = 0.0
    for k, body in enumerate(components):
        position, angle = recorded[sample][k]
        if character is not None:
            transform = character.transform(body.id, pose)
        else:
            transform = body.pose_a if pose == "a" else (body.pose_b or body.pose_a)
        expected = transform.apply(body.outline)
        rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        actual = body.outline @ rotation.T + position
        worst = max(worst, float(np.abs(actual - expected).max()))
    return worst

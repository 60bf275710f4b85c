"""A hand-built four-bar and its closed-form motion, shared by the render tests."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from chacra.geometry import Transform
from chacra.model import Body, Joint, Mechanism, Motion

STEPS = 36
GROUND_PIVOT = np.array([0.0, 0.0])
ROCKER_PIVOT = np.array([80.0, 0.0])
CRANK, COUPLER, ROCKER = 25.0, 90.0, 60.0
ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"

BASE_OUTLINE = np.array(
    [[-22, -34], [104, -34], [104, -8], [92, 10], [68, 10], [56, -8], [24, -8], [14, 14], [-14, 14], [-22, -8]],
    dtype=float,
)
FLAG_OUTLINE = np.array(
    [[-7, -7], [52, -5], [58, -22], [92, -4], [96, 0], [92, 4], [58, 22], [52, 5], [-7, 7]], dtype=float
)


def coupler_point(crank_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """Crank tip A and coupler-rocker pin B of the open four-bar at a crank angle."""
    angle = math.radians(crank_deg)
    tip = GROUND_PIVOT + CRANK * np.array([math.cos(angle), math.sin(angle)])
    gap = ROCKER_PIVOT - tip
    distance = float(np.hypot(*gap))
    along = (COUPLER**2 - ROCKER**2 + distance**2) / (2 * distance)
    height = math.sqrt(COUPLER**2 - along**2)
    unit = gap / distance
    normal = np.array([-unit[1], unit[0]])
    return tip, tip + along * unit + height * normal


def heading(vector) -> float:
    return math.degrees(math.atan2(vector[1], vector[0]))


def four_bar_poses(steps: int = STEPS, start_deg: float = 30.0) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    motor = np.arange(steps) * 360.0 / steps
    poses = {name: np.zeros((steps, 3)) for name in ("base", "crank", "coupler", "flag")}
    for index, turn in enumerate(motor):
        crank_deg = start_deg + turn
        tip, pin = coupler_point(crank_deg)
        poses["crank"][index] = [crank_deg % 360.0, *GROUND_PIVOT]
        poses["coupler"][index] = [heading(pin - tip), *tip]
        poses["flag"][index] = [heading(pin - ROCKER_PIVOT), *ROCKER_PIVOT]
    return motor, poses


def make_four_bar() -> tuple[Mechanism, Motion]:
    motor, poses = four_bar_poses()
    first = {name: Transform.from_row(rows[0]) for name, rows in poses.items()}
    bodies = (
        Body("base", "component", first["base"], outline=BASE_OUTLINE, name="Base"),
        Body("crank", "crank", first["crank"], layer=2),
        Body("coupler", "connector", first["coupler"], layer=1),
        Body("flag", "component", first["flag"], outline=FLAG_OUTLINE, color="#9fd3c7", name="Flag"),
    )
    joints = (
        Joint("motor", "base", GROUND_PIVOT, "crank", np.zeros(2)),
        Joint("j2", "crank", np.array([CRANK, 0.0]), "coupler", np.zeros(2)),
        Joint("j3", "coupler", np.array([COUPLER, 0.0]), "flag", np.array([ROCKER, 0.0])),
        Joint("j4", "base", ROCKER_PIVOT, "flag", np.zeros(2)),
    )
    mechanism = Mechanism("Waving flag", "base", bodies, joints, (), "motor")
    return mechanism, Motion("Waving flag", motor, poses)


def make_ten_bodies() -> tuple[Mechanism, Motion]:
    """The four-bar plus six trimmer bars riding on the coupler: ten bodies for timing."""
    mechanism, motion = make_four_bar()
    bodies, joints, poses = list(mechanism.bodies), list(mechanism.joints), dict(motion.poses)
    for index in range(6):
        body_id = f"rider{index}"
        rows = poses["coupler"].copy()
        rows[:, 0] += 10.0 * index
        length = 20.0 + 4 * index
        outline = np.array([[-4, -4], [length, -3], [length, 3], [-4, 4]], dtype=float)
        role = "trimmer" if index % 2 else "propagator"
        bodies.append(Body(body_id, role, Transform.from_row(rows[0]), outline=outline, layer=3))
        joints.append(Joint(f"r{index}", "coupler", np.zeros(2), body_id, np.zeros(2)))
        poses[body_id] = rows
    bigger = Mechanism("Ten bodies", "base", tuple(bodies), tuple(joints), (), "motor")
    return bigger, Motion("Ten bodies", motion.motor_deg, poses)


@pytest.fixture
def four_bar() -> tuple[Mechanism, Motion]:
    return make_four_bar()


@pytest.fixture
def ten_bodies() -> tuple[Mechanism, Motion]:
    return make_ten_bodies()


@pytest.fixture
def artifacts() -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS

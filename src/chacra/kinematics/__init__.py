"""Kinematics: the constraint model of §3.1 and its solvers."""

from chacra.kinematics.compiled import CompiledMechanism, compile_mechanism
from chacra.kinematics.constraints import ConstraintSystem
from chacra.kinematics.plan import Plan, make_plan
from chacra.kinematics.solve import (
    Kinematics,
    degrees_of_freedom,
    joint_gaps,
    lock_error,
    open_joints_in_pose_a,
    motion_from_trace,
    prepared,
    motor_angles,
    simulate,
    trace,
)
from chacra.kinematics.trace import DyadMargin, Trace

__all__ = [
    "CompiledMechanism",
    "compile_mechanism",
    "ConstraintSystem",
    "Plan",
    "make_plan",
    "Kinematics",
    "degrees_of_freedom",
    "joint_gaps",
    "lock_error",
    "open_joints_in_pose_a",
    "motion_from_trace",
    "prepared",
    "motor_angles",
    "simulate",
    "trace",
    "DyadMargin",
    "Trace",
]
